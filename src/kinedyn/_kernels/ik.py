"""Levenberg–Marquardt inverse kinematics over the compiled ``kin`` array.

One solve runs the damped least-squares iteration of Levenberg and
Marquardt on the task error ``e = [p_t - p; log(R_t R^T)]`` (position, then
orientation as a rotation vector in the base frame), weighted by the mask
``w`` (6 weights, 0 drops a component; see TASK below):

    (J^T W J + lambda I) dq = J^T W e

with the damping ``lambda`` adapted from the gain ratio of each trial step
(Nielsen's rule: H. B. Nielsen, "Damping parameter in Marquardt's method",
IMM-REP-1999-05, DTU, 1999; K. Madsen, H. B. Nielsen and O. Tingleff,
"Methods for non-linear least squares problems", 2nd ed., DTU, 2004, §3.2).
A trial is accepted only if it lowers ``E = e^T W e / 2``, so the iteration
is a descent method through and near singularities, where the damping keeps
the step finite. One pass down the chain gives both the pose and the joint
axes of the Jacobian (:func:`.ik_step.pose_axes`).

Joint limits are an active set: a joint at a limit whose descent direction
points outwards is frozen for the step, and a free joint whose step would
cross its limit is put onto it while the step of the others is solved again.
Revolute joints whose range spans a full turn iterate unclamped and are
returned at the angle nearest to the initial guess inside their range.

A run starts with the damping ``lambda_0 = min(LAMBDA0, E_0)`` (relative
to the largest diagonal entry of ``J^T W J``; ``E_0`` is the error at the
start), and the damping is held to the order of the error, ``lambda <=
TAIL lambda_0 E / E_0``: near the solution the iteration becomes
Gauss-Newton and converges quadratically, as with the damping
``lambda = ||e||^2`` of N. Yamashita and M. Fukushima, "On the rate of
convergence of the Levenberg-Marquardt method", Computing Suppl. 15,
2001, pp. 239-249, or Sugihara's ``lambda = E + w_n`` (T. Sugihara,
"Solvability-unconcerned inverse kinematics by the Levenberg-Marquardt
method", IEEE Trans. Robotics 27(5), 2011).

A run ends when it converges, when it stops descending (E falls by less
than WINDOW_DROP over WINDOW iterations while the damping is not coming
down from above LAMBDA_LOW, three steps in a row gain almost nothing, or
FLAT_STEPS steps in a row blocked by a joint limit gain less than
FLAT_GAIN), when the damping saturates, or after ``max_iter`` iterations.
Then it restarts from a random configuration inside the limits drawn from
a seeded SplitMix64 stream, the same stream for every target, so that a
batch solves each target exactly as a single call does.

Output layout (one row per target, ``n + INFO`` floats): the joint values,
then position error (m), orientation error (rad), iterations, restarts
used, and the status code below.
"""

import numpy as np
from numba import njit, prange

from ._cache import install as _install_cache
from ._compile import kernel
from .ik_step import (HI, LIM_ROWS, LIMIT_HI, LIMIT_LO, LO, SAMPLE_HI, SAMPLE_LO, WRAP, bounded_step, evaluate,
                      jacobian_columns, masked_norms, rigid_status, uniform, weighted_energy)
from .kinematics import check_q
from .abi import BAD_SHAPE, OK
from .pose_ops import KIN_RO

_install_cache()  # before any @njit(cache=True): see _cache

# The output row (offsets after the n joint values) and the outcomes of a solve (out[n + STATUS]): see .abi.
from .abi import (AT_LIMIT, CENTRE, CONVERGED, INFO, ITERATIONS, MAX_ITER, OUT_OF_REACH, POS_ERR,  # noqa: E402,F401
                  REACH, RESTARTS, ROT_ERR, STALLED, STATUS, TASK)

# The ``task`` array (TASK,): the 6 weights [x, y, z, wx, wy, wz], then a point
# c (3) on joint 1's axis and a radius r such that the tool origin is always
# within r of c. A target beyond r (in the weighted position components) is
# out of reach for certain: only OUT_OF_REACH_RUNS runs look for the closest q.
OUT_OF_REACH_RUNS = 3

