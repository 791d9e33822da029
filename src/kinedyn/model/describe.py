"""A robot as text: the joint table and the link table that ``print(robot)`` and ``kinedyn info`` show.

One set of rows, two renderings: :func:`describe` lays them out as plain text
(``str(robot)``); the command line draws the same rows with rich.
"""

from __future__ import annotations

import numpy as np


def number(v, digits: int = 4) -> str:
    """A number, or a vector as ``[a, b, c]``, to ``digits`` significant digits (-0 shown as 0).

    >>> number([0.5, -0.0, 1 / 3])
    '[0.5, 0, 0.3333]'
    """
    arr = np.asarray(v, dtype=float)
    if arr.ndim == 0:
        return f"{float(arr) + 0.0:.{digits}g}"
    return "[" + ", ".join(f"{x + 0.0:.{digits}g}" if abs(x) > 1e-15 else "0" for x in arr) + "]"


def limit(v: float) -> str:
    """A limit, or ``-`` when there is none (infinite)."""
    return "-" if not np.isfinite(v) else number(v, 4)


def uses_dh(robot) -> bool:
    """Whether the joint table shows DH parameters (standard or modified) rather than placements."""
    return robot.convention in ("standard", "modified") and all(j.dh is not None for j in robot.joints)


def joint_table(robot) -> tuple[list[str], list[list[str]]]:
    """``(columns, rows)`` of the joint table: number, name, type, DH row or placement, axis, limits.

    Limits are in rad, rad/s and N m for revolute and helical joints (m, m/s, N for prismatic ones).
    A robot with a helical joint gets a ``pitch`` column (m/rad; ``-`` for the other joints).

    >>> import kinedyn as kd
    >>> cols, rows = joint_table(kd.load("planar2r"))
    >>> cols[:7], rows[0][:3]
    (['#', 'name', 'type', 'a', 'alpha', 'd', 'theta'], ['1', 'shoulder', 'R'])
    """
    dh = uses_dh(robot)
    cols = ["#", "name", "type"] + (["a", "alpha", "d", "theta"] if dh else ["origin xyz", "axis", "offset"])
    helical = any(j.type == "H" for j in robot.joints)
    cols += ["pitch"] if helical else []
    cols += ["qmin", "qmax", "qd max", "tau max"]
    rows = []
    for i, j in enumerate(robot.joints):
        geo = ([number(j.dh[k], 5) for k in ("a", "alpha", "d", "theta")] if dh
               else [number(j.origin[:3, 3]), number(j.axis), number(j.offset)])
        if helical:
            geo.append(number(j.pitch, 5) if j.type == "H" else "-")
        rows.append([str(i + 1), j.name, j.type, *geo, limit(j.qlim[0]), limit(j.qlim[1]), limit(j.qd_max),
                     limit(j.tau_max)])
    return cols, rows


def has_link_table(robot) -> bool:
    """Whether the robot has inertial or drive data worth a link table."""
    return robot.has_dynamics or any(j.motor_inertia or j.viscous or j.coulomb.any() for j in robot.joints)


def link_table(robot) -> tuple[list[str], list[list[str]]]:
    """``(columns, rows)`` of the link and drive table: mass, COM, inertia diagonal, gear, Jm, B, Coulomb."""
    cols = ["link", "mass kg", "com m", "inertia diag kg m²", "G", "Jm", "B", "Tc+/Tc-"]
    rows = [[k.name, number(k.mass), number(k.com), number(np.diag(k.inertia)), number(j.gear, 6),
             number(j.motor_inertia), number(j.viscous), number(j.coulomb)]
            for j, k in zip(robot.joints, robot.links)]
    return cols, rows


def _layout(title: str, cols: list[str], rows: list[list[str]]) -> list[str]:
    widths = [max(len(c), *(len(r[k]) for r in rows)) for k, c in enumerate(cols)]
    left = {"name", "type", "link"}

    def line(cells):
        return "  ".join(c.ljust(w) if col in left else c.rjust(w)
                         for c, w, col in zip(cells, widths, cols)).rstrip()

    return [title, line(cols)] + [line(r) for r in rows]


def header(robot) -> list[str]:
    """The lines above the tables: name and description, joints and convention, gravity, provenance (extras)."""
    kind = f"{robot.convention} DH (each joint moves about its z axis)" if uses_dh(robot) else "placement + axis"
    out = [f"{robot.name}: {robot.description or '(no description)'}",
           f"{robot.n} joints {robot.joint_types}, {kind}, gravity {number(robot.gravity)} m/s²"]
    for key, value in robot.extras.items():
        if isinstance(value, (list, tuple)):
            value = ", ".join(map(str, value)) or "none"
        out.append(f"{key.replace('_', ' ')}: {value}")
    return out


def configurations(robot) -> str:
    """The named configurations on one line."""
    return "configurations: " + "; ".join(f"{k} {number(v)}" for k, v in robot.configs.items())


def describe(robot) -> str:
    """The robot as text: name, joints, the joint table, the link table and the configurations.

    >>> import kinedyn as kd
    >>> print(describe(kd.load("planar2r")))          # doctest: +ELLIPSIS
    planar2r: ...
    2 joints RR, standard DH (each joint moves about its z axis), gravity [0, -9.81, 0] m/s²
    joints (rad, m; limits rad, rad/s, N m)
    #  name      type  a  alpha  d  theta    qmin   qmax  qd max  tau max
    1  shoulder  R     1      0  0      0  -3.142  3.142       -        -
    ...
    """
    out = header(robot)
    pitch = "; pitch m/rad" if "H" in robot.joint_types else ""
    out += _layout(f"joints (rad, m{pitch}; limits rad, rad/s, N m)", *joint_table(robot))
    if has_link_table(robot):
        out += _layout("links and drives", *link_table(robot))
    out.append(configurations(robot))
    return "\n".join(out)
