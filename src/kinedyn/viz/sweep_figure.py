"""``plot_sweep``: the figure of a finished sweep (a :class:`~kinedyn.analysis.sweep.SweepResult` or its Zarr store).

Three panels: how densely the random configurations reach each part of the
workspace (samples per cell, log scale), a metric on the same cells (its
worst value by default: the minimum of ``sigma_min``, the maximum of
``gravity_torque_margin``, ...), and the metric's histogram over every
sample. A spatial arm is drawn in its ``r``–``z`` section (``r`` the
distance from the vertical axis through the reach centre: the rotation about
joint 1 folded away), a planar arm in its x–y plane. Nothing is sampled
here: the figure reads the voxel grids only.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ArgumentError
from ._backend import new_figure, save_figure

__all__ = ["plot_sweep", "SweepPlot"]

STATS = ("min", "mean", "max")


@dataclass(frozen=True, eq=False)
class SweepPlot:
    """The figure of :func:`plot_sweep` and what it shows."""

    figure: object
    path: Path | None
    metric: str
    stat: str
    view: str
    cells: int
    value_range: tuple

    def to_dict(self) -> dict:
        return {"path": None if self.path is None else str(self.path), "metric": self.metric, "stat": self.stat,
                "view": self.view, "cells": self.cells, "value_range": list(self.value_range)}

    def __repr__(self) -> str:
        return (f"SweepPlot({self.view}, {self.stat} of {self.metric} on {self.cells} cells"
                + (f", saved to {self.path}" if self.path else "") + ")")


def _fold(result, metric, stat):
    """Cells of the drawn plane: (h, v) edges, samples per cell, and the metric's statistic per cell."""
    a = result.variables
    x, y, z = (a[k][1] for k in ("x", "y", "z"))
    count = a["count"][1].astype(float)
    v = float(result.summary["voxel"])
    if len(z) == 1:                                      # planar: the x-y plane as it is
        vals = a[f"{metric}_{stat}"][1][:, :, 0] if metric else None
        weights = a[f"{metric}_count"][1][:, :, 0] if metric else None
        edges = (np.append(x - v / 2, x[-1] + v / 2), np.append(y - v / 2, y[-1] + v / 2))
        return "plane", edges, count[:, :, 0], vals, weights, ("x (m)", "y (m)")
    cx, cy = 0.5 * (x[0] + x[-1]), 0.5 * (y[0] + y[-1])
    r = np.hypot(x[:, None] - cx, y[None, :] - cy)      # (nx, ny)
    nr = int(np.ceil(r.max() / v)) + 1
    rb = np.minimum((r / v).astype(int), nr - 1)
    C = np.zeros((nr, len(z)))
    np.add.at(C, rb, count)
    vals = weights = None
    if metric:
        m = a[f"{metric}_{stat}"][1]
        w = a[f"{metric}_count"][1].astype(float)
        weights = np.zeros((nr, len(z)))
        np.add.at(weights, rb, w)
        if stat == "mean":
            S = np.zeros((nr, len(z)))
            np.add.at(S, rb, np.where(w > 0, m * w, 0.0))
            with np.errstate(invalid="ignore", divide="ignore"):
                vals = np.where(weights > 0, S / weights, np.nan)
        else:
            fill = np.inf if stat == "min" else -np.inf
            vals = np.full((nr, len(z)), fill)
            (np.fmin if stat == "min" else np.fmax).at(vals, rb, np.where(w > 0, m, np.nan))
            vals = np.where(np.isfinite(vals), vals, np.nan)
    edges = (np.arange(nr + 1) * v, np.append(z - v / 2, z[-1] + v / 2))
    return "section", edges, C, vals, weights, ("r = distance from the vertical axis of joint 1 (m)", "z (m)")


