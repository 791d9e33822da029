"""``kinedyn view``: the arm (or a mechanism, or a pick-and-place scenario) in the browser, live.

A thin shell over :func:`kinedyn.viz.view`: it starts the viewer, prints its
address, and serves until Ctrl-C or SIGTERM (the server is closed first;
:func:`kinedyn.cli.main` then prints ``kinedyn: interrupted`` and exits 130 or 143).
"""

from __future__ import annotations

import sys
import warnings
from typing import Annotated, Optional

import numpy as np
import typer

from ..errors import ArgumentError
from .app import app
from .common import BaseOpt, DegOpt, TipOpt, load_robot, parse_q, say

ViewQOpt = Annotated[Optional[str], typer.Option(
    "--q", help="First configuration: joint values, comma-separated (rad, m), or a name. Default: ready, else zero.")]
ViewRobotArg = Annotated[Optional[str], typer.Argument(
    metavar="ROBOT", help="Built-in robot or mechanism name, or a robot / mechanism file (not with --scenario).")]


def _motion(r, traj, via, method, duration, simulate, q0, deg):
    """The motion to play back from --traj, --via or --simulate (at most one), or None."""
    given = [name for name, v in (("--traj", traj), ("--via", via), ("--simulate", simulate)) if v is not None]
    if len(given) > 1:
        raise ArgumentError(f"{' and '.join(given)}: give one motion to play back")
    if traj is not None:
        from .viz import read_trajectory_csv

        return read_trajectory_csv(traj, r)
    if via is not None:
        from ..trajectory import joint
        from .trajectory import _parse_via

        Q = _parse_via(r, via, deg)
        if duration is not None and not duration > 0:
            raise ArgumentError(f"--duration: expected a positive number of seconds, got {duration}")
        if duration is None:
            return joint(Q, method=method, robot=r)
        return joint(Q, times=np.linspace(0.0, duration, len(Q)), method=method)
    if simulate is not None:
        if not (np.isfinite(simulate) and 0 < simulate <= 60):
            raise ArgumentError(f"--simulate: expected a duration in (0, 60] s, got {simulate}")
        if not r.has_dynamics:
            raise ArgumentError(f"--simulate: {r.name} has no link masses, so nothing to simulate")
        from ..dynamics import simulate as run

        say(f"simulating {simulate:g} s from q = {np.round(q0, 4).tolist()} (at rest, no joint torque) ...")
        return run(r, q0, np.zeros(r.n), simulate, t_eval=np.linspace(0.0, simulate, int(50 * simulate) + 1))
    return None


@app.command()
def view(robot: ViewRobotArg = None, q: ViewQOpt = None, deg: DegOpt = False,
         port: Annotated[Optional[int], typer.Option("--port", help="Port to serve on (default: a free one).")] = None,
         host: Annotated[str, typer.Option(
             "--host", help="Address to listen on. 127.0.0.1 (default): this machine only; 0.0.0.0: the network"
                            " too (no authentication: a warning is printed).")] = "127.0.0.1",
         traj: Annotated[Optional[str], typer.Option(
             "--traj", help="Play back a CSV of samples (from `kinedyn trajectory --out` or `kinedyn simulate --out`).")]
         = None,
         via: Annotated[Optional[str], typer.Option(
             "--via", help="Play back a joint trajectory through waypoints separated by ';', e.g. 'zero; ready'.")]
         = None,
         method: Annotated[str, typer.Option("--method", help="quintic, cubic or trapezoidal (--via).")] = "quintic",
         duration: Annotated[Optional[float], typer.Option(
             "--duration", help="Seconds for the motion through --via (default: timed from the limits).")] = None,
         simulate: Annotated[Optional[float], typer.Option(
             "--simulate", help="Play back a simulation of SECONDS from --q at rest with no joint torque.")] = None,
         scenario: Annotated[Optional[str], typer.Option(
             "--scenario", help="A pick-and-place scenario file: its scene, motion, contacts and report.")] = None,
         qa: Annotated[Optional[str], typer.Option(
             "--qa", help="Mechanisms: actuated joint values (comma-separated) or a named configuration.")] = None,
         pose: Annotated[Optional[str], typer.Option(
             "--pose", help="Mechanisms: platform coordinates to start from (inverse kinematics).")] = None,
         no_meshes: Annotated[bool, typer.Option("--no-meshes", help="Draw URDF robots as stick figures.")] = False,
         radians: Annotated[bool, typer.Option("--radians", help="Sliders in radians (default degrees).")] = False,
         open_browser: Annotated[bool, typer.Option("--open", help="Open the page in the default browser.")] = False,
         tip: TipOpt = None, base: BaseOpt = None):
    """Open an interactive view in the browser: move the joints or drag the tool, watch the singularity come.

    The page shows a slider per joint, the named configurations, a gizmo on the
    tool (drag it: inverse kinematics moves the arm), and, live, the singular
    values, the singularity report with the lost directions drawn at the tool,
    the velocity and force ellipsoids and the gravity torques. With --traj,
    --via, --simulate or --scenario: a time slider and a play button. For a
    parallel mechanism (e.g. fivebar): sliders for the actuated joints, the
    assembly mode and both kinds of singularity. Runs until Ctrl-C.
    """
    from .._kernels import set_compile_notifier
    from ..viz.view import view as start_view

    set_compile_notifier(say)
    kwargs = {"port": port, "host": host, "meshes": not no_meshes, "degrees": not radians}
    if scenario is not None:
        if robot is not None:
            raise ArgumentError("--scenario: the scenario file names its robot; leave ROBOT out")
        for name, v in (("--traj", traj), ("--via", via), ("--simulate", simulate), ("--q", q)):
            if v is not None:
                raise ArgumentError(f"{name}: not with --scenario (it plays the scenario's own motion)")
        target, how = None, f"scenario {scenario}"
        kwargs["scenario"] = scenario
    elif robot is None:
        raise ArgumentError("ROBOT: expected a robot or mechanism name or file (or --scenario FILE)")
    else:
        from .parallel import configuration, is_mechanism

        if is_mechanism(robot):
            from .parallel import load

            if q is not None or traj is not None or via is not None or simulate is not None:
                raise ArgumentError("--q, --traj, --via, --simulate: for serial robots; a mechanism takes --qa or"
                                    " --pose")
            target = load(robot)
            kwargs["q"], how = configuration(target, qa, pose)
        else:
            if qa is not None or pose is not None:
                raise ArgumentError("--qa, --pose: for parallel mechanisms; a serial robot takes --q")
            target = load_robot(robot, tip, base)
            q0 = parse_q(target, q, deg) if q is not None else None
            motion = _motion(target, traj, via, method, duration, simulate,
                             q0 if q0 is not None else target.configs["zero"], deg)
            kwargs["q"], kwargs["traj"] = q0, motion
            how = target.name
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        handle = start_view(target, **kwargs)
    for w in caught:
        print(f"kinedyn: warning: {w.message}", file=sys.stderr, flush=True)
    try:
        print(f"kinedyn view: {how} at {handle.url}  (Ctrl-C to stop)", flush=True)
        if open_browser:
            import webbrowser

            webbrowser.open(handle.url)
        while not handle.wait(0.5):
            pass
    finally:  # Ctrl-C (SIGINT) or SIGTERM: the server is closed, then main says "interrupted" (exit 130 / 143)
        handle.close()
