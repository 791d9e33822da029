"""Every assembly mode (forward kinematics) and working mode (inverse kinematics) from several starts.

A parallel mechanism usually has several solutions of each position
problem: *assembly modes* (the platform poses and passive joints for given
actuated joints: the open and crossed four-bar, the two intersections of the
five-bar's distal circles, up to 6 for the planar 3-RRR and up to 40 for the
Gough–Stewart platform) and *working modes* (the leg postures for a given
platform pose, e.g. each leg's elbow up or down). Newton iteration finds the
one its start leads to; these functions start it from many places (the named
configurations, then seeded random starts spread over the joint ranges and
around the named platform poses) and keep the distinct solutions. There is
no guarantee that every solution is found: ``attempts`` and ``failures``
say how hard it was tried.
"""

from __future__ import annotations

import itertools
import numbers
from dataclasses import dataclass

import numpy as np

from .._validate import as_array, as_int
from ..errors import ArgumentError
from ._linalg import Result, num
from ..spatial import rotation_from_vector
from .loops import _fit_pose, _tips, as_pose
from .position import PositionSolution, _start, solve_fk, solve_ik, wrap_joints

__all__ = ["AssemblyModes", "assembly_modes", "working_modes"]


@dataclass(frozen=True, eq=False)
class AssemblyModes(Result):
    """The distinct solutions of a position problem found from several starts.

    Attributes
    ----------
    problem : {"forward", "inverse"}
        ``"forward"``: assembly modes for the actuated values ``given``;
        ``"inverse"``: working modes for the platform pose ``given``.
    given : ndarray
    solutions : tuple of PositionSolution
        Distinct successful solutions, nearest to the reference start first.
    attempts, failures : int
        Starts tried, and how many of them ended without a solution (for working modes: with some
        leg left without one).
    """

    problem: str
    given: np.ndarray
    solutions: tuple
    attempts: int
    failures: int

    def __len__(self) -> int:
        return len(self.solutions)

    def __getitem__(self, i) -> PositionSolution:
        return self.solutions[i]

    def explain(self) -> str:
        what = "assembly modes" if self.problem == "forward" else "working modes"
        inside = sum(s.within_limits for s in self.solutions)
        return (f"{len(self.solutions)} distinct {what} found ({inside} within the joint limits) from"
                f" {self.attempts} starts ({self.failures} of which found none).")

    def __repr__(self) -> str:
        lines = [f"AssemblyModes({self.problem}: {self.explain()}"]
        for i, s in enumerate(self.solutions):
            coords = ", ".join(f"{n}={num(c)}" for n, c in zip(s.coordinate_names, s.coordinates))
            lines.append(f"  {i + 1}: {coords}{'' if s.within_limits else ' (outside limits)'}")
        return "\n".join(lines) + ")"


def _key(types: str, q: np.ndarray, scale: float) -> np.ndarray:
    """Joint values with revolute angles as (cos, sin): equal keys, same configuration.

    A helical joint's angle stays as it is: a turn further is another place along its axis.
    """
    parts = []
    for t, v in zip(types, q):
        parts += [np.cos(v), np.sin(v)] if t == "R" else [v] if t == "H" else [v / scale]
    return np.array(parts)


def _distinct(mech, sols, ref: np.ndarray, dedupe_tol: float) -> tuple:
    kept, keys = [], []
    for s in sols:
        k = np.r_[_key(mech.joint_types, s.q, mech.scale), s.pose[:3, 3] / mech.scale, s.pose[:3, :3].ravel()]
        if all(np.abs(k - other).max() > dedupe_tol for other in keys):
            kept.append(s)
            keys.append(k)
    ref_key = _key(mech.joint_types, ref, mech.scale)
    order = np.argsort([np.linalg.norm(_key(mech.joint_types, s.q, mech.scale) - ref_key) for s in kept],
                       kind="stable")
    return tuple(kept[i] for i in order)


def _random_q(mech, rng) -> np.ndarray:
    lo, hi = mech.qlim
    span = np.array([mech.scale if t == "P" else np.pi for t in mech.joint_types])
    lo = np.where(np.isfinite(lo), lo, -span)
    hi = np.where(np.isfinite(hi), hi, span)
    return rng.uniform(lo, hi)


def _random_pose(mech, rng, home: np.ndarray) -> np.ndarray:
    T = home.copy()
    T[:3, 3] += rng.uniform(-1.0, 1.0, 3) * mech.scale * (np.array([1, 1, 0]) if mech.planar else 1.0)
    if mech.platform == "rigid":
        if mech.planar:
            phi = np.array([0.0, 0.0, rng.uniform(-np.pi, np.pi)])
        elif rng.uniform() < 0.5:
            phi = rng.normal(size=3) * 0.4
        else:
            axis = rng.normal(size=3)
            phi = axis / np.linalg.norm(axis) * rng.uniform(0, np.pi)
        T[:3, :3] = rotation_from_vector(phi) @ T[:3, :3]
    return T


