"""Workspace, singularity and capability sweeps: the same call on a laptop and on a Dask cluster.

``sweep(robot, metrics, samples=N)`` evaluates metrics of
:mod:`~kinedyn.analysis.sweep_metrics` at ``N`` random configurations (or on
a joint grid, ``grid=``), in blocks that run on the workers of a Dask
cluster (:mod:`~kinedyn.analysis.sweep_engine`). Each block is reduced where
it ran (:mod:`~kinedyn.analysis.sweep_reduce`): per voxel of the tool's
workspace the number of samples and the min / mean / max of each metric,
fixed-edge histograms, the worst configurations. Only those reductions
travel to the client, never the samples.

The result is the same, bit for bit, for any number of workers, any block
size and any order in which blocks finish: samples are a function of
``(seed, sample index)``, and every reduction is exact. With ``out=`` the
sweep is written to a Zarr store (:mod:`~kinedyn.analysis.sweep_store`)
as it goes, and a sweep interrupted and started again with the same
arguments continues where it stopped.
"""

from __future__ import annotations

import os
import time
import uuid
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import ArgumentError
from . import sweep_engine as E
from . import sweep_store as S
from .sweep_metrics import UNITS
from .sweep_plan import make_plan
from .sweep_reduce import Accumulator, histogram_edges, limbs_to_float

__all__ = ["sweep", "SweepResult", "open_sweep"]


@dataclass(frozen=True, eq=False)
class SweepResult:
    """The reductions of a sweep; ``.dataset`` (or ``.to_xarray()``) opens them as an ``xarray.Dataset``.

    Attributes
    ----------
    arguments : dict
        What the sweep was asked (robot, metrics, samples, seed, chunk, voxel, ...).
    summary : dict
        Samples, blocks, per-metric ``min`` / ``mean`` / ``max`` (over finite values) and
        ``nonfinite`` counts, reached voxels, the worst configurations.
    variables : dict
        ``name -> (dims, array, attrs)``: ``count`` ``(x, y, z)``, ``<metric>_min``, ``_mean``,
        ``_max``, ``_count`` on the voxel grid, ``<metric>_hist`` over ``<metric>_bin``, the
        worst configurations ``<metric>_worst_q`` ..., ``dexterity`` ``(x, y, z)``.
    path : Path or None
        The Zarr store, when the sweep was written to one.
    seconds : float
        Wall time of this run (not part of the result's numbers).
    """

    arguments: dict
    summary: dict
    variables: dict
    path: Path | None = None
    seconds: float = 0.0
    resumed_blocks: int = 0
    notes: tuple = field(default=())

    def to_xarray(self):
        """The result as an ``xarray.Dataset`` (opened lazily from the store when there is one)."""
        import xarray as xr

        if self.path is not None:
            return xr.open_zarr(str(self.path), consolidated=False)
        ds = xr.Dataset({k: (d, a, at) for k, (d, a, at) in self.variables.items()})
        ds.attrs.update({"kinedyn_sweep": self.arguments, "summary": self.summary})
        return ds

    @property
    def dataset(self):
        return self.to_xarray()

    def grid(self, name: str) -> np.ndarray:
        """One voxel grid ``(nx, ny, nz)``: ``"count"``, ``"sigma_min_mean"``, ``"dexterity"``, ..."""
        if name not in self.variables:
            raise ArgumentError(f"name: expected one of {', '.join(sorted(self.variables))}, got {name!r}")
        return self.variables[name][1]

    def to_dict(self) -> dict:
        return dict(self.summary)

    def __repr__(self) -> str:
        s = self.summary
        parts = ", ".join(f"{m} {v['min']:.4g}..{v['max']:.4g}" for m, v in s["metrics"].items()
                          if v["min"] is not None)
        where = f", in {self.path}" if self.path else ""
        return (f"SweepResult({s['robot']}: {s['samples']} samples in {s['blocks']} blocks,"
                f" {s['voxels_reached']} voxels of {s['voxel']:.3g} m reached; {parts}{where})")


