"""The pieces of one Levenberg–Marquardt step of :mod:`.ik`: error, pose and axes, damped solve.

All are inlined into the solver except :func:`evaluate`, which the solver
calls at three places and which is compiled once (that keeps the first
compilation short).
"""

import numpy as np
from numba import njit

from ._cache import install as _install_cache
from ._compile import kernel
from .abi import NOT_FINITE, OK
from .joint_model import joint_axis, joint_pose_inline, next_pose_inline, point_column
from .pose_ops import compose, read_pose

_install_cache()  # before any @njit(cache=True): see _cache

from .abi import BAD_TARGET  # noqa: E402,F401 - status of rigid_status: T is not a rigid transform

# Rows of the ``lim`` array (LIM_ROWS, n).
LO = 0            # bounds of the iteration (-inf/inf for a joint that turns a full circle)
HI = 1
SAMPLE_LO = 2     # restarts draw uniformly in [SAMPLE_LO, SAMPLE_HI]
SAMPLE_HI = 3
WRAP = 4          # 1.0: revolute joint whose range spans a full turn (or is unlimited):
LIMIT_LO = 5      # it iterates unclamped, and the result is the angle nearest to q0
LIMIT_HI = 6      # (mod 2 pi) inside [LIMIT_LO, LIMIT_HI]
LIM_ROWS = 7


@njit(cache=True, inline="always")
def log_rotation(m00, m01, m02, m10, m11, m12, m20, m21, m22):
    """Rotation vector ``theta u`` of the rotation matrix ``M`` (the log map), robust up to theta = pi."""
    c = 0.5 * (m00 + m11 + m22 - 1.0)
    ax, ay, az = 0.5 * (m21 - m12), 0.5 * (m02 - m20), 0.5 * (m10 - m01)
    s = np.sqrt(ax * ax + ay * ay + az * az)
    th = np.arctan2(s, c)
    if c > 0.0:
        f = 1.0 + s * s / 6.0 if s < 1e-8 else th / s
        return f * ax, f * ay, f * az
    # theta >= pi/2: the axis from the symmetric part, u u^T = (sym(M) - c I) / (1 - c)
    d = 1.0 - c
    uxx, uyy, uzz = (m00 - c) / d, (m11 - c) / d, (m22 - c) / d
    uxy, uxz, uyz = 0.5 * (m01 + m10) / d, 0.5 * (m02 + m20) / d, 0.5 * (m12 + m21) / d
    if uxx >= uyy and uxx >= uzz:
        ux = np.sqrt(max(uxx, 0.0))
        uy, uz = uxy / ux, uxz / ux
    elif uyy >= uzz:
        uy = np.sqrt(max(uyy, 0.0))
        ux, uz = uxy / uy, uyz / uy
    else:
        uz = np.sqrt(max(uzz, 0.0))
        ux, uy = uxz / uz, uyz / uz
    norm = np.sqrt(ux * ux + uy * uy + uz * uz)
    if ux * ax + uy * ay + uz * az < 0.0:
        norm = -norm
    f = th / norm
    return f * ux, f * uy, f * uz


@njit(cache=True, inline="always")
def task_error(T, tt, o):
    """``[p_t - p; log(R_t R^T)]`` for pose tuple ``T`` and the target stored row-major at ``tt[o:o + 16]``."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22, px, py, pz = T
    a00, a01, a02, a10, a11, a12 = tt[o], tt[o + 1], tt[o + 2], tt[o + 4], tt[o + 5], tt[o + 6]
    a20, a21, a22 = tt[o + 8], tt[o + 9], tt[o + 10]
    wx, wy, wz = log_rotation(
        a00 * r00 + a01 * r01 + a02 * r02, a00 * r10 + a01 * r11 + a02 * r12, a00 * r20 + a01 * r21 + a02 * r22,
        a10 * r00 + a11 * r01 + a12 * r02, a10 * r10 + a11 * r11 + a12 * r12, a10 * r20 + a11 * r21 + a12 * r22,
        a20 * r00 + a21 * r01 + a22 * r02, a20 * r10 + a21 * r11 + a22 * r12, a20 * r20 + a21 * r21 + a22 * r22)
    return tt[o + 3] - px, tt[o + 7] - py, tt[o + 11] - pz, wx, wy, wz


@njit(cache=True, inline="always")
def pose_axes(kin, q, Z):
    """Tool pose at ``q`` (a pose tuple), recording each joint's world point and axis in ``Z`` (6, n).

    One pass down the chain serves both the error and the Jacobian
    (:func:`jacobian_columns`): ``Z[0:3, i]`` is the origin of joint ``i``'s
    frame, ``Z[3:6, i]`` its axis.
    """
    n = kin.shape[0] - 2
    T = read_pose(kin, n, 0)
    for i in range(n):
        F = joint_pose_inline(kin, i, T)
        Z[0, i], Z[1, i], Z[2, i] = F[9], F[10], F[11]
        Z[3, i], Z[4, i], Z[5, i] = joint_axis(kin, i, F)
        T = next_pose_inline(kin, i, F, q[i])
    return compose(T, kin, n + 1, 0)


@njit(cache=True, inline="always")
def jacobian_columns(kin, Z, px, py, pz, J):
    """The tool Jacobian from ``Z`` into ``J``: column ``i`` is the joint model's :func:`.point_column` at ``p``."""
    for i in range(kin.shape[0] - 2):
        J[0, i], J[1, i], J[2, i], J[3, i], J[4, i], J[5, i] = point_column(
            kin, i, Z[3, i], Z[4, i], Z[5, i], Z[0, i], Z[1, i], Z[2, i], px, py, pz)


