"""A sweep on disk: a Zarr (v3) store that xarray opens, written block by block, resumable.

Layout of ``out`` (a directory):

* ``kinedyn/status.json`` — the arguments, their fingerprint and whether the
  sweep is complete; written whole or not at all (an atomic rename), and
  the one thing that decides what the store holds.
* ``kinedyn/checkpoint.npz`` — the exact reductions of the finished blocks
  and which blocks those are; replaced whole (atomic rename) every few
  seconds and at the end. A block counts as done only once it is in here.
* per-sample arrays (``q``, ``position``, one per metric; when asked), in
  chunks of one block each: the workers write their own block's rows.
  A block killed mid-write is not in the checkpoint, so it is computed and
  written again, with the same values.
* the voxel grids, histograms and worst configurations, written once at the
  end, before ``kinedyn/status.json`` says ``complete``.

``kinedyn/`` is a (memberless) Zarr group of its own, so its two files are
not in the way of anything that lists the store's arrays.

Opening it with a different set of arguments is refused (the fingerprint
names the arguments that differ); a complete store is read, not recomputed.
zarr is imported inside the functions (``import kinedyn`` stays fast).
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

from .._io import atomic_path, write_text_atomic
from ..errors import ArgumentError

STATUS = "kinedyn/status.json"
CHECKPOINT = "kinedyn/checkpoint.npz"


def read_status(out) -> dict | None:
    path = Path(out) / STATUS
    if not path.exists():
        return None
    try:
        with open(path, encoding="utf-8") as fh:
            status = json.load(fh)
    except (OSError, ValueError) as err:
        raise ArgumentError(f"out: cannot read {path}: {err}") from None
    if not isinstance(status, dict) or "fingerprint" not in status or "arguments" not in status:
        raise ArgumentError(f"out: {path} is not a kinedyn sweep status file")
    return status


def _write_status(out, plan, complete: bool, summary=None) -> None:
    status = {"kind": "kinedyn sweep", "fingerprint": plan.fingerprint, "arguments": plan.arguments(),
              "complete": bool(complete), "summary": summary}
    write_text_atomic(Path(out) / STATUS, json.dumps(status, indent=1, sort_keys=True))


def _differences(old: dict, new: dict) -> str:
    keys = sorted(k for k in set(old) | set(new) if old.get(k) != new.get(k))
    return ", ".join(f"{k} ({old.get(k)!r} there, {new.get(k)!r} now)" if k != "robot_digest" else
                     "the robot's description" for k in keys[:4]) or "the format"


def prepare(plan, out):
    """Create ``out`` for ``plan``, or reopen it to resume; returns ``(status, checkpoint or None)``."""
    import zarr

    out = Path(out)
    status = read_status(out)
    if status is None:
        if out.exists() and (not out.is_dir() or any(out.iterdir())):
            raise ArgumentError(f"out: {out} exists and is not a kinedyn sweep; choose a new path")
        try:
            root = zarr.open_group(str(out), mode="w", attributes={"kinedyn_sweep": plan.arguments()})
            root.create_group("kinedyn", attributes={"note": "status and checkpoint of a kinedyn sweep"})
        except OSError as err:
            raise ArgumentError(f"out: cannot create {out}: {err.strerror or err}") from None
        if plan.save_samples:
            _create_sample_arrays(plan, out)
        _write_status(out, plan, False)
        return read_status(out), None
    if status["fingerprint"] != plan.fingerprint:
        diff = _differences(status["arguments"], plan.arguments())
        raise ArgumentError(f"out: {out} holds a sweep with other arguments: {diff}; resume it with the same"
                            " arguments, or choose a new path")
    if status.get("complete"):
        return status, None
    path = out / CHECKPOINT
    if not path.exists():
        return status, None
    with np.load(path, allow_pickle=False) as data:
        checkpoint = {k: data[k] for k in data.files}
    if str(checkpoint.get("fingerprint")) != plan.fingerprint:
        return status, None
    return status, checkpoint


def save_checkpoint(plan, out, state: dict, done: np.ndarray, dex_done: np.ndarray) -> None:
    """Replace the checkpoint whole: the reductions so far and which blocks they cover."""
    path = Path(out) / CHECKPOINT
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            np.savez(fh, fingerprint=np.array(plan.fingerprint), done=done, dexterity_done=dex_done, **state)


def _create_sample_arrays(plan, out) -> None:
    import zarr

    g = zarr.open_group(str(out), mode="r+")
    n, N, c = plan.n, plan.samples, plan.chunk
    a = g.create_array("q", shape=(N, n), chunks=(c, n), dtype="float64", dimension_names=["sample", "joint"],
                       fill_value=np.nan)
    a.attrs.update({"units": "rad or m", "long_name": "joint values of each sample"})
    a = g.create_array("position", shape=(N, 3), chunks=(c, 3), dtype="float64",
                       dimension_names=["sample", "xyz"], fill_value=np.nan)
    a.attrs.update({"units": "m", "long_name": "tool position of each sample, base frame"})
    from .sweep_metrics import UNITS

    for m in plan.sample_metrics:
        a = g.create_array(m, shape=(N,), chunks=(c,), dtype="float64", dimension_names=["sample"],
                           fill_value=np.nan)
        a.attrs.update({"units": UNITS[m], "long_name": f"{m} of each sample"})


def write_samples(plan, start: int, stop: int, Q, P, values) -> None:
    """Write one block's rows (on the worker that computed them): whole chunks of the per-sample arrays."""
    import zarr

    g = zarr.open_group(plan.out, mode="r+")
    g["q"][start:stop] = Q
    g["position"][start:stop] = P
    for m, x in values.items():
        g[m][start:stop] = x


def finish(plan, out, variables: dict, summary: dict) -> None:
    """Write the grids, then mark the store complete (and drop the checkpoint)."""
    import zarr

    g = zarr.open_group(str(out), mode="r+")
    for name, (dims, data, attrs) in variables.items():
        data = np.asarray(data)
        a = g.create_array(name, shape=data.shape, chunks=data.shape if data.size else None, dtype=data.dtype,
                           dimension_names=list(dims), overwrite=True,
                           fill_value=np.nan if data.dtype.kind == "f" else 0)
        a[...] = data
        a.attrs.update(attrs)
    g.attrs.update({"kinedyn_sweep": plan.arguments(), "summary": summary})
    _write_status(out, plan, True, summary)
    try:
        os.unlink(Path(out) / CHECKPOINT)
    except FileNotFoundError:
        pass


def read_variables(out, names=None) -> dict:
    """The grid variables of a complete store (not the per-sample arrays) as ``name -> (dims, data, attrs)``."""
    import zarr

    g = zarr.open_group(str(out), mode="r")
    per_sample = {"q", "position"}
    variables = {}
    for name, a in g.arrays():
        dims = tuple(a.metadata.dimension_names or ())
        if "sample" in dims or name in per_sample:
            continue
        if names is not None and name not in names:
            continue
        variables[name] = (dims, a[...], dict(a.attrs))
    return variables