def _variables(plan, acc: Accumulator) -> dict:
    """The grids, histograms and worst configurations as named variables with units."""
    dims = tuple(plan.dims)
    xyz = ("x", "y", "z")
    v = {}
    for axis, centres in zip(xyz, plan.axes()):
        v[axis] = ((axis,), centres, {"units": "m", "long_name": f"voxel centre, {axis} (base frame)"})
    v["count"] = (xyz, acc.count.reshape(dims), {"units": "1", "long_name": "samples whose tool lies in the voxel"})
    for m in plan.sample_metrics:
        fin, mn, mx, limbs = acc.stats[m]
        has = fin > 0
        with np.errstate(invalid="ignore", divide="ignore"):
            mean = np.where(has, limbs_to_float(limbs) / np.where(has, fin, 1), np.nan)
        u = UNITS[m]
        v[f"{m}_count"] = (xyz, fin.reshape(dims), {"units": "1", "long_name": f"samples with a finite {m}"})
        for stat, arr in (("min", mn), ("mean", mean), ("max", mx)):
            arr = np.where(has, arr, np.nan)
            v[f"{m}_{stat}"] = (xyz, arr.reshape(dims), {"units": u, "long_name": f"{stat} of {m} in the voxel"})
        edges = histogram_edges(m, plan)
        v[f"{m}_bin"] = ((f"{m}_bin",), edges[:-1], {"units": u, "long_name": f"lower edge of the {m} bin"})
        v[f"{m}_bin_upper"] = ((f"{m}_bin",), edges[1:], {"units": u, "long_name": f"upper edge of the {m} bin"})
        v[f"{m}_hist"] = ((f"{m}_bin",), acc.hist[m], {"units": "1", "long_name": f"samples per {m} bin"})
        if m in acc.worst:
            idx, val, q, p = acc.worst[m]
            w = f"{m}_worst"
            v[f"{w}_index"] = ((w,), idx, {"units": "1", "long_name": "sample index", "worse": plan.worse[m]})
            v[f"{w}_value"] = ((w,), val, {"units": u, "long_name": f"{m} of the worst samples"})
            v[f"{w}_q"] = ((w, "joint"), q, {"units": "rad or m", "long_name": "joint values"})
            v[f"{w}_position"] = ((w, "xyz"), p, {"units": "m", "long_name": "tool position"})
    if "dexterity" in plan.metrics:
        v["dexterity"] = (xyz, acc.dexterity.reshape(dims),
                          {"units": "1", "long_name": f"fraction of {plan.orientations} tool orientations reached"
                           " by verified IK at the voxel centre (NaN: voxel not reached)"})
    return v


def _summary(plan, acc: Accumulator) -> dict:
    metrics = {}
    for m in plan.sample_metrics:
        fin, mn, mx, limbs = acc.stats[m]
        total = int(fin.sum())
        mean = float(limbs_to_float(limbs.sum(axis=0))) / total if total else None
        metrics[m] = {"min": float(mn.min()) if total else None, "mean": mean,
                      "max": float(mx.max()) if total else None, "nonfinite": acc.nonfinite[m], "units": UNITS[m]}
    if "dexterity" in plan.metrics:
        d = acc.dexterity[np.isfinite(acc.dexterity)]
        metrics["dexterity"] = {"min": float(d.min()) if len(d) else None,
                                "mean": float(np.add.reduce(d)) / len(d) if len(d) else None,
                                "max": float(d.max()) if len(d) else None, "nonfinite": 0, "units": "1",
                                "voxels": int(len(d))}
    worst = {m: [{"index": int(i), "value": float(x), "q": q.tolist(), "position": p.tolist()}
                 for i, x, q, p in zip(*acc.worst[m])] for m in plan.sample_metrics if m in acc.worst}
    return {"robot": plan.robot_name, "samples": int(acc.samples), "blocks": plan.blocks, "chunk": plan.chunk,
            "seed": plan.seed, "voxel": plan.voxel, "grid_shape": list(plan.dims),
            "voxels_reached": int(np.count_nonzero(acc.count)), "outside_grid": int(acc.outside),
            "metrics": metrics, "worst": worst}


