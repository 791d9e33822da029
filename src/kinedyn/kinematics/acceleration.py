"""Acceleration analysis: the time derivative of the Jacobian, and ``[a; alpha]`` of any link or point.

Differentiating the lecture's velocity relation ``[v; w] = J_k(q) qd`` once
more gives ``[a; alpha] = J_k(q) qdd + Jdot_k(q, qd) qd``: the same Jacobian
times the joint accelerations, plus terms quadratic in the joint rates
(centripetal and Coriolis accelerations). ``a`` is the classical linear
acceleration of the point — the second time derivative of its position —
so for two points of one link ``a_Q = a_P + w x (w x r) + alpha x r``
(``r`` from ``P`` to ``Q``). Computed recursively in the base frame
(Featherstone, *Rigid Body Dynamics Algorithms*, 2008, §2.10–2.11): with
joint motion subspaces ``S_i`` and link velocities ``v_i``,
``Sdot_i = v_i x S_i``, and the column ``i`` of the point Jacobian,
``[s_u + s_w x p; s_w]``, has the derivative ``[sdot_u + sdot_w x p + s_w x v_p; sdot_w]``.

Both functions are the dispatch's own (:func:`kinedyn._dispatch.public`), like every other kernel call.
"""

from __future__ import annotations

import numpy as np

from .. import _dispatch


@_dispatch.public(_dispatch.jacobian_dot)
def jacobian_dot(robot, q, qd, link=None, point=None, frame="base") -> np.ndarray:
    """Time derivative ``Jdot = dJ/dt`` of the Jacobian of link ``link`` (or of a point on it).

    With it the acceleration is ``[a; alpha] = J qdd + Jdot qd``.

    Parameters
    ----------
    robot : Robot
    q, qd : array_like, shape (n,) or (N, n)
        Joint values and rates (``q`` may also name a configuration).
    link : int, str or None
        0..n, a link name, or ``None``/``"tool"`` (default) for the tool.
    point : array_like, shape (3,), optional
        A point fixed on the link, in the link's frame; default its origin.
    frame : {"base", "end"}
        ``"base"``: the derivative of the base-frame Jacobian. ``"end"``: the
        derivative of the link-frame Jacobian ``diag(R^T, R^T) J`` (which
        includes the rotation of the frame itself, so ``J qdd + Jdot qd`` in
        that frame is ``d/dt (R^T [v; w])``, not ``R^T [a; alpha]``).

    Returns
    -------
    ndarray, shape (6, k) or (N, 6, k)
        Rows ``[v; w]``, ``k = min(link, n)`` columns.

    Warns
    -----
    JointLimitWarning
        If a value of ``q`` is outside its joint's limits (computed all the same).

    >>> import kinedyn as kd
    >>> arm = kd.load("planar2r")
    >>> # stretched out, turning joint 1 at 1 rad/s: tip speed 2 m/s, centripetal acceleration 2 m/s^2 inwards
    >>> arm.jacobian_dot([0.0, 0.0], [1.0, 0.0])[:2] @ [1.0, 0.0]
    array([-2.,  0.])
    """


@_dispatch.public(_dispatch.acceleration)
def acceleration(robot, q, qd, qdd, link=None, point=None, frame="base") -> np.ndarray:
    """Acceleration ``[a; alpha]`` of link ``link`` (or a point on it): ``J qdd + Jdot qd``.

    ``a`` is the classical linear acceleration of the point (second time
    derivative of its position), ``alpha`` the angular acceleration of the
    link. No gravity is involved.

    Parameters
    ----------
    robot : Robot
    q, qd, qdd : array_like, shape (n,) or (N, n)
    link, point : as for :func:`jacobian_dot`
    frame : {"base", "end"}
        Coordinates of the result: the base frame, or the link's own frame
        (``R^T a``, ``R^T alpha``).

    Returns
    -------
    ndarray, shape (6,) or (N, 6)

    Warns
    -----
    JointLimitWarning
        If a value of ``q`` is outside its joint's limits (computed all the same).

    >>> import kinedyn as kd
    >>> arm = kd.load("planar2r")
    >>> acc = arm.acceleration([0.0, 0.0], [1.0, 0.0], [0.0, 0.0])   # uniform rotation, arm stretched out
    >>> acc[:3] + 0.0                                              # centripetal: w^2 r = 2 m/s^2 towards the base
    array([-2.,  0.,  0.])
    """
