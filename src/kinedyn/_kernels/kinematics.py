"""Forward kinematics and geometric Jacobians of one configuration.

Frames follow :mod:`kinedyn.model.joint`: link ``i``'s frame is
``frame_{i-1} @ origin_i @ motion_i(q_i + offset_i) @ frame_i``. The entry
points take the packed ``kin`` array (see :mod:`.layout`), write into a
caller-allocated ``out`` and return a status code (0 ok, 1 wrong length of
``q``, 2 non-finite ``q``). Their signatures are explicit, so a call with
an array of another dtype, layout or rank raises ``TypeError`` at once and
the Python wrapper takes its validating slow path.
"""

import numpy as np
from numba import njit

from ._cache import install as _install_cache
from ._compile import kernel
from .abi import (AXIS, AXIS_Z, BAD_SHAPE, FLAGS, FRAME, FRAME_IDENTITY, HELICAL, NOT_FINITE, OFFSET, OK, ORIGIN,
                  ORIGIN_IDENTITY, OVERFLOW, PITCH, PRISMATIC, TYPE)

_install_cache()  # before any @njit(cache=True): see _cache


@njit(cache=True, inline="always")
def check_q(kin, q):
    """Status of ``q`` against the model: length and finiteness."""
    if q.shape[0] != kin.shape[0] - 2:
        return BAD_SHAPE
    for i in range(q.shape[0]):
        if not np.isfinite(q[i]):
            return NOT_FINITE
    return OK


@njit(cache=True, inline="always")
def check_out(out):
    """``OVERFLOW`` if the flat result ``out`` holds NaN or infinity (``x - x`` is NaN there), else ``OK``."""
    t = 0.0
    for i in range(out.shape[0]):
        t += out[i] - out[i]
    return OK if t == 0.0 else OVERFLOW


# A pose is a tuple of 12 floats: the rotation row-major, then the translation.
# Tuples stay in registers; small arrays would be allocated on every call.


@njit(cache=True, inline="always")
def read_pose(kin, i, s):
    """The 12-slot transform stored at ``kin[i, s:]`` as a pose tuple.

    (Indexing ``kin[i, ...]`` directly: a row view would cost a reference
    count update on every call.)
    """
    return (kin[i, s], kin[i, s + 1], kin[i, s + 2], kin[i, s + 3], kin[i, s + 4], kin[i, s + 5],
            kin[i, s + 6], kin[i, s + 7], kin[i, s + 8], kin[i, s + 9], kin[i, s + 10], kin[i, s + 11])


@njit(cache=True, inline="always")
def compose(T, kin, i, s):
    """``T @ B`` where ``B`` is the 12-slot transform at ``kin[i, s:]``."""
    a00, a01, a02, a10, a11, a12, a20, a21, a22, ax, ay, az = T
    b00, b01, b02, b10, b11, b12, b20, b21, b22, bx, by, bz = read_pose(kin, i, s)
    return (a00 * b00 + a01 * b10 + a02 * b20, a00 * b01 + a01 * b11 + a02 * b21,
            a00 * b02 + a01 * b12 + a02 * b22,
            a10 * b00 + a11 * b10 + a12 * b20, a10 * b01 + a11 * b11 + a12 * b21,
            a10 * b02 + a11 * b12 + a12 * b22,
            a20 * b00 + a21 * b10 + a22 * b20, a20 * b01 + a21 * b11 + a22 * b21,
            a20 * b02 + a21 * b12 + a22 * b22,
            ax + a00 * bx + a01 * by + a02 * bz, ay + a10 * bx + a11 * by + a12 * bz,
            az + a20 * bx + a21 * by + a22 * bz)


