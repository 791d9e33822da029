"""Recursive Newton–Euler: inverse dynamics, gravity torques and joint friction of one configuration.

R. Featherstone, *Rigid Body Dynamics Algorithms*, Springer 2008, Table 5.1,
in base coordinates (see :mod:`.spatial_ops` for the angular-first 6-tuples):
the link-to-link transforms are identities, so the forward pass adds the
joint terms and the backward pass is a running sum of the link forces.
Cores address a configuration in flat arrays by offset (``off``).
"""

from numba import njit

from .joint_model import joint_pose, next_pose, subspace
from .spatial_ops import (FEXT, FRICTION, armature, base_pose, body_com, body_force, cross, cross_motion, friction,
                          wrench_at_origin)
from .abi import KD_DYN

# RNEA, Featherstone Table 5.1 (base coordinates):
#   v_i = v_{i-1} + S_i qd_i,   a_i = a_{i-1} + S_i qdd_i + v_i x S_i qd_i,   a_0 = -g
#   f_i = I_i a_i + v_i x* I_i v_i - f_ext_i,   tau_i = S_i . sum_{k >= i} f_k  (+ armature qdd + friction)

@njit(cache=True, inline="always")
def forward_step(kd, i, T, v, a, qi, qdi, qddi):
    """One step of the forward pass: ``(S_i, T_i, v_i, a_i)`` from link ``i - 1``'s pose ``T``, ``v``, ``a``.

    The sweep shared by :func:`rnea_into` and the regressor kernel
    (:mod:`.regressor`): ``S_i`` the joint's motion subspace, ``T_i`` link
    ``i``'s world pose, ``v_i = v_{i-1} + S_i qd_i`` and
    ``a_i = a_{i-1} + S_i qdd_i + v_i x S_i qd_i`` (world coordinates).
    """
    J = joint_pose(kd, i, T)
    S = subspace(kd, i, J)
    T = next_pose(kd, i, J, qi)
    vJ = (S[0] * qdi, S[1] * qdi, S[2] * qdi, S[3] * qdi, S[4] * qdi, S[5] * qdi)
    v = (v[0] + vJ[0], v[1] + vJ[1], v[2] + vJ[2], v[3] + vJ[3], v[4] + vJ[4], v[5] + vJ[5])
    c = cross_motion(v, vJ)
    a = (a[0] + S[0] * qddi + c[0], a[1] + S[1] * qddi + c[1], a[2] + S[2] * qddi + c[2],
         a[3] + S[3] * qddi + c[3], a[4] + S[4] * qddi + c[4], a[5] + S[5] * qddi + c[5])
    return S, T, v, a


@njit(cache=True, inline="always")
def rnea_into(kd, q, qd, qdd, off, gx, gy, gz, fext, foff, flags, w, out):
    n = kd.shape[0] - 2
    T = base_pose(kd)
    v = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    a = (0.0, 0.0, 0.0, -gx, -gy, -gz)
    for i in range(n):
        S, T, v, a = forward_step(kd, i, T, v, a, q[off + i], qd[off + i], qdd[off + i])
        f = body_force(body_com(kd, i, T), v, a)
        for r in range(6):
            w[i, r] = S[r]
            w[i, 6 + r] = f[r]
        if flags & FEXT:
            e = wrench_at_origin(fext, foff + i, T[9], T[10], T[11])
            for r in range(6):
                w[i, 6 + r] -= e[r]
    F0 = F1 = F2 = F3 = F4 = F5 = 0.0
    for i in range(n - 1, -1, -1):
        F0 += w[i, 6]
        F1 += w[i, 7]
        F2 += w[i, 8]
        F3 += w[i, 9]
        F4 += w[i, 10]
        F5 += w[i, 11]
        tau = (w[i, 0] * F0 + w[i, 1] * F1 + w[i, 2] * F2 + w[i, 3] * F3 + w[i, 4] * F4 + w[i, 5] * F5
               + armature(kd, i) * qdd[off + i])
        if flags & FRICTION:
            tau += friction(kd, i, qd[off + i])
        out[off + i] = tau


# Gravity torques: RNEA with qd = qdd = 0 collapses to tau_i = S_i . sum_{k >= i} (c_k x (-m_k g), -m_k g).

@njit(cache=True, inline="always")
def gravity_into(kd, q, off, gx, gy, gz, w, out):
    n = kd.shape[0] - 2
    T = base_pose(kd)
    d = KD_DYN
    for i in range(n):
        J = joint_pose(kd, i, T)
        S = subspace(kd, i, J)
        T = next_pose(kd, i, J, q[off + i])
        m = kd[i, d]
        lx, ly, lz = kd[i, d + 1], kd[i, d + 2], kd[i, d + 3]
        for r in range(6):
            w[i, r] = S[r]
        w[i, 6] = m
        w[i, 7] = m * (T[9] + T[0] * lx + T[1] * ly + T[2] * lz)
        w[i, 8] = m * (T[10] + T[3] * lx + T[4] * ly + T[5] * lz)
        w[i, 9] = m * (T[11] + T[6] * lx + T[7] * ly + T[8] * lz)
    M = Hx = Hy = Hz = 0.0
    for i in range(n - 1, -1, -1):
        M += w[i, 6]
        Hx += w[i, 7]
        Hy += w[i, 8]
        Hz += w[i, 9]
        nx, ny, nz = cross(Hx, Hy, Hz, -gx, -gy, -gz)
        out[off + i] = (w[i, 0] * nx + w[i, 1] * ny + w[i, 2] * nz
                        - M * (w[i, 3] * gx + w[i, 4] * gy + w[i, 5] * gz))


@njit(cache=True, inline="always")
def friction_into(kd, qd, off, out):
    for i in range(kd.shape[0] - 2):
        out[off + i] = friction(kd, i, qd[off + i])
