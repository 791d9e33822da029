"""``kinedyn check SCENARIO`` (does this pick-and-place dig into the table?) and ``kinedyn trajectory ROBOT``."""

from __future__ import annotations

from typing import Annotated, Optional

import numpy as np
import typer

from ..errors import ArgumentError
from .app import app
from .common import time_option  # option checks before any work or output
from .common import (BaseOpt, DegOpt, JsonOpt, RobotArg, TipOpt, console, fmt, load_robot, parse_numbers, parse_q,
                     print_json, say)

PlotOpt = Annotated[Optional[str], typer.Option("--plot", help="Save a figure to this file (.png, .pdf, .svg).")]


def _verdict_style(verdict: str) -> str:
    return {"safe": "green", "touches": "yellow"}.get(verdict, "red")


def _print_report(out, result) -> None:
    from rich.table import Table

    sc = result.scenario
    out.print(f"[bold]{sc.name}[/bold]: {sc.robot.name}, positions {', '.join(sc.position_names)};"
              f" segments {'; '.join(s.label for s in sc.segments)}")
    if result.failure is not None:
        out.print(f"[bold red]cannot follow[/bold red]: {result.failure.message}")
        return
    report = result.report
    table = Table(box=None, pad_edge=False, title="joint values at the positions", title_justify="left")
    table.add_column("position")
    for j in sc.robot.joints:
        table.add_column(j.name, justify="right")
    for name, q in zip(sc.position_names, result.configurations):
        table.add_row(name, *[f"{v:.4f}" for v in q])
    out.print(table)
    if report.events:
        table = Table(box=None, pad_edge=False, title="contacts", title_justify="left")
        for col in ("t s", "segment", "what", "obstacle", "kind", "depth mm", "approach m/s", "leaves s"):
            table.add_column(col, justify="right" if col[0] in "tdal" else "left")
        for e in report.events:
            table.add_row(f"{e.time:.6g}", e.segment, e.geometry, e.obstacle,
                          f"[red]{e.kind}[/red]" if e.kind == "penetrating" else e.kind, f"{e.depth * 1e3:.3g}",
                          f"{e.approach_speed:.3g}", "-" if e.end is None else f"{e.end:.4g}")
        out.print(table)
    if report.violations:
        table = Table(box=None, pad_edge=False, title="limit violations", title_justify="left")
        for col in ("kind", "joint", "from s", "to s", "worst", "limit", "segment"):
            table.add_column(col, justify="right" if col not in ("kind", "segment") else "left")
        for v in report.violations:
            table.add_row(v.kind, f"{v.joint} {v.joint_name}", f"{v.start:.4g}", f"{v.end:.4g}", f"{v.worst:.4g}",
                          f"{v.limit:.4g}", v.segment)
        out.print(table)
    table = Table(box=None, pad_edge=False, title="closest approach", title_justify="left")
    for col in ("what", "clearance mm", "at t s", "to"):
        table.add_column(col, justify="right" if col != "what" and col != "to" else "left")
    for name, rec in report.min_clearance.items():
        table.add_row(name, f"{rec['distance'] * 1e3:.4g}", f"{rec['time']:.4g}", rec["obstacle"])
    out.print(table)
    style = _verdict_style(report.verdict)
    out.print(f"[bold {style}]{report.verdict}[/bold {style}]: {report.summary}")


@app.command()
def check(scenario: Annotated[str, typer.Argument(metavar="SCENARIO", help="A scenario file (.yaml).")],
          plot: PlotOpt = None,
          dt: Annotated[Optional[float], typer.Option("--dt", help="Sampling interval, s (default: the file's).")]
          = None,
          tip: Annotated[Optional[str], typer.Option(
              "--tip", help="URDF robot: the link that ends the chain (overrides the scenario's robot.tip).")] = None,
          base: Annotated[Optional[str], typer.Option(
              "--base", help="URDF robot: the link that starts the chain (overrides robot.base).")] = None,
          json_out: JsonOpt = False):
    """Check a pick-and-place scenario: contacts of pegs and links with the table, and limits along the way.

    Exit code 0 when the motion is safe or only touches, 1 when something
    penetrates, a limit is exceeded, or a straight line cannot be followed.
    """
    from .. import _budget
    from .._kernels import set_compile_notifier
    from ..trajectory.scenario import check_scenario, read_scenario

    dt = time_option(dt, "--dt", allow_none=True)
    sc = read_scenario(scenario, tip=tip, base=base)
    if dt is not None:  # the motion's length is only known once planned: a first bound from the segment times
        known = sum(s.duration or 0.0 for s in sc.segments)
        _budget.samples(known, dt, "--dt")
    set_compile_notifier(say)  # after every check of the options: nothing is printed before an option error
    try:
        result = check_scenario(sc, dt)
    except ArgumentError as err:  # the budget of samples, found once the motion is planned: name the option
        text = str(err)
        raise ArgumentError("--" + text if text.startswith("dt:") else text) from None
    if plot is not None and result.report is not None:
        from ..viz.trajectory_plots import plot_interference

        plot_interference(result.report, plot, title=f"{sc.name}: {result.verdict}")
    if json_out:
        print_json(result.to_dict())
    else:
        out = console()
        _print_report(out, result)
        if plot is not None:
            out.print(f"figure written to {plot}" if result.report is not None else "no figure: nothing to plot")
    return 0 if result.verdict in ("safe", "touches") else 1


