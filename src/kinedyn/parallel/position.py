"""Position analysis by Newton iteration on the loop-closure equations.

*Inverse kinematics* (:func:`solve_ik`): the platform pose is given; each
loop then involves only its own leg, so each leg is solved on its own, as a
serial inverse-kinematics problem in the rows its contact constrains:
``S_i J_i(q_i) dq_i = -e_i`` (Gauss–Newton). *Forward kinematics*
(:func:`solve_fk`): the actuated joints are given; the unknowns are the
platform pose and every passive joint, coupled through all loops:
``[-Jt, Jp] [dτ; dq_p] = -e`` with ``Jt``, ``Jp`` the loop Jacobians of
:mod:`.loops` (Merlet, *Parallel Robots*, 2nd ed., 2006, sec. 4.3; Tsai,
*Robot Analysis*, 1999, ch. 3). Steps are least-squares (SVD), limited to
``max_step`` (rad, or ``max_step * mech.scale`` m) and halved until the
residual falls (backtracking), so a failed solve ends with a reason rather
than a wild jump. Which solution is found depends on the start: see
:mod:`.modes` for every assembly and working mode.
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass, replace

import numpy as np

from .. import kinematics
from .._validate import as_array
from ..errors import ArgumentError
from ._linalg import Result, num, vec
from ..spatial import rotation_from_vector, rotation_vector
from .loops import _fit_pose, _tips, as_pose, evaluate

__all__ = ["PositionSolution", "solve_fk", "solve_ik", "wrap_joints"]

#: Default convergence tolerance on the largest loop-closure error (m, rad).
TOL = 1e-10
REASONS = ("converged", "max_iterations", "stalled", "unreachable")


@dataclass(frozen=True, eq=False)
class PositionSolution(Result):
    """Result of a forward or inverse position analysis.

    Attributes
    ----------
    problem : {"forward", "inverse"}
    success : bool
        Every loop closes to ``tol``.
    q : ndarray (n,)
        Every leg joint (the best found when not successful).
    pose : ndarray (4, 4)
        Platform pose in the base frame.
    coordinates : ndarray
        The platform coordinates (``mech.coordinate_names``).
    residual : float
        Largest loop-closure error (m or rad).
    leg_residuals : ndarray (legs,)
    iterations : int
    reason : {"converged", "max_iterations", "stalled", "unreachable"}
        ``stalled``: no step (down to 1/1024 of a Newton step) lowered the
        residual; ``unreachable``: a leg's least-squares fit converged with
        a residual left (the pose is outside what that leg can reach).
    within_limits : bool
    limit_violations : tuple of str
        ``leg.joint`` of every joint outside its limits.
    condition : float or None
        Condition number of the Newton matrix at the end (``None``: rank lost).
    coordinate_names : tuple of str
    """

    problem: str
    success: bool
    q: np.ndarray
    pose: np.ndarray
    coordinates: np.ndarray
    residual: float
    leg_residuals: np.ndarray
    iterations: int
    reason: str
    within_limits: bool
    limit_violations: tuple
    condition: float | None
    coordinate_names: tuple

    def explain(self) -> str:
        """One sentence on the outcome."""
        what = "forward kinematics" if self.problem == "forward" else "inverse kinematics"
        if self.success:
            text = f"The {what} converged in {self.iterations} iterations (loop error {num(self.residual, 2)})."
            if not self.within_limits:
                text += f" Joints outside their limits: {', '.join(self.limit_violations)}."
            return text
        worst = int(np.argmax(self.leg_residuals))
        why = {"max_iterations": "did not converge within the iteration limit",
               "stalled": "stalled: no step lowers the loop error (no assembly near this start, or none at all)",
               "unreachable": "found no solution: a leg cannot reach the platform there"}[self.reason]
        return (f"The {what} {why}; the loops stay open by {num(self.residual, 3)} (worst: leg {worst + 1}).")

    def __repr__(self) -> str:
        coords = ", ".join(f"{n}={num(c)}" for n, c in zip(self.coordinate_names, self.coordinates))
        return (f"PositionSolution({self.problem}, success={self.success}, reason={self.reason!r},"
                f" residual {num(self.residual, 3)}, {self.iterations} iterations\n  platform {coords}\n"
                f"  q = {vec(self.q)}\n  {self.explain()})")


def wrap_joints(mech, q: np.ndarray, skip=()) -> np.ndarray:
    """Revolute joints moved by whole turns into their limits (or into (-pi, pi] when unlimited).

    Helical joints are not moved: a whole turn of a screw is another pose.
    """
    q = np.array(q, dtype=float)
    lo, hi = mech.qlim
    for i, t in enumerate(mech.joint_types):
        if t != "R" or i in skip:
            continue
        if np.isfinite(lo[i]) and np.isfinite(hi[i]):
            if lo[i] <= q[i] <= hi[i]:
                continue
            k = np.ceil((lo[i] - q[i]) / (2 * np.pi))
            cand = q[i] + 2 * np.pi * k
            if cand <= hi[i]:
                q[i] = cand
        else:
            q[i] = np.pi - (np.pi - q[i]) % (2 * np.pi)
    return q


def _limits(mech, q) -> tuple:
    lo, hi = mech.qlim
    eps = 1e-9
    bad = np.nonzero((q < lo - eps) | (q > hi + eps))[0]
    return tuple(mech.joint_names[i] for i in bad)


def _cond(M: np.ndarray):
    if M.size == 0:
        return 1.0
    s = np.linalg.svd(M, compute_uv=False)
    if s[0] == 0 or s[-1] <= 1e-12 * s[0] or M.shape[0] < M.shape[1]:
        return None
    return float(s[0] / s[-1])


def _lstsq(M: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    return np.linalg.lstsq(M, rhs, rcond=1e-12)[0]


def _move(mech, T: np.ndarray, d: np.ndarray) -> np.ndarray:
    """The platform pose ``T`` displaced by ``d`` (platform twist coordinates, base frame)."""
    full = np.zeros(6)
    full[list(mech.twist_rows)] = d
    out = T.copy()
    out[:3, 3] += full[:3]
    if mech.platform == "rigid":
        out[:3, :3] = rotation_from_vector(full[3:]) @ T[:3, :3]
    return out


def _check_options(tol, max_iter, max_step):
    if tol is not None and (isinstance(tol, bool) or not isinstance(tol, numbers.Real)):
        raise ArgumentError(f"tol: expected a number in (0, 1), got {tol!r}")
    tol = TOL if tol is None else float(tol)
    if not 0 < tol < 1:
        raise ArgumentError(f"tol: expected a number in (0, 1), got {tol!r}")
    if isinstance(max_iter, bool) or not isinstance(max_iter, (int, np.integer)) or max_iter < 1:
        raise ArgumentError(f"max_iter: expected a positive integer, got {max_iter!r}")
    if not (isinstance(max_step, (int, float)) and max_step > 0):
        raise ArgumentError(f"max_step: expected a positive number, got {max_step!r}")
    return tol, int(max_iter), float(max_step)


def _start(mech, q0) -> np.ndarray:
    if q0 is None:
        return np.array(next(iter(mech.configs.values()), np.zeros(mech.n)), dtype=float)
    if isinstance(q0, str):
        return mech.config(q0).copy()
    return as_array(q0, "q0", (mech.n,)).copy()  # never write into the caller's array


def _clip(step: np.ndarray, limit: np.ndarray) -> np.ndarray:
    worst = float(np.max(np.abs(step) / limit, initial=0.0))
    return step / worst if worst > 1.0 else step


def _newton(mech, x0, unpack, residual, jacobian, limit, tol, max_iter):
    """Gauss–Newton with step clipping and backtracking. Returns (x, e, iterations, reason, M)."""
    x = x0
    e = residual(x)
    M = None
    for it in range(max_iter + 1):
        if np.abs(e).max(initial=0.0) < tol:
            return x, e, it, "converged", jacobian(x)
        if it == max_iter:
            return x, e, it, "max_iterations", jacobian(x)
        M = jacobian(x)
        step = _clip(_lstsq(M, -e), limit)
        norm0 = float(e @ e)
        alpha, moved = 1.0, False
        while alpha >= 1.0 / 1024:
            xn = unpack(x, alpha * step)
            en = residual(xn)
            if float(en @ en) < norm0:
                x, e, moved = xn, en, True
                break
            alpha *= 0.5
        if not moved:
            g = M.T @ e
            small = np.linalg.norm(g) <= 1e-6 * np.linalg.norm(M) * np.linalg.norm(e)
            reason = "unreachable" if small else "stalled"  # at a least-squares minimum with the loops open
            return x, e, it, reason, M
    return x, e, max_iter, "max_iterations", M  # pragma: no cover


def _result(mech, problem, q, T, e, iterations, reason, M, tol, skip=()) -> PositionSolution:
    q = wrap_joints(mech, q, skip)
    leg_err = mech.leg_errors(e)
    res = float(leg_err.max(initial=0.0))
    success = res < tol
    if success:
        reason = "converged"
    elif reason == "converged":
        reason = "stalled"
    viol = _limits(mech, q)
    return PositionSolution(problem, success, q, T, mech.coordinates(T), res, leg_err, int(iterations), reason,
                            not viol, viol, _cond(M) if M is not None else None, mech.coordinate_names)


def solve_fk(mech, qa, q0=None, pose0=None, tol=None, max_iter=100, max_step=0.5) -> PositionSolution:
    """Forward kinematics: the platform pose and passive joints for the actuated joint values ``qa``.

    Parameters
    ----------
    mech : Mechanism
    qa : array_like (a,)
        Actuated joint values, in the order of ``mech.actuated``.
    q0 : array_like (n,) or str, optional
        Start for every joint (its actuated entries are replaced by ``qa``);
        default the mechanism's first named configuration. The solution
        found is the assembly mode this start leads to.
    pose0 : array_like (4, 4) or coordinates, optional
        Start for the platform; default the pose the legs' tips give at the start.
    tol : float, optional
        Largest loop-closure error accepted (default 1e-10, m and rad).
    max_iter : int
    max_step : float
        Largest change of any unknown in one step (rad, or ``max_step * mech.scale`` m).

    Returns
    -------
    PositionSolution
        Never raises for a failed solve: ``success``, ``reason`` and
        ``residual`` say what happened.

    >>> import kinedyn as kd
    >>> m = kd.load_mechanism("fivebar")
    >>> sol = solve_fk(m, [2.0, 1.0])
    >>> sol.success, sol.coordinates.round(4)
    (True, array([0.2873, 0.7563]))
    """
    tol, max_iter, max_step = _check_options(tol, max_iter, max_step)
    qa = as_array(qa, "qa", (len(mech.actuated),))
    q = _start(mech, q0)
    act, pas = list(mech.actuated), list(mech.passive)
    q[act] = qa
    T0 = _fit_pose(mech, _tips(mech, q)) if pose0 is None else as_pose(mech, pose0, "pose0")
    p = mech.p
    types = np.array([t == "P" for t in mech.joint_types])
    scale = mech.scale
    lin = np.array([r < 3 for r in mech.twist_rows])
    limit = max_step * np.r_[np.where(lin, scale, 1.0), np.where(types[pas], scale, 1.0)]

    def unpack(x, d):
        qn = x[0].copy()
        qn[pas] += d[p:]
        return qn, _move(mech, x[1], d[:p])

    def residual(x):
        return evaluate(mech, x[0], x[1], jacobians=False)

    def jacobian(x):
        _, Jq, Jt = evaluate(mech, x[0], x[1])
        return np.hstack([-Jt, Jq[:, pas]])

    (q, T), e, it, reason, M = _newton(mech, (q, T0), unpack, residual, jacobian, limit, tol, max_iter)
    return _result(mech, "forward", q, T, e, it, reason, M, tol, skip=set(act))


def solve_ik(mech, pose, q0=None, tol=None, max_iter=100, max_step=0.5) -> PositionSolution:
    """Inverse kinematics: every leg joint for the platform pose ``pose``.

    Each leg is solved on its own (its loop involves only its joints once
    the platform is placed).

    Parameters
    ----------
    mech : Mechanism
    pose : array_like (4, 4), or the platform coordinates (``mech.coordinate_names``)
    q0 : array_like (n,) or str, optional
        Start for every joint (default the first named configuration): it
        picks the working mode (e.g. elbow up or down of each leg).
    tol, max_iter, max_step : as for :func:`solve_fk`

    Returns
    -------
    PositionSolution

    >>> import kinedyn as kd
    >>> m = kd.load_mechanism("fivebar")
    >>> sol = solve_ik(m, [0.2, 0.7])
    >>> sol.success, sol.q[list(m.actuated)].round(4)
    (True, array([2.2609, 1.0784]))
    """
    tol, max_iter, max_step = _check_options(tol, max_iter, max_step)
    T = as_pose(mech, pose)
    q = _start(mech, q0)
    e_all, iters, reasons, Ms = [], 0, [], []
    for leg, s, rows in zip(mech.legs, mech.leg_slices, mech.loop_rows):
        rows_l = list(rows)
        types = np.array([t == "P" for t in leg.robot.joint_types])
        limit = max_step * np.where(types, mech.scale, 1.0)
        target = T @ leg.attachment
        chain = leg.chain

        def residual(x, chain=chain, target=target, leg=leg, rows_l=rows_l):
            tip = kinematics.fk(chain, x)
            full = np.zeros(6)
            full[:3] = tip[:3, 3] - target[:3, 3]
            if leg.contact == "rigid":
                full[3:] = rotation_vector(tip[:3, :3] @ target[:3, :3].T)
            return full[rows_l]

        def jacobian(x, chain=chain, rows_l=rows_l):
            return kinematics.jacobian(chain, x)[rows_l]

        x, e, it, reason, M = _newton(mech, q[s].copy(), lambda x, d: x + d, residual, jacobian, limit, tol,
                                      max_iter)
        q[s] = x
        e_all.append(e)
        iters = max(iters, it)
        reasons.append(reason)
        Ms.append(M)
    e = np.concatenate(e_all)
    bad = [r for r in reasons if r != "converged"]
    reason = bad[0] if bad else "converged"
    blocks = [M for M in Ms if M is not None]
    conds = [_cond(M) for M in blocks]
    cond = None if any(c is None for c in conds) else max(conds, default=1.0)
    sol = _result(mech, "inverse", q, T, e, iters, reason, None, tol)
    return replace(sol, condition=cond)