def open_sweep(path) -> SweepResult:
    """The result of a complete sweep written to ``path`` (a Zarr store).

    >>> import kinedyn as kd, tempfile, os
    >>> out = os.path.join(tempfile.mkdtemp(), "ws.zarr")
    >>> r = kd.sweep(kd.load("planar2r"), "sigma_min", samples=2000, client="inline", out=out)
    >>> open_sweep(out).summary == r.summary
    True
    """
    status = S.read_status(path)
    if status is None:
        raise ArgumentError(f"path: {path} is not a kinedyn sweep (no {S.STATUS} in it)")
    if not status.get("complete"):
        raise ArgumentError(f"path: the sweep in {path} is not complete; run it again with the same arguments"
                            " to finish it")
    return SweepResult(status["arguments"], status["summary"], S.read_variables(path), Path(path))


def sweep(robot, metrics=("sigma_min",), samples=None, *, grid=None, seed=0, chunk=None, client=None, out=None,
          voxel=None, rows=None, save_samples=False, keep_worst=10, orientations=32, ik_restarts=4, workers=None,
          progress=None, note=None, checkpoint_seconds=5.0) -> SweepResult:
    """Evaluate metrics over the configurations of an arm, on Dask, reduced onto a voxel grid of its workspace.

    Parameters
    ----------
    robot : Robot
    metrics : str or sequence of str
        Some of ``reach``, ``sigma_min``, ``manipulability``, ``condition``, ``rank``, ``singular``,
        ``gravity_torque_margin``, ``dexterity`` (see :mod:`kinedyn.analysis.sweep_metrics`).
    samples : int
        Random configurations, uniform inside the joint limits (at most 1e11). Or:
    grid : int or sequence of int
        Points per joint of a regular grid over the joint limits.
    seed : int
        With the sample index, the only source of the random configurations.
    chunk : int, optional
        Samples per block (rounded up to a whole number of 1024-sample units; default about a 16th of
        the samples, at most 131072).
        Any value gives the same result; it only changes the work per task.
    client : None, "inline", str or distributed.Client
        ``None``: a local cluster of one process per core (started once); ``"tcp://host:8786"``:
        a running scheduler; a ``Client``; ``"inline"``: in this process, without Dask.
    out : str or Path, optional
        A Zarr store (a directory) to write to, block by block; run again to resume.
    voxel : float, optional
        Voxel edge, m (default the reach / 20).
    rows : str, optional
        Rows of the Jacobian for the singular values (default the arm's task: all six for a 6R).
    save_samples : bool
        Also write every sample's ``q``, ``position`` and metrics to ``out``.
    keep_worst : int
        Worst configurations kept per metric.
    orientations, ik_restarts : int
        Dexterity: tool orientations tried per voxel, and IK restarts per pose.
    workers : int, optional
        Worker processes of the local cluster (default: one per core).
    progress : callable, optional
        ``progress(blocks_done, blocks, samples_done, seconds)`` after every block.
    note : callable, optional
        ``note(text)`` for notes such as "preparing kernels on 2 workers".
    checkpoint_seconds : float
        With ``out``: seconds between checkpoints.

    Returns
    -------
    SweepResult

    >>> import kinedyn as kd
    >>> r = kd.sweep(kd.load("planar2r"), "sigma_min,reach", samples=4096, client="inline")
    >>> r.summary["samples"], round(r.summary["metrics"]["reach"]["max"], 2)
    (4096, 2.0)
    >>> r.dataset["sigma_min_min"].dims
    ('x', 'y', 'z')
    """
    from ..model import RobotModel

    t0 = time.perf_counter()
    if not isinstance(robot, RobotModel):
        raise ArgumentError(f"robot: expected a Robot, got {type(robot).__name__}")
    if not (isinstance(checkpoint_seconds, (int, float)) and checkpoint_seconds >= 0):
        raise ArgumentError(f"checkpoint_seconds: expected a non-negative number, got {checkpoint_seconds!r}")
    if out is not None and not isinstance(out, (str, os.PathLike)):
        raise ArgumentError(f"out: expected a path, got {out!r}")
    if save_samples and out is None:
        raise ArgumentError("save_samples: needs out= (a Zarr store to write the samples to)")
    plan = make_plan(robot, metrics, samples, grid, seed, chunk, voxel, rows, keep_worst, save_samples,
                     orientations, ik_restarts, None if out is None else os.path.abspath(out))
    if out is not None:
        status = S.read_status(out)
        if status is not None and status["fingerprint"] == plan.fingerprint and status.get("complete"):
            return open_sweep(out)
    dask_client, close = E.connect(client, workers)
    try:
        return _run(robot, plan, dask_client, out, progress, note or (lambda text: None), checkpoint_seconds, t0)
    finally:
        if close:
            dask_client.close()


