"""Derivatives of the geometric Jacobian with respect to the joint values (the kinematic Hessian).

For the Jacobian of a point ``p`` fixed on a link, columns ``[v_i; w_i]``
in the base frame (``w_i = z_i`` for a revolute or helical joint, 0 for a
prismatic one; ``v_i = w_i x (p - o_i) + h_i w_i`` for a helical joint of
pitch ``h_i``), a joint ``j`` moves everything beyond it rigidly, so

* ``dw_i/dq_j = w_j x w_i`` for ``j < i``, and 0 for ``j >= i``;
* ``dv_i/dq_j = w_j x v_i`` for ``j <= i``, and ``w_i x v_j`` for ``j > i``

(e.g. R. Haschke, "Kinematic Hessian", or K. M. Lynch and F. C. Park,
*Modern Robotics*, 2017, sec. 5.1; the prismatic cases come out right
because ``w`` is zero for a prismatic joint, the helical ones because the
term ``h_i w_i`` turns with ``w_i``). ``dv_i/dq_j`` is the second
derivative ``d^2 p / dq_i dq_j``, symmetric in ``i, j``.

:func:`hessian` is the public face (``robot.hessian(q)``). For a batch it applies
:func:`jacobian_derivatives` to the Jacobians of the whole batch (a few vector
operations over all configurations at once); for one configuration it takes
the ``k`` slices from the recursive ``Jdot`` kernel instead, ``H[i] =
jacobian_dot(q, e_i)`` (``Jdot = sum_i H[i] qd_i`` is linear in ``qd``), which
is several times faster than numpy on one small array. The two routes are
independent and the tests hold them equal. It is Pinocchio's kinematic Hessian
(``getJointKinematicHessian`` with ``LOCAL_WORLD_ALIGNED``) of the link frame,
re-indexed: Pinocchio's (C++) tensor ``Hp`` (6, k, k) has ``Hp[:, i, j] = H[j, :, i]``
(rows ``[v; w]`` in both; its Python binding hands out the column-major buffer with C strides).
"""

from __future__ import annotations

import numpy as np

from .._validate import as_array, as_q
from ..kinematics import jacobian, jacobian_dot


def cross(a, b) -> np.ndarray:
    """``a x b`` over the last axis (3), broadcasting; several times faster than ``np.cross`` on small arrays."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def jacobian_derivatives(J) -> np.ndarray:
    """``H[j] = dJ/dq_j`` of a base-frame geometric Jacobian of a point.

    Parameters
    ----------
    J : array_like, shape (6, k) or (N, 6, k)

    Returns
    -------
    ndarray, shape (k, 6, k) or (N, k, 6, k)
        ``H[..., j, :, i]`` is the derivative of column ``i`` by joint ``j``.

    >>> import kinedyn as kd
    >>> arm = kd.load("planar2r")
    >>> H = jacobian_derivatives(arm.jacobian([0.0, 0.0]))
    >>> H[1, :2, 1]                       # d(column 2)/dq2 = z x (z x r): back along the link
    array([-1.,  0.])
    """
    J = np.asarray(J, dtype=float)
    single = J.ndim == 2
    if single:
        J = J[None]
    v = np.swapaxes(J[:, :3, :], 1, 2)   # (N, k, 3)
    w = np.swapaxes(J[:, 3:, :], 1, 2)
    k = v.shape[1]
    wv = cross(w[:, :, None, :], v[:, None, :, :])   # [j, i] = w_j x v_i
    ww = cross(w[:, :, None, :], w[:, None, :, :])   # [j, i] = w_j x w_i
    j_idx, i_idx = np.meshgrid(np.arange(k), np.arange(k), indexing="ij")
    upper = (j_idx <= i_idx)[None, :, :, None]
    dv = np.where(upper, wv, np.swapaxes(wv, 1, 2))     # j > i: w_i x v_j
    dw = np.where((j_idx < i_idx)[None, :, :, None], ww, 0.0)
    H = np.concatenate([dv, dw], axis=3)                # (N, j, i, 6)
    H = np.swapaxes(H, 2, 3)                            # (N, j, 6, i)
    return H[0] if single else H


def hessian(robot, q, link=None, point=None) -> np.ndarray:
    """The kinematic Hessian: ``H[i] = dJ/dq_i``, the derivative of the geometric Jacobian by each joint.

    ``J`` is the base-frame Jacobian of ``link`` (or of a ``point`` fixed on
    it), rows ``[v; w]``, as :func:`kinedyn.kinematics.jacobian` gives it;
    ``H[i, :, j] = d J[:, j] / dq_i``. The linear rows are the second
    derivatives of the point's position, ``H[i, :3, j] = d^2 p / dq_i dq_j``
    (symmetric in ``i, j``); the time derivative of the Jacobian is
    ``Jdot = sum_i H[i] qd_i``. A batch: the closed form from the Jacobians' own
    columns; one configuration: ``k`` slices of the recursive ``Jdot`` kernel (see
    the module docstring).

    Parameters
    ----------
    robot : Robot
    q : array_like, shape (n,) or (N, n), or str
    link : int, str or None
        0..n, a link name, or ``None``/``"tool"`` (default) for the tool.
    point : array_like, shape (3,), optional
        A point fixed on the link, in the link's frame; default its origin.

    Returns
    -------
    ndarray, shape (k, 6, k) or (N, k, 6, k)
        ``k = min(link, n)`` joints move the link (the columns of its Jacobian);
        ``k = n`` for the tool.

    Raises
    ------
    ShapeError, NonFiniteError, ArgumentError
        For a bad ``q``, ``point`` or ``link``.

    Examples
    --------
    The two-link arm stretched out: turning joint 2 swings column 1's
    velocity back along the arm, ``d(z x r)/dq2 = z x (z x r2) = -r2``:

    >>> import kinedyn as kd
    >>> arm = kd.load("planar2r")
    >>> H = arm.hessian([0.0, 0.0])
    >>> H.shape, H[1, :2, 0], H[1, :2, 1]
    ((2, 6, 2), array([-1.,  0.]), array([-1.,  0.]))
    """
    Q, batched = as_q(robot, q)
    pt = None if point is None else as_array(point, "point", (3,))
    return hessian_of(robot, Q, batched, link, pt)


def hessian_of(robot, Q: np.ndarray, batched: bool, link, point) -> np.ndarray:
    """:func:`hessian` of validated ``Q`` (N, n): (k, 6, k) for one configuration, (N, k, 6, k) for a batch."""
    if batched:
        return jacobian_derivatives(jacobian(robot, Q, link, point))
    q = Q[0]
    k = min(robot.link_index(link), robot.n)    # joints after the link do not move it
    H = np.empty((k, 6, k))
    e = np.zeros(robot.n)
    for i in range(k):
        e[i] = 1.0
        H[i] = jacobian_dot(robot, q, e, link, point)
        e[i] = 0.0
    return H
