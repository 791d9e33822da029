"""``plot_arm``: the arm as a stick figure, with what the analysis finds drawn on it.

Links are a thick polyline through the frames (the DH common normals and
joint offsets), joints are markers (round: revolute, square: prismatic) with
short arrows along their axes, frames optionally as x–y–z triads. On the tool
go the translational **velocity and force manipulability ellipsoids**
(:func:`kinedyn.analysis.manipulability_ellipsoid`: semi-axes ``s_i`` and
``1/s_i`` along the left singular vectors of the linear Jacobian, Yoshikawa
1985) and, at a singularity, the **lost directions** of
:func:`kinedyn.analysis.singularity` as double-headed arrows: for an arm with
a concurrent wrist the wrist-centre directions the arm loses (red) and the
angular directions the wrist loses (purple), otherwise the lost task
directions at the tool. Planar arms (every revolute axis along z, motion in
the x–y plane: :func:`~kinedyn.viz._geometry.is_planar`) are drawn in 2-D,
with ellipses instead of ellipsoids.
"""

from __future__ import annotations

import textwrap
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import analysis
from ..analysis._result import num, plain, vec
from ..analysis.rows import TWIST_ROWS, describe_direction, parse_rows
from ..errors import ArgumentError
from . import _arm_marks as marks
from . import _draw
from ._backend import new_figure, save_figure
from ._geometry import ArmGeometry, arm_geometry, is_planar

__all__ = ["plot_arm", "ArmPlot", "DrawnEllipsoid", "LostArrow"]


@dataclass(frozen=True, eq=False)
class DrawnEllipsoid:
    """One ellipsoid as drawn on the tool.

    Attributes
    ----------
    kind : {"velocity", "force"}
    rows : tuple of str
        ``("vx", "vy", "vz")`` (spatial) or ``("vx", "vy")`` (planar).
    centre : ndarray (3,)
    axes : ndarray (m, m)
        Unit axes (columns).
    lengths : ndarray (m,)
        Semi-axes in physical units (m/s per rad/s, or N per N·m); 0 on a flat
        velocity axis, ``inf`` on an unbounded force axis.
    singular_axes : ndarray (m,) of bool
    degenerate : bool
    scale : float
        Metres of the figure per physical unit of the semi-axes: one scale
        shared by every ellipsoid of the figure (stated in its legend).
    drawn : ndarray (m,)
        Semi-axes as drawn, m (an unbounded one is the half-length of the open strip).
    """

    kind: str
    rows: tuple
    centre: np.ndarray
    axes: np.ndarray
    lengths: np.ndarray
    singular_axes: np.ndarray
    degenerate: bool
    scale: float
    drawn: np.ndarray

    def __repr__(self) -> str:
        return (f"DrawnEllipsoid({self.kind}, semi-axes {' '.join(num(x) for x in self.lengths)}"
                + (", DEGENERATE" if self.degenerate else "") + ")")

    def to_dict(self) -> dict:
        return {k: plain(getattr(self, k)) for k in self.__dataclass_fields__}


@dataclass(frozen=True, eq=False)
class LostArrow:
    """A direction lost at a singularity, drawn as a double-headed arrow.

    ``kind`` is ``"linear"`` (a velocity of the point ``origin``) or
    ``"angular"`` (an axis of angular velocity); ``direction`` is a unit 3-vector.
    """

    kind: str
    origin: np.ndarray
    direction: np.ndarray
    label: str

    def __repr__(self) -> str:
        return f"LostArrow({self.kind} at {vec(self.origin, 3)}: {self.label})"

    def to_dict(self) -> dict:
        return {k: plain(getattr(self, k)) for k in self.__dataclass_fields__}