# Status of a call of ``solve`` besides OK / BAD_SHAPE / NOT_FINITE and BAD_TARGET: BAD_OPTION (see .abi).
from .abi import BAD_OPTION  # noqa: E402

CHUNK = 16          # targets per parallel chunk
LAMBDA0 = 1e-1      # initial damping min(LAMBDA0, E_0), relative to the largest diagonal entry of J^T W J
TAIL = 100.0        # after each accepted step lambda <= TAIL * lambda_0 * E / E_0 (E_0: the run's start)
WINDOW = 5          # iterations over which a run must descend ...
WINDOW_DROP = 0.9   # ... to below this fraction of its error
LAMBDA_LOW = 1e-3   # ... unless the damping is still coming down from above this (relative, like LAMBDA0)
FLAT_GAIN = 0.01    # a step with a joint blocked by its limit that lowers E by less than this fraction ...
FLAT_STEPS = 3      # ... this many times in a row: the run is stalled at the limit
TWO_PI = 2.0 * np.pi


# Explicit, with int64 offsets: ``solve`` passes literal zeros, which would otherwise compile a second copy
# of this (the largest) kernel beside the one ``solve_path`` and ``solve_batch`` use.
SOLVE_ONE = (f"void({KIN_RO}, float64[::1], int64, float64[::1], int64, float64[:, ::1], float64[::1], float64,"
             " float64, int64, int64, int64, float64[::1], int64, float64[:, ::1], boolean[:, ::1])")


