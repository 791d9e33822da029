"""Where the singularities are: a scan over a grid of the workspace, and bisection onto one.

:func:`scan_singularities` solves the position problem at every point of a
grid of platform poses (inverse kinematics) or of actuated values (forward
kinematics), each from its neighbour's solution (continuation: one working
or assembly mode is followed), and evaluates both kinds of singularity
there. Between grid points a singularity shows as a sign change of
``det A`` (parallel) or ``det B`` (serial). Each row of ``A ṫ = B q̇_a`` is
defined only up to its sign (:mod:`.jacobians` fixes it by a rule that
itself flips where a ``B`` entry crosses zero), so along the scan every
point's rows are first aligned with its predecessor's (positive dot product
of the ``[A B]`` rows) before the determinants are compared.
:func:`locate_singularity` then bisects between two points on either side.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._validate import as_array, as_int
from ..errors import ArgumentError
from ._linalg import Result, check_tol
from .jacobians import mechanism_jacobians
from .singularity import ParallelSingularity, _report

__all__ = ["SingularityScan", "scan_singularities", "locate_singularity"]


@dataclass(frozen=True, eq=False)
class SingularityScan(Result):
    """Both kinds of singularity over a grid of platform poses or actuated values.

    Attributes
    ----------
    over : {"pose", "actuated"}
    names : tuple of str
        The coordinates varied (platform coordinate names, or ``qa1``, ``qa2``, ...).
    axes : tuple of ndarray
        The grid values along each varied coordinate; the arrays below have
        the grid's shape ``tuple(len(a) for a in axes)``.
    assembled : ndarray of bool
        The position analysis succeeded there. Where it did not (no
        assembly, out of reach) the measures below are NaN, by design.
    inverse_condition_A, inverse_condition_B : ndarray
        ``s_min / s_max`` of ``A`` and of ``B`` (0 at the singularity).
    det_A, det_B : ndarray
        Determinants with rows aligned along the scan (NaN when not square).
    parallel, serial : ndarray of bool
        Singular, or ``inverse_condition`` below ``near``, at the grid point.
    parallel_crossings, serial_crossings : ndarray of bool
        The determinant changes sign between this point and its next
        neighbour along some axis: a singularity lies between them.
    near : float
    q : ndarray (*shape, n)
        The assembled configuration at each point (NaN where not assembled).
    """

    over: str
    names: tuple
    axes: tuple
    assembled: np.ndarray
    inverse_condition_A: np.ndarray
    inverse_condition_B: np.ndarray
    det_A: np.ndarray
    det_B: np.ndarray
    parallel: np.ndarray
    serial: np.ndarray
    parallel_crossings: np.ndarray
    serial_crossings: np.ndarray
    near: float
    q: np.ndarray

    def explain(self) -> str:
        ok = int(self.assembled.sum())
        return (f"{ok} of {self.assembled.size} grid points assembled; parallel (direct) singularity at or near"
                f" {int(self.parallel.sum())} points and between {int(self.parallel_crossings.sum())} neighbouring"
                f" pairs; serial (inverse) at or near {int(self.serial.sum())} points and between"
                f" {int(self.serial_crossings.sum())} pairs.")

    def __repr__(self) -> str:
        grid = " x ".join(f"{n}[{len(a)}]" for n, a in zip(self.names, self.axes))
        return f"SingularityScan(over {self.over}: {grid}\n  {self.explain()})"


def _crossings(det: np.ndarray, ok: np.ndarray) -> np.ndarray:
    out = np.zeros(det.shape, dtype=bool)
    for ax in range(det.ndim):
        a, m, o = (np.moveaxis(x, ax, 0) for x in (det, ok, out))
        o[:-1] |= (np.sign(a[1:]) * np.sign(a[:-1]) < 0) & m[1:] & m[:-1]
    return out


def _serpentine(shape):
    """Grid indices in boustrophedon order: each point next to the one before."""
    if len(shape) == 1:
        yield from ((i,) for i in range(shape[0]))
        return
    inner = list(_serpentine(shape[1:]))
    for i in range(shape[0]):
        for rest in (reversed(inner) if i % 2 else inner):
            yield (i,) + rest


def _aligned(A, B, ref):
    """``A``, ``B`` with each row's sign matching the reference rows ``ref = [A B]`` (None: as they are)."""
    if ref is None:
        return A, B
    rows = np.hstack([A, B])
    flip = np.where(np.einsum("ij,ij->i", rows, ref) < 0, -1.0, 1.0)[:, None]
    return A * flip, B * flip