def _run(robot, plan, client, out, progress, note, checkpoint_seconds, t0) -> SweepResult:
    acc = Accumulator(plan)
    done = np.zeros(plan.blocks, bool)
    dex_done = None
    if out is not None:
        _, ckpt = S.prepare(plan, out)
        if ckpt is not None:
            acc.load(ckpt)
            done = np.array(ckpt["done"], bool)
            dex_done = np.array(ckpt["dexterity_done"], bool) if ckpt["dexterity_done"].size else None
    resumed = int(done.sum())
    if resumed:
        note(f"resuming {out}: {resumed} of {plan.blocks} blocks already done")
    if client is not None:
        note("preparing the kernels on every worker (numba compiles them on a fresh install, first run only;"
             " later runs load them from its disk cache)")
    tw = time.perf_counter()
    n = E.warm_workers(client, robot, plan)
    where = f"{n} worker{'s' if n != 1 else ''}" if client is not None else "this process"
    note(f"kernels ready on {where} ({time.perf_counter() - tw:.1f} s)")
    last = [time.perf_counter()]
    dex = {"done": dex_done}

    def checkpoint(force=False):
        if out is None or (not force and time.perf_counter() - last[0] < checkpoint_seconds):
            return
        d = dex["done"] if dex["done"] is not None else np.zeros(0, bool)
        S.save_checkpoint(plan, out, acc.state(), done, d)
        last[0] = time.perf_counter()

    def on_block(part):
        acc.add(part)
        done[part.block] = True
        if part.warmed:
            note(f"worker {part.worker} prepared its kernels in its first task (a fresh worker)")
        if progress is not None:
            progress(int(done.sum()), plan.blocks, int(acc.samples), time.perf_counter() - t0)
        checkpoint()

    token = uuid.uuid4().hex[:10]
    try:
        todo = [(E.run_block, b) for b in np.flatnonzero(~done).tolist()]
        E.run_tasks(client, robot, plan, todo, on_block, token)
        if "dexterity" in plan.metrics:
            groups = plan.dexterity_blocks(np.flatnonzero(acc.count > 0))
            if dex["done"] is None or len(dex["done"]) != len(groups):
                dex["done"] = np.zeros(len(groups), bool)
            note(f"dexterity: IK at {plan.orientations} orientations in each of {int(np.count_nonzero(acc.count))}"
                 f" reached voxels ({len(groups)} tasks)")

            def on_dex(result):
                i, vox, frac = result
                acc.dexterity[vox] = frac
                dex["done"][i] = True
                checkpoint()

            todo = [(_dexterity_task, (i, g)) for i, g in enumerate(groups) if not dex["done"][i]]
            E.run_tasks(client, robot, plan, todo, on_dex, token + "d")
    except BaseException:
        checkpoint(force=True)
        raise
    variables, summary = _variables(plan, acc), _summary(plan, acc)
    path = None
    if out is not None:
        S.finish(plan, out, variables, summary)
        path = Path(out)
    return SweepResult(plan.arguments(), summary, variables, path, time.perf_counter() - t0, resumed)


def _dexterity_task(robot, plan, arg):
    i, voxels = arg
    vox, frac = E.run_dexterity(robot, plan, voxels)
    return i, vox, frac