def plot_sweep(source, path=None, *, metric=None, stat=None, figsize=None, dpi: int = 110) -> SweepPlot:
    """Draw a finished sweep: reach density, a metric on the workspace cells, the metric's histogram.

    Parameters
    ----------
    source : SweepResult, str or Path
        A result, or the Zarr store a sweep wrote.
    path : str or Path, optional
        Save the figure there, whole or not at all.
    metric : str, optional
        One of the sweep's metrics (default the first other than ``reach``).
    stat : {"min", "mean", "max"}, optional
        Per cell; default the worse side of the metric (``min`` of ``sigma_min``, ``max`` of a torque ratio).

    >>> import kinedyn as kd
    >>> r = kd.sweep(kd.load("planar2r"), "sigma_min", samples=4096, client="inline")
    >>> p = plot_sweep(r)
    >>> p.view, p.stat
    ('plane', 'min')
    """
    from ..analysis.sweep import SweepResult, open_sweep
    from ..analysis.sweep_metrics import UNITS, WORSE

    result = source if isinstance(source, SweepResult) else open_sweep(source)
    metrics = [m for m in result.arguments["metrics"] if m in result.summary["metrics"]]
    drawable = [m for m in metrics if m != "dexterity"]
    if metric is None:
        metric = next((m for m in drawable if m != "reach"), drawable[0] if drawable else None)
    if metric is not None and metric not in drawable:
        raise ArgumentError(f"metric: expected one of the sweep's metrics ({', '.join(drawable)}), got {metric!r}")
    if stat is None:
        stat = {"low": "min", "high": "max"}.get(WORSE.get(metric), "mean")
    if stat not in STATS:
        raise ArgumentError(f"stat: expected 'min', 'mean' or 'max', got {stat!r}")
    view, (he, ve), C, vals, _, labels = _fold(result, metric, stat)
    s = result.summary
    fig = new_figure(figsize or (15.0, 4.9))
    ax1, ax2, ax3 = fig.add_subplot(131), fig.add_subplot(132), fig.add_subplot(133)
    Cm = np.where(C > 0, C, np.nan)
    im = ax1.pcolormesh(he, ve, Cm.T, cmap="Greys", norm="log", shading="flat", rasterized=True)
    fig.colorbar(im, ax=ax1, shrink=0.85, label="samples per cell")
    ax1.set_title("where the tool goes:\nsamples per cell", fontsize=10)
    unit = UNITS.get(metric, "")
    if vals is not None:
        fin = vals[np.isfinite(vals)]
        log = len(fin) and fin.min() > 0 and fin.max() / fin.min() > 100
        im2 = ax2.pcolormesh(he, ve, vals.T, cmap="viridis_r" if stat == "max" else "viridis", shading="flat",
                             norm="log" if log else None, rasterized=True)
        fig.colorbar(im2, ax=ax2, shrink=0.85, label=f"{stat} of {metric} ({unit})")
        ax2.set_title(f"{stat} of {metric}\nover the configurations reaching each cell", fontsize=10)
        hist = result.variables[f"{metric}_hist"][1]
        lo_e, hi_e = result.variables[f"{metric}_bin"][1], result.variables[f"{metric}_bin_upper"][1]
        keep = np.isfinite(lo_e) & np.isfinite(hi_e) & (hist > 0)
        if keep.any():
            ax3.bar(lo_e[keep], hist[keep], width=hi_e[keep] - lo_e[keep], align="edge", color="C0")
            if np.all(lo_e[keep] > 0) and hi_e[keep].max() / lo_e[keep].min() > 100:
                ax3.set_xscale("log")
        m = s["metrics"][metric]
        ax3.set_title(f"{metric} over all {s['samples']:.3g} samples", fontsize=10)
        ax3.text(0.03, 0.96, f"min {m['min']:.3g}\nmean {m['mean']:.3g}\nmax {m['max']:.3g}", transform=ax3.transAxes,
                 va="top", fontsize=9, bbox={"facecolor": "white", "alpha": 0.8, "edgecolor": "0.7"})
        ax3.set_xlabel(f"{metric} ({unit})")
        ax3.set_ylabel("samples")
        ax3.grid(alpha=0.3)
    used = np.nonzero(C.sum(axis=1) > 0)[0]
    for ax in (ax1, ax2):
        if view == "section" and len(used):
            ax.set_xlim(0.0, he[used[-1] + 1] + 0.5 * (he[1] - he[0]))
        ax.set_xlabel(labels[0])
        ax.set_ylabel(labels[1])
        ax.set_aspect("equal", adjustable="box")
        ax.grid(alpha=0.3)
    fig.suptitle(f"{s['robot']}: sweep of {s['samples']:.3g} random configurations (seed {s['seed']}),"
                 f" cells of {s['voxel']:.3g} m", fontsize=11)
    fig.tight_layout()
    saved = save_figure(fig, path, dpi=dpi) if path is not None else None
    finite = vals[np.isfinite(vals)] if vals is not None else np.zeros(0)
    rng = (float(finite.min()), float(finite.max())) if len(finite) else (None, None)
    return SweepPlot(fig, saved, metric, stat, view, int(np.count_nonzero(C)), rng)
