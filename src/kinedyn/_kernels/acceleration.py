"""Acceleration analysis of one configuration: ``Jdot`` and ``[a; alpha]`` of a point of any link.

Spatial quantities as in :mod:`.spatial_ops` (world frame, angular first).
With ``S_i`` the motion subspace of joint ``i`` and ``v_i`` the velocity of
link ``i``, ``Sdot_i = v_i x S_i``; the spatial acceleration of link ``k``
is ``a_k = sum_{i<=k} (S_i qdd_i + Sdot_i qd_i)`` (no gravity here). The
classical (second time derivative) acceleration of a body point ``p`` is
``a_p = a_k,lin + alpha x p + w x v_p`` with ``v_p = v_k,lin + w x p``
(Featherstone 2008, eq. 2.48) — the lecture's ``a_Q = a_P + w x (w x r) + alpha x r``.

Point Jacobian column ``i``: ``[s_u + s_w x p; s_w]``; its time derivative
``[sdot_u + sdot_w x p + s_w x v_p; sdot_w]``. Outputs are linear first.
``code`` packs the link and the frame flag as in :mod:`.kinematics`.
"""

import numpy as np
from numba import njit

from ._compile import kernel
from .abi import ACCELERATION_WIDTH, BAD_SHAPE, OK
from .kinematics import check_out, check_q, compose, split_code
from .pose_ops import KIN_RO
from .spatial_ops import FASTMATH, base_pose, check_vector, cross, cross_motion, store
from .sweep import ZERO6, forward_step


# Scratch columns (abi.ACCELERATION_WIDTH per joint): S_i, Sdot_i.
S_COL = 0
SDOT_COL = 6


@njit(cache=True, inline="always")
def chain_to(kin, q, qd, qdd, off, k, w, use_qdd):
    """Walk to link ``k`` (:func:`.sweep.forward_step`, no gravity): its pose, velocity, acceleration (if ``use_qdd``).

    Stores ``S_i`` and ``Sdot_i = v_i x S_i`` of joints ``i < min(k, n)`` in the scratch rows.
    """
    n = kin.shape[0] - 2
    T, v, a = base_pose(kin), ZERO6, ZERO6
    for i in range(min(k, n)):
        S, T, v, a = forward_step(kin, i, T, v, a, q[off + i], qd[off + i], qdd[off + i] if use_qdd else 0.0)
        store(w, i, S_COL, S)
        store(w, i, SDOT_COL, cross_motion(v, S))
    if k > n:
        T = compose(T, kin, n + 1, 0)
    return T, v, a


@njit(cache=True, inline="always")
def point_of(T, px0, py0, pz0):
    r00, r01, r02, r10, r11, r12, r20, r21, r22, tx, ty, tz = T
    return (tx + r00 * px0 + r01 * py0 + r02 * pz0, ty + r10 * px0 + r11 * py0 + r12 * pz0,
            tz + r20 * px0 + r21 * py0 + r22 * pz0)


@njit(cache=True, inline="always")
def to_local(T, x, y, z):
    """``R^T [x, y, z]`` for the rotation of pose ``T``."""
    return (T[0] * x + T[3] * y + T[6] * z, T[1] * x + T[4] * y + T[7] * z, T[2] * x + T[5] * y + T[8] * z)


@njit(cache=True, inline="always")
def acceleration_into(kin, q, qd, qdd, off, k, local, px0, py0, pz0, w, out, oo):
    """``[a_p; alpha]`` of the point ``(px0, py0, pz0)`` (link-``k`` frame) into ``out[oo:oo + 6]``."""
    T, v, a = chain_to(kin, q, qd, qdd, off, k, w, True)
    px, py, pz = point_of(T, px0, py0, pz0)
    wx, wy, wz = v[0], v[1], v[2]
    c0, c1, c2 = cross(wx, wy, wz, px, py, pz)
    vx, vy, vz = v[3] + c0, v[4] + c1, v[5] + c2
    d0, d1, d2 = cross(a[0], a[1], a[2], px, py, pz)
    e0, e1, e2 = cross(wx, wy, wz, vx, vy, vz)
    ax, ay, az = a[3] + d0 + e0, a[4] + d1 + e1, a[5] + d2 + e2
    bx, by, bz = a[0], a[1], a[2]
    if local:
        ax, ay, az = to_local(T, ax, ay, az)
        bx, by, bz = to_local(T, bx, by, bz)
    out[oo], out[oo + 1], out[oo + 2], out[oo + 3], out[oo + 4], out[oo + 5] = ax, ay, az, bx, by, bz


