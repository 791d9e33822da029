"""Numerical inverse position kinematics: damped least squares with joint limits and restarts.

``ik(robot, T)`` finds joint values ``q`` with ``fk(robot, q) == T`` by the
Levenberg–Marquardt iteration of :mod:`kinedyn._kernels.ik` (adaptive
damping, limits as an active set, seeded random restarts). It is honest:
``success`` is true only when the returned ``q`` reproduces ``T`` within the
tolerances, checked by forward kinematics at that very ``q``; otherwise the
closest ``q`` found is returned with the reason.
"""

from __future__ import annotations

import numpy as np

from .. import _budget
from .._kernels import Lazy
from .._kernels.abi import INFO, ITERATIONS, POS_ERR, RESTARTS, ROT_ERR, STATUS  # the kernel's output row
from .._validate import as_int, as_q, as_transform_batch
from ..errors import ArgumentError, ShapeError
from .ik_secondary import DEFAULT_OBJECTIVE_MAX_ITER
from .ik_solution import AT_LIMIT, CONVERGED, OUT_OF_REACH, STALLED, IKSolution
from .ik_task import parse_mask, reach_bound, setup, tolerance

K = Lazy("ik")

__all__ = ["ik", "IKSolution", "parse_mask", "reach_bound", "DEFAULT_TOL", "DEFAULT_MAX_ITER",
           "DEFAULT_RESTARTS"]

#: Default tolerance on the position error (m) and on the orientation error (rad).
DEFAULT_TOL = 1e-9
#: Default iteration cap of one run (a run that stops descending ends earlier).
DEFAULT_MAX_ITER = 100
#: Default number of restarts from random configurations inside the limits.
DEFAULT_RESTARTS = 100