@kernel(SOLVE_ONE, cache=True)
def solve_one(kin, tt, to, q0, qo, lim, w, tol_p, tol_r, max_iter, restarts, seed, out, oo, S, F):
    """Solve one target (``tt[to:to + 16]``) from ``q0[qo:qo + n]``; write the row ``out[oo:oo + n + INFO]``.

    ``S`` (24 + 2 n, n) and ``F`` (2, n) are scratch, see :func:`scratch`.
    """
    n = kin.shape[0] - 2
    J, A, L = S[0:6], S[6:6 + n], S[6 + n:6 + 2 * n]
    Z, Zt = S[6 + 2 * n:12 + 2 * n], S[12 + 2 * n:18 + 2 * n]
    g, dq, q, qt = S[18 + 2 * n], S[19 + 2 * n], S[20 + 2 * n], S[21 + 2 * n]
    best, b = S[22 + 2 * n], S[23 + 2 * n]
    fixed, free = F[0], F[1]
    e = np.empty(6)
    et = np.empty(6)
    state = np.uint64(seed)
    far = 0.0
    for k in range(3):
        if w[k] > 0.0:
            d = tt[to + 4 * k + 3] - w[CENTRE + k]
            far += d * d
    unreachable = np.sqrt(far) > w[REACH] * (1.0 + 1e-9) + 1e-12
    if unreachable:
        restarts = min(restarts, OUT_OF_REACH_RUNS - 1)
    tol_p2, tol_r2 = tol_p * tol_p, tol_r * tol_r
    best_E = np.inf
    best_status = MAX_ITER
    total = 0
    status = MAX_ITER
    runs = 0
    for run in range(restarts + 1):
        runs = run
        for i in range(n):
            if run == 0:
                v = q0[qo + i]
            else:
                state, u = uniform(state)
                v = lim[SAMPLE_LO, i] + u * (lim[SAMPLE_HI, i] - lim[SAMPLE_LO, i])
            q[i] = min(max(v, lim[LO, i]), lim[HI, i])
        px, py, pz = evaluate(kin, q, Z, tt, to, e)
        E = weighted_energy(e, w)
        best_here = False
        if E < best_E:
            best_E = E
            best_here = True
            for i in range(n):
                best[i] = q[i]
        p, r = masked_norms(e, w)
        if p * p <= tol_p2 and r * r <= tol_r2:
            status = CONVERGED
            for i in range(n):     # the q that converged, even if an earlier run came lower in E
                best[i] = q[i]     # (with a loose tol: smaller in one component, larger in the other)
            break
        run_status = MAX_ITER
        lam = -1.0
        nu = 2.0
        scale = 1.0
        slow = 0
        flat = 0
        fresh = False
        E_start = E
        lam_start = 1.0
        E_window = E
        lam_window = np.inf
        for it in range(max_iter):
            total += 1
            if not fresh:
                jacobian_columns(kin, Z, px, py, pz, J)
                for i in range(n):
                    s = 0.0
                    for k in range(6):
                        s += w[k] * J[k, i] * e[k]
                    g[i] = s
                    for j in range(i + 1):
                        s = 0.0
                        for k in range(6):
                            s += w[k] * J[k, i] * J[k, j]
                        A[i, j] = s
                        A[j, i] = s
                    fixed[i] = (q[i] <= lim[LO, i] and g[i] < 0.0) or (q[i] >= lim[HI, i] and g[i] > 0.0)
                if lam < 0.0:
                    scale = 0.0
                    for i in range(n):
                        scale = max(scale, A[i, i])
                    scale = max(scale, 1e-12)
                    lam = min(LAMBDA0, E_start) * scale    # near the target, damping of the order of E
                    lam_start = lam
                fresh = True
            if not bounded_step(A, g, lam, q, lim, fixed, free, L, b, dq, n):
                lam *= nu
                nu *= 2.0
                continue
            pred = 0.0       # decrease of the quadratic model: g.dq - dq.A.dq / 2
            step = 0.0
            for i in range(n):
                s = 0.0
                for j in range(n):
                    s += A[i, j] * dq[j]
                pred += dq[i] * (g[i] - 0.5 * s)
                step = max(step, abs(dq[i]))
                qt[i] = min(max(q[i] + dq[i], lim[LO, i]), lim[HI, i])
            tx, ty, tz = evaluate(kin, qt, Zt, tt, to, et)
            En = weighted_energy(et, w)
            blocked = False
            for i in range(n):
                blocked = blocked or not free[i]
            flat = flat + 1 if blocked and not En < (1.0 - FLAT_GAIN) * E else 0
            if En < E:
                rho = (E - En) / pred if pred > 0.0 else 1.0
                t = 2.0 * rho - 1.0
                lam *= max(1.0 / 3.0, 1.0 - t * t * t)
                # lambda of the order of E near the solution: the undamped Gauss-Newton tail, quadratic
                lam = min(lam, TAIL * lam_start * (En / E_start))
                nu = 2.0
                slow = slow + 1 if E - En < 1e-6 * E and rho < 0.5 else 0
                E = En
                e, et = et, e
                px, py, pz = tx, ty, tz
                for i in range(n):
                    q[i] = qt[i]
                Z, Zt = Zt, Z
                fresh = False
                if E < best_E:
                    best_E = E
                    best_here = True
                    for i in range(n):
                        best[i] = q[i]
                p, r = masked_norms(e, w)
                if p * p <= tol_p2 and r * r <= tol_r2:
                    run_status = CONVERGED
                    break
                if slow >= 3 or flat >= FLAT_STEPS:
                    run_status = STALLED
                    break
            else:
                lam *= nu
                nu *= 2.0
                if lam > 1e10 * scale or step < 1e-15 or flat >= FLAT_STEPS:
                    run_status = STALLED
                    break
            if (it + 1) % WINDOW == 0:
                # no real descent over the window, and not because the damping is still coming down from high
                if E > WINDOW_DROP * E_window and (lam > 0.01 * lam_window or lam < LAMBDA_LOW * scale):
                    run_status = STALLED
                    break
                E_window = E
                lam_window = lam
        if run_status == STALLED:
            for i in range(n):
                if fixed[i] or flat >= FLAT_STEPS and (q[i] <= lim[LO, i] or q[i] >= lim[HI, i]):
                    run_status = AT_LIMIT
        if best_here:
            best_status = run_status
        if run_status == CONVERGED:
            status = CONVERGED
            for i in range(n):
                best[i] = q[i]
            break
        status = best_status
    for i in range(n):
        v = best[i]
        if lim[WRAP, i] != 0.0:
            v += TWO_PI * np.round((q0[qo + i] - v) / TWO_PI)
            if v > lim[LIMIT_HI, i]:
                v -= TWO_PI
            elif v < lim[LIMIT_LO, i]:
                v += TWO_PI
        q[i] = v
    for i in range(n):
        out[oo + i] = q[i]
    evaluate(kin, q, Z, tt, to, e)
    p, r = masked_norms(e, w)
    if status == CONVERGED and not (p <= tol_p and r <= tol_r):
        status = MAX_ITER
    if unreachable and status != CONVERGED:
        status = OUT_OF_REACH
    out[oo + n + POS_ERR] = p
    out[oo + n + ROT_ERR] = r
    out[oo + n + ITERATIONS] = total
    out[oo + n + RESTARTS] = runs
    out[oo + n + STATUS] = status


