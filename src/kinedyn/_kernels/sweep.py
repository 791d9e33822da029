"""The forward sweep the dynamics algorithms share: one joint step of pose, ``S``, ``v`` and ``c`` or ``a``.

Featherstone 2008 (Tables 5.1, 6.2, 7.1; spatial_v2's ``ID.m``, ``HandC.m``,
``FDab.m``) in world coordinates at the world origin (see
:mod:`.spatial_ops`), so every link-to-link transform ``X_up`` is the
identity and the passes add tuples. Joint ``i`` (0-based) after the link of
world pose ``T``, velocity ``v`` and acceleration ``a``::

    S_i, T_i = jcalc                                  (the joint model)
    v_i = v_{i-1} + S_i qd_i
    c_i = v_i x S_i qd_i                              (velocity-product acceleration)
    a_i = a_{i-1} + S_i qdd_i + c_i,   a_0 = -g       (gravity as a base acceleration)

:func:`joint_step` is the first line (CRBA, gravity), :func:`velocity_step`
the first three (ABA, the Coriolis matrix), :func:`forward_step` all four
(RNEA, the regressor, the acceleration of a point and J̇).

Departure from DESIGN.md ("one forward sweep" that every algorithm consumes):
fk, the Jacobians and the IK step need poses and joint axes only, so they
step the joint model directly (``joint_pose_inline``, ``next_pose_inline``:
this sweep's first line without ``S``, in one compile unit), not through
these functions.
"""

from numba import njit

from ._cache import install as _install_cache
from .joint_model import joint_pose, next_pose, subspace
from .spatial_ops import add6, cross_motion, scale6

_install_cache()  # before any @njit(cache=True): see _cache

ZERO6 = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


@njit(cache=True, inline="always")
def base_acceleration(gx, gy, gz):
    """``a_0 = -g``: the base accelerates up, so every link feels gravity (angular first)."""
    return 0.0, 0.0, 0.0, -gx, -gy, -gz


@njit(cache=True, inline="always")
def joint_step(kd, i, T, qi):
    """``(S_i, T_i)``: joint ``i``'s motion subspace and link ``i + 1``'s world pose from the pose ``T`` before."""
    J = joint_pose(kd, i, T)
    return subspace(kd, i, J), next_pose(kd, i, J, qi)


@njit(cache=True, inline="always")
def velocity_step(kd, i, T, v, qi, qdi):
    """``(S_i, T_i, v_i, c_i)`` from the pose ``T`` and velocity ``v`` of the link before."""
    S, T = joint_step(kd, i, T, qi)
    vJ = scale6(S, qdi)
    v = add6(v, vJ)
    return S, T, v, cross_motion(v, vJ)


@njit(cache=True, inline="always")
def forward_step(kd, i, T, v, a, qi, qdi, qddi):
    """``(S_i, T_i, v_i, a_i)`` from the pose ``T``, velocity ``v`` and acceleration ``a`` of the link before."""
    S, T, v, c = velocity_step(kd, i, T, v, qi, qdi)
    return S, T, v, add6(add6(a, scale6(S, qddi)), c)
