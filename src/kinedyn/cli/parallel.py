"""Parallel mechanisms on the command line: ``kinedyn mechanisms``, ``kinedyn mechanism NAME``, and the
handlers that ``kinedyn velocity | singularity | statics`` call for a mechanism.

A configuration of a mechanism is chosen by ``--pose`` (platform coordinates:
inverse kinematics from the first named configuration, so in its working
mode), or by ``--qa`` (actuated values, or the name of a named configuration:
forward kinematics, in the assembly mode nearest that configuration), or
else is the first named configuration.
"""

from __future__ import annotations

from typing import Annotated, Optional

import numpy as np
import typer

from ..errors import ArgumentError, ConvergenceError
from .app import app
from .common import JsonOpt, console, fmt, matrix_table, parse_numbers, print_json, say

MechArg = Annotated[str, typer.Argument(metavar="MECHANISM", help="Built-in mechanism name, or a mechanism file.")]
QaOpt = Annotated[Optional[str], typer.Option(
    "--qa", help="Actuated joint values, comma-separated (rad, m; degrees with --deg), or a named configuration.")]
PoseOpt = Annotated[Optional[str], typer.Option(
    "--pose", help="Platform coordinates, comma-separated (e.g. x,y,theta in the plane; m, rad; degrees with --deg).")]
MechDegOpt = Annotated[bool, typer.Option(
    "--deg", help="Revolute actuated values (--qa) and the pose's angles (theta, roll, pitch, yaw) are in degrees.")]


def is_mechanism(name) -> bool:
    """Whether ``name`` is a built-in mechanism or a YAML file whose top level says ``kind: parallel``."""
    from ..parallel import is_mechanism as _is

    return _is(name)


def load(name):
    """The mechanism named on the command line (kernel compilation announced on stderr)."""
    from .._kernels import set_compile_notifier
    from ..parallel import load_mechanism

    set_compile_notifier(say)
    return load_mechanism(name)


#: Platform coordinates that are angles (converted from degrees with --deg).
ANGLE_COORDINATES = {"theta", "roll", "pitch", "yaw"}


def configuration(mech, qa=None, pose=None, deg: bool = False):
    """``(q, how)``: the assembled configuration chosen by ``--qa`` / ``--pose`` (see the module docstring).

    ``deg``: revolute actuated values and the angle coordinates of the pose are in degrees.
    """
    from ..parallel import solve_fk, solve_ik

    if qa is not None and pose is not None:
        raise ArgumentError("--qa and --pose: give one of them (actuated values or a platform pose), not both")
    if pose is not None:
        coords = parse_numbers(pose, "--pose", len(mech.coordinate_names))
        if deg:
            angle = np.array([c in ANGLE_COORDINATES for c in mech.coordinate_names])
            coords = np.where(angle, np.radians(coords), coords)
        sol = solve_ik(mech, coords)
        how = "inverse kinematics from --pose"
    elif qa is not None:
        text = qa.strip()
        if text in mech.configs:
            return mech.config(text).copy(), f"configuration {text!r}"
        values = parse_numbers(qa, "--qa", len(mech.actuated))
        if deg:
            revolute = np.array([mech.joint_types[j] != "P" for j in mech.actuated])   # angles: R and H
            values = np.where(revolute, np.radians(values), values)
        sol = solve_fk(mech, values)
        how = "forward kinematics from --qa"
    else:
        if not mech.configs:
            raise ArgumentError(f"{mech.name} has no named configuration: give --qa or --pose")
        name = next(iter(mech.configs))
        return mech.config(name).copy(), f"configuration {name!r}"
    if not sol.success:
        raise ConvergenceError(f"{how}: {sol.explain()}")
    return sol.q, how


def _header(out, mech, q, how) -> None:
    from ..parallel import platform_pose

    coords = mech.coordinates(platform_pose(mech, q))
    names = ", ".join(f"{n} = {fmt(c, 5)}" for n, c in zip(mech.coordinate_names, coords))
    qa = q[list(mech.actuated)]
    out.print(f"{mech.name} ({how}): platform {names}; actuated {fmt(qa, 5)}")


def _state_dict(mech, q, how) -> dict:
    from ..parallel import platform_pose

    T = platform_pose(mech, q)
    return {"mechanism": mech.name, "configuration": how, "q": q, "qa": q[list(mech.actuated)],
            "pose": T, "coordinates": dict(zip(mech.coordinate_names, mech.coordinates(T)))}