@dataclass(frozen=True, eq=False)
class ArmPlot:
    """The figure of :func:`plot_arm` and the data drawn on it.

    Attributes
    ----------
    figure : matplotlib.figure.Figure
    path : Path or None
        Where the figure was saved.
    planar : bool
        Drawn in the x–y plane.
    q : ndarray (n,) or (N, n)
    geometry : ArmGeometry
        The stick-figure points (a batch, also for one configuration).
    ellipsoids : tuple of DrawnEllipsoid
    lost : tuple of LostArrow
    singular : bool or None
        Whether the (first) configuration is singular; ``None`` if not assessed.
    explanation : str or None
        The singularity report's sentences.
    """

    figure: object
    path: Path | None
    planar: bool
    q: np.ndarray
    geometry: ArmGeometry
    ellipsoids: tuple
    lost: tuple
    singular: bool | None
    explanation: str | None

    def __repr__(self) -> str:
        lines = [f"ArmPlot({'planar' if self.planar else '3-D'}, q = {vec(self.q, 4)}"
                 + (f", saved to {self.path}" if self.path else "")]
        lines += [f"  {e!r}" for e in self.ellipsoids] + [f"  {a!r}" for a in self.lost]
        if self.explanation:
            lines.append(f"  {self.explanation}")
        return "\n".join(lines) + ")"

    def to_dict(self) -> dict:
        return {"path": None if self.path is None else str(self.path), "planar": self.planar, "q": plain(self.q),
                "joints": plain(self.geometry.joints[0]), "tool": plain(self.geometry.tool[0]),
                "ellipsoids": [e.to_dict() for e in self.ellipsoids], "lost": [a.to_dict() for a in self.lost],
                "singular": self.singular, "explanation": self.explanation}


def as_robot(robot):
    """A Robot, or a built-in name / robot file loaded."""
    if isinstance(robot, (str, Path)):
        from ..model import library
        from ..robot import Robot

        return library.load(robot, Robot)
    if not hasattr(robot, "_kin"):
        raise ArgumentError(f"robot: expected a kinedyn Robot or a robot name, got {type(robot).__name__}")
    return robot


def singularity_rows(robot, planar: bool):
    """The task rows a singularity is judged on: the robot's declared task (``robot.task``) when it has one,
    else the tip in the plane (and its turn) for planar arms, else all six."""
    if tuple(robot.task) != (0, 1, 2, 3, 4, 5):
        return None                         # the analyses default to robot.task
    if planar:
        return "xy" if robot.n <= 2 else "xy wz"
    return None


def _ellipsoid_kinds(ellipsoids) -> tuple:
    if ellipsoids is False or ellipsoids is None:
        return ()
    if ellipsoids is True:
        return ("velocity", "force")
    kinds = (ellipsoids,) if isinstance(ellipsoids, str) else tuple(ellipsoids)
    for k in kinds:
        if k not in ("velocity", "force"):
            raise ArgumentError(f"ellipsoids: expected True, 'velocity', 'force' or both, got {ellipsoids!r}")
    return kinds


def _ellipsoids(robot, q, kinds, planar, centre, size) -> tuple:
    rows = "xy" if planar else "v"
    found = [analysis.manipulability_ellipsoid(robot, q, kind, rows=rows) for kind in kinds]
    scale = marks.common_scale([e.lengths for e in found], size)
    return tuple(DrawnEllipsoid(kind, e.rows, centre.copy(), e.axes, e.lengths, e.singular_axes, e.degenerate,
                                float(scale), marks.drawn_lengths(e.lengths, scale, size))
                 for kind, e in zip(kinds, found))