@njit(cache=True, inline="always")
def move(T, kin, i, qi):
    """``T @ motion(axis, qi + offset)`` for joint ``i`` (0-based).

    With ``th = qi + offset``: prismatic, a translation ``th`` along the axis;
    revolute, a rotation ``th`` about it; helical, both, the translation
    being ``pitch * th`` (the two commute: the rotation keeps its axis).
    """
    r00, r01, r02, r10, r11, r12, r20, r21, r22, px, py, pz = T
    th = qi + kin[i, OFFSET]
    ax, ay, az = kin[i, AXIS], kin[i, AXIS + 1], kin[i, AXIS + 2]
    kind = kin[i, TYPE]
    if kind == PRISMATIC:
        return (r00, r01, r02, r10, r11, r12, r20, r21, r22,
                px + th * (r00 * ax + r01 * ay + r02 * az),
                py + th * (r10 * ax + r11 * ay + r12 * az),
                pz + th * (r20 * ax + r21 * ay + r22 * az))
    if kind == HELICAL:
        h = kin[i, PITCH] * th
        px, py, pz = (px + h * (r00 * ax + r01 * ay + r02 * az), py + h * (r10 * ax + r11 * ay + r12 * az),
                      pz + h * (r20 * ax + r21 * ay + r22 * az))
    c, s = np.cos(th), np.sin(th)
    if int(kin[i, FLAGS]) & AXIS_Z:
        return (c * r00 + s * r01, c * r01 - s * r00, r02,
                c * r10 + s * r11, c * r11 - s * r10, r12,
                c * r20 + s * r21, c * r21 - s * r20, r22, px, py, pz)
    v = 1.0 - c
    m00, m01, m02 = c + v * ax * ax, v * ax * ay - s * az, v * ax * az + s * ay
    m10, m11, m12 = v * ax * ay + s * az, c + v * ay * ay, v * ay * az - s * ax
    m20, m21, m22 = v * ax * az - s * ay, v * ay * az + s * ax, c + v * az * az
    return (r00 * m00 + r01 * m10 + r02 * m20, r00 * m01 + r01 * m11 + r02 * m21,
            r00 * m02 + r01 * m12 + r02 * m22,
            r10 * m00 + r11 * m10 + r12 * m20, r10 * m01 + r11 * m11 + r12 * m21,
            r10 * m02 + r11 * m12 + r12 * m22,
            r20 * m00 + r21 * m10 + r22 * m20, r20 * m01 + r21 * m11 + r22 * m21,
            r20 * m02 + r21 * m12 + r22 * m22, px, py, pz)


@njit(cache=True, inline="always")
def joint_frame(kin, i, T):
    """World pose of joint ``i``'s frame (0-based) at ``q = 0`` of that joint, from link ``i``'s pose."""
    if int(kin[i, FLAGS]) & ORIGIN_IDENTITY:
        return T
    return compose(T, kin, i, ORIGIN)


@njit(cache=True, inline="always")
def link_frame(kin, i, J, qi):
    """World pose of link ``i + 1`` from joint ``i``'s frame ``J`` and its value ``qi``."""
    M = move(J, kin, i, qi)
    if int(kin[i, FLAGS]) & FRAME_IDENTITY:
        return M
    return compose(M, kin, i, FRAME)


@njit(cache=True, inline="always")
def pose(kin, q, off, k):
    """World pose of link ``k`` (0..n; ``n + 1`` is the tool) at ``q[off:off + n]``.

    A batch is passed flat with an offset, never as row views ``Q[j]``: in a
    parallel loop every view would update the parent's reference count from
    several threads at once.
    """
    n = kin.shape[0] - 2
    T = read_pose(kin, n, 0)
    for i in range(min(k, n)):
        T = link_frame(kin, i, joint_frame(kin, i, T), q[off + i])
    if k > n:
        T = compose(T, kin, n + 1, 0)
    return T


@njit(cache=True, inline="always")
def write_pose(T, out, f):
    """Write pose ``T`` to ``out[f]`` of an (F, 4, 4) array."""
    for r in range(3):
        out[f, r, 0] = T[3 * r]
        out[f, r, 1] = T[3 * r + 1]
        out[f, r, 2] = T[3 * r + 2]
        out[f, r, 3] = T[9 + r]
        out[f, 3, r] = 0.0
    out[f, 3, 3] = 1.0


@njit(cache=True, inline="always")
def frames_into(kin, q, off, out):
    """Frames 0..n at ``q[off:off + n]`` into ``out`` (n + 1, 4, 4): one pass down the chain."""
    n = kin.shape[0] - 2
    T = read_pose(kin, n, 0)
    write_pose(T, out, 0)
    for i in range(n):
        T = link_frame(kin, i, joint_frame(kin, i, T), q[off + i])
        write_pose(T, out, i + 1)


