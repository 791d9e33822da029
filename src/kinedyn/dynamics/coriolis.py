"""The Coriolis matrix ``C(q, qd)``, consistent with the Christoffel symbols."""

from __future__ import annotations

import numpy as np

from .. import _dispatch


@_dispatch.public(_dispatch.coriolis)
def coriolis(robot, q, qd) -> np.ndarray:
    """Coriolis and centrifugal matrix ``C(q, qd)`` (n, n), with ``Mdot - 2 C`` skew-symmetric.

    ``C(q, qd) qd`` is the velocity-product part of the inverse dynamics. Of
    the many matrices with that product, this is the one built from the
    Christoffel symbols of the first kind, ``C_ij = sum_k c_ijk qd_k`` with
    ``c_ijk = (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) / 2`` — so that
    ``Mdot = C + C^T`` and ``Mdot - 2 C`` is skew (the passivity property the
    control laws rely on). Computed in O(n²) without symbols: S. Echeandia and
    P. M. Wensing, "Numerical methods to compute the Coriolis matrix and
    Christoffel symbols for rigid-body systems", *J. Comput. Nonlinear Dynam.*
    16(9), 2021: ``C = sum_k J_k^T (I_k Jdot_k + B(I_k, v_k) J_k)`` with
    ``B(I, v) = ((v x*) I - I (v x) + (I v) xbar*) / 2``, accumulated over
    composite bodies as in the CRBA.

    Parameters
    ----------
    robot : Robot
    q, qd : array_like, shape (n,) or (N, n)

    Returns
    -------
    ndarray, shape (n, n) or (N, n, n)

    Warns
    -----
    JointLimitWarning
        If a value of ``q`` is outside its joint's limits (computed all the same).

    Examples
    --------
    Spong's planar 2R: ``C = [[h qd2, h (qd1 + qd2)], [-h qd1, 0]]`` with
    ``h = -m2 l1 lc2 sin(q2)`` (here ``-0.5 sin q2``):

    >>> import kinedyn as kd
    >>> kd.load("planar2r").coriolis([0.0, np.pi / 2], [1.0, 0.0])
    array([[ 0. , -0.5],
           [ 0.5,  0. ]])
    """