def ik(robot, T, q0=None, mask=None, tol=DEFAULT_TOL, max_iter=DEFAULT_MAX_ITER, restarts=DEFAULT_RESTARTS,
       joint_limits=True, seed=None, warm_start=False, posture=None, objective=None, posture_weights=None,
       objective_max_iter=DEFAULT_OBJECTIVE_MAX_ITER) -> IKSolution:
    """Joint values that put the tool at pose ``T``, by damped least squares (Levenberg–Marquardt).

    Minimises ``E = e^T W e / 2`` over ``q``, with the task error
    ``e = [p_T - p(q); log(R_T R(q)^T)]`` (position, then the rotation
    vector taking the tool's orientation to the target's, both in the base
    frame) and ``W = diag(mask)``. Each step solves
    ``(J^T W J + λ I) Δq = J^T W e`` with the geometric Jacobian ``J`` and a
    damping ``λ`` adapted by Nielsen's gain-ratio rule (Madsen, Nielsen and
    Tingleff, "Methods for non-linear least squares problems", 2004, §3.2),
    so steps stay finite at and near singularities; a trial step is kept
    only if it lowers ``E``. Joint limits are an active set (a joint that
    would cross its limit is put onto it and the others re-solved). A run
    that stops descending restarts from a random configuration inside the
    limits.

    Parameters
    ----------
    robot : Robot
    T : array_like, shape (4, 4) or (N, 4, 4)
        Target pose(s) of the tool in the world (base) frame. A batch is
        solved in one compiled call, in parallel.
    q0 : array_like, shape (n,) or (N, n), or str, optional
        Initial guess (clamped into the limits), or a configuration name.
        Default ``robot.configs["ready"]``, else the middle of the limits.
    mask : str or array_like (6,), optional
        Task components to solve for: ``"xyz wxyz"`` (all), ``"xyz"``
        (position only), ``"xy wz"`` (a planar arm), ... or 6 weights
        ``[x, y, z, wx, wy, wz]`` (see :func:`parse_mask`). Default: the
        directions the arm moves in if it has joints enough for them (all
        six for a 6-joint arm, ``"xy"`` for planar2r, ``"xy wz"`` for
        planar3r, ``"xyz wz"`` for a SCARA).
    tol : float or (float, float)
        Tolerance on the position error (m) and the orientation error (rad).
    max_iter : int
        Iterations of one run at most; a run that stops descending ends sooner.
    restarts : int
        Restarts from random configurations inside the limits.
    joint_limits : bool
        Keep ``q`` inside ``robot.qlim``. Revolute joints whose range spans a
        full turn (or that have no limits) are returned at the angle nearest
        to ``q0`` that lies inside their range.
    seed : int, optional
        Seed of the restart sequence (default 0, so results are reproducible).
    warm_start : bool
        For a batch (a path): solve the targets in order, each from the
        previous solution (sequentially, not in parallel).
    posture : array_like (n,) or str, optional
        For an arm with more joints than task rows (the Panda): after the
        task is met, move along the self-motions to the configuration
        nearest ``posture`` (a preferred configuration, or its name),
        minimising ``||q - posture||_W^2 / 2`` with the task still met
        within ``tol`` (see :mod:`~kinedyn.kinematics.ik_secondary`).
    objective : callable, optional
        Instead of ``posture``: ``f(q) -> float`` (or ``-> (float, gradient
        (n,))``) minimised the same way in the null space of the task.
    posture_weights : array_like (n,), optional
        The positive diagonal of ``W`` (default ones).
    objective_max_iter : int
        Null-space steps at most.

    Returns
    -------
    IKSolution
        ``q``, ``success``, ``residual`` (position m, orientation rad),
        ``iterations``, ``restarts``, ``reason`` (stacked for a batch); with
        ``posture``/``objective``, ``secondary`` reports the objective before
        and after the null-space phase.

    >>> import kinedyn as kd
    >>> puma = kd.load("puma560")
    >>> T = puma.fk([0.1, 0.6, -2.5, 0.3, 0.7, -0.2])
    >>> sol = puma.ik(T)
    >>> sol.success, bool(np.allclose(puma.fk(sol.q), T, atol=1e-8))
    (True, True)
    >>> far = T.copy(); far[:3, 3] = [3.0, 0.0, 0.0]           # beyond the arm's reach
    >>> sol = puma.ik(far)
    >>> sol.success, sol.reason[:19]
    (False, 'target out of reach')
    >>> panda = kd.load("panda")
    >>> T = panda.fk([0.3, -0.2, 0.1, -2.0, 0.2, 1.9, 0.5])
    >>> sol = panda.ik(T, posture="ready")                     # the solution nearest the ready posture
    >>> sol.success, bool(sol.secondary.after < sol.secondary.before), bool(sol.residual.max() <= 1e-9)
    (True, True, True)
    """
    if posture is not None or objective is not None or posture_weights is not None:
        from .ik_secondary import Objective, check_max_iter, improve

        phi = Objective(robot, posture, posture_weights, objective)    # checked before the solve
        cap = check_max_iter(objective_max_iter)
        plain = ik(robot, T, q0, mask, tol, max_iter, restarts, joint_limits, seed, warm_start)
        return improve(robot, plain, T, mask, tol, joint_limits, phi, cap)
    s = setup(robot)
    if mask is None:
        w, mask_text = s.task, s.mask
        if w is None:
            raise ArgumentError(s.mask_problem)
    else:
        weights, mask_text = parse_mask(mask)
        w = s.task_of(weights, mask if isinstance(mask, str) else tuple(weights.tolist()))
    tol_p, tol_r = tolerance(tol)
    lim = s.lim if joint_limits is True else s.lim_free if joint_limits is False else None
    if lim is None:
        raise ArgumentError(f"joint_limits: expected True or False, got {joint_limits!r}")
    if type(q0) is str:
        q0 = s.named_q0(robot, q0)
    elif q0 is not None and not (type(q0) is np.ndarray and q0.dtype == _F64 and q0.flags.carray):
        q0 = _as_float(q0)
    if not (type(T) is np.ndarray and T.dtype == _F64 and T.flags.carray):
        T = _as_float(T)
    status = -1
    # The fast path takes what the kernel's signature takes: a call numba refuses costs ~100 us (its TypeError
    # explains every signature). T and q0 are now kernel-ready float64 arrays or left for the validation (their
    # dtype says which); the kernel checks shapes, finiteness and the rigid transform itself. numba would
    # silently truncate a float max_iter / restarts / seed: only plain ints go. Everything else (batches, bad
    # input) is validated first.
    if (type(T) is np.ndarray and T.dtype == _F64 and T.ndim == 2
            and (q0 is None or type(q0) is np.ndarray and q0.dtype == _F64 and q0.ndim == 1)
            and type(max_iter) is int and type(restarts) is int and (seed is None or type(seed) is int)
            and 0 < max_iter <= _budget.CAPS["iterations"] and 0 <= restarts <= _budget.CAPS["restarts"]
            and (warm_start is False or warm_start is True)):
        out = np.empty(s.width)
        try:
            status = K.solve(robot._kin, T, s.q0 if q0 is None else q0, lim, w, tol_p, tol_r, max_iter, restarts,
                             0 if seed is None else seed, out)
        except (TypeError, OverflowError):      # a seed beyond int64; TypeError: a case not foreseen above
            pass
        if status == 0:
            return _single(robot, s, out, w, mask_text, T, max_iter)
    return _validated(robot, s, T, q0, w, mask_text, tol_p, tol_r, max_iter, restarts, lim, seed, warm_start)