def _dets(A, B):
    dA = np.linalg.det(A) if A.shape[0] == A.shape[1] else np.nan
    dB = np.linalg.det(B) if B.shape[0] == B.shape[1] else np.nan
    return dA, dB


def _names(mech, over):
    if over not in ("pose", "actuated"):
        raise ArgumentError(f"over: expected 'pose' or 'actuated', got {over!r}")
    return mech.coordinate_names if over == "pose" else tuple(f"qa{i + 1}" for i in range(len(mech.actuated)))


def _solver(mech, over):
    from .position import solve_fk, solve_ik

    return (lambda v, s: solve_ik(mech, v, q0=s)) if over == "pose" else (lambda v, s: solve_fk(mech, v, q0=s))


def scan_singularities(mech, grid, at=None, over="pose", q0=None, near=0.02, tol=None) -> SingularityScan:
    """Scan a grid of platform poses (``over="pose"``) or actuated values (``over="actuated"``).

    Parameters
    ----------
    mech : Mechanism
    grid : mapping of str to array_like
        The values of each varied coordinate: platform coordinates
        (``mech.coordinate_names``, e.g. ``{"x": ..., "y": ...}``) or actuated
        joints (``qa1``, ``qa2``, ... in the order of ``mech.actuated``).
    at : array_like, optional
        All coordinates (of the kind scanned); the ones not varied keep
        these values. Default: those of ``q0``.
    over : {"pose", "actuated"}
    q0 : array_like (n,) or str, optional
        Start of the continuation (default the first named configuration).
    near : float
        Also flag points whose inverse condition number is below this.
    tol : float, optional
        Relative rank tolerance (default 1e-9).

    Returns
    -------
    SingularityScan

    >>> import kinedyn as kd
    >>> m = kd.load_mechanism("3rrr")
    >>> scan = scan_singularities(m, {"theta": np.radians(np.arange(0, 61, 5))})
    >>> scan.axes[0][scan.parallel_crossings].round(4)    # between 35 and 40 deg: the distal lines meet
    array([0.6109])
    """
    from .loops import platform_pose
    from .position import _start

    tol = check_tol(tol)
    names_all = _names(mech, over)
    if not isinstance(grid, dict) or not grid:
        raise ArgumentError(f"grid: expected a mapping of coordinate names ({', '.join(names_all)}) to values")
    unknown = [k for k in grid if k not in names_all]
    if unknown:
        raise ArgumentError(f"grid: unknown coordinates {unknown}; expected some of {', '.join(names_all)}")
    names = tuple(grid)
    axes = tuple(as_array(np.atleast_1d(grid[k]), f"grid[{k!r}]", (None,)) for k in names)
    from .. import _budget

    _budget.count(int(np.prod([len(a) for a in axes], dtype=float)), "grid", "starts")  # one solve per point
    qstart = _start(mech, q0)
    if at is None:
        base = mech.coordinates(platform_pose(mech, qstart)) if over == "pose" else qstart[list(mech.actuated)]
    else:
        base = as_array(at, "at", (len(names_all),))
    idx = [names_all.index(k) for k in names]
    shape = tuple(len(a) for a in axes)
    icA, icB, detA, detB = (np.full(shape, np.nan) for _ in range(4))
    ok, par, ser = (np.zeros(shape, dtype=bool) for _ in range(3))
    Qs = np.full(shape + (mech.n,), np.nan)
    solve = _solver(mech, over)
    prev, ref = qstart, None
    for point in _serpentine(shape):
        vals = base.copy()
        vals[idx] = [axes[d][point[d]] for d in range(len(shape))]
        sol = solve(vals, prev)
        if not sol.success and prev is not qstart:
            sol = solve(vals, qstart)
        if not sol.success:
            continue
        prev = sol.q
        mj = mechanism_jacobians(mech, sol.q, tol)
        rep = _report(mech, mj, tol)
        A, B = _aligned(mj.A, mj.B, ref)
        ref = np.hstack([A, B])
        ok[point] = True
        Qs[point] = sol.q
        icA[point], icB[point] = rep.inverse_condition_A, rep.inverse_condition_B
        detA[point], detB[point] = _dets(A, B)
        par[point] = rep.parallel or rep.inverse_condition_A < near
        ser[point] = rep.serial or rep.inverse_condition_B < near
    return SingularityScan(over, names, axes, ok, icA, icB, detA, detB, par, ser, _crossings(detA, ok),
                           _crossings(detB, ok), float(near), Qs)


