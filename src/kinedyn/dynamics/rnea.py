"""Inverse dynamics by the recursive Newton–Euler algorithm.

The joint torques that produce the accelerations ``qdd`` at ``(q, qd)``::

    tau = M(q) qdd + C(q, qd) qd + G(q) + tau_friction(qd) - Jbar(q)^T F_ext

— the lecture's equation of motion: ``tau`` has to balance gravity, drive
the arm against friction, overcome the centrifugal and Coriolis forces and
the external forces, and still produce the acceleration.
"""

from __future__ import annotations

import numpy as np

from .. import _dispatch


@_dispatch.public(_dispatch.rnea)
def rnea(robot, q, qd, qdd, gravity=None, f_ext=None, friction=True) -> np.ndarray:
    """Joint torques (forces, for prismatic joints; torques about the screw, for helical ones) for the motion
    ``(q, qd, qdd)``: inverse dynamics.

    Recursive Newton–Euler algorithm, R. Featherstone, *Rigid Body Dynamics
    Algorithms*, Springer 2008, Table 5.1, evaluated in base coordinates:
    forward pass ``v_i = v_{i-1} + S_i qd_i``,
    ``a_i = a_{i-1} + S_i qdd_i + v_i x S_i qd_i`` (``a_0 = -g``),
    ``f_i = I_i a_i + v_i x* I_i v_i - f_ext_i``; backward pass
    ``tau_i = S_i^T sum_{k >= i} f_k``. Then the drive terms are added: the
    rotor inertia ``G² Jm qdd_i`` and, with ``friction``, ``G² B qd_i + |G| Tc(sign qd_i)``.

    Parameters
    ----------
    robot : Robot
    q, qd, qdd : array_like, shape (n,) or (N, n)
        Joint values, rates and accelerations (``q`` may name a configuration;
        an (n,) ``qd`` or ``qdd`` is used for every row of a batch).
    gravity : array_like, shape (3,), or 0, optional
        Gravitational acceleration in the base frame; default ``robot.gravity``; ``0`` for none.
    f_ext : array_like, shape (n, 6) or (N, n, 6), optional
        Row ``k - 1``: the wrench ``[f; m]`` the environment applies to link
        ``k``, at the origin of frame ``k``, in base coordinates.
    friction : bool
        Include viscous and Coulomb friction (the rotor inertia is always included).

    Returns
    -------
    ndarray, shape (n,) or (N, n)

    Warns
    -----
    JointLimitWarning
        If a value of ``q`` is outside its joint's limits (computed all the same).

    Examples
    --------
    Holding the two-link arm out horizontally takes ``m g l/2 + m g (l + l/2) = 19.62`` N m
    at the shoulder and ``m g l/2 = 4.905`` N m at the elbow:

    >>> import kinedyn as kd
    >>> arm = kd.load("planar2r")
    >>> arm.rnea([0.0, 0.0], [0.0, 0.0], [0.0, 0.0])
    array([19.62 ,  4.905])
    """
