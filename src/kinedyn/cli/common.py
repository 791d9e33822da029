"""Shared pieces of the commands: options, parsing of numbers and configurations, output."""

from __future__ import annotations

import json
import sys
from typing import Annotated, Optional

import numpy as np
import typer

from ..errors import ArgumentError

RobotArg = Annotated[str, typer.Argument(
    metavar="ROBOT", help="Built-in robot name, or a .yaml / .urdf / MuJoCo .xml file (a .xacro file only with"
                          " --allow-xacro, which runs the file's code).")]
TipOpt = Annotated[Optional[str], typer.Option("--tip", help="URDF, MJCF: the link (MJCF: body) that ends the chain.")]
BaseOpt = Annotated[Optional[str], typer.Option("--base",
                                                help="URDF, MJCF: the link (MJCF: body) that starts the chain.")]
QOpt = Annotated[Optional[str], typer.Option(
    "--q", help="Joint values, comma-separated (rad, m; degrees with --deg), or a named configuration (e.g. ready)."
                " Default: zero.")]
DegOpt = Annotated[bool, typer.Option(
    "--deg", help="Revolute joint values and angles given (--q, --via, --pose, --qa, --lock, ...) are in degrees;"
                  " without it, radians.")]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print machine-readable JSON.")]
LinkOpt = Annotated[Optional[str], typer.Option(
    "--link", help="Link index 0..n, a link name, or 'tool' (default).")]


def count_option(value, option: str, kind: str, low: int = 1) -> int:
    """An integer option within its budget (``kinedyn._budget.CAPS[kind]``), checked before any work or output."""
    from .. import _budget

    return _budget.count(value, option, kind, low)


def time_option(value, option: str, allow_none: bool = False, low: float = 0.0, high: float = 1e9):
    """A positive, finite time (s) within ``(low, high]``, checked before any work or output."""
    if value is None and allow_none:
        return None
    if value is None or not (np.isfinite(value) and low < value <= high):
        raise ArgumentError(f"{option}: expected a time in seconds in ({low:g}, {high:g}], got {value}")
    return float(value)


def finite_option(value, option: str, low: float = -np.inf, high: float = np.inf) -> float:
    """A finite number option within ``[low, high]``."""
    if value is None or not (np.isfinite(value) and low <= value <= high):
        raise ArgumentError(f"{option}: expected a finite number in [{low:g}, {high:g}], got {value}")
    return float(value)


def say(message: str) -> None:
    """A progress note for the user, on stderr (stdout stays clean for --json)."""
    print(message, file=sys.stderr, flush=True)


#: Whether ``--allow-xacro`` was given to the running command (taken out of the arguments by ``cli.main``).
ALLOW_XACRO = {"on": False}


def load_robot(name: str, tip=None, base=None):
    """The robot named on the command line; compiling kernels is announced on stderr.

    A ``.xacro`` file is expanded only with ``--allow-xacro`` (it runs the file's code).
    """
    import kinedyn as kd
    from .._kernels import set_compile_notifier

    set_compile_notifier(say)
    return kd.load(name, tip=tip, base=base, allow_xacro=ALLOW_XACRO["on"])


def parse_numbers(text: str, option: str, count: int | None = None) -> np.ndarray:
    """Comma- (or space-) separated numbers, e.g. ``"0.1, -0.2,0.3"``."""
    parts = [p for p in text.replace(",", " ").split()]
    try:
        values = np.array([float(p) for p in parts])
    except ValueError:
        raise ArgumentError(f"{option}: expected comma-separated numbers, got {text!r}") from None
    if count is not None and len(values) != count:
        raise ArgumentError(f"{option}: expected {count} numbers, got {len(values)} ({text!r})")
    if not np.isfinite(values).all():
        raise ArgumentError(f"{option}: expected finite numbers, got {text!r}")
    return values


def to_radians(robot, q: np.ndarray) -> np.ndarray:
    """Revolute and helical entries from degrees to radians (prismatic ones stay metres)."""
    revolute = np.array([t != "P" for t in robot.joint_types])
    return np.where(revolute, np.radians(q), q)


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def parse_q(robot, text, deg: bool = False, option: str = "--q") -> np.ndarray:
    """A configuration from ``--q``: numbers, or the name of one of ``robot.configs``."""
    if text is None:
        return robot.configs["zero"].copy()
    stripped = text.strip()
    if stripped and "," not in stripped and " " not in stripped and not _is_number(stripped):
        from .._validate import as_q

        return as_q(robot, stripped, option)[0][0]
    q = parse_numbers(text, option, robot.n)
    q = to_radians(robot, q) if deg else q
    from ..model.limits import warn_outside_limits

    warn_outside_limits(robot, q, option, deg)   # "kinedyn: warning: --q: joint 2 (shoulder) = ... outside ..."
    return q