@njit(cache=True, inline="always")
def jacobian_dot_into(kin, q, qd, off, k, local, px0, py0, pz0, w, out, oo):
    """``Jdot`` (6, m) of the point ``(px0, py0, pz0)`` of link ``k`` into ``out[oo:]`` (row-major, m columns).

    ``local``: the derivative of the link-frame Jacobian ``diag(R^T, R^T) J``,
    i.e. ``diag(R^T, R^T) (Jdot - [w]x J)`` blockwise.
    """
    n = kin.shape[0] - 2
    m = min(k, n)
    T, v, a = chain_to(kin, q, qd, qd, off, k, w, False)
    px, py, pz = point_of(T, px0, py0, pz0)
    wx, wy, wz = v[0], v[1], v[2]
    c0, c1, c2 = cross(wx, wy, wz, px, py, pz)
    vx, vy, vz = v[3] + c0, v[4] + c1, v[5] + c2
    for i in range(m):
        sx, sy, sz = w[i, S_COL], w[i, S_COL + 1], w[i, S_COL + 2]
        tx, ty, tz = w[i, SDOT_COL], w[i, SDOT_COL + 1], w[i, SDOT_COL + 2]
        d0, d1, d2 = cross(tx, ty, tz, px, py, pz)
        e0, e1, e2 = cross(sx, sy, sz, vx, vy, vz)
        lx, ly, lz = w[i, SDOT_COL + 3] + d0 + e0, w[i, SDOT_COL + 4] + d1 + e1, w[i, SDOT_COL + 5] + d2 + e2
        if local:
            f0, f1, f2 = cross(sx, sy, sz, px, py, pz)
            jx, jy, jz = w[i, S_COL + 3] + f0, w[i, S_COL + 4] + f1, w[i, S_COL + 5] + f2
            g0, g1, g2 = cross(wx, wy, wz, jx, jy, jz)
            h0, h1, h2 = cross(wx, wy, wz, sx, sy, sz)
            lx, ly, lz = to_local(T, lx - g0, ly - g1, lz - g2)
            tx, ty, tz = to_local(T, tx - h0, ty - h1, tz - h2)
        out[oo + i] = lx
        out[oo + m + i] = ly
        out[oo + 2 * m + i] = lz
        out[oo + 3 * m + i] = tx
        out[oo + 4 * m + i] = ty
        out[oo + 5 * m + i] = tz


# Compiled cores shared by the entry points and the batched twins (explicit signatures: one copy each).
# They run the configurations j0 <= j < j1 of the flat arrays (a batched twin calls them once per chunk).
CORE_ACCELERATION = (f"void({KIN_RO}, float64[::1], float64[::1], float64[::1], int64, int64, int64, int64,"
                     " float64, float64, float64, float64[:, ::1], float64[::1])")
CORE_JACOBIAN_DOT = (f"void({KIN_RO}, float64[::1], float64[::1], int64, int64, int64, int64, float64, float64,"
                     " float64, float64[:, ::1], float64[::1])")


@kernel(CORE_ACCELERATION, cache=True, fastmath=FASTMATH)
def acceleration_core(kin, q, qd, qdd, j0, j1, k, local, px0, py0, pz0, w, out):
    n = kin.shape[0] - 2
    for j in range(j0, j1):
        acceleration_into(kin, q, qd, qdd, j * n, k, local, px0, py0, pz0, w, out, j * 6)


@kernel(CORE_JACOBIAN_DOT, cache=True, fastmath=FASTMATH)
def jacobian_dot_core(kin, q, qd, j0, j1, k, local, px0, py0, pz0, w, out):
    n = kin.shape[0] - 2
    m = min(k, n)
    for j in range(j0, j1):
        jacobian_dot_into(kin, q, qd, j * n, k, local, px0, py0, pz0, w, out, j * 6 * m)


@kernel(f"int64({KIN_RO}, float64[::1], float64[::1], float64[::1], int64, float64[::1], float64[::1])",
        cache=True, fastmath=FASTMATH)
def acceleration(kin, q, qd, qdd, code, point, out):
    """``[a; alpha]`` (6,) of a point fixed on link ``k``; returns a status."""
    status = check_q(kin, q) if point.shape[0] == 3 else BAD_SHAPE
    if status == OK:
        status = check_vector(kin, qd)
    if status == OK:
        status = check_vector(kin, qdd)
    if status == OK:
        k, local = split_code(code)
        w = np.empty((kin.shape[0] - 2, ACCELERATION_WIDTH))
        acceleration_core(kin, q, qd, qdd, 0, 1, k, local, point[0], point[1], point[2], w, out)
        status = check_out(out)
    return status


@kernel(f"int64({KIN_RO}, float64[::1], float64[::1], int64, float64[::1], float64[:, ::1])", cache=True,
        fastmath=FASTMATH)
def jacobian_dot(kin, q, qd, code, point, out):
    """``Jdot`` (6, min(k, n)) of a point fixed on link ``k``; returns a status."""
    status = check_q(kin, q) if point.shape[0] == 3 else BAD_SHAPE
    if status == OK:
        status = check_vector(kin, qd)
    if status == OK:
        k, local = split_code(code)
        w = np.empty((kin.shape[0] - 2, ACCELERATION_WIDTH))
        jacobian_dot_core(kin, q, qd, 0, 1, k, local, point[0], point[1], point[2], w, out.reshape(out.size))
        status = check_out(out.reshape(out.size))
    return status