@njit(cache=True, inline="always")
def jacobian_into(kin, q, off, k, local, px0, py0, pz0, out):
    """Geometric Jacobian (6, min(k, n)) of a point of link ``k`` at ``q[off:]`` into ``out``.

    Column ``i``: ``[z_i x (p - o_i); z_i]`` for a revolute joint,
    ``[z_i; 0]`` for a prismatic one, ``[z_i x (p - o_i) + h_i z_i; z_i]``
    for a helical one of pitch ``h_i``, with ``p = p_k + R_k @ (px0, py0, pz0)``;
    rows ``[v; w]``; in link ``k``'s frame when ``local`` is non-zero.
    """
    n = kin.shape[0] - 2
    m = min(k, n)
    T = read_pose(kin, n, 0)
    for i in range(m):
        J = joint_frame(kin, i, T)
        if int(kin[i, FLAGS]) & AXIS_Z:
            out[3, i], out[4, i], out[5, i] = J[2], J[5], J[8]
        else:
            ax, ay, az = kin[i, AXIS], kin[i, AXIS + 1], kin[i, AXIS + 2]
            out[3, i] = J[0] * ax + J[1] * ay + J[2] * az
            out[4, i] = J[3] * ax + J[4] * ay + J[5] * az
            out[5, i] = J[6] * ax + J[7] * ay + J[8] * az
        out[0, i], out[1, i], out[2, i] = J[9], J[10], J[11]
        T = link_frame(kin, i, J, q[off + i])
    if k > n:
        T = compose(T, kin, n + 1, 0)
    r00, r01, r02, r10, r11, r12, r20, r21, r22, px, py, pz = T
    px += r00 * px0 + r01 * py0 + r02 * pz0
    py += r10 * px0 + r11 * py0 + r12 * pz0
    pz += r20 * px0 + r21 * py0 + r22 * pz0
    for i in range(m):
        zx, zy, zz = out[3, i], out[4, i], out[5, i]
        if kin[i, TYPE] != PRISMATIC:
            dx, dy, dz = px - out[0, i], py - out[1, i], pz - out[2, i]
            vx, vy, vz = zy * dz - zz * dy, zz * dx - zx * dz, zx * dy - zy * dx
            wx, wy, wz = zx, zy, zz
            if kin[i, TYPE] == HELICAL:
                h = kin[i, PITCH]
                vx, vy, vz = vx + h * zx, vy + h * zy, vz + h * zz
        else:
            vx, vy, vz = zx, zy, zz
            wx, wy, wz = 0.0, 0.0, 0.0
        if local:
            vx, vy, vz = (r00 * vx + r10 * vy + r20 * vz, r01 * vx + r11 * vy + r21 * vz,
                          r02 * vx + r12 * vy + r22 * vz)
            wx, wy, wz = (r00 * wx + r10 * wy + r20 * wz, r01 * wx + r11 * wy + r21 * wz,
                          r02 * wx + r12 * wy + r22 * wz)
        out[0, i], out[1, i], out[2, i] = vx, vy, vz
        out[3, i], out[4, i], out[5, i] = wx, wy, wz


# Entry points. ``code`` packs the link index and the frame flag:
# ``code = k + LOCAL * local`` (see ``split_code``).
from .abi import LOCAL  # noqa: E402 - the frame code, defined once


@njit(cache=True, inline="always")
def split_code(code):
    return code % LOCAL, code // LOCAL


# Each entry point takes q as a read-only array: a writable one converts to it (numba's "safe" conversion,
# no copy), so one compiled copy serves both, and the read-only arrays of ``robot.configs`` take the fast
# path too. (Two signatures, writable and read-only, compiled the same code twice on a first run.)
Q_RO = "Array(float64, 1, 'C', readonly=True)"


@kernel(f"int64(float64[:, ::1], {Q_RO}, int64, float64[:, ::1])", cache=True)
def fk(kin, q, k, out):
    """Pose of link ``k`` (``n + 1``: tool) into ``out`` (4, 4); returns a status."""
    status = check_q(kin, q)
    if status == OK:
        T = pose(kin, q, 0, k)
        for r in range(3):
            out[r, 0], out[r, 1], out[r, 2], out[r, 3] = T[3 * r], T[3 * r + 1], T[3 * r + 2], T[9 + r]
            out[3, r] = 0.0
        out[3, 3] = 1.0
        status = check_out(out.reshape(16))
    return status


@kernel(f"int64(float64[:, ::1], {Q_RO}, float64[:, :, ::1])", cache=True)
def fk_all(kin, q, out):
    """Frames 0..n into ``out`` (n + 1, 4, 4); returns a status."""
    status = check_q(kin, q)
    if status == OK:
        frames_into(kin, q, 0, out)
        status = check_out(out.reshape(out.size))
    return status


@kernel(f"int64(float64[:, ::1], {Q_RO}, int64, float64[:, ::1])", cache=True)
def jacobian(kin, q, code, out):
    """Geometric Jacobian of link ``k``'s origin into ``out`` (6, min(k, n)); returns a status."""
    status = check_q(kin, q)
    if status == OK:
        k, local = split_code(code)
        jacobian_into(kin, q, 0, k, local, 0.0, 0.0, 0.0, out)
        status = check_out(out.reshape(out.size))
    return status


@kernel(f"int64(float64[:, ::1], {Q_RO}, int64, float64[::1], float64[:, ::1])", cache=True)
def jacobian_at(kin, q, code, point, out):
    """Geometric Jacobian of a point fixed on link ``k`` (in its frame) into ``out``; returns a status."""
    status = check_q(kin, q) if point.shape[0] == 3 else BAD_SHAPE
    if status == OK:
        k, local = split_code(code)
        jacobian_into(kin, q, 0, k, local, point[0], point[1], point[2], out)
        status = check_out(out.reshape(out.size))
    return status