def _check(starts, seed, dedupe_tol):
    starts = as_int(starts, "starts", 0, 100000)
    seed = as_int(seed, "seed", 0)
    if isinstance(dedupe_tol, bool) or not isinstance(dedupe_tol, numbers.Real) or not dedupe_tol > 0:
        raise ArgumentError(f"dedupe_tol: expected a positive number, got {dedupe_tol!r}")
    return starts, seed, float(dedupe_tol)


def assembly_modes(mech, qa, starts=32, seed=0, q0=None, limits=True, dedupe_tol=1e-6, tol=None) -> AssemblyModes:
    """Every assembly mode found for the actuated values ``qa``, from several starts.

    Parameters
    ----------
    mech : Mechanism
    qa : array_like (a,)
    starts : int
        Random starts on top of ``q0`` and the named configurations.
    seed : int
        Seed of the random starts (the result is reproducible).
    q0 : array_like (n,) or str, optional
        The reference start (default the first named configuration); solutions
        are sorted by their distance to it.
    limits : bool
        Keep only solutions with every joint within its limits.
    dedupe_tol : float
        Solutions closer than this (joint cos/sin, poses in units of ``mech.scale``) are one.
    tol : float, optional
        Convergence tolerance of each solve.

    >>> import kinedyn as kd
    >>> modes = assembly_modes(kd.load_mechanism("fourbar"), [np.pi / 3])
    >>> len(modes)                     # open and crossed
    2
    """
    starts, seed, dedupe_tol = _check(starts, seed, dedupe_tol)
    qa = as_array(qa, "qa", (len(mech.actuated),))
    ref = _start(mech, q0)
    rng = np.random.default_rng(seed)
    home = _fit_pose(mech, _tips(mech, ref))
    tries = [(ref, None)] + [(q, None) for q in mech.configs.values()]
    for _ in range(starts):
        q = _random_q(mech, rng)
        q[list(mech.actuated)] = qa
        tries.append((q, _random_pose(mech, rng, home)))
    found, failures = [], 0
    for q, T in tries:
        sol = solve_fk(mech, qa, q0=q, pose0=T, tol=tol)
        if sol.success and (sol.within_limits or not limits):
            found.append(sol)
        else:
            failures += 1
    return AssemblyModes("forward", qa, _distinct(mech, found, ref, dedupe_tol), len(tries), failures)


def working_modes(mech, pose, starts=16, seed=0, q0=None, limits=True, max_modes=256, dedupe_tol=1e-6,
                  tol=None) -> AssemblyModes:
    """Every working mode (leg posture combination) found for the platform pose ``pose``.

    Each leg is solved from several starts on its own; the working modes are
    the combinations of each leg's distinct solutions.

    Parameters
    ----------
    mech : Mechanism
    pose : array_like (4, 4) or platform coordinates
    starts : int
        Random starts per leg on top of ``q0`` and the named configurations.
    seed : int
    q0 : array_like (n,) or str, optional
    limits : bool
        Keep only leg solutions within the joint limits.
    max_modes : int
        At most this many combinations of the legs' solutions are solved (the first ones in
        leg-by-leg order, not the nearest); the modes found are returned nearest to ``q0`` first.
    dedupe_tol, tol : float

    >>> import kinedyn as kd
    >>> len(working_modes(kd.load_mechanism("fivebar"), [0.25, 0.7]))   # each elbow in or out
    4
    """
    starts, seed, dedupe_tol = _check(starts, seed, dedupe_tol)
    max_modes = as_int(max_modes, "max_modes", 1)
    T = as_pose(mech, pose)
    ref = _start(mech, q0)
    rng = np.random.default_rng(seed)
    seeds = [ref] + list(mech.configs.values()) + [_random_q(mech, rng) for _ in range(starts)]
    per_leg = [[] for _ in mech.legs]
    keys = [[] for _ in mech.legs]
    failures = 0
    accept = 10 * (tol or 1e-10)
    for qs in seeds:
        sol = solve_ik(mech, T, q0=qs, tol=tol)
        failures += bool((sol.leg_residuals >= accept).any())  # a start fails when some leg found no solution
        for i, s in enumerate(mech.leg_slices):
            if sol.leg_residuals[i] >= accept:
                continue
            qleg = sol.q[s]
            lo, hi = mech.qlim[:, s]
            if limits and ((qleg < lo - 1e-9) | (qleg > hi + 1e-9)).any():
                continue
            key = _key(mech.legs[i].robot.joint_types, qleg, mech.scale)
            if all(np.abs(key - o).max() > dedupe_tol for o in keys[i]):
                per_leg[i].append(qleg)
                keys[i].append(key)
    out = []
    for combo in itertools.islice(itertools.product(*per_leg), max_modes):
        q = wrap_joints(mech, np.concatenate(combo))
        out.append(solve_ik(mech, T, q0=q, tol=tol))
    out = [s for s in out if s.success]
    modes = _distinct(mech, out, ref, dedupe_tol)[:max_modes]
    return AssemblyModes("inverse", mech.coordinates(T), modes, len(seeds), failures)
