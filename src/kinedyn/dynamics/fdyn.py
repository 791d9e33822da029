"""Forward dynamics: the joint accelerations that given torques produce.

Solves the lecture's equation of motion for ``qdd``::

    M(q) qdd = tau - C(q, qd) qd - G(q) - tau_friction(qd) + Jbar(q)^T F_ext

by the articulated-body algorithm (O(n), no matrix is formed), or — as a
cross-check — by a Cholesky factorisation of the CRBA's ``M(q)``.
"""

from __future__ import annotations

import numpy as np

from .. import _dispatch


@_dispatch.public(_dispatch.fdyn)
def fdyn(robot, q, qd, tau, gravity=None, f_ext=None, friction=True, method="aba") -> np.ndarray:
    """Joint accelerations ``qdd`` produced by the torques ``tau`` at ``(q, qd)``: forward dynamics.

    ``method="aba"``: the articulated-body algorithm, R. Featherstone, *Rigid
    Body Dynamics Algorithms*, Springer 2008, Table 7.1, in base coordinates
    (pass 1: velocities and bias forces; pass 2, tip to base: articulated
    inertias ``IA_i``, ``U_i = IA_i S_i``, ``D_i = S_i^T U_i + G² Jm``;
    pass 3, base to tip: ``qdd_i = (u_i - U_i^T a'_i) / D_i``). The rotor
    inertia enters ``D_i``, exactly as it enters the diagonal of ``M``.
    ``method="cholesky"``: ``qdd = M^-1 (tau - rnea(q, qd, 0))`` with ``M``
    from the CRBA factorised as ``L L^T`` — O(n³), for cross-checking.

    Coulomb friction is 0 at ``qd = 0`` (no stiction model): a joint at rest
    starts moving under any torque.

    Parameters
    ----------
    robot : Robot
    q, qd, tau : array_like, shape (n,) or (N, n)
    gravity, f_ext, friction : as for :func:`~kinedyn.dynamics.rnea`
    method : {"aba", "cholesky"}

    Returns
    -------
    ndarray, shape (n,) or (N, n)

    Warns
    -----
    JointLimitWarning
        If a value of ``q`` is outside its joint's limits (computed all the same).

    Raises
    ------
    SingularityError
        If ``M(q)`` is singular (a joint that moves no mass and has no rotor inertia).

    Examples
    --------
    Released from rest, stretched out horizontally, the 2R arm starts to fall:

    >>> import kinedyn as kd
    >>> arm = kd.load("planar2r")
    >>> qdd = arm.fdyn([0.0, 0.0], [0.0, 0.0], [0.0, 0.0])
    >>> qdd.round(4)
    array([-12.6129,  16.8171])
    >>> np.allclose(arm.rnea([0.0, 0.0], [0.0, 0.0], qdd), 0.0)
    True
    """