def _lost(rep, rows, tool) -> tuple:
    if not rep.singular:
        return ()
    out = []
    if rep.arm_singular is not None:
        c = rep.wrist_centre
        for u in rep.arm_lost.T:
            out.append(LostArrow("linear", c.copy(), u / np.linalg.norm(u),
                                 "wrist centre: " + describe_direction(u, (0, 1, 2))))
        for u in rep.wrist_lost.T:
            out.append(LostArrow("angular", c.copy(), u / np.linalg.norm(u),
                                 "wrist: " + describe_direction(u, (3, 4, 5))))
        return tuple(out)
    idx = parse_rows([TWIST_ROWS.index(r) for r in rep.rows])       # the rows the report used
    for u in rep.lost_directions.T:
        u6 = np.zeros(6)
        u6[list(idx)] = u
        label = describe_direction(u, idx)
        for kind, part in (("linear", u6[:3]), ("angular", u6[3:])):
            if np.linalg.norm(part) > 1e-6:
                out.append(LostArrow(kind, tool.copy(), part / np.linalg.norm(part), label))
    return tuple(out)


def draw_pose(ax, robot, g: ArmGeometry, i: int, planar: bool, alpha: float = 1.0, joint_axes: bool = True,
              frames: bool = False) -> None:
    """One configuration of the stick figure (links, joints, axes, frames) into ``ax``."""
    size = g.size()
    _draw.links(ax, g.polyline[i], planar, alpha=alpha)
    prismatic = np.array([t == "P" for t in robot.joint_types])
    for s in g.strokes[i][prismatic]:
        _draw.links(ax, s, planar, alpha=alpha, lw=7.0, color=_draw.JOINT_P)
    _draw.joints(ax, g.joints[i], robot.joint_types, planar, alpha=alpha)
    if joint_axes and alpha >= 1.0:
        _draw.joint_axes(ax, g.joints[i], g.axes[i], planar, 0.12 * size)
    if frames:
        for T in g.frames[i]:
            _draw.triad(ax, T, 0.08 * size, planar, alpha=alpha)
    base = g.polyline[i, 0]
    if planar:
        ax.scatter([base[0]], [base[1]], s=160, marker="^", color="0.3", zorder=4)
    else:
        ax.scatter([base[0]], [base[1]], [base[2]], s=120, marker="^", color="0.3", depthshade=False)