def velocity_command(name, qa=None, qa_dot=None, twist=None, pose=None, json_out=False, deg=False):
    """``kinedyn velocity MECHANISM``: the loop velocity equations, forward (--qa-dot) and inverse (--twist)."""
    from ..parallel import forward_velocity, inverse_velocity, mechanism_jacobians
    from ..parallel.jacobians import describe

    mech = load(name)
    q, how = configuration(mech, qa, pose, deg)
    mj = mechanism_jacobians(mech, q)
    fwd = None if qa_dot is None else forward_velocity(mech, q, parse_numbers(qa_dot, "--qa-dot", len(mech.actuated)))
    inv = None if twist is None else inverse_velocity(mech, q, parse_numbers(twist, "--twist", mech.p))
    if json_out:
        print_json({**_state_dict(mech, q, how), "jacobians": mj, "forward": fwd, "inverse": inv})
        return
    out = console()
    _header(out, mech, q, how)
    out.print("Every loop is a serial leg gripping the platform; eliminating the passive rates leaves "
              + describe(mj) + ".")
    labels = [f"leg {i + 1} {k}" for i, k in zip(mj.legs, mj.kinds)]
    out.print(matrix_table(mj.A, title="A (platform side)", col_labels=list(mech.twist_names), row_labels=labels))
    out.print(matrix_table(mj.B, title="B (actuator side)", col_labels=list(mj.actuated_names), row_labels=labels))
    if mj.forward is not None:
        out.print(matrix_table(mj.forward, title="forward Jacobian A^-1 B (platform twist per actuated rate)",
                               row_labels=list(mech.twist_names), col_labels=list(mj.actuated_names)))
    for sol, label in ((fwd, "forward"), (inv, "inverse")):
        if sol is None:
            continue
        out.print(f"[bold]{label} problem[/bold] ({sol.status}): platform twist "
                  + ", ".join(f"{n} = {fmt(v, 5)}" for n, v in zip(mech.twist_names, sol.twist)))
        out.print(matrix_table(sol.qd[None, :], title="joint rates", col_labels=list(mech.joint_names)))
        out.print(sol.explain())


def singularity_command(name, qa=None, pose=None, json_out=False, deg=False):
    """``kinedyn singularity MECHANISM``: serial (B) and parallel (A) singularities, with their directions."""
    from ..parallel import singularity

    mech = load(name)
    q, how = configuration(mech, qa, pose, deg)
    rep = singularity(mech, q)
    if json_out:
        print_json({**_state_dict(mech, q, how), "singularity": rep})
        return
    out = console()
    _header(out, mech, q, how)
    from ..analysis.rank import condition_text

    kind = rep.kind + (", near-singular" if rep.near_singular else "")
    out.print(f"kind: [bold]{kind}[/bold]. A (platform side): rank {rep.rank_A} of {rep.expected_rank_A},"
              f" singular values {fmt(rep.singular_values_A, 4)}, condition {condition_text(rep.condition_A)};"
              f" B (actuator side): rank {rep.rank_B} of {rep.expected_rank_B}, singular values"
              f" {fmt(rep.singular_values_B, 4)}, condition {condition_text(rep.condition_B)}"
              f" (near-singular above {rep.near_condition:g})")
    out.print(rep.explain())


def statics_command(name, qa=None, pose=None, wrench=None, tau=None, json_out=False, deg=False):
    """``kinedyn statics MECHANISM``: actuator efforts for a platform --wrench, or the wrench held by --tau."""
    from ..parallel import actuator_forces, platform_wrench

    mech = load(name)
    if wrench is None and tau is None:
        raise ArgumentError("--wrench or --tau: give the wrench the platform exerts"
                            f" ({', '.join(mech.wrench_names)}) or the actuator efforts")
    q, how = configuration(mech, qa, pose, deg)
    res = []
    if wrench is not None:
        res.append(actuator_forces(mech, q, parse_numbers(wrench, "--wrench", mech.p)))
    if tau is not None:
        res.append(platform_wrench(mech, q, parse_numbers(tau, "--tau", len(mech.actuated))))
    if json_out:
        print_json({**_state_dict(mech, q, how), "statics": res})
        return
    out = console()
    _header(out, mech, q, how)
    for r in res:
        out.print(f"[bold]{r.problem.replace('_', ' ')}[/bold] ({r.status}): wrench the platform exerts "
                  + ", ".join(f"{n} = {fmt(v, 5)}" for n, v in zip(mech.wrench_names, r.wrench))
                  + f"; actuator efforts {fmt(r.tau, 5)}")
        out.print(r.explain())