def locate_singularity(mech, start, end, kind="parallel", over="actuated", q0=None, iterations=60,
                       tol=None) -> tuple[np.ndarray, ParallelSingularity]:
    """Bisect between two points (actuated values or platform coordinates) onto a singularity.

    ``det A`` (``kind="parallel"``) or ``det B`` (``"serial"``) must change
    sign between ``start`` and ``end`` along the straight segment (as a scan's
    ``*_crossings`` report); the position is solved by continuation from
    ``q0`` at ``start``.

    Returns
    -------
    q : ndarray (n,)
        The assembled configuration at the singularity (to ~2^-iterations of
        the segment).
    report : ParallelSingularity
        Its report at the relative tolerance 1e-6 (the bisection stops at
        rounding, a hair from the exact singularity).

    >>> import kinedyn as kd
    >>> m = kd.load_mechanism("3rrr")
    >>> q, rep = locate_singularity(m, [0, 0, 0.6], [0, 0, 0.65], over="pose")
    >>> rep.kind, rep.uncontrolled[:, 0].round(6) + 0.0          # spin about the platform centre
    ('parallel', array([0., 0., 1.]))
    """
    from .position import _start

    if kind not in ("parallel", "serial"):
        raise ArgumentError(f"kind: expected 'parallel' or 'serial', got {kind!r}")
    k = len(_names(mech, over))
    a, b = as_array(start, "start", (k,)), as_array(end, "end", (k,))
    iterations = as_int(iterations, "iterations", 0, 200)
    solve = _solver(mech, over)
    tol = check_tol(tol)

    def det_at(v, seed, ref):
        sol = solve(v, seed)
        if not sol.success:
            raise ArgumentError(f"start, end: the position analysis failed on the segment: {sol.explain()}")
        mj = mechanism_jacobians(mech, sol.q, tol)
        A, B = _aligned(mj.A, mj.B, ref)
        return sol.q, _dets(A, B)[0 if kind == "parallel" else 1], np.hstack([A, B])

    qa_, da, ref = det_at(a, _start(mech, q0), None)
    # walk to the end in small steps so the continuation stays on one branch
    steps = np.linspace(0.0, 1.0, 9)[1:]
    lo_t, lo_q, lo_d, lo_ref = 0.0, qa_, da, ref
    hi = None
    for t in steps:
        q, d, r = det_at(a + t * (b - a), lo_q, lo_ref)
        if np.sign(d) != np.sign(lo_d):
            hi = (t, q, d, r)
            break
        lo_t, lo_q, lo_d, lo_ref = t, q, d, r
    if hi is None or not np.isfinite(da):
        raise ArgumentError(f"start, end: det {'A' if kind == 'parallel' else 'B'} does not change sign between"
                            " them: no singularity of that kind is bracketed")
    hi_t = hi[0]
    for _ in range(iterations):
        mid = 0.5 * (lo_t + hi_t)
        q, d, r = det_at(a + mid * (b - a), lo_q, lo_ref)
        if np.sign(d) == np.sign(lo_d):
            lo_t, lo_q, lo_d, lo_ref = mid, q, d, r
        else:
            hi_t = mid
    mj = mechanism_jacobians(mech, lo_q, tol)
    return lo_q, _report(mech, mj, max(tol, 1e-6))
