"""The articulated-body algorithm of one configuration: forward dynamics in O(n).

See :mod:`.spatial_ops` for the angular-first 6-tuples; the articulated
inertias are full 6x6 matrices in the scratch rows.
"""

from numba import njit

from .abi import OK, SINGULAR  # SINGULAR: the status code of a singular inertia matrix
from .joint_model import joint_pose, next_pose, subspace
from .spatial_ops import (FEXT, FRICTION, armature, base_pose, body_inertia, cross_force, cross_motion, friction,
                          inertia_times, wrench_at_origin)

#: A joint whose articulated inertia ``D_i`` is below this fraction of the trace of ``IA_i`` is singular.
SINGULAR_RATIO = 1e-13

# ABA, Featherstone Table 7.1 (base coordinates, so the articulated inertias of children are simply added):
#   pass 1: v_i = v_{i-1} + S_i qd_i,  c_i = v_i x S_i qd_i,  IA_i = I_i,  pA_i = v_i x* I_i v_i - f_ext_i
#   pass 2: U_i = IA_i S_i,  D_i = S_i . U_i + armature_i,  u_i = tau_i - friction_i - S_i . pA_i,
#           IA_{i-1} += IA_i - U_i U_i^T / D_i,  pA_{i-1} += pA_i + Ia c_i + U_i u_i / D_i
#   pass 3: a_0 = -g,  a'_i = a_{i-1} + c_i,  qdd_i = (u_i - U_i . a'_i) / D_i,  a_i = a'_i + S_i qdd_i
# Scratch columns: S 0:6, c 6:12, IA 12:48 (row-major 6x6), pA 48:54, U 54:60, D 60, u 61.

from .abi import ABA_WIDTH  # noqa: E402,F401 - scratch columns per joint, defined once


@njit(cache=True, inline="always")
def aba_into(kd, q, qd, tau, off, gx, gy, gz, fext, foff, flags, w, out):
    n = kd.shape[0] - 2
    T = base_pose(kd)
    v = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    for i in range(n):
        J = joint_pose(kd, i, T)
        S = subspace(kd, i, J)
        T = next_pose(kd, i, J, q[off + i])
        I = body_inertia(kd, i, T)
        qdi = qd[off + i]
        vJ = (S[0] * qdi, S[1] * qdi, S[2] * qdi, S[3] * qdi, S[4] * qdi, S[5] * qdi)
        v = (v[0] + vJ[0], v[1] + vJ[1], v[2] + vJ[2], v[3] + vJ[3], v[4] + vJ[4], v[5] + vJ[5])
        c = cross_motion(v, vJ)
        p = cross_force(v, inertia_times(I, v))
        for r in range(6):
            w[i, r] = S[r]
            w[i, 6 + r] = c[r]
            w[i, 48 + r] = p[r]
        if flags & FEXT:
            e = wrench_at_origin(fext, foff + i, T[9], T[10], T[11])
            for r in range(6):
                w[i, 48 + r] -= e[r]
        m, hx, hy, hz, ixx, iyy, izz, ixy, ixz, iyz = I
        # [[I_O, [h]x], [[h]x^T, m 1]]
        w[i, 12], w[i, 13], w[i, 14], w[i, 15], w[i, 16], w[i, 17] = ixx, ixy, ixz, 0.0, -hz, hy
        w[i, 18], w[i, 19], w[i, 20], w[i, 21], w[i, 22], w[i, 23] = ixy, iyy, iyz, hz, 0.0, -hx
        w[i, 24], w[i, 25], w[i, 26], w[i, 27], w[i, 28], w[i, 29] = ixz, iyz, izz, -hy, hx, 0.0
        w[i, 30], w[i, 31], w[i, 32], w[i, 33], w[i, 34], w[i, 35] = 0.0, hz, -hy, m, 0.0, 0.0
        w[i, 36], w[i, 37], w[i, 38], w[i, 39], w[i, 40], w[i, 41] = -hz, 0.0, hx, 0.0, m, 0.0
        w[i, 42], w[i, 43], w[i, 44], w[i, 45], w[i, 46], w[i, 47] = hy, -hx, 0.0, 0.0, 0.0, m
    for i in range(n - 1, -1, -1):
        D = armature(kd, i)
        trace = D
        u = tau[off + i] - (w[i, 0] * w[i, 48] + w[i, 1] * w[i, 49] + w[i, 2] * w[i, 50] + w[i, 3] * w[i, 51]
                            + w[i, 4] * w[i, 52] + w[i, 5] * w[i, 53])
        if flags & FRICTION:
            u -= friction(kd, i, qd[off + i])
        for r in range(6):
            b = 12 + 6 * r
            U = (w[i, b] * w[i, 0] + w[i, b + 1] * w[i, 1] + w[i, b + 2] * w[i, 2] + w[i, b + 3] * w[i, 3]
                 + w[i, b + 4] * w[i, 4] + w[i, b + 5] * w[i, 5])
            w[i, 54 + r] = U
            D += w[i, r] * U
            trace += w[i, b + r]
        if not D > SINGULAR_RATIO * trace:
            return SINGULAR
        w[i, 60] = D
        w[i, 61] = u
        if i > 0:
            inv = 1.0 / D
            uD = u * inv
            for r in range(6):
                Ur = w[i, 54 + r] * inv
                b = 12 + 6 * r
                acc = w[i, 48 + r] + w[i, 54 + r] * uD
                for s in range(6):
                    Ia = w[i, b + s] - Ur * w[i, 54 + s]
                    w[i - 1, b + s] += Ia
                    acc += Ia * w[i, 6 + s]
                w[i - 1, 48 + r] += acc
    a = (0.0, 0.0, 0.0, -gx, -gy, -gz)
    for i in range(n):
        a = (a[0] + w[i, 6], a[1] + w[i, 7], a[2] + w[i, 8], a[3] + w[i, 9], a[4] + w[i, 10], a[5] + w[i, 11])
        qddi = (w[i, 61] - (w[i, 54] * a[0] + w[i, 55] * a[1] + w[i, 56] * a[2] + w[i, 57] * a[3]
                            + w[i, 58] * a[4] + w[i, 59] * a[5])) / w[i, 60]
        a = (a[0] + w[i, 0] * qddi, a[1] + w[i, 1] * qddi, a[2] + w[i, 2] * qddi,
             a[3] + w[i, 3] * qddi, a[4] + w[i, 4] * qddi, a[5] + w[i, 5] * qddi)
        out[off + i] = qddi
    return OK