def plot_arm(robot, q, path=None, *, ellipsoids=False, singular: bool = True, frames: bool = False,
             joint_axes: bool = True, title=None, ax=None, figsize=None, dpi: int = 110) -> ArmPlot:
    """The arm at ``q`` as a stick figure, optionally with its ellipsoids and the directions it has lost.

    Parameters
    ----------
    robot : Robot or str
        A robot, or a built-in name / robot file.
    q : array_like (n,) or (N, n), or str
        A configuration (or a name in ``robot.configs``). For a batch every
        pose is drawn, the first solid and the others faded (a path, or a
        self-motion); ellipsoids and singularity are those of the first.
    path : str or Path, optional
        Save the figure there (``.png``, ``.pdf``, ``.svg``, ...), whole or not at all.
    ellipsoids : bool, str or sequence of str
        ``True`` for both, or ``"velocity"`` / ``"force"``: the tool's
        translational manipulability ellipsoids (ellipses for a planar arm),
        drawn at one common scale (the largest bounded semi-axis of either is
        30 % of the figure) that the legend states with the semi-axes; an
        unbounded force axis is an open strip, not a closed ellipse.
    singular : bool
        Draw the lost directions when the configuration is singular
        (judged on all six rows; on ``"xy"`` / ``"xy wz"`` for a planar arm),
        beside the tool (a dotted leader joins them), never on a link.
    frames : bool
        Draw the frames 0..n and the tool as x–y–z triads (red, green, blue).
    joint_axes : bool
        Short grey arrows along the joint axes (3-D only).
    title : str, optional
        Default: the robot's name, ``q`` and the singularity verdict. A
        title that does not name the robot is prefixed with its name.
    ax : matplotlib axes, optional
        Draw into this axes (3-D for spatial arms, 2-D for planar ones) instead of a new figure.
    figsize : (float, float), optional
    dpi : int

    Returns
    -------
    ArmPlot
        The figure and what was drawn: ``ellipsoids[k].lengths`` are the
        physical semi-axes (one is 0 on a flat velocity ellipse).

    >>> import kinedyn as kd
    >>> arm = kd.load("planar2r")
    >>> p = plot_arm(arm, "stretched", ellipsoids="velocity")
    >>> p.planar, p.ellipsoids[0].lengths.round(6), p.ellipsoids[0].degenerate
    (True, array([2.236068, 0.      ]), True)
    >>> p.lost[0].label
    'linear velocity along x'
    """
    robot = as_robot(robot)
    from .._validate import as_q

    Q, batched = as_q(robot, q)
    kinds = _ellipsoid_kinds(ellipsoids)
    planar = is_planar(robot)
    g = arm_geometry(robot, Q)
    size = g.size()
    q0 = Q[0]
    tool = g.tool[0]
    drawn = _ellipsoids(robot, q0, kinds, planar, tool, size)
    rows = singularity_rows(robot, planar)
    rep = analysis.singularity(robot, q0, rows=rows) if singular else None
    lost = _lost(rep, rows, tool) if rep is not None else ()
    own = ax is None
    if own:
        fig = new_figure(figsize or ((6.4, 5.6) if planar else (6.8, 6.4)))
        ax = _draw.new_axes(fig, planar)
    else:
        if (getattr(ax, "name", "") == "3d") == planar:
            raise ArgumentError(f"ax: expected a {'2-D' if planar else '3-D'} axes for {robot.name}")
        fig = ax.figure
    for i in range(len(Q) - 1, -1, -1):
        draw_pose(ax, robot, g, i, planar, alpha=1.0 if i == 0 else 0.22, joint_axes=joint_axes,
                  frames=frames and i == 0)
    if len(Q) > 1:
        _draw.links(ax, g.tool, planar, alpha=0.6, lw=1.0, color="0.4")
    marks.mark_tool(ax, tool, planar)
    for e in drawn:
        marks.draw_ellipsoid(ax, e, planar)
    ends = marks.draw_lost(ax, lost, drawn, planar, size)
    lo, hi = g.extent()
    for e in drawn:
        reach = 1.1 * e.drawn.max()
        lo, hi = np.minimum(lo, e.centre - reach), np.maximum(hi, e.centre + reach)
    for a, b in ends:
        lo, hi = np.minimum(lo, np.minimum(a, b) - 0.05 * size), np.maximum(hi, np.maximum(a, b) + 0.05 * size)
    if drawn:  # the common scale, stated once
        ax.plot([], [], color="none", label=marks.scale_label(drawn[0].scale, [e.kind for e in drawn], planar))
    _draw.set_limits(ax, lo, hi, planar)
    if title is None:
        qdeg = [v if t == "P" else np.degrees(v) for v, t in zip(q0, robot.joint_types)]
        state = ""
        if rep is not None:
            state = ("singular: loses " + "; ".join(rep.lost_labels()) if rep.singular
                     else f"regular, inverse condition {num(rep.inverse_condition, 3)}")
        title = f"{robot.name}  q = {vec(qdeg, 4)} (deg, m)\n" + textwrap.fill(state, 90)
    elif title and robot.name not in title:
        title = f"{robot.name}: {title}"
    ax.set_title(title, fontsize=9)
    if drawn or lost:
        if own:
            handles, labels = ax.get_legend_handles_labels()
            fig.subplots_adjust(bottom=0.1 + 0.032 * len(labels))
            fig.legend(handles, labels, loc="lower left", bbox_to_anchor=(0.03, 0.0), fontsize=7, frameon=False)
        else:
            ax.legend(loc="upper left", bbox_to_anchor=(0.0, -0.12), fontsize=7, frameon=False)  # below the axes
    saved = save_figure(fig, path, dpi) if path is not None else None
    return ArmPlot(fig, saved, planar, Q if batched else q0.copy(), g, drawn, lost,
                   None if rep is None else bool(rep.singular), None if rep is None else rep.explain())

