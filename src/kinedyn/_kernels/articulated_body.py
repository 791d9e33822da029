"""The articulated-body algorithm of one configuration: forward dynamics in O(n).

Featherstone 2008, Table 7.1 (spatial_v2's ``FDab.m``), in base
coordinates, so the articulated inertias of children are simply added. The
first pass is :func:`.sweep.velocity_step`; see :mod:`.spatial_ops` for the
angular-first 6-tuples. The articulated inertias are full 6x6 matrices in
the scratch rows.

    pass 1:  S_i, v_i, c_i = velocity_step,   IA_i = I_i,   pA_i = v_i x* I_i v_i - f_ext_i
    pass 2:  U_i = IA_i S_i,   D_i = S_i . U_i + armature_i,   u_i = tau_i - friction_i - S_i . pA_i,
             Ia = IA_i - U_i U_i^T / D_i,   IA_{i-1} += Ia,   pA_{i-1} += pA_i + Ia c_i + U_i u_i / D_i
    pass 3:  a_0 = -g,   a'_i = a_{i-1} + c_i,   qdd_i = (u_i - U_i . a'_i) / D_i,   a_i = a'_i + S_i qdd_i
"""

from numba import njit

from ._cache import install as _install_cache
from .abi import OK, SINGULAR  # SINGULAR: the status code of a singular inertia matrix
from .spatial_ops import (FEXT, FRICTION, add6, armature, base_pose, body_inertia, cross_force, dot6, friction,
                          inertia_times, load6, matrix_times, scale6, store, store_inertia_matrix, sub6,
                          wrench_at_origin)
from .sweep import ZERO6, base_acceleration, velocity_step

_install_cache()  # before any @njit(cache=True): see _cache

#: A joint whose articulated inertia ``D_i`` is below this fraction of the trace of ``IA_i`` is singular.
SINGULAR_RATIO = 1e-13

from .abi import ABA_WIDTH  # noqa: E402,F401 - scratch columns per joint, defined once

# Scratch columns (ABA_WIDTH per joint): S_i, c_i, IA_i (row-major 6x6), pA_i, U_i, D_i, u_i.
S_COL = 0
C_COL = 6
IA_COL = 12
PA_COL = 48
U_COL = 54
D_COL = 60
TORQUE_COL = 61     # u_i


@njit(cache=True, inline="always")
def aba_into(kd, q, qd, tau, off, gx, gy, gz, fext, foff, flags, w, out):
    n = kd.shape[0] - 2
    T, v = base_pose(kd), ZERO6
    for i in range(n):
        S, T, v, c = velocity_step(kd, i, T, v, q[off + i], qd[off + i])
        I = body_inertia(kd, i, T)
        pA = cross_force(v, inertia_times(I, v))
        if flags & FEXT:
            pA = sub6(pA, wrench_at_origin(fext, foff + i, T[9], T[10], T[11]))
        store(w, i, S_COL, S)
        store(w, i, C_COL, c)
        store(w, i, PA_COL, pA)
        store_inertia_matrix(w, i, IA_COL, I)
    for i in range(n - 1, -1, -1):
        S = load6(w, i, S_COL)
        U = matrix_times(w, i, IA_COL, S)
        D = dot6(S, U) + armature(kd, i)
        trace = armature(kd, i)
        for r in range(6):
            trace += w[i, IA_COL + 7 * r]
        if not D > SINGULAR_RATIO * trace:
            return SINGULAR
        u = tau[off + i] - dot6(S, load6(w, i, PA_COL))
        if flags & FRICTION:
            u -= friction(kd, i, qd[off + i])
        store(w, i, U_COL, U)
        w[i, D_COL] = D
        w[i, TORQUE_COL] = u
        if i > 0:
            inv = 1.0 / D
            uD = u * inv
            for r in range(6):          # row r of Ia = IA_i - U U^T / D, into the parent's IA and pA
                Ur = U[r] * inv
                b = IA_COL + 6 * r
                acc = w[i, PA_COL + r] + U[r] * uD
                for s in range(6):
                    Ia = w[i, b + s] - Ur * U[s]
                    w[i - 1, b + s] += Ia
                    acc += Ia * w[i, C_COL + s]
                w[i - 1, PA_COL + r] += acc
    a = base_acceleration(gx, gy, gz)
    for i in range(n):
        a = add6(a, load6(w, i, C_COL))
        qddi = (w[i, TORQUE_COL] - dot6(load6(w, i, U_COL), a)) / w[i, D_COL]
        a = add6(a, scale6(load6(w, i, S_COL), qddi))
        out[off + i] = qddi
    return OK