@njit(cache=True, inline="always")
def scratch(n):
    """Scratch of one solver: rows J (6), A and L (n each), Z and Zt (6 each), g, dq, q, qt, best, b; flags."""
    return np.empty((24 + 2 * n, n)), np.empty((2, n), dtype=np.bool_)


@kernel(f"int64({KIN_RO}, float64[:, ::1], float64[::1], float64[:, ::1], float64[::1], float64, float64,"
        " int64, int64, int64, float64[::1])", cache=True)
def solve(kin, T, q0, lim, w, tol_p, tol_r, max_iter, restarts, seed, out):
    """Solve for one target ``T`` (4, 4) from ``q0``; the row goes to ``out`` (n + INFO,). Returns a status."""
    n = kin.shape[0] - 2
    status = check_q(kin, q0)
    if status != OK:
        return status
    if (T.shape[0] != 4 or T.shape[1] != 4 or out.shape[0] != n + INFO or lim.shape[0] != LIM_ROWS
            or lim.shape[1] != n or w.shape[0] != TASK):
        return BAD_SHAPE
    if max_iter < 1 or restarts < 0 or seed < 0 or not (tol_p > 0.0) or not (tol_r > 0.0):
        return BAD_OPTION
    status = rigid_status(T)
    if status != OK:
        return status
    S, F = scratch(n)
    solve_one(kin, T.reshape(16), 0, q0, 0, lim, w, tol_p, tol_r, max_iter, restarts, seed, out, 0,
              S, F)
    return OK


@kernel(cache=True, parallel=True)
def solve_batch(kin, T, Q0, lim, w, tol_p, tol_r, max_iter, restarts, seed, out):
    """Solve every target of ``T`` (N, 4, 4) independently, in parallel; ``Q0`` is (N, n) or (1, n)."""
    N = T.shape[0]
    n = kin.shape[0] - 2
    tt = T.reshape(N * 16)
    q0 = Q0.reshape(Q0.shape[0] * n)
    qstep = n if Q0.shape[0] == N else 0
    width = out.shape[1]
    of = out.reshape(N * width)
    for c in prange((N + CHUNK - 1) // CHUNK):
        S, F = scratch(n)
        for j in range(c * CHUNK, min(N, (c + 1) * CHUNK)):
            solve_one(kin, tt, 16 * j, q0, qstep * j, lim, w, tol_p, tol_r, max_iter, restarts, seed, of,
                      width * j, S, F)


@kernel(cache=True)
def solve_path(kin, T, Q0, lim, w, tol_p, tol_r, max_iter, restarts, seed, out):
    """Solve the targets of ``T`` (N, 4, 4) in order, each from the previous solution (warm start).

    The first target starts from ``Q0[0]``; after a failure the next one
    starts from its own ``Q0`` row again (``Q0`` is (N, n) or (1, n)).
    """
    N = T.shape[0]
    n = kin.shape[0] - 2
    tt = T.reshape(N * 16)
    q0 = Q0.reshape(Q0.shape[0] * n)
    qstep = n if Q0.shape[0] == N else 0
    width = out.shape[1]
    of = out.reshape(N * width)
    S, F = scratch(n)
    for j in range(N):
        if j > 0 and of[width * (j - 1) + n + STATUS] == CONVERGED:
            solve_one(kin, tt, 16 * j, of, width * (j - 1), lim, w, tol_p, tol_r, max_iter, restarts, seed, of,
                      width * j, S, F)
        else:
            solve_one(kin, tt, 16 * j, q0, qstep * j, lim, w, tol_p, tol_r, max_iter, restarts, seed, of,
                      width * j, S, F)
