"""``kinedyn dynamics``, ``kinedyn lagrange`` and ``kinedyn simulate``, and their part of ``kinedyn demo``."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import numpy as np
import typer

from ..dynamics.lagrange import AUTO_SIMPLIFY_JOINTS
from ..errors import ArgumentError
from .app import app
from .common import count_option, finite_option, time_option  # option checks before any work or output
from .common import (BaseOpt, DegOpt, JsonOpt, LockOpt, PayloadOpt, RobotArg, TipOpt, apply_lock, apply_payload,
                     console, fmt, load_robot, matrix_table, parse_numbers, parse_q, print_json, say, to_radians)

RatesOpt = Annotated[Optional[str], typer.Option("--qd", help="Joint rates, comma-separated (rad/s, m/s). Default: 0.")]
GravityOpt = Annotated[Optional[str], typer.Option(
    "--gravity", help="Gravity gx,gy,gz in the base frame (m/s²), or 0. Default: the robot's.")]
NoFrictionOpt = Annotated[bool, typer.Option("--no-friction", help="Leave out viscous and Coulomb friction.")]
WrenchOpt = Annotated[Optional[str], typer.Option(
    "--wrench", help="fx,fy,fz,mx,my,mz applied BY the environment TO the last link, at its frame origin, base"
                     " coordinates (N, N m).")]


def _rates(robot, text, deg, option):
    """Joint rates or accelerations from an option: numbers (degrees with --deg), default zero."""
    if text is None:
        return np.zeros(robot.n)
    values = parse_numbers(text, option, robot.n)
    return to_radians(robot, values) if deg else values


def _clean(v, scale):
    """Round-off (below 1e-12 of the largest torque) printed as 0."""
    v = np.asarray(v, dtype=float)
    return np.where(np.abs(v) < 1e-12 * max(1.0, scale), 0.0, v)


def _gravity(text):
    if text is None:
        return None
    if text.strip() in ("0", "0.0", "none"):
        return 0
    return parse_numbers(text, "--gravity", 3)


def _wrench(robot, text):
    if text is None:
        return None
    f_ext = np.zeros((robot.n, 6))
    f_ext[-1] = parse_numbers(text, "--wrench", 6)
    return f_ext


@app.command()
def dynamics(robot: RobotArg, q: Annotated[Optional[str], typer.Option(
                 "--q", help="Joint values, comma-separated, or a configuration name. Default: zero.")] = None,
             qd: RatesOpt = None,
             qdd: Annotated[Optional[str], typer.Option(
                 "--qdd", help="Joint accelerations: print the torques that produce them (inverse dynamics).")]
             = None,
             tau: Annotated[Optional[str], typer.Option(
                 "--tau", help="Joint torques: print the accelerations they produce (forward dynamics).")] = None,
             terms: Annotated[bool, typer.Option("--terms", help="Also print M(q), C(q, qd), G(q) and friction.")]
             = False,
             gravity: GravityOpt = None, no_friction: NoFrictionOpt = False, wrench: WrenchOpt = None,
             payload: PayloadOpt = None, lock: LockOpt = None,
             deg: DegOpt = False, tip: TipOpt = None, base: BaseOpt = None, json_out: JsonOpt = False):
    """Inverse (--qdd) or forward (--tau) dynamics at --q, --qd: tau = M qdd + C qd + G + friction - J^T F.

    --payload adds a rigid body held at the tool; --lock fixes joints (the other joints' --q, --qd, --qdd follow).
    """
    if qdd is not None and tau is not None:
        raise ArgumentError("--qdd and --tau: give one (inverse dynamics from --qdd, forward dynamics from --tau)")
    r = apply_payload(apply_lock(load_robot(robot, tip, base), lock, deg), payload)
    qv = parse_q(r, q, deg)
    qdv = _rates(r, qd, deg, "--qd")
    g = _gravity(gravity)
    f_ext = _wrench(r, wrench)
    friction = not no_friction
    if tau is not None:
        tauv = parse_numbers(tau, "--tau", r.n)
        qddv = r.fdyn(qv, qdv, tauv, gravity=g, f_ext=f_ext, friction=friction)
        problem = "forward"
    else:
        qddv = _rates(r, qdd, deg, "--qdd")
        tauv = r.rnea(qv, qdv, qddv, gravity=g, f_ext=f_ext, friction=friction)
        problem = "inverse"
    M, C = r.inertia(qv), r.coriolis(qv, qdv)
    G = r.gravity_torques(qv, gravity=g)
    F = r.friction_torques(qdv) if friction else np.zeros(r.n)
    ext = -r.jacobian(qv, link=r.n).T @ f_ext[-1] if f_ext is not None else np.zeros(r.n)
    parts = {"inertial M qdd": M @ qddv, "Coriolis/centrifugal C qd": C @ qdv, "gravity G": G, "friction": F,
             "external -J^T F": ext}
    if json_out:
        data = {"robot": r.name, "problem": problem, "q": qv, "qd": qdv, "qdd": qddv, "tau": tauv, "parts": parts,
                "joints": list(r.joint_names), "payloads": list(r.extras.get("payloads", [])),
                "locked_joints": list(r.extras.get("locked_joints", []))}
        if terms:
            data.update({"M": M, "C": C, "G": G, "friction": F})
        print_json(data)
        return
    from rich.table import Table

    out = console()
    what = "torques for the accelerations" if problem == "inverse" else "accelerations from the torques"
    out.print(f"[bold]{r.name}[/bold] {problem} dynamics ({what}) at q = {fmt(qv, 5)}, qd = {fmt(qdv, 5)}")
    for note in r.extras.get("locked_joints", []):
        out.print(f"locked: {note}")
    for note in r.extras.get("payloads", []):
        out.print(f"payload held at the tool: {note}")
    table = Table(box=None, pad_edge=False)
    for col in ["joint", "qdd", "tau", *parts]:
        table.add_column(col, justify="left" if col == "joint" else "right")
    scale = max(float(np.abs(v).max(initial=0.0)) for v in [tauv, *parts.values()])
    parts = {k: _clean(v, scale) for k, v in parts.items()}
    shown_tau = _clean(tauv, scale) if problem == "inverse" else tauv
    for i, name in enumerate(r.joint_names):
        table.add_row(name, fmt(qddv[i], 6), fmt(shown_tau[i], 6), *(fmt(v[i], 5) for v in parts.values()))
    out.print(table)
    out.print("tau has to balance gravity, drive the arm against friction, overcome the centrifugal and Coriolis"
              " forces and the external load, and still produce the acceleration: tau = M qdd + C qd + G +"
              " friction - J^T F (units N m for revolute and helical, N for prismatic joints).")
    if terms:
        labels = list(r.joint_names)
        out.print(matrix_table(M, "M(q), joint-space inertia (rotor inertia on the diagonal)", labels, labels))
        out.print(matrix_table(C, "C(q, qd), Coriolis matrix (Christoffel, Mdot - 2C skew)", labels, labels))
        out.print(f"G(q) = {fmt(G)}")
        out.print(f"friction(qd) = {fmt(F)}")


@app.command()
def lagrange(robot: RobotArg,
             latex: Annotated[bool, typer.Option("--latex", help="Print LaTeX instead of plain text.")] = False,
             simplify: Annotated[Optional[bool], typer.Option(
                 "--simplify/--no-simplify",
                 help=f"Trigonometric simplification (default: up to {AUTO_SIMPLIFY_JOINTS} joints).")]
             = None,
             tip: TipOpt = None, base: BaseOpt = None, json_out: JsonOpt = False):
    """Symbolic equations of motion tau = M(q) qdd + C(q, qd) qd + G(q) by Euler–Lagrange (sympy)."""
    from ..dynamics import lagrange as derive

    r = load_robot(robot, tip, base)
    if simplify is None and r.n > AUTO_SIMPLIFY_JOINTS:
        say(f"{r.name}: deriving {r.n} joints without simplification (about 10 s; --simplify takes minutes)")
    model = derive(r, simplify=simplify)
    if json_out:
        print_json(model.to_dict())
        return
    if latex:
        print(model.latex())
        return
    out = console()
    out.print(f"[bold]{r.name}[/bold]: tau = M(q) qdd + C(q, qd) qd + G(q), from L = T - V by Euler–Lagrange"
              f" ({'simplified' if model.simplified else 'not simplified'}, {model.seconds:.2g} s); qi, qdi are"
              " the joint values and rates. Friction and external forces come on top.")
    for name, X in (("M", model.M), ("C", model.C)):
        for i in range(r.n):
            for j in range(r.n):
                if name == "M" and j < i:
                    continue
                out.print(f"{name}[{i + 1},{j + 1}] = {X[i, j]}", soft_wrap=True)
    for i in range(r.n):
        out.print(f"G[{i + 1}] = {model.G[i]}", soft_wrap=True)


def _controller(r, name, target, kp, kdv):
    from ..dynamics import computed_torque, pd

    if name == "none":
        return None
    if target is None:
        raise ArgumentError(f"--controller {name}: give the set point with --target")
    if name == "pd":
        return pd(kp, kdv, target, gravity_compensation=r)
    if name == "computed-torque":
        return computed_torque(r, target, kp, kdv)
    raise ArgumentError(f"--controller: expected none, pd or computed-torque, got {name!r}")


@app.command()
def simulate(robot: RobotArg,
             q0: Annotated[Optional[str], typer.Option("--q0", help="Initial joint values or a configuration name.")]
             = None,
             qd0: Annotated[Optional[str], typer.Option("--qd0", help="Initial joint rates. Default: 0.")] = None,
             t: Annotated[float, typer.Option("--t", help="Duration (s).")] = 1.0,
             tau: Annotated[Optional[str], typer.Option("--tau", help="Constant joint torques. Default: 0.")] = None,
             controller: Annotated[str, typer.Option(
                 "--controller", help="none, pd (with gravity compensation) or computed-torque.")] = "none",
             target: Annotated[Optional[str], typer.Option(
                 "--target", help="Set point of the controller (joint values or a configuration name).")] = None,
             kp: Annotated[float, typer.Option("--kp", help="Controller position gain.")] = 100.0,
             kd: Annotated[float, typer.Option("--kd", help="Controller velocity gain.")] = 20.0,
             samples: Annotated[int, typer.Option("--samples", help="Samples in the result.")] = 201,
             max_evaluations: Annotated[Optional[int], typer.Option(
                 "--max-evaluations", help="Budget of forward-dynamics evaluations (default 200000): the simulation"
                                           " stops there, with exit code 1.")] = None,
             method: Annotated[str, typer.Option("--method", help="RK45, RK23, DOP853, Radau, BDF or LSODA.")]
             = "RK45",
             gravity: GravityOpt = None, no_friction: NoFrictionOpt = False,
             out_file: Annotated[Optional[str], typer.Option(
                 "--out", help="Write the samples to FILE.csv or FILE.npz.")] = None,
             deg: DegOpt = False, tip: TipOpt = None, base: BaseOpt = None, json_out: JsonOpt = False):
    """Simulate the arm (forward dynamics integrated in time) and report the motion and its energy."""
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from .. import _budget
    from ..dynamics import simulate as run

    t = time_option(t, "--t", high=1e12)
    samples = count_option(samples, "--samples", "samples", low=2)
    if max_evaluations is not None:
        max_evaluations = count_option(max_evaluations, "--max-evaluations", "evaluations")
    kp, kd = finite_option(kp, "--kp", 0.0), finite_option(kd, "--kd", 0.0)
    r = load_robot(robot, tip, base)
    _budget.memory(8.0 * samples * (6 * r.n + 4), "--samples", "the samples")
    if out_file is not None and Path(out_file).suffix.lower() not in (".csv", ".npz"):
        raise ArgumentError(f"--out: expected a .csv or .npz file name, got {out_file!r}")
    qv = parse_q(r, q0, deg, "--q0")
    qdv = _rates(r, qd0, deg, "--qd0")
    targetv = None if target is None else parse_q(r, target, deg, "--target")
    law = _controller(r, controller, targetv, kp, kd)
    if law is not None and tau is not None:
        raise ArgumentError("--tau and --controller: give one")
    torque = law if law is not None else (None if tau is None else parse_numbers(tau, "--tau", r.n))
    with Progress(TextColumn("simulating"), BarColumn(), TextColumn("{task.percentage:>3.0f}%"),
                  TimeElapsedColumn(), console=_stderr_console(), transient=True) as bar:
        task = bar.add_task("simulate", total=1.0)
        sim = run(r, qv, qdv, t, torque=torque, method=method, t_eval=np.linspace(0.0, t, samples),
                  friction=not no_friction, gravity=_gravity(gravity),
                  progress=lambda f: bar.update(task, completed=f), max_evaluations=max_evaluations)
    if out_file is not None:
        (sim.to_npz if out_file.lower().endswith(".npz") else sim.to_csv)(out_file)
    code = 0 if sim.success else 1
    if json_out:
        print_json(sim.to_dict())
        return code
    out = console()
    drive = (f"controller {controller} to {fmt(targetv, 4)}" if law is not None
             else ("no torque" if tau is None else f"constant torque {fmt(torque, 4)}"))
    out.print(f"[bold]{r.name}[/bold] simulated for {t:g} s from q = {fmt(qv, 4)}, qd = {fmt(qdv, 4)} with {drive}"
              f" ({sim.method}, {sim.nfev} forward-dynamics calls, {'ok' if sim.success else sim.message})")
    out.print(f"  end: q = {fmt(sim.q[-1], 5)}, qd = {fmt(sim.qd[-1], 5)}")
    out.print(f"  energy: {sim.energy[0]:.6g} J -> {sim.energy[-1]:.6g} J (largest change {sim.energy_drift:.3g} J;"
              " constant only without torque and friction)")
    if out_file is not None:
        out.print(f"  {len(sim.t)} samples written to {out_file}")
    return code


def _stderr_console():
    import sys

    from rich.console import Console

    return Console(file=sys.stderr)


def demo_section(out) -> None:
    """The dynamics part of the tour: accelerations, inverse and forward dynamics, a short simulation."""
    import kinedyn as kd

    arm = load_robot("planar2r")
    a = arm.acceleration([0.0, 0.0], [1.0, 0.0], [0.0, 0.0])
    out.print("[bold]Accelerations[/bold]: [a; alpha] = J qdd + Jdot qd")
    out.print(f"  two-link arm stretched out, turning at 1 rad/s: tip acceleration {fmt(a[:2], 4)} m/s² — pure"
              " centripetal acceleration, from the quadratic velocity terms Jdot qd alone.")
    puma = load_robot("puma560")
    q, qd = puma.configs["nominal"], np.full(6, 0.5)
    qdd = np.array([1.0, -1.0, 0.5, 0.0, 0.0, 0.0])
    tau = puma.rnea(q, qd, qdd)
    parts = [puma.inertia(q) @ qdd, puma.coriolis(q, qd) @ qd, puma.gravity_torques(q), puma.friction_torques(qd)]
    out.print("\n[bold]Inverse dynamics[/bold] of the Puma 560 at its nominal pose (qd = 0.5 rad/s, qdd ="
              f" {fmt(qdd, 3)} rad/s²): tau = {fmt(tau, 4)} N m")
    for name, v in zip(("M qdd", "C qd", "G", "friction"), parts):
        out.print(f"  {name:9s} {fmt(v, 4)}")
    out.print("  tau has to balance gravity, drive the arm against friction, overcome the centrifugal and Coriolis"
              " forces, and still produce the acceleration (the lecture's equation of motion).")
    back = puma.fdyn(q, qd, tau)
    out.print(f"[bold]Forward dynamics[/bold] (articulated-body algorithm) of those torques gives back qdd ="
              f" {fmt(back, 4)}")
    sim = kd.simulate(arm, [0.0, 0.0], [0.0, 0.0], 2.0, friction=False)
    out.print(f"\n[bold]Simulation[/bold]: the two-link arm released horizontally swings as a double pendulum;"
              f" over {sim.t[-1]:g} s ({sim.nfev} forward-dynamics calls) its energy drifts by"
              f" {sim.energy_drift:.1e} J.")