def _parse_via(robot, text: str, deg: bool) -> np.ndarray:
    parts = [p.strip() for p in text.split(";") if p.strip()]
    if len(parts) < 2:
        raise ArgumentError(f"--via: expected at least two waypoints separated by ';', got {text!r}")
    return np.array([parse_q(robot, p, deg, "--via") for p in parts])


@app.command()
def trajectory(robot: RobotArg,
               via: Annotated[str, typer.Option(
                   "--via", help="Waypoints separated by ';': joint vectors (comma-separated) or configuration"
                                 " names, e.g. 'zero; ready' or '0,0,0,0,0,0; 0.5,-1,1,0,0.3,0'.")],
               method: Annotated[str, typer.Option("--method", help="quintic, cubic or trapezoidal.")] = "quintic",
               duration: Annotated[Optional[float], typer.Option(
                   "--duration", help="Total duration, s (default: timed from the velocity limits, or 1 s a segment).")]
               = None,
               times: Annotated[Optional[str], typer.Option(
                   "--times", help="Comma-separated time of each waypoint, s.")] = None,
               qdd_max: Annotated[Optional[str], typer.Option(
                   "--qdd-max", help="Acceleration limit(s) for the timing: one number or one per joint.")] = None,
               dt: Annotated[float, typer.Option("--dt", help="Sampling interval of the CSV and plot, s.")] = 0.01,
               out: Annotated[Optional[str], typer.Option("--out", help="Write the samples as CSV here ('-': stdout).")]
               = None,
               plot: PlotOpt = None,
               torque: Annotated[bool, typer.Option(
                   "--torque", help="Add inverse-dynamics torques (rnea), checked against the torque limits.")] = False,
               deg: DegOpt = False, tip: TipOpt = None, base: BaseOpt = None, json_out: JsonOpt = False):
    """A joint trajectory through --via points: sampled as CSV, plotted, and its peaks against the limits.

    The verdict compares the peak joint rates with the model's velocity limits and, with --torque, the
    peak torques with its effort limits (a limit the model lacks is said to be missing). Exit code 0
    when every limit is kept, 1 when one is exceeded (like `kinedyn check`).
    """
    from .. import _budget
    from ..trajectory import joint

    dt = time_option(dt, "--dt")
    duration = time_option(duration, "--duration", allow_none=True)
    r = load_robot(robot, tip, base)
    Q = _parse_via(r, via, deg)
    t = None if times is None else parse_numbers(times, "--times", len(Q))
    amax = None if qdd_max is None else parse_numbers(qdd_max, "--qdd-max")
    if amax is not None and len(amax) not in (1, r.n):
        raise ArgumentError(f"--qdd-max: expected 1 or {r.n} numbers, got {len(amax)}")
    if amax is not None and len(amax) == 1:
        amax = float(amax[0])
    if torque and not r.has_dynamics:
        raise ArgumentError(f"--torque: {r.name} has no link masses, so no inverse dynamics")
    traj = joint(Q, times=t, method=method, robot=r, qdd_max=amax, duration=duration)
    _budget.samples(traj.duration, dt, "--dt")
    if out is not None:
        if out == "-":
            data, header = traj.to_array(dt, r, torque)
            print(",".join(header))
            for row in data:
                print(",".join(repr(float(v)) for v in row))
        else:
            traj.to_csv(out, dt, r, torque)
    if plot is not None:
        from ..viz.trajectory_plots import plot_trajectory

        plot_trajectory(traj, plot, robot=r, torque=torque, dt=min(dt, traj.duration / 200))
    s = traj.sample_times(min(dt, traj.duration / 1000))
    q, qd, qdd = traj.sample(s)
    peaks = {"qd": np.abs(qd).max(axis=0), "qdd": np.abs(qdd).max(axis=0)}
    if torque:
        peaks["tau"] = np.abs(np.asarray(r.rnea(q, qd, qdd))).max(axis=0)
    verdicts = limit_verdicts(r, peaks)
    violated = any(v["exceeded"] for v in verdicts.values())
    if json_out:
        print_json({"robot": r.name, "trajectory": traj.to_dict(), "peaks": peaks,
                    "qd_max": r.qd_max, "tau_max": r.tau_max, "limits": verdicts, "csv": out, "plot": plot})
        return 1 if violated else 0
    if out == "-":
        return 1 if violated else 0
    con = console()
    con.print(f"{r.name}: {method} trajectory through {len(Q)} waypoints, {traj.duration:.4g} s"
              f" (times {fmt(traj.times, 4)} s)")
    from rich.table import Table

    rate, acc, effort = _units(r)
    table = Table(box=None, pad_edge=False)
    cols = ["joint", f"peak |qd| {rate}", f"qd max {rate}", f"peak |qdd| {acc}"]
    cols += [f"peak |tau| {effort}", f"tau max {effort}"] if torque else []
    for col in cols:
        table.add_column(col, justify="right" if col != "joint" else "left")
    for j, jt in enumerate(r.joints):
        row = [jt.name, f"{peaks['qd'][j]:.4g}", f"{jt.qd_max:.4g}" if np.isfinite(jt.qd_max) else "-",
               f"{peaks['qdd'][j]:.4g}"]
        if torque:
            row += [f"{peaks['tau'][j]:.4g}", f"{jt.tau_max:.4g}" if np.isfinite(jt.tau_max) else "-"]
        table.add_row(*row)
    con.print(table)
    for verdict in verdicts.values():
        con.print(verdict["text"], markup=False)
    if out is not None:
        con.print(f"samples every {dt:g} s written to {out}")
    if plot is not None:
        con.print(f"figure written to {plot}")
    return 1 if violated else 0


