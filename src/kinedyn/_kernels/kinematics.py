"""Forward kinematics and geometric Jacobians of one configuration.

Frames follow :mod:`kinedyn.model.joint`: link ``i``'s frame is
``frame_{i-1} @ origin_i @ motion_i(q_i + offset_i) @ frame_i``, each step
and each Jacobian column the joint model's (:mod:`.joint_model`). The entry
points take the packed, read-only ``kin`` array (see :mod:`.abi`), write into a
caller-allocated ``out`` and return a status code (0 ok, 1 wrong length of
``q``, 2 non-finite ``q``). Their signatures are explicit, so a call with
an array of another dtype, layout or rank raises ``TypeError`` at once and
the Python wrapper takes its validating slow path.
"""

import numpy as np
from numba import njit

from ._cache import install as _install_cache
from ._compile import kernel
from .abi import BAD_SHAPE, NOT_FINITE, OK, OVERFLOW
from .joint_model import joint_axis, joint_pose_inline, next_pose_inline, point_column
from .pose_ops import KIN_RO, compose, read_pose  # noqa: F401 - compose, read_pose: used by the IK step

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
        T = next_pose_inline(kin, i, joint_pose_inline(kin, i, T), q[off + i])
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
        T = next_pose_inline(kin, i, joint_pose_inline(kin, i, T), q[off + i])
        write_pose(T, out, i + 1)


@njit(cache=True, inline="always")
def jacobian_into(kin, q, off, k, local, px0, py0, pz0, out):
    """Geometric Jacobian (6, min(k, n)) of a point of link ``k`` at ``q[off:]`` into ``out``.

    Column ``i``: the joint model's :func:`.joint_model.point_column` at
    ``p = p_k + R_k @ (px0, py0, pz0)`` (``[z_i x (p - o_i); z_i]`` for a
    revolute joint); rows ``[v; w]``; in link ``k``'s frame when ``local`` is non-zero.
    """
    n = kin.shape[0] - 2
    m = min(k, n)
    T = read_pose(kin, n, 0)
    for i in range(m):
        J = joint_pose_inline(kin, i, T)
        out[0, i], out[1, i], out[2, i] = J[9], J[10], J[11]
        out[3, i], out[4, i], out[5, i] = joint_axis(kin, i, J)
        T = next_pose_inline(kin, i, J, q[off + i])
    if k > n:
        T = compose(T, kin, n + 1, 0)
    r00, r01, r02, r10, r11, r12, r20, r21, r22, px, py, pz = T
    px += r00 * px0 + r01 * py0 + r02 * pz0
    py += r10 * px0 + r11 * py0 + r12 * pz0
    pz += r20 * px0 + r21 * py0 + r22 * pz0
    for i in range(m):
        vx, vy, vz, wx, wy, wz = point_column(kin, i, out[3, i], out[4, i], out[5, i], out[0, i], out[1, i],
                                              out[2, i], px, py, pz)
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


@kernel(f"int64({KIN_RO}, {Q_RO}, int64, float64[:, ::1])", cache=True)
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


@kernel(f"int64({KIN_RO}, {Q_RO}, float64[:, :, ::1])", cache=True)
def fk_all(kin, q, out):
    """Frames 0..n into ``out`` (n + 1, 4, 4); returns a status."""
    status = check_q(kin, q)
    if status == OK:
        frames_into(kin, q, 0, out)
        status = check_out(out.reshape(out.size))
    return status


@kernel(f"int64({KIN_RO}, {Q_RO}, int64, float64[:, ::1])", cache=True)
def jacobian(kin, q, code, out):
    """Geometric Jacobian of link ``k``'s origin into ``out`` (6, min(k, n)); returns a status."""
    status = check_q(kin, q)
    if status == OK:
        k, local = split_code(code)
        jacobian_into(kin, q, 0, k, local, 0.0, 0.0, 0.0, out)
        status = check_out(out.reshape(out.size))
    return status


@kernel(f"int64({KIN_RO}, {Q_RO}, int64, float64[::1], float64[:, ::1])", cache=True)
def jacobian_at(kin, q, code, point, out):
    """Geometric Jacobian of a point fixed on link ``k`` (in its frame) into ``out``; returns a status."""
    status = check_q(kin, q) if point.shape[0] == 3 else BAD_SHAPE
    if status == OK:
        k, local = split_code(code)
        jacobian_into(kin, q, 0, k, local, point[0], point[1], point[2], out)
        status = check_out(out.reshape(out.size))
    return status