@app.command()
def mechanisms(json_out: JsonOpt = False):
    """List the built-in parallel mechanisms."""
    from ..parallel import load_mechanism, mechanisms as names

    rows = []
    for n in names():
        m = load_mechanism(n)
        rows.append({"name": n, "kind": "planar" if m.planar else "spatial", "legs": len(m.legs), "joints": m.n,
                     "actuated": len(m.actuated), "dof": m.dof, "description": m.description})
    if json_out:
        print_json(rows)
        return
    from rich.table import Table

    table = Table(box=None, pad_edge=False)
    for col in ("name", "kind", "legs", "joints", "actuated", "dof", "description"):
        table.add_column(col)
    for r in rows:
        table.add_row(*(str(r[k]) for k in ("name", "kind", "legs", "joints", "actuated", "dof", "description")))
    console().print(table)


def _parse_scan(text: str, mech):
    grid = {}
    for part in [p for p in text.split(",") if p.strip()]:
        if "=" not in part:
            raise ArgumentError(f"--scan: expected name=start:stop:count items, got {part!r}")
        key, spec = (s.strip() for s in part.split("=", 1))
        bits = spec.split(":")
        if len(bits) != 3:
            raise ArgumentError(f"--scan: expected {key}=start:stop:count, got {part!r}")
        lo, hi = parse_numbers(bits[0], "--scan", 1)[0], parse_numbers(bits[1], "--scan", 1)[0]
        try:
            count = int(bits[2])
        except ValueError:
            raise ArgumentError(f"--scan: count must be an integer, got {bits[2]!r}") from None
        if not 1 <= count <= 1000:
            raise ArgumentError(f"--scan: count must be in 1..1000, got {count}")
        grid[key] = np.linspace(lo, hi, count)
    if not grid:
        raise ArgumentError("--scan: expected name=start:stop:count items")
    from .. import _budget

    points = int(np.prod([len(v) for v in grid.values()], dtype=float))
    if points > _budget.CAPS["starts"]:
        raise ArgumentError(f"--scan: {points} grid points, over the cap of {_budget.CAPS['starts']} (one solve each)")
    over = "pose" if all(k in mech.coordinate_names for k in grid) else "actuated"
    return grid, over


@app.command()
def mechanism(name: MechArg, qa: QaOpt = None, pose: PoseOpt = None, deg: MechDegOpt = False,
              modes: Annotated[bool, typer.Option("--modes", help="Find every assembly mode (for --qa) or"
                                                  " working mode (for --pose) from several starts.")] = False,
              scan: Annotated[Optional[str], typer.Option("--scan", help="Scan for singularities, e.g."
                                                          " 'x=0:0.5:11,y=0.3:0.8:11' (platform coordinates) or"
                                                          " 'qa1=0:3:31' (actuated values).")] = None,
              json_out: JsonOpt = False):
    """Show a parallel mechanism: its legs and loop equations, and its position analysis."""
    from rich.table import Table

    from ..parallel import assembly_modes, scan_singularities, working_modes

    mech = load(name)
    q, how = configuration(mech, qa, pose, deg)
    found = None
    if modes:
        found = (working_modes(mech, mech.coordinates(_pose_of(mech, q))) if pose is not None
                 else assembly_modes(mech, q[list(mech.actuated)], q0=q))
    sc = None
    if scan is not None:
        grid, over = _parse_scan(scan, mech)
        sc = scan_singularities(mech, grid, over=over, q0=q)
    legs = [{"name": leg.name, "robot": leg.robot.name, "joints": leg.robot.joint_types, "contact": leg.contact,
             "equations": len(rows), "actuated": [leg.robot.joint_names[i] for i in leg.actuated]}
            for leg, rows in zip(mech.legs, mech.loop_rows)]
    if json_out:
        print_json({**_state_dict(mech, q, how), "planar": mech.planar, "platform": mech.platform,
                    "dof": mech.dof, "legs": legs, "modes": found, "scan": sc})
        return
    out = console()
    kind = "planar" if mech.planar else "spatial"
    out.print(f"[bold]{mech.name}[/bold]: {mech.description or '(no description)'}")
    out.print(f"{kind}, {mech.platform} platform ({', '.join(mech.coordinate_names)}); {len(mech.legs)} legs,"
              f" {mech.n} joints, {mech.m} loop equations: mobility p + n - m = {mech.p} + {mech.n} - {mech.m}"
              f" = {mech.dof}, {len(mech.actuated)} actuated")
    table = Table(box=None, pad_edge=False, title="legs (each a serial chain gripping the platform)")
    for col in ("leg", "robot", "joints", "contact", "equations", "actuated"):
        table.add_column(col)
    for r in legs:
        table.add_row(r["name"], r["robot"], r["joints"], r["contact"], str(r["equations"]), ", ".join(r["actuated"]))
    out.print(table)
    _header(out, mech, q, how)
    out.print(matrix_table(q[None, :], title="joints", col_labels=list(mech.joint_names)))
    if found is not None:
        out.print(found.explain())
        for i, s in enumerate(found.solutions):
            coords = ", ".join(f"{n} = {fmt(c, 5)}" for n, c in zip(mech.coordinate_names, s.coordinates))
            out.print(f"  {i + 1}: {coords}; q = {fmt(s.q, 4)}")
    if sc is not None:
        out.print(sc.explain())
        for label, mask in (("parallel", sc.parallel_crossings | sc.parallel), ("serial", sc.serial_crossings | sc.serial)):
            pts = np.argwhere(mask)[:8]
            if len(pts):
                where = "; ".join(", ".join(f"{n} = {fmt(sc.axes[d][i], 4)}" for d, (n, i) in
                                            enumerate(zip(sc.names, p))) for p in pts)
                out.print(f"  {label}: at or just after {where}")


