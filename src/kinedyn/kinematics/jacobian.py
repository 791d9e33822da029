"""Jacobians of any link or point, the twist they give, and the analytic (rpy-rate) Jacobian.

The geometric Jacobian of link ``k`` is the lecture's ``J_k``: column ``i``
(joint ``i <= k``) is ``[z_{i-1} x (p - p_{i-1}); z_{i-1}]`` for a revolute
joint, ``[z_{i-1}; 0]`` for a prismatic one and
``[z_{i-1} x (p - p_{i-1}) + h z_{i-1}; z_{i-1}]`` for a helical one of pitch
``h`` (m/rad), where ``z_{i-1}`` is the
joint axis, ``p_{i-1}`` a point on it and ``p`` the point whose velocity is
asked for. Joints after ``k`` do not move link ``k``, so ``J_k`` has ``k``
columns. Rows are ordered ``[v; w]``.
"""

from __future__ import annotations

import numpy as np

from .. import _dispatch
from .._dispatch.kinematics import RPY_WARN_CONDITION  # noqa: F401 - above it the analytic Jacobian warns
from .._validate import as_batch, as_like


@_dispatch.public(_dispatch.jacobian)
def jacobian(robot, q, link=None, point=None, frame="base", kind="geometric") -> np.ndarray:
    """Jacobian of link ``link`` (or of a point fixed on it) at ``q``.

    Parameters
    ----------
    robot : Robot
    q : array_like, shape (n,) or (N, n), or str
    link : int, str or None
        0..n, a link name, or ``None``/``"tool"`` (default) for the tool.
    point : array_like, shape (3,), optional
        A point fixed on the link, in the link's frame; default its origin.
    frame : {"base", "end"}
        Express both rows in the base frame, or in the frame of the link.
    kind : {"geometric", "analytic"}
        ``"analytic"`` maps joint rates to ``[v; roll-, pitch-, yaw-rate]``
        (``R = Rz(y) Ry(p) Rx(r)``); it raises :class:`SingularityError` at
        pitch = ±90°, where the rates do not exist, and warns
        (:class:`SingularityWarning`) within a factor ``RPY_WARN_CONDITION``
        of it.

    Returns
    -------
    ndarray, shape (6, k) or (N, 6, k)
        ``k = min(link, n)`` columns: joints after the link do not move it.

    Warns
    -----
    JointLimitWarning
        If a value of ``q`` is outside its joint's limits (the Jacobian is computed all the same).

    >>> import kinedyn as kd
    >>> arm = kd.load("planar2r")
    >>> arm.jacobian([0.0, 0.0])[:2]          # stretched out: the lecture's singular pose
    array([[0., 0.],
           [2., 1.]])
    """


def rpy_rate_matrix(rpy) -> np.ndarray:
    """``E(rpy)`` with ``w = E @ [roll_rate, pitch_rate, yaw_rate]`` for ``R = Rz(y) Ry(p) Rx(r)``.

    Parameters
    ----------
    rpy : array_like, shape (3,) or (N, 3)

    >>> rpy_rate_matrix([0.0, 0.0, 0.0])
    array([[ 1., -0.,  0.],
           [ 0.,  1.,  0.],
           [-0.,  0.,  1.]])
    """
    rpy, batched = as_batch(rpy, "rpy", (3,))
    p, y = rpy[:, 1], rpy[:, 2]
    cp, sp, cy, sy = np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    z, o = np.zeros_like(p), np.ones_like(p)
    E = np.stack([np.stack([cy * cp, -sy, z], -1),
                  np.stack([sy * cp, cy, z], -1),
                  np.stack([-sp, z, o], -1)], -2)
    return E if batched else E[0]


def velocity(robot, q, qd, link=None, point=None, frame="base") -> np.ndarray:
    """Twist ``[v; w]`` of link ``link`` (or a point on it): ``J_k(q) @ qd[:k]``.

    Parameters
    ----------
    q, qd : array_like, shape (n,) or (N, n)
    link, point, frame : as for :func:`jacobian`

    Returns
    -------
    ndarray, shape (6,) or (N, 6)

    >>> import kinedyn as kd
    >>> kd.load("planar2r").velocity([0.0, 0.0], [1.0, 0.0])[:3]
    array([0., 2., 0.])
    """
    J = jacobian(robot, q, link, point, frame)
    batched = J.ndim == 3
    qd = as_like(robot, qd, "qd", len(J) if batched else 1, batched)
    m = J.shape[-1]
    if batched:
        return np.einsum("nij,nj->ni", J, qd[:, :m])
    return J @ qd[0, :m]
