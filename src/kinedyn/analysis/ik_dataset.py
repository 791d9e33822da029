"""IK data sets: random reachable poses with every verified IK solution, written to Zarr on the sweep engine.

Poses are the tool poses ``fk(q)`` of random configurations drawn like a
sweep's (``(seed, unit)``), so each is reachable. Each block finds, on a
worker, every closed-form solution where the arm has a closed form
(:func:`kinedyn.kinematics.ik_all`: 8 branches for a UR or Puma-type arm,
2 for a planar 2R or SCARA), or one numerical solution (damped least squares
from a random start) where it has none; each kept solution is checked by
forward kinematics (``position_error``, ``orientation_error``), and the
block writes its own rows of the store. ``kinedyn/status.json`` says
``complete`` only after every block is written.

Arrays (dims): ``pose (sample, row, col)``, ``q_sampled (sample, joint)``,
``solutions (sample, solution, joint)`` (NaN where there are fewer),
``solution_count (sample)``, ``within_limits (sample, solution)``,
``branch (sample, solution)`` (an index into the ``branches`` attribute; -1 none),
``position_error`` / ``orientation_error (sample, solution)``.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import spatial
from .._io import write_text_atomic
from ..errors import ArgumentError
from ..kinematics import fk, ik, ik_all
from ..kinematics.ik_closed import NoClosedFormError
from .sweep_metrics import UNIT, random_unit, sampling_box

__all__ = ["ik_dataset", "IKDataset"]

STATUS = "kinedyn/status.json"


@dataclass(frozen=True, eq=False)
class IKPlan:
    samples: int
    seed: int
    chunk: int
    lo: np.ndarray
    hi: np.ndarray
    closed_form: bool
    branches: tuple
    width: int
    out: str
    robot_name: str = ""
    robot_digest: str = ""
    metrics: tuple = ()
    n: int = 0

    @property
    def blocks(self):
        return -(-self.samples // self.chunk)


@dataclass(frozen=True, eq=False)
class IKDataset:
    """Where an IK data set was written and what it holds."""

    path: Path
    samples: int
    closed_form: bool
    branches: tuple
    solutions: int

    def to_xarray(self):
        import xarray as xr

        return xr.open_zarr(str(self.path), consolidated=False)

    def to_dict(self) -> dict:
        return {"path": str(self.path), "samples": self.samples, "closed_form": self.closed_form,
                "branches": list(self.branches), "solutions": self.solutions}


def _configs(plan, start, stop):
    u0, u1 = start // UNIT, (stop - 1) // UNIT
    Q = np.concatenate([random_unit(plan.seed, u, plan.lo, plan.hi) for u in range(u0, u1 + 1)])
    return Q[start - u0 * UNIT: stop - u0 * UNIT]


def ik_block(robot, plan, b):
    """Solve and write the rows of block ``b``; returns ``(b, solutions found)``."""
    import zarr

    start, stop = b * plan.chunk, min((b + 1) * plan.chunk, plan.samples)
    Q = _configs(plan, start, stop)
    T = fk(robot, Q)
    k, w, n = len(Q), plan.width, robot.n
    sol = np.full((k, w, n), np.nan)
    within = np.zeros((k, w), bool)
    branch = np.full((k, w), -1, np.int16)
    perr = np.full((k, w), np.nan)
    rerr = np.full((k, w), np.nan)
    if plan.closed_form:
        codes = {label: i for i, label in enumerate(plan.branches)}
        for j in range(k):
            for s, c in enumerate(ik_all(robot, T[j]).solutions[:w]):
                sol[j, s], within[j, s] = c.q, c.within_limits
                branch[j, s] = codes.get(c.label, -1)
    else:
        rng = np.random.default_rng(np.random.SeedSequence(plan.seed, spawn_key=(10 ** 9 + b,)))
        q0 = plan.lo + rng.random((k, n)) * (plan.hi - plan.lo)
        found = ik(robot, T, q0=q0, restarts=8, seed=plan.seed)
        ok = np.asarray(found.success)
        sol[ok, 0] = found.q[ok]
        within[ok, 0] = True
        branch[ok, 0] = 0
    has = np.isfinite(sol[..., 0])
    for j, s in zip(*np.nonzero(has)):
        Ts = fk(robot, sol[j, s])
        perr[j, s] = np.linalg.norm(Ts[:3, 3] - T[j, :3, 3])
        rerr[j, s] = spatial.rotation_angle(Ts[:3, :3], T[j, :3, :3])
    g = zarr.open_group(plan.out, mode="r+")
    for name, data in (("pose", T), ("q_sampled", Q), ("solutions", sol), ("solution_count", has.sum(axis=1)),
                       ("within_limits", within), ("branch", branch), ("position_error", perr),
                       ("orientation_error", rerr)):
        g[name][start:stop] = data
    return b, int(has.sum())


def ik_dataset(robot, samples, out, *, seed=0, chunk=None, client="inline", workers=None, progress=None) -> IKDataset:
    """Write ``samples`` random reachable poses and all their verified IK solutions to the Zarr store ``out``.

    Parameters
    ----------
    robot : Robot
    samples : int
        Poses (at most 10**8).
    out : str or Path
        A new Zarr store (a directory that does not exist yet, or is empty).
    seed : int
    chunk : int, optional
        Poses per block (a whole number of 1024-pose units).
    client : "inline", None, str or distributed.Client
        As for :func:`kinedyn.sweep`; default this process.
    workers : int, optional
    progress : callable, optional
        ``progress(blocks_done, blocks)``.

    Returns
    -------
    IKDataset

    >>> import kinedyn as kd, tempfile, os
    >>> d = kd.ik_dataset(kd.load("planar2r"), 50, os.path.join(tempfile.mkdtemp(), "ik.zarr"))
    >>> ds = d.to_xarray()
    >>> int(ds.solution_count.min()) >= 1, bool(float(ds.position_error.max()) < 1e-9)
    (True, True)
    """
    import zarr

    from . import sweep_engine as E
    from .sweep_plan import _count, robot_digest

    samples = _count(samples, "samples", 1, 10 ** 8, "1e8")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ArgumentError(f"seed: expected a non-negative integer, got {seed!r}")
    chunk = max(1, min(16, samples // (16 * UNIT))) * UNIT if chunk is None else _count(chunk, "chunk", 1, 10 ** 6)
    chunk = -(-chunk // UNIT) * UNIT
    out = Path(out)
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise ArgumentError(f"out: {out} exists; an IK data set is written to a new path")
    lo, hi = sampling_box(robot)
    try:
        probe = [ik_all(robot, T) for T in fk(robot, random_unit(seed, 10 ** 9, lo, hi)[:16])]
        closed, width = True, max(8, max(len(p.solutions) for p in probe))
        branches = tuple(sorted({s.label for p in probe for s in p.solutions}))
    except NoClosedFormError:
        closed, width, branches = False, 1, ("numerical",)
    plan = IKPlan(samples, int(seed), chunk, lo, hi, closed, branches, width, str(out.resolve()), robot.name,
                  robot_digest(robot), (), robot.n)
    dask_client, close = E.connect(client, workers)
    try:
        g = zarr.open_group(str(out), mode="w", attributes={"kinedyn_ik_dataset": {
            "robot": robot.name, "samples": samples, "seed": int(seed), "closed_form": closed}})
        g.create_group("kinedyn")
        n, c = robot.n, chunk
        arrays = (("pose", (samples, 4, 4), ["sample", "row", "col"], "float64", "m", "target tool pose"),
                  ("q_sampled", (samples, n), ["sample", "joint"], "float64", "rad or m", "configuration sampled"),
                  ("solutions", (samples, width, n), ["sample", "solution", "joint"], "float64", "rad or m",
                   "verified IK solutions (NaN: none)"),
                  ("solution_count", (samples,), ["sample"], "int64", "1", "solutions found"),
                  ("within_limits", (samples, width), ["sample", "solution"], "bool", "1", "inside qlim"),
                  ("branch", (samples, width), ["sample", "solution"], "int16", "1", "index into attrs branches"),
                  ("position_error", (samples, width), ["sample", "solution"], "float64", "m", "|p(q) - p|"),
                  ("orientation_error", (samples, width), ["sample", "solution"], "float64", "rad",
                   "angle of R(q) R^T"))
        for name, shape, dims, dtype, units, long_name in arrays:
            a = g.create_array(name, shape=shape, chunks=(c,) + shape[1:], dtype=dtype, dimension_names=dims,
                               fill_value=np.nan if dtype == "float64" else (False if dtype == "bool" else -1))
            a.attrs.update({"units": units, "long_name": long_name})
        g["branch"].attrs["branches"] = list(branches)
        write_text_atomic(out / STATUS, json.dumps({"kind": "kinedyn ik dataset", "complete": False}))
        found = [0]
        done = [0]

        def tally(result):
            found[0] += result[1]
            done[0] += 1
            if progress is not None:
                progress(done[0], plan.blocks)

        E.run_tasks(dask_client, robot, plan, [(ik_block, b) for b in range(plan.blocks)], tally,
                    plan.robot_digest[:8] + str(seed))
        write_text_atomic(out / STATUS, json.dumps({"kind": "kinedyn ik dataset", "complete": True,
                                                    "solutions": found[0]}))
    finally:
        if close:
            dask_client.close()
    return IKDataset(out, samples, closed, branches, found[0])