def _validated(robot, s, T, q0, w, mask_text, tol_p, tol_r, max_iter, restarts, lim, seed, warm_start):
    """The slow path: validate every argument, then solve one target or a batch."""
    Ts, batched = as_transform_batch(T, "T")
    max_iter = _budget.count(as_int(max_iter, "max_iter", 1), "max_iter", "iterations")
    restarts = _budget.count(as_int(restarts, "restarts", 0), "restarts", "restarts", low=0)
    seed = 0 if seed is None else as_int(seed, "seed", 0, 2 ** 63 - 1)
    if not isinstance(warm_start, (bool, np.bool_)):
        raise ArgumentError(f"warm_start: expected True or False, got {warm_start!r}")
    if q0 is None:
        Q0 = s.q0.reshape(1, -1).copy()
    else:
        Q0, q0_batched = as_q(robot, q0, "q0")
        if q0_batched and (not batched or len(Q0) != len(Ts)):
            want = f"({len(Ts)}, {robot.n})" if batched else f"({robot.n},)"
            raise ShapeError(f"q0: expected shape ({robot.n},) or {want} like T, got {Q0.shape}")
    n = robot.n
    if not batched:
        out = np.empty(n + INFO)
        status = K.solve(robot._kin, Ts[0], Q0[0], lim, w, tol_p, tol_r, max_iter, restarts, seed, out)
        if status != 0:      # every argument passed validation, so this would be a bug
            raise ArgumentError(f"T: the solver refused the validated arguments (status {status})")
        return _single(robot, s, out, w, mask_text, Ts[0], max_iter)
    out = np.empty((len(Ts), n + INFO))
    if len(Ts):
        solver = K.solve_path if warm_start else K.solve_batch
        solver(robot._kin, Ts, Q0, lim, w, tol_p, tol_r, max_iter, restarts, seed, out)
    return _batch(robot, s, out, w, mask_text, Ts, max_iter)


_F64 = np.dtype(np.float64)   # the kernel takes C-contiguous, writable, aligned float64 arrays (flags.carray)


def _as_float(x):
    """``x`` (nested lists, ints, a read-only or Fortran-ordered array) as a fresh float64 array; else unchanged.

    Only integers and floats are converted; the rest (booleans, complex, strings, ragged lists) is left to
    the validation, which refuses it by name.
    """
    try:
        raw = np.asarray(x)
    except (TypeError, ValueError):
        return x
    return np.array(raw, dtype=np.float64, order="C") if raw.dtype.kind in "fiu" else x


def _reach_distance(s, w, T) -> float:
    """Distance of the target from the reach centre, over the weighted position components."""
    d = (np.asarray(T, dtype=float)[:3, 3] - s.centre) * (w[:3] > 0)
    return float(np.sqrt(d @ d))


def _reason(robot, s, status, q, residual, max_iter, w, T) -> str:
    p, r = residual
    closest = f"the closest pose found is {p:.3g} m and {r:.3g} rad away"
    if status == CONVERGED:
        return "converged"
    if status == OUT_OF_REACH:
        return (f"target out of reach: its position is {_reach_distance(s, w, T):.3g} m from the shoulder"
                f" (a point on joint 1's axis), and the arm reaches {s.reach:.3g} m from there at most;"
                f" closest distance {p:.3g} m")
    if status == AT_LIMIT:
        lo, hi = robot.qlim
        at = [str(i + 1) for i in range(robot.n) if q[i] <= lo[i] or q[i] >= hi[i]]
        joints = f" (joint{'s' if len(at) > 1 else ''} {', '.join(at)})" if at else ""
        return f"stalled at a joint limit{joints}: {closest}"
    if status == STALLED:
        return f"stalled: every run stopped short of the target; {closest} (probably out of reach)"
    return f"max iterations: no run converged within {max_iter} iterations; {closest}"


def _single(robot, s, out, w, mask_text, T, max_iter) -> IKSolution:
    n = s.n
    info = out[n:].tolist()
    status, iterations, restarts = int(info[STATUS]), int(info[ITERATIONS]), int(info[RESTARTS])
    residual = out[n + POS_ERR:n + ROT_ERR + 1]
    if status == CONVERGED:
        return IKSolution.converged(out[:n], residual, iterations, restarts, mask_text)
    return IKSolution(out[:n], False, residual, iterations, restarts,
                      _reason(robot, s, status, out[:n], residual, max_iter, w, T), status, mask_text)


def _batch(robot, s, out, w, mask_text, Ts, max_iter) -> IKSolution:
    n = robot.n
    status = out[:, n + STATUS].astype(np.int64)
    q = np.ascontiguousarray(out[:, :n])
    residual = np.ascontiguousarray(out[:, n + POS_ERR:n + ROT_ERR + 1])
    reasons = tuple("converged" if c == CONVERGED else _reason(robot, s, c, q[j], residual[j], max_iter, w, Ts[j])
                    for j, c in enumerate(status.tolist()))
    return IKSolution(q, status == CONVERGED, residual, out[:, n + ITERATIONS].astype(np.int64),
                      out[:, n + RESTARTS].astype(np.int64), reasons, status, mask_text)
