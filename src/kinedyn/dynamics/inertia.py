"""The joint-space inertia matrix ``M(q)`` by the composite-rigid-body algorithm."""

from __future__ import annotations

import numpy as np

from .. import _dispatch


@_dispatch.public(_dispatch.inertia)
def inertia(robot, q) -> np.ndarray:
    """Joint-space inertia matrix ``M(q)``, symmetric positive definite, rotor inertia included.

    Composite-rigid-body algorithm, R. Featherstone, *Rigid Body Dynamics
    Algorithms*, Springer 2008, Table 6.2, in base coordinates: with the
    composite inertias ``IC_i = sum_{k >= i} I_k`` of the links beyond joint
    ``i``, ``F = IC_i S_i`` and ``M_ji = M_ij = S_j^T F`` for ``j <= i``; the
    rotor inertias ``G² Jm`` are added to the diagonal. The kinetic energy is
    ``qd^T M(q) qd / 2``. The full matrix is returned (both triangles).

    Parameters
    ----------
    robot : Robot
    q : array_like, shape (n,) or (N, n), or str

    Returns
    -------
    ndarray, shape (n, n) or (N, n, n)

    Warns
    -----
    JointLimitWarning
        If a value of ``q`` is outside its joint's limits (computed all the same).

    Examples
    --------
    The planar 2R arm stretched out: ``M11 = I1 + I2 + m1 lc1² + m2 (l1² + lc2² + 2 l1 lc2 cos q2)``
    (Spong, Hutchinson & Vidyasagar) with the built-in uniform 1 kg, 1 m rods:

    >>> import kinedyn as kd
    >>> kd.load("planar2r").inertia([0.0, 0.0]).round(6)
    array([[2.666667, 0.833333],
           [0.833333, 0.333333]])
    """