@kernel(cache=True)
def evaluate(kin, q, Z, tt, to, e):
    """Tool pose at ``q`` (joint axes into ``Z``) and the task error into ``e`` (6,); returns the tool position.

    Not inlined: the solver evaluates at three places, and one compiled copy keeps compilation short.
    """
    T = pose_axes(kin, q, Z)
    e[0], e[1], e[2], e[3], e[4], e[5] = task_error(T, tt, to)
    return T[9], T[10], T[11]


@njit(cache=True, inline="always")
def weighted_energy(e, w):
    """``E = e^T W e / 2``."""
    return 0.5 * (w[0] * e[0] * e[0] + w[1] * e[1] * e[1] + w[2] * e[2] * e[2]
                  + w[3] * e[3] * e[3] + w[4] * e[4] * e[4] + w[5] * e[5] * e[5])


@njit(cache=True, inline="always")
def masked_norms(e, w):
    """Euclidean norms of the masked position and orientation components of ``e``."""
    p = 0.0
    r = 0.0
    for i in range(3):
        if w[i] > 0.0:
            p += e[i] * e[i]
        if w[i + 3] > 0.0:
            r += e[i + 3] * e[i + 3]
    return np.sqrt(p), np.sqrt(r)


@njit(cache=True, inline="always")
def uniform(state):
    """SplitMix64: the next state and a float in [0, 1)."""
    state = state + np.uint64(0x9E3779B97F4A7C15)
    z = state
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    z = z ^ (z >> np.uint64(31))
    return state, float(z >> np.uint64(11)) * (1.0 / 9007199254740992.0)


@njit(cache=True, inline="always")
def damped_solve(A, lam, free, L, b, n):
    """Solve ``(A + lam I) x = b`` over the ``free`` joints by Cholesky, in place in ``b``.

    Rows and columns of the other joints are dropped (their ``x`` is 0).
    ``L``'s diagonal holds the reciprocals ``1 / L_ii``: one division per
    row instead of one per entry (the divisions are the factorisation's
    latency chain). Returns False if the matrix is not positive definite.
    """
    for i in range(n):
        for j in range(i + 1):
            if not (free[i] and free[j]):
                L[i, j] = 1.0 if i == j else 0.0
                continue
            s = A[i, j] + (lam if i == j else 0.0)
            for k in range(j):
                s -= L[i, k] * L[j, k]
            if i == j:
                if not s > 0.0:
                    return False
                L[i, i] = 1.0 / np.sqrt(s)
            else:
                L[i, j] = s * L[j, j]
    for i in range(n):
        s = b[i] if free[i] else 0.0
        for k in range(i):
            s -= L[i, k] * b[k]
        b[i] = s * L[i, i]
    for i in range(n - 1, -1, -1):
        s = b[i]
        for k in range(i + 1, n):
            s -= L[k, i] * b[k]
        b[i] = s * L[i, i]
    return True


@njit(cache=True, inline="always")
def bounded_step(A, g, lam, q, lim, frozen, free, L, b, dq, n):
    """The damped step ``(A + lam I) dq = g`` with the joint limits as an active set.

    Joints in ``frozen`` (at a limit, with the descent pointing out) stay;
    a free joint whose step would cross its limit is put onto the limit
    and the step of the others is solved again, ``(A_ff + lam I) dq_f =
    g_f - A_fb dq_b`` (at most n passes). Returns False if not positive definite.
    """
    for i in range(n):
        free[i] = not frozen[i]
        dq[i] = 0.0
    for _ in range(n + 1):
        for i in range(n):
            s = 0.0
            if free[i]:
                s = g[i]
                for j in range(n):
                    if not free[j]:
                        s -= A[i, j] * dq[j]
            b[i] = s
        if not damped_solve(A, lam, free, L, b, n):
            return False
        hit = False
        for i in range(n):
            if free[i]:
                dq[i] = b[i]
                v = q[i] + b[i]
                if v < lim[LO, i]:
                    dq[i] = lim[LO, i] - q[i]
                    free[i] = False
                    hit = True
                elif v > lim[HI, i]:
                    dq[i] = lim[HI, i] - q[i]
                    free[i] = False
                    hit = True
        if not hit:
            break
    return True


@njit(cache=True, inline="always")
def rigid_status(T):
    """OK if ``T`` (4, 4) is a finite rigid transform (to 1e-6), else NOT_FINITE or BAD_TARGET."""
    for r in range(4):
        for c in range(4):
            if not np.isfinite(T[r, c]):
                return NOT_FINITE
    if abs(T[3, 0]) > 1e-6 or abs(T[3, 1]) > 1e-6 or abs(T[3, 2]) > 1e-6 or abs(T[3, 3] - 1.0) > 1e-6:
        return BAD_TARGET
    for i in range(3):
        for j in range(3):
            s = T[0, i] * T[0, j] + T[1, i] * T[1, j] + T[2, i] * T[2, j]
            if abs(s - (1.0 if i == j else 0.0)) > 1e-6:
                return BAD_TARGET
    det = (T[0, 0] * (T[1, 1] * T[2, 2] - T[1, 2] * T[2, 1]) - T[0, 1] * (T[1, 0] * T[2, 2] - T[1, 2] * T[2, 0])
           + T[0, 2] * (T[1, 0] * T[2, 1] - T[1, 1] * T[2, 0]))
    return OK if det > 0.0 else BAD_TARGET
