"""Recursive Newton–Euler: inverse dynamics, gravity torques and joint friction of one configuration.

R. Featherstone, *Rigid Body Dynamics Algorithms*, Springer 2008, Table 5.1
(spatial_v2's ``ID.m``), in base coordinates (see :mod:`.spatial_ops` for
the angular-first 6-tuples): the link-to-link transforms are identities, so
the forward pass is :func:`.sweep.forward_step` and the backward pass a
running sum of the link forces. Cores address a configuration in flat
arrays by offset (``off``).

    forward:   S_i, v_i, a_i = forward_step          a_0 = -g
               f_i = I_i a_i + v_i x* I_i v_i - f_ext_i
    backward:  F = sum_{k >= i} f_k,   tau_i = S_i . F  (+ armature qdd_i + friction)
"""

from numba import njit

from ._cache import install as _install_cache
from .abi import COM, KD_DYN, MASS
from .spatial_ops import (FEXT, FRICTION, add6, armature, base_pose, body_com, body_force, cross, dot6, friction,
                          load6, store, sub6, wrench_at_origin)
from .sweep import ZERO6, base_acceleration, forward_step, joint_step

_install_cache()  # before any @njit(cache=True): see _cache

# Scratch columns of RNEA (abi.RNEA_WIDTH per joint): S_i, then the link force f_i.
S_COL = 0
F_COL = 6


@njit(cache=True, inline="always")
def rnea_into(kd, q, qd, qdd, off, gx, gy, gz, fext, foff, flags, w, out):
    n = kd.shape[0] - 2
    T, v, a = base_pose(kd), ZERO6, base_acceleration(gx, gy, gz)
    for i in range(n):
        S, T, v, a = forward_step(kd, i, T, v, a, q[off + i], qd[off + i], qdd[off + i])
        f = body_force(body_com(kd, i, T), v, a)
        if flags & FEXT:
            f = sub6(f, wrench_at_origin(fext, foff + i, T[9], T[10], T[11]))
        store(w, i, S_COL, S)
        store(w, i, F_COL, f)
    F = ZERO6
    for i in range(n - 1, -1, -1):
        F = add6(F, load6(w, i, F_COL))
        tau = dot6(load6(w, i, S_COL), F) + armature(kd, i) * qdd[off + i]
        if flags & FRICTION:
            tau += friction(kd, i, qd[off + i])
        out[off + i] = tau


# Gravity torques: RNEA with qd = qdd = 0 collapses to tau_i = S_i . sum_{k >= i} (c_k x (-m_k g), -m_k g),
# so the backward pass sums the masses and first moments m_k c_k only.
# Scratch columns (abi.GRAVITY_WIDTH per joint): S_i, m_i, m_i c_i (world).
M_COL = 6
H_COL = 7


@njit(cache=True, inline="always")
def gravity_into(kd, q, off, gx, gy, gz, w, out):
    n = kd.shape[0] - 2
    T = base_pose(kd)
    m_, c_ = KD_DYN + MASS, KD_DYN + COM
    for i in range(n):
        S, T = joint_step(kd, i, T, q[off + i])
        m = kd[i, m_]
        lx, ly, lz = kd[i, c_], kd[i, c_ + 1], kd[i, c_ + 2]
        store(w, i, S_COL, S)
        w[i, M_COL] = m
        w[i, H_COL] = m * (T[9] + T[0] * lx + T[1] * ly + T[2] * lz)
        w[i, H_COL + 1] = m * (T[10] + T[3] * lx + T[4] * ly + T[5] * lz)
        w[i, H_COL + 2] = m * (T[11] + T[6] * lx + T[7] * ly + T[8] * lz)
    M = Hx = Hy = Hz = 0.0
    for i in range(n - 1, -1, -1):
        M += w[i, M_COL]
        Hx += w[i, H_COL]
        Hy += w[i, H_COL + 1]
        Hz += w[i, H_COL + 2]
        nx, ny, nz = cross(Hx, Hy, Hz, -gx, -gy, -gz)
        out[off + i] = dot6(load6(w, i, S_COL), (nx, ny, nz, -M * gx, -M * gy, -M * gz))


@njit(cache=True, inline="always")
def friction_into(kd, qd, off, out):
    for i in range(kd.shape[0] - 2):
        out[off + i] = friction(kd, i, qd[off + i])
