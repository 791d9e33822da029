"""``kinedyn excite ROBOT`` (an excitation trajectory, optionally a simulated log) and ``kinedyn identify``."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import numpy as np
import typer

from ..errors import ArgumentError
from .app import app
from .common import BaseOpt, JsonOpt, RobotArg, TipOpt, console, fmt, load_robot, print_json, say

PlotOpt = Annotated[Optional[str], typer.Option("--plot", help="Save a figure to this file (.png, .pdf, .svg).")]


@app.command()
def excite(robot: RobotArg,
           out: Annotated[str, typer.Option("--out", help="Write the samples to this CSV file.")] = "excite.csv",
           duration: Annotated[float, typer.Option("--duration", help="Length (and period) of the motion, s.")]
           = 20.0,
           harmonics: Annotated[int, typer.Option("--harmonics", help="Fourier harmonics per joint.")] = 5,
           rate: Annotated[float, typer.Option("--rate", help="Sample rate of the CSV, Hz.")] = 200.0,
           qd_max: Annotated[Optional[float], typer.Option(
               "--qd-max", help="Velocity limit (rad/s); default the robot's, else 1.")] = None,
           qdd_max: Annotated[Optional[float], typer.Option(
               "--qdd-max", help="Acceleration limit (rad/s²); default 3.")] = None,
           maxiter: Annotated[int, typer.Option("--maxiter", help="Optimiser iterations.")] = 50,
           seed: Annotated[int, typer.Option("--seed", help="Seed of the starting guess and the noise.")] = 0,
           simulate: Annotated[bool, typer.Option(
               "--simulate", help="Write a synthetic log instead: the robot simulated along the motion (kd.simulate,"
                                  " computed-torque tracking), with --noise and --encoder-bits.")] = False,
           noise: Annotated[float, typer.Option("--noise", help="With --simulate: torque noise std, N m.")] = 0.0,
           encoder_bits: Annotated[int, typer.Option(
               "--encoder-bits", help="With --simulate: round q to 2 pi / 2**bits (0: no rounding).")] = 0,
           plot: PlotOpt = None, tip: TipOpt = None, base: BaseOpt = None, json_out: JsonOpt = False):
    """An excitation trajectory for identification: Fourier series optimised for cond(W_b), at rest at both ends.

    The CSV has columns t, q1..qn, tau1..taun, qd1..qdn, qdd1..qddn (the torques of
    the robot's own model), or with --simulate t, q1..qn, tau1..taun of a simulated
    run with noise: a log to try `kinedyn identify` on.
    """
    from ..identification import MotionLog, excite as make, simulated_log

    if encoder_bits < 0 or encoder_bits > 64:
        raise ArgumentError(f"--encoder-bits: expected 0..64, got {encoder_bits}")
    if not rate > 0:
        raise ArgumentError(f"--rate: expected a positive sample rate, got {rate}")
    if not (np.isfinite(duration) and duration > 0):
        raise ArgumentError(f"--duration: expected a positive time in seconds, got {duration}")
    if harmonics < 2:
        raise ArgumentError(f"--harmonics: expected at least 2, got {harmonics}")
    r = load_robot(robot, tip, base)
    say(f"{r.name}: optimising a {duration:g} s excitation ({harmonics} harmonics per joint)")
    ex = make(r, duration=duration, harmonics=harmonics, qd_max=qd_max, qdd_max=qdd_max, maxiter=maxiter, seed=seed)
    tr = ex.trajectory
    if simulate:
        say(f"{r.name}: simulating the motion at {rate:g} Hz")
        log = simulated_log(r, tr, rate=rate, noise=noise, seed=seed,
                            resolution=2 * np.pi / 2 ** encoder_bits if encoder_bits else 0.0)
    else:
        t = np.arange(0.0, duration * rate + 0.5) / rate
        t = np.minimum(t[t <= duration + 1e-12], duration)
        q, qd, qdd = tr.sample(t)
        log = MotionLog(t=t, q=q, qd=qd, qdd=qdd, tau=r.rnea(q, qd, qdd), source="excitation")
    path = log.to_csv(out)
    if plot is not None:
        from ..viz.trajectory_plots import plot_trajectory

        plot_trajectory(tr, plot, robot=r, torque=True)
    if json_out:
        print_json({**ex.to_dict(), "out": str(path), "simulated": simulate, "samples": log.samples})
        return
    con = console()
    con.print(f"[bold]{r.name}[/bold]: excitation of {duration:g} s, {harmonics} harmonics per joint,"
              f" cond(W_b) {ex.initial_condition:.4g} -> {ex.condition:.4g} ({ex.message.lower()},"
              f" {ex.iterations} iterations)")
    con.print(f"limits kept: q in {fmt(ex.limits['lo'], 4)}..{fmt(ex.limits['hi'], 4)},"
              f" |qd| <= {fmt(ex.limits['qd_max'], 4)}, |qdd| <= {fmt(ex.limits['qdd_max'], 4)}")
    what = (f"simulated log (torque noise {noise:g} N m, {encoder_bits or 'no'} encoder bits)" if simulate
            else "reference samples with the model's torques")
    con.print(f"wrote {path}: {log.samples} samples at {rate:g} Hz, {what}")


@app.command()
def identify(robot: RobotArg,
             data: Annotated[str, typer.Argument(metavar="DATA", help="CSV log: t, q1..qn, tau1..taun [, qd*, qdd*].")],
             out: Annotated[Optional[str], typer.Option("--out", help="Write the identified robot file (.yaml).")]
             = None,
             method: Annotated[str, typer.Option("--method", help="ols, wls or physical.")] = "ols",
             cutoff: Annotated[Optional[float], typer.Option(
                 "--cutoff", help="Cut-off of the zero-phase filter differentiating q, Hz (default 10).")] = None,
             validate: Annotated[Optional[str], typer.Option(
                 "--validate", help="A second CSV log to report the prediction error on.")] = None,
             plot: PlotOpt = None, tip: TipOpt = None, base: BaseOpt = None, json_out: JsonOpt = False):
    """Identify ROBOT's dynamic parameters from a log: base parameters with std, residual RMS, a robot file."""
    from ..identification import identify as run

    if out is not None and Path(out).suffix.lower() not in (".yaml", ".yml"):
        raise ArgumentError(f"--out: expected a robot file ending in .yaml, got {out!r}")
    r = load_robot(robot, tip, base)
    res = run(r, data, method=method, cutoff=cutoff)
    check = res.validate(validate) if validate is not None else None
    written = res.robot.to_yaml(out) if out is not None else None
    if plot is not None:
        from ..viz.identification_plots import plot_identification

        plot_identification(res, validate or data, plot, nominal=r)
    if json_out:
        d = res.to_dict()
        d["out"] = str(written) if written else None
        d["validation"] = check.to_dict() if check else None
        print_json(d)
        return
    from rich.table import Table

    con = console()
    cut = "qd, qdd as logged" if res.cutoff is None else f"q differentiated (zero-phase filter at {res.cutoff:g} Hz)"
    con.print(f"[bold]{r.name}[/bold]: {res.method.upper()} identification from {res.samples} samples, {cut};"
              f" {res.base.count} base parameters, cond {res.condition:.4g}")
    table = Table(box=None, pad_edge=False)
    for col in ("#", "base parameter", "nominal", "identified", "std"):
        table.add_column(col, justify="left" if col == "base parameter" else "right")
    for i, row in enumerate(res.table(), 1):
        table.add_row(str(i), row["name"], f"{row['nominal']:.5g}", f"{row['estimate']:.5g}", f"{row['std']:.2g}")
    con.print(table)
    con.print(f"residual RMS per joint: {fmt(res.rms, 4)}; noise estimate {fmt(res.sigma, 4)}")
    if check is not None:
        con.print(f"validation on {validate}: RMS {fmt(check.rms, 4)} (relative {fmt(check.relative, 3)})")
    if res.note:
        con.print(f"note: {res.note}")
    if written:
        con.print(f"wrote {written} (the identified robot; kinedyn info {written})")
    if plot is not None:
        con.print(f"wrote {plot}")