def _pose_of(mech, q):
    from ..parallel import platform_pose

    return platform_pose(mech, q)


def demo_section(out) -> None:
    """The lecture's closed chains: loops as serial legs, one linear system, two kinds of singularity."""
    from rich.markup import escape

    from ..parallel import (forward_velocity, locate_singularity, mechanism_jacobians, platform_pose,
                            scan_singularities, singularity, solve_ik, stewart_inverse_jacobian)

    m = load("fivebar")
    out.print("[bold]Parallel manipulators[/bold]: every loop is a serial chain whose end grips the platform")
    q = m.config("home")
    out.print(f"  five-bar: {len(m.legs)} legs (2R chains), {m.m} loop velocity equations J_leg q̇_leg = ṫ for"
              f" {m.n} joint rates and {m.p} platform rates: mobility {m.dof}")
    v = forward_velocity(m, q, [1.0, 0.0])
    out.print(escape(f"  one linear system: q̇_a = [1, 0] rad/s -> platform velocity {fmt(v.twist, 4)} m/s,"
                     f" passive rates {fmt(v.qd[list(m.passive)], 4)} rad/s ({v.status})"))
    ys = np.linspace(0.7, 0.1, 13)
    sc = scan_singularities(m, {"y": ys}, q0=q)
    hits = np.nonzero(sc.parallel_crossings)[0]
    if len(hits):
        i = int(hits[0])
        qs, rep = locate_singularity(m, [0.25, ys[i]], [0.25, ys[i + 1]], over="pose", q0=sc.q[i])
        y = platform_pose(m, qs)[1, 3]
        out.print(escape(f"  lowering P along x = 0.25: det A changes sign between y = {ys[i]:.2f} and"
                         f" {ys[i + 1]:.2f} m; bisection puts it at y = {y:.6f} m, where the distal links are"
                         f" aligned. ") + rep.explain())
    start = q.copy()
    angle = np.arctan2(0.8, 0.6)
    start[m.leg_slices[0]] = [angle, 0.0]
    s = solve_ik(m, [np.cos(angle), np.sin(angle)], q0=start)  # P at 1 m = l1 + l2 from A1
    if s.success:
        out.print("  left leg stretched out (P at the edge of its reach): " + singularity(m, s.q).explain())
    st = load("stewart")
    mj = mechanism_jacobians(st, "home")
    closed = stewart_inverse_jacobian(st, st.coordinates(mj.pose))
    out.print(escape(f"  Gough-Stewart platform: B^-1 A from the loops equals Merlet's closed form"
                     f" [u_i, R p_i x u_i] to {np.abs(mj.inverse - closed).max():.1e}"))
