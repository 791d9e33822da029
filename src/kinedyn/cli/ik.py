"""``kinedyn ik``: inverse position kinematics, numerical or every closed-form solution."""

from __future__ import annotations

from typing import Annotated, Optional

import numpy as np
import typer

from .. import spatial
from ..errors import ArgumentError
from .app import app
from .common import count_option  # option checks before any work or output
from .common import (BaseOpt, DegOpt, JsonOpt, RobotArg, TipOpt, console, fmt, load_robot, parse_numbers, parse_q,
                     print_json)

PoseOpt = Annotated[Optional[str], typer.Option(
    "--pose", help="Target x,y,z (m) and roll,pitch,yaw (rad, or deg with --deg), R = Rz(yaw) Ry(pitch) Rx(roll).")]
TOpt = Annotated[Optional[str], typer.Option("--T", help="Target as 16 numbers, the 4x4 transform row by row.")]
FromQOpt = Annotated[Optional[str], typer.Option(
    "--from-q", help="Target = the tool pose at this configuration (numbers or a name such as nominal).")]
AllOpt = Annotated[bool, typer.Option("--all", help="Every closed-form solution (arms that have a closed form).")]
Q0Opt = Annotated[Optional[str], typer.Option("--q0", help="Initial guess (numbers or a name). Default: ready.")]
MaskOpt = Annotated[Optional[str], typer.Option(
    "--mask", help="Task components, e.g. 'xyz' (position only) or 'xy wz'. Default: what the arm can move in.")]
TolOpt = Annotated[Optional[str], typer.Option(
    "--tol", help="Tolerance: one number, or position (m),orientation (rad). Default 1e-9.")]
MaxIterOpt = Annotated[int, typer.Option("--max-iter", help="Iterations per run at most.")]
RestartsOpt = Annotated[int, typer.Option("--restarts", help="Random restarts inside the joint limits.")]
SeedOpt = Annotated[Optional[int], typer.Option("--seed", help="Seed of the restarts (default 0).")]
PostureOpt = Annotated[Optional[str], typer.Option(
    "--posture", help="Redundant arms: of the solutions, the one nearest this configuration (numbers or a name).")]
NoLimitsOpt = Annotated[bool, typer.Option("--no-limits", help="Ignore the joint limits.")]


def target_pose(robot, pose, T, from_q, deg: bool) -> np.ndarray:
    """The 4x4 target from exactly one of --pose, --T and --from-q."""
    given = [name for name, v in (("--pose", pose), ("--T", T), ("--from-q", from_q)) if v is not None]
    if len(given) != 1:
        raise ArgumentError("target: expected exactly one of --pose, --T and --from-q"
                            + (f", got {' and '.join(given)}" if given else ""))
    if pose is not None:
        v = parse_numbers(pose, "--pose", 6)
        rpy = np.radians(v[3:]) if deg else v[3:]
        return spatial.xyz_rpy_to_transform(v[:3], rpy)
    if T is not None:
        from .._validate import as_transform

        return as_transform(parse_numbers(T, "--T", 16).reshape(4, 4), "--T")
    return robot.fk(parse_q(robot, from_q, deg, "--from-q"))


def _angles(robot, q, deg: bool):
    """Joint values for display: round-off below 1e-10 (rad, m) shown as 0, angles (revolute, helical) in degrees
    if asked."""
    q = np.where(np.abs(q) < 1e-10, 0.0, q)
    return np.where([t != "P" for t in robot.joint_types], np.degrees(q), q) if deg else q


def _describe_target(robot, T) -> str:
    xyz, rpy = spatial.transform_to_xyz_rpy(T)
    return (f"{robot.name}: target position {fmt(xyz, 5)} m, roll-pitch-yaw {fmt(rpy, 5)} rad"
            f" = {fmt(np.degrees(rpy), 5)} deg")


def _joint_header(robot, deg):
    unit = "deg" if deg else "rad"
    return [f"q{i + 1} ({'m' if t == 'P' else unit})" for i, t in enumerate(robot.joint_types)]


