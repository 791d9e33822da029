"""Finding singular configurations, and scanning a joint path for singularities.

:func:`find_singularities` drives the vanishing singular value ``s_g`` of
the task Jacobian (``g`` its generic rank) to zero by Newton steps on
``s_g(q)``: its gradient is ``ds_g/dq_j = u_g^T (dJ/dq_j) v_g`` (the
first-order perturbation of a simple singular value, Golub & Van Loan,
*Matrix Computations*, 4th ed., sec. 8.6.1), with ``dJ/dq_j`` from
:func:`~kinedyn.analysis.hessian.jacobian_derivatives`. ``s_g`` grows about
linearly with the distance from a simple singularity, so the step
``-s_g grad / |grad|^2`` reaches it in a few iterations. Joint limits are
kept by projection. :func:`scan_singularities` samples the inverse condition
``s_g / s_1`` along a path and refines every dip between samples.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._validate import as_int, as_q
from ..errors import ArgumentError
from ..kinematics import jacobian
from ._result import Result, num, vec
from .hessian import jacobian_derivatives
from .rank import check_tol
from .rows import task_rows
from .singularity import singularity
from .task import generic_task, sample_configurations

#: A search has converged when ``s_g / s_1`` is below this (1000 times under the default rank tolerance).
FIND_TOL = 1e-12
#: Found configurations closer than this (rad or m, joint angle differences wrapped) are the same.
SAME_Q = 1e-6


def _task_sigma(robot, Q, link, point, rows, g):
    """``s_g``, ``s_1`` and ``ds_g/dq`` for a batch (N, n)."""
    J6 = jacobian(robot, Q, link, point).reshape(len(Q), 6, -1)
    J = J6[:, list(rows)]
    U, s, Vt = np.linalg.svd(J, full_matrices=True)
    H = jacobian_derivatives(J6)[:, :, list(rows), :]
    grad = np.einsum("nm,njmi,ni->nj", U[:, :, g - 1], H, Vt[:, g - 1, :])
    full = np.zeros(Q.shape)
    full[:, :J.shape[2]] = grad
    return s[:, g - 1], s[:, 0], full


def _generic_rank(robot, k, point, rows) -> int:
    """The generic rank of the task, which must be at least 1 for anything to become singular."""
    g = generic_task(robot, k, None if point is None else np.asarray(point, float), "base", rows).rank
    if g == 0:
        raise ArgumentError("rows: this task's Jacobian is zero at every configuration; nothing can become singular")
    return g


def _limits(robot):
    lo, hi = robot.qlim
    return np.where(np.isfinite(lo), lo, -np.inf), np.where(np.isfinite(hi), hi, np.inf)


def _wrapped_distance(robot, a, b) -> float:
    d = np.asarray(a) - np.asarray(b)
    rev = np.array([t == "R" for t in robot.joint_types])   # a helical joint a turn away is elsewhere: no wrap
    d = np.where(rev, (d + np.pi) % (2 * np.pi) - np.pi, d)
    return float(np.abs(d).max())


@dataclass(frozen=True, eq=False)
class SingularitySearch(Result):
    """Singular configurations found from ``starts`` starting configurations.

    Attributes: ``configurations`` (M, n), ``reports`` (one
    :class:`~kinedyn.analysis.singularity.SingularityReport` each),
    ``starts``, ``converged`` (how many starts reached a singularity; the
    others stalled at a non-zero local minimum of ``s_g`` or a joint limit).
    """

    configurations: np.ndarray
    reports: tuple
    starts: int
    converged: int

    def __repr__(self) -> str:
        lines = [f"SingularitySearch({len(self.reports)} distinct singular configurations from {self.starts}"
                 f" starts, {self.converged} converged"]
        for r in self.reports:
            lines.append(f"  q = {vec(r.q)}: rank {r.rank}/{r.generic_rank}, lost " + "; ".join(r.lost_labels()))
        return "\n".join(lines) + ")"


def find_singularities(robot, q0=None, link=None, rows=None, point=None, starts=16, seed=0, tol=None,
                       max_iter=60) -> SingularitySearch:
    """Singular configurations near ``q0`` (or near ``starts`` random configurations inside the limits).

    Parameters
    ----------
    robot : Robot
    q0 : array_like (n,) or (N, n), or str, optional
        Starting configurations; default ``starts`` seeded random ones.
    link, rows, point : the task (see :func:`~kinedyn.analysis.singularity.singularity`)
    starts, seed : int
        Number of random starts and their seed, when ``q0`` is not given.
    tol : float, optional
        Rank tolerance of the reports (default 1e-9).
    max_iter : int

    Returns
    -------
    SingularitySearch
        Distinct converged configurations (``s_g / s_1 <= 1e-12``), inside
        the joint limits, sorted by ``s_g / s_1``.

    >>> import kinedyn as kd
    >>> arm = kd.load("planar2r")
    >>> found = arm.find_singularities([0.3, 0.4], rows="xy")
    >>> print(abs(found.configurations[0, 1]).round(9))       # the elbow straightened: q2 = 0
    0.0
    """
    tol = check_tol(tol)
    rows = task_rows(robot, rows)
    k = robot.link_index(link)
    max_iter = as_int(max_iter, "max_iter", 0)
    if q0 is None:
        Q = sample_configurations(robot, as_int(starts, "starts", 1), seed=as_int(seed, "seed", 0))
    else:
        Q = as_q(robot, q0, "q0")[0].copy()
    linkarg = None if k == robot.n + 1 else k
    g = _generic_rank(robot, k, point, rows)
    lo, hi = _limits(robot)
    Q = np.clip(Q, lo, hi)
    sg, s1, grad = _task_sigma(robot, Q, linkarg, point, rows, g)
    active = np.ones(len(Q), bool)
    for _ in range(max_iter):
        active &= sg > FIND_TOL * s1
        if not active.any():
            break
        idx = np.flatnonzero(active)
        G = grad[idx].copy()
        at_lo = (Q[idx] <= lo) & (G > 0)
        at_hi = (Q[idx] >= hi) & (G < 0)
        G[at_lo | at_hi] = 0.0
        gn = np.einsum("ij,ij->i", G, G)
        stalled = gn <= (1e-14 * np.maximum(s1[idx], 1e-300)) ** 2
        active[idx[stalled]] = False
        idx, G, gn = idx[~stalled], G[~stalled], gn[~stalled]
        if not len(idx):
            break
        step = -(sg[idx] / gn)[:, None] * G
        big = np.abs(step).max(axis=1)
        step *= np.minimum(1.0, 0.5 / np.maximum(big, 1e-300))[:, None]
        accepted = np.zeros(len(idx), bool)
        for _ in range(12):
            trial = np.clip(Q[idx] + step, lo, hi)
            t_sg, t_s1, t_grad = _task_sigma(robot, trial, linkarg, point, rows, g)
            ok = (t_sg < sg[idx]) & ~accepted
            sel = idx[ok]
            Q[sel], sg[sel], s1[sel], grad[sel] = trial[ok], t_sg[ok], t_s1[ok], t_grad[ok]
            accepted |= ok
            if accepted.all():
                break
            step[~accepted] *= 0.5
        active[idx[~accepted]] = False
    done = sg <= FIND_TOL * s1
    order = np.argsort((sg / np.maximum(s1, 1e-300))[done])
    found = []
    for q in Q[done][order]:
        if all(_wrapped_distance(robot, q, f) > SAME_Q for f in found):
            found.append(q)
    C = np.array(found).reshape(-1, robot.n)
    reports = tuple(singularity(robot, C, link, rows, point, tol)) if len(C) else ()
    return SingularitySearch(C, reports, len(Q), int(done.sum()))


@dataclass(frozen=True, eq=False)
class PathSingularity(Result):
    """Where a path passes through (``kind="through"``) or near (``"near"``) a singularity.

    ``parameter`` is the path position in samples (``12.4``: 40 % of the way
    from sample 12 to 13, joints interpolated linearly); ``segment`` the
    samples of the stretch below ``near``; ``q`` and ``inverse_condition``
    at the refined minimum; ``report`` its singularity report.
    """

    parameter: float
    segment: tuple
    q: np.ndarray
    inverse_condition: float
    kind: str
    report: object

    def __repr__(self) -> str:
        return (f"PathSingularity({self.kind} at s = {self.parameter:.6g}, inverse condition"
                f" {num(self.inverse_condition, 3)}, q = {vec(self.q)})")


@dataclass(frozen=True, eq=False)
class SingularityScan(Result):
    """Inverse condition ``s_g / s_1`` at every sample of a path, and the events found along it."""

    inverse_condition: np.ndarray
    events: tuple
    near: float
    tol: float

    def __repr__(self) -> str:
        lines = [f"SingularityScan({len(self.inverse_condition)} samples, min inverse condition"
                 f" {num(self.inverse_condition.min(), 3)}, {len(self.events)} events (near < {num(self.near)})"]
        lines += [f"  {e!r}" for e in self.events]
        return "\n".join(lines) + ")"


def scan_singularities(robot, path, link=None, rows=None, point=None, near=1e-3, tol=None) -> SingularityScan:
    """Where a joint path (N, n) passes through or near a singularity of the task.

    Every stretch of samples with inverse condition ``s_g / s_1 < near``,
    every local minimum between samples that dips below ``near`` and (for a
    square task Jacobian) every sign change of ``det J`` between two samples
    becomes one event, refined between samples (Brent's method on ``s_g / s_1``,
    or on ``det J`` for a sign change). An event is ``"through"`` when the
    refined inverse condition is at most ``tol`` (the rank drops), else ``"near"``.

    Parameters
    ----------
    robot : Robot
    path : array_like (N, n)
        Joint configurations along the path, N >= 2; joints are interpolated
        linearly between samples.
    link, rows, point : the task (see :func:`~kinedyn.analysis.singularity.singularity`)
    near : float
        Inverse-condition threshold of "near a singularity", in (0, 1); default 1e-3.
    tol : float, optional
        Rank tolerance (default 1e-9): events at or below it pass *through*.

    Returns
    -------
    SingularityScan
        ``inverse_condition`` (N,) at the samples and the ``events``, each a
        :class:`PathSingularity` with its singularity report.

    >>> import kinedyn as kd
    >>> arm = kd.load("planar2r")
    >>> path = np.linspace([0.0, 0.5], [0.0, -0.5], 8)       # the elbow straightens on the way
    >>> scan = arm.scan_singularities(path, rows="xy")
    >>> [(e.kind, round(e.parameter, 6)) for e in scan.events]
    [('through', 3.5)]
    """
    from scipy.optimize import brentq, minimize_scalar

    tol = check_tol(tol)
    Q, batched = as_q(robot, path, "path")
    if not batched or len(Q) < 2:
        raise ArgumentError(f"path: expected shape (N, {robot.n}) with N >= 2 samples, got {np.shape(path)}")
    try:
        near = float(near)
    except (TypeError, ValueError):
        raise ArgumentError(f"near: expected a number in (0, 1), got {near!r}") from None
    if not 0.0 < near < 1.0:
        raise ArgumentError(f"near: expected a number in (0, 1), got {near!r}")
    rows = task_rows(robot, rows)
    k = robot.link_index(link)
    linkarg = None if k == robot.n + 1 else k
    g = _generic_rank(robot, k, point, rows)
    N = len(Q)

    def jac(X):
        return jacobian(robot, X, linkarg, point).reshape(len(X), 6, -1)[:, list(rows)]

    J = jac(Q)
    s = np.linalg.svd(J, compute_uv=False)
    rho = np.where(s[:, 0] > 0, s[:, g - 1] / np.where(s[:, 0] > 0, s[:, 0], 1.0), 0.0)

    def q_at(t):
        i = min(int(np.floor(t)), N - 2)
        return Q[i] + (t - i) * (Q[i + 1] - Q[i])

    def rho_at(t):
        si = np.linalg.svd(jac(q_at(t)[None])[0], compute_uv=False)
        return si[g - 1] / si[0] if si[0] > 0 else 0.0

    def refine(a, b):
        if b <= a:
            return float(a), rho_at(a)
        res = minimize_scalar(rho_at, bounds=(a, b), method="bounded", options={"xatol": 1e-12 * max(1.0, b)})
        t, r = min([(float(res.x), float(res.fun)), (float(a), rho_at(a)), (float(b), rho_at(b))],
                   key=lambda c: c[1])
        h = 1e-6 * (b - a)
        for _ in range(4):  # a simple singularity is a V, |c (t - t*)|: put t* between two close points
            tl, tr = max(a, t - h), min(b, t + h)
            rl, rr = rho_at(tl), rho_at(tr)
            if rl + rr <= 0.0 or r == 0.0:
                break
            ts = (rl * tr + rr * tl) / (rl + rr)
            rs = rho_at(ts)
            if rs >= r:
                break
            t, r, h = ts, rs, max(h * 1e-3, 1e-15 * max(1.0, b))
        return t, r

    raw = []  # (parameter, rho, segment)
    below = rho < near
    i = 0
    while i < N:
        if below[i]:
            j = i
            while j + 1 < N and below[j + 1]:
                j += 1
            m = i + int(np.argmin(rho[i:j + 1]))
            raw.append(refine(max(m - 1, 0), min(m + 1, N - 1)) + ((i, j),))
            i = j + 1
        else:
            i += 1
    for i in range(N):
        if below[i]:
            continue
        left = rho[i - 1] if i else np.inf
        right = rho[i + 1] if i + 1 < N else np.inf
        if rho[i] < left and rho[i] <= right:
            t, r = refine(max(i - 1, 0), min(i + 1, N - 1))
            if r < near:
                raw.append((t, r, (max(i - 1, 0), min(i + 1, N - 1))))
    if J.shape[1] == J.shape[2] == g:
        det = np.linalg.det(J)
        for i in range(N - 1):
            if det[i] * det[i + 1] < 0 and not any(seg[0] <= i and i + 1 <= seg[1] for _, _, seg in raw):
                t = brentq(lambda x: np.linalg.det(jac(q_at(x)[None])[0]), i, i + 1, xtol=1e-14)
                raw.append((float(t), rho_at(t), (i, i + 1)))
    raw.sort(key=lambda e: e[0])
    events, merged = [], []
    for e in raw:
        if merged and (abs(e[0] - merged[-1][0]) < 1e-6 or e[2][0] < merged[-1][2][1]):
            if e[1] < merged[-1][1]:
                merged[-1] = e
            continue
        merged.append(e)
    if merged:
        qs = np.array([q_at(t) for t, _, _ in merged])
        reports = singularity(robot, qs, link, rows, point, tol)
        for (t, r, seg), q, rep in zip(merged, qs, reports):
            kind = "through" if r <= tol else "near"
            events.append(PathSingularity(float(t), tuple(int(x) for x in seg), q, float(r), kind, rep))
    return SingularityScan(rho, tuple(events), near, tol)