def _units(robot) -> tuple[str, str, str]:
    """Units of the rate, acceleration and effort columns for the robot's joint types."""
    kinds = set(robot.joint_types)
    if kinds == {"P"}:
        return "m/s", "m/s²", "N"
    if kinds <= {"R", "H"}:   # a helical joint's q is an angle, its effort a torque
        return "rad/s", "rad/s²", "N·m"
    return "rad/s|m/s", "rad/s²|m/s²", "N·m|N"


def limit_verdicts(robot, peaks: dict) -> dict:
    """The trajectory's peaks against the model's limits: ``{"velocity": ..., "torque": ...}`` (torque if computed).

    Each entry: ``exceeded`` (1-based joint numbers over their limit), ``unlimited`` (joints the model
    gives no limit), ``text`` (the sentence printed). A limit the model does not have is said to be
    missing, never reported as kept.
    """
    out = {}
    for key, name, peak, lim, fix in (
            ("velocity", "velocity", peaks["qd"], robot.qd_max,
             "lengthen the motion (--duration) or let it be timed from the limits"),
            ("torque", "torque", peaks.get("tau"), robot.tau_max,
             "lengthen the motion (--duration) or lower --qdd-max")):
        if peak is None:
            continue
        limited = np.isfinite(lim)
        over = [int(j) + 1 for j in np.flatnonzero(limited & (peak > lim * (1 + 1e-9)))]
        free = [int(j) + 1 for j in np.flatnonzero(~limited)]
        if not limited.any():
            text = f"No {name} limits in the model: the {name} peaks are not checked."
        elif over:
            text = (f"Joint{'s' if len(over) > 1 else ''} {', '.join(map(str, over))} exceed{'' if len(over) > 1 else 's'}"
                    f" {'their' if len(over) > 1 else 'its'} {name} limit{'s' if len(over) > 1 else ''}: {fix}.")
        else:
            text = (f"Every joint stays within its {name} limit." if not free else
                    f"Joints with a {name} limit stay within it; joint{'s' if len(free) > 1 else ''}"
                    f" {', '.join(map(str, free))} ha{'ve' if len(free) > 1 else 's'} none in the model.")
        out[key] = {"exceeded": over, "unlimited": free, "text": text}
    return out


def demo_section(out) -> None:
    """The lecture's pick-and-place: joint interpolation 1→2 digs a peg into the table, translation does not."""
    import yaml

    from ..trajectory.lecture import PICK_AND_PLACE
    from ..trajectory.scenario import check_scenario, parse_scenario

    sc = parse_scenario(yaml.safe_load(PICK_AND_PLACE), "examples/pick_and_place.yaml")
    out.print("[bold]Pick and place (Lecture 24)[/bold]: a UR5 lifts a three-peg block 10 cm straight up"
              " (1→2), carries it over a fixture (2→3) and sets it on the holes (3→4).")
    rows = []
    for motion in ("joint", "translate"):
        res = check_scenario(sc.with_motion(0, motion, duration=None))
        rep = res.report
        s = rep.samples
        first = s.times <= res.trajectory.times[1] + 1e-12
        pegs = [i for i, k in enumerate(s.kinds) if k == "point"]
        low = float(s.clearance[pegs][:, first].min())
        deep = [e for e in rep.events if e.kind == "penetrating" and e.segment == res.scenario.segments[0].label]
        rows.append((motion, low, deep, res))
    for motion, low, deep, res in rows:
        what = (f"{max(deep, key=lambda e: e.depth).geometry} goes {max(e.depth for e in deep) * 1e3:.3g} mm into"
                f" the table" if deep else "no peg ever goes below the table top")
        out.print(f"  1→2 as a {motion:9s} motion ({res.trajectory.times[1]:.3g} s): lowest peg"
                  f" {low * 1e3:+.2f} mm from the table top; {what}; verdict for the whole motion:"
                  f" {res.verdict}")
    out.print("  Position 2 was taught with the wrist the other way round (the UR5's other wrist solution for the"
              " same pose). Interpolating the joints swings the wrist while lifting, and a peg digs in, although"
              " the motion starts at rest and 2 is straight above 1; demanding that the tool only translate keeps"
              " every peg above the table (touching at the start, then moving up).")
    out.print("  Try: kinedyn check examples/pick_and_place.yaml --plot pegs.png")