@app.command()
def ik(robot: RobotArg, pose: PoseOpt = None, T: TOpt = None, from_q: FromQOpt = None, all_solutions: AllOpt = False,
       q0: Q0Opt = None, mask: MaskOpt = None, tol: TolOpt = None, max_iter: MaxIterOpt = 100,
       restarts: RestartsOpt = 100, seed: SeedOpt = None, no_limits: NoLimitsOpt = False,
       posture: PostureOpt = None, deg: DegOpt = False, tip: TipOpt = None, base: BaseOpt = None,
       json_out: JsonOpt = False):
    """Inverse kinematics: joint values that put the tool at a pose (exit code 1 if there are none)."""
    from ..kinematics.ik import DEFAULT_TOL

    max_iter = count_option(max_iter, "--max-iter", "iterations")
    restarts = count_option(restarts, "--restarts", "restarts", low=0)
    r = load_robot(robot, tip, base)
    target = target_pose(r, pose, T, from_q, deg)
    if all_solutions and posture is not None:
        raise ArgumentError("--posture: not used with --all (every closed-form solution is listed)")
    if all_solutions:
        return _closed_form(r, target, deg, json_out)
    tolv = DEFAULT_TOL if tol is None else parse_numbers(tol, "--tol")
    guess = None if q0 is None else parse_q(r, q0, deg, "--q0")
    q_ref = None if posture is None else parse_q(r, posture, deg, "--posture")
    sol = r.ik(target, q0=guess, mask=mask, tol=tolv, max_iter=max_iter, restarts=restarts,
               joint_limits=not no_limits, seed=seed, posture=q_ref)
    if json_out:
        print_json({"robot": r.name, "target": target, "solution": sol})
        return 0 if sol.success else 1
    from rich.table import Table

    out = console()
    out.print(_describe_target(r, target))
    table = Table(box=None, pad_edge=False)
    for col in _joint_header(r, deg):
        table.add_column(col, justify="right")
    table.add_row(*[fmt(v, 7) for v in _angles(r, sol.q, deg)])
    if sol.success:
        out.print(f"[bold]solved[/bold] (mask {sol.mask}) in {sol.iterations} iterations, {sol.restarts} restarts:"
                  f" position error {sol.residual[0]:.2g} m, orientation error {sol.residual[1]:.2g} rad")
        if sol.secondary is not None:
            sec = sol.secondary
            out.print(f"posture: |q - posture| (rad, m) from {np.sqrt(2 * sec.before):.4g} at the first solution"
                      f" to {np.sqrt(2 * sec.after):.4g} in {sec.iterations} null-space steps ({sec.reason})")
    else:
        out.print(f"[bold]NO SOLUTION[/bold] (mask {sol.mask}): {sol.reason}.")
        out.print(f"The closest configuration found ({sol.iterations} iterations, {sol.restarts} restarts):")
    out.print(table)
    return 0 if sol.success else 1


def _closed_form(r, target, deg, json_out):
    sols = r.ik_all(target)
    if json_out:
        print_json({"robot": r.name, "target": target, "closed_form": sols})
        return 0 if sols.reachable else 1
    out = console()
    out.print(_describe_target(r, target))
    out.print(f"{sols.family} closed form (task {sols.mask}): {sols.reason}.")
    if sols.reachable:
        out.print(solutions_table(r, sols, deg))
    return 0 if sols.reachable else 1


def solutions_table(r, sols, deg: bool):
    """A rich table of closed-form solutions: label, joint values, inside the limits, free joint."""
    from rich.table import Table

    table = Table(box=None, pad_edge=False)
    table.add_column("#", justify="right")
    table.add_column("branch")
    for col in _joint_header(r, deg):
        table.add_column(col, justify="right")
    table.add_column("in limits")
    for i, s in enumerate(sols):
        cells = [fmt(v, 5) for v in _angles(r, s.q, deg)]
        if s.free_joint:
            cells[s.free_joint - 1] += " (free)"
        table.add_row(str(i + 1), s.label, *cells, "yes" if s.within_limits else "no")
    return table


def demo_section(out) -> None:
    """The lecture's inverse kinematics: eight Puma solutions, the wrist's 0°/180° case, honest failures."""
    puma = load_robot("puma560")
    T = puma.fk(puma.configs["nominal"])
    sols = puma.ik_all(T)
    out.print("[bold]Inverse kinematics[/bold]: the Puma 560 tool pose at its nominal (table-top) configuration"
              f" is reached by {len(sols)} joint configurations (closed form, Pieper's spherical wrist):")
    out.print(solutions_table(puma, sols, deg=True))
    single = puma.ik_all(puma.fk(puma.configs["wrist_singular"]))
    s = next(s for s in single if s.free_joint)
    out.print(f"  With q5 = 0 the wrist axes 4 and 6 line up - the 0 deg / 180 deg special case of the wrist"
              f" algorithm: {s.note}. That branch has one joint angle free, so {len(single)} branches are listed.")
    panda = load_robot("panda")
    targets = panda.fk(np.random.default_rng(1).uniform(*panda.qlim, size=(300, panda.n)))
    found = panda.ik(targets)                       # one batch, solved in parallel
    out.print(f"  The 7-joint Panda has no closed form; the numerical solver (Levenberg-Marquardt, limits,"
              f" restarts) reached {int(found.success.sum())} of {len(found)} random reachable poses"
              f" from its default start, mean {np.mean(found.iterations):.1f} iterations"
              f" and {np.mean(found.restarts):.2f} restarts.")
    far = T.copy()
    far[:3, 3] = [1.5, 0.0, 0.5]
    sol = puma.ik(far)
    out.print(f"  A pose 1.5 m away is out of the Puma's reach: success = {sol.success}; {sol.reason}.")