def parse_link(robot, text):
    """``--link``: an index 0..n, a name, or None for the tool (no ``--link``, or ``--link tool``)."""
    if text is None:
        return None
    text = text.strip()
    k = robot.link_index(int(text) if text.lstrip("-").isdigit() else text)
    return None if k == robot.link_index(None) else k


def jsonable(x):
    """``x`` with numpy arrays and scalars as lists, floats and ints; non-finite floats as None."""
    from ..analysis._result import plain

    return plain(x)


def print_json(data) -> None:
    print(json.dumps(jsonable(data), indent=2))


def console():
    """A rich console on stdout: no colour or wrapping tricks when piped (160 columns)."""
    from rich.console import Console

    tty = sys.stdout.isatty()
    return Console(highlight=False, width=None if tty else 160, soft_wrap=not tty)


def matrix_table(M, title: str | None = None, row_labels=None, col_labels=None, digits: int = 6):
    """A rich table of a matrix, ``-0`` printed as ``0``."""
    from rich.table import Table

    M = np.atleast_2d(np.asarray(M, dtype=float))
    table = Table(title=title, title_justify="left", show_header=col_labels is not None, box=None,
                  pad_edge=False)
    if row_labels is not None:
        table.add_column("", style="bold")
    for j in range(M.shape[1]):
        table.add_column(col_labels[j] if col_labels is not None else "", justify="right")
    for i, row in enumerate(M):
        cells = [f"{v + 0.0:.{digits}g}" if abs(v) > 10 ** -(digits + 6) else "0" for v in row]
        table.add_row(*(([row_labels[i]] if row_labels is not None else []) + cells))
    return table


def fmt(v, digits: int = 6) -> str:
    """A number, or a vector as ``[a, b, c]``, to ``digits`` significant digits."""
    arr = np.asarray(v, dtype=float)
    if arr.ndim == 0:
        return f"{float(arr) + 0.0:.{digits}g}"
    return "[" + ", ".join(f"{x + 0.0:.{digits}g}" if abs(x) > 1e-15 else "0" for x in arr) + "]"


# <peers: --lock and --payload, shared by the commands that take them>
LockOpt = Annotated[Optional[str], typer.Option(
    "--lock", help="Lock joints at values (a reduced model): NAME=VALUE or NUMBER=VALUE (the # of kinedyn info),"
                   " comma-separated, e.g. 'panda_joint7=0.5,3=-1'. Values in rad/m (--deg: degrees).")]
PayloadOpt = Annotated[Optional[str], typer.Option(
    "--payload", help="A rigid payload held at the tool: MASS[,cx,cy,cz[,ixx,iyy,izz[,ixy,ixz,iyz]]] (kg; com in"
                      " the tool frame, m; inertia about the com, kg m²). Default: none.")]


def apply_lock(robot, text, deg: bool = False):
    """``robot.lock(...)`` from ``--lock NAME=VALUE,...`` (joint names or the 1-based numbers of ``kinedyn info``)."""
    if text is None:
        return robot
    joints, values = [], []
    for part in [p for p in text.replace(" ", "").split(",") if p]:
        key, sep, value = part.partition("=")
        if not sep or not key:
            raise ArgumentError(f"--lock: expected NAME=VALUE or NUMBER=VALUE pairs, got {part!r}")
        if key.isdigit():
            k = int(key)
            if not 1 <= k <= robot.n:
                raise ArgumentError(f"--lock: joint number {k} is not in 1..{robot.n}")
            key = robot.joint_names[k - 1]
        if key not in robot.joint_names:
            raise ArgumentError(f"--lock: {robot.name} has no joint {key!r}; joints: {', '.join(robot.joint_names)}")
        try:
            x = float(value)
        except ValueError:
            raise ArgumentError(f"--lock: expected a number for {key}, got {value!r}") from None
        if deg and robot.joints[robot.joint_names.index(key)].type != "P":   # revolute or helical: an angle
            x = float(np.radians(x))
        joints.append(key)
        values.append(x)
    if not joints:
        raise ArgumentError("--lock: expected NAME=VALUE pairs, got nothing")
    return robot.lock(joints, values)


def apply_payload(robot, text):
    """``robot.with_payload(...)`` from ``--payload MASS[,cx,cy,cz[,ixx,iyy,izz[,ixy,ixz,iyz]]]``."""
    if text is None:
        return robot
    v = parse_numbers(text, "--payload")
    if len(v) not in (1, 4, 7, 10):
        raise ArgumentError(f"--payload: expected MASS, MASS,cx,cy,cz, or those and 3 or 6 inertia values,"
                            f" got {len(v)} numbers ({text!r})")
    inertia = v[4:] if len(v) > 4 else None
    try:
        return robot.with_payload(v[0], v[1:4] if len(v) >= 4 else None, inertia)
    except ArgumentError as err:
        raise ArgumentError(f"--payload: {err}") from None
