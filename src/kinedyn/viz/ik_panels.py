"""``plot_ik_solutions``: every closed-form inverse-kinematics solution of one tool pose, one small panel each.

Drawn on top of one another the solutions hide each other: a wrist flip
(``q4 + π, −q5, q6 + π``) leaves the links where they were and changes only
the wrist's frames. Here each solution gets its own panel, all with the same
view and limits, labelled with its branch (shoulder left / right, elbow up /
down, wrist flip / no-flip) and its wrist angles; the frame of joint ``n - 2``
(for the Puma frame 4, whose z is joint 5's axis) is drawn as a triad (x red,
y green, z blue): a flipped wrist turns its x and z round.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import kinematics
from ..errors import ArgumentError
from . import _draw
from ._arm_marks import mark_tool
from ._backend import new_figure, save_figure
from ._geometry import arm_geometry, is_planar
from .arm import as_robot, draw_pose

__all__ = ["plot_ik_solutions", "IKSolutionsPlot"]


@dataclass(frozen=True, eq=False)
class IKSolutionsPlot:
    """The figure of :func:`plot_ik_solutions`: one panel per solution.

    Attributes
    ----------
    figure : matplotlib.figure.Figure
    path : Path or None
    target : ndarray (4, 4)
        The tool pose every solution reaches.
    solutions : tuple of ClosedFormSolution
        In the order of the panels (left to right, top to bottom).
    labels : tuple of str
        The panel titles (the branches).
    """

    figure: object
    path: Path | None
    target: np.ndarray
    solutions: tuple
    labels: tuple

    def __repr__(self) -> str:
        where = f", saved to {self.path}" if self.path else ""
        return f"IKSolutionsPlot({len(self.solutions)} panels{where}: " + "; ".join(self.labels) + ")"


def _target(robot, pose) -> np.ndarray:
    if isinstance(pose, str):
        return kinematics.fk(robot, pose)
    T = np.asarray(pose, dtype=float)
    if T.shape == (4, 4):
        return T
    if T.shape == (robot.n,):
        return kinematics.fk(robot, T)
    raise ArgumentError(f"pose: expected a tool pose of shape (4, 4), a configuration of shape ({robot.n},) or a"
                        f" configuration name, got shape {T.shape}")


def _panel_title(s, robot) -> str:
    branch = s.label.replace(", wrist", "\nwrist")
    wrist = ", ".join(f"q{j + 1} = {np.degrees(s.q[j]):.0f}°" for j in range(max(robot.n - 3, 0), robot.n)
                      if robot.joint_types[j] != "P")
    return f"{branch}\n{wrist}" + ("" if s.within_limits else "\n(outside the joint limits)")


def plot_ik_solutions(robot, pose, path=None, *, columns: int = 4, figsize=None, dpi: int = 110) -> IKSolutionsPlot:
    """Every closed-form IK solution of ``pose`` in its own labelled panel (same view and scale in each).

    Parameters
    ----------
    robot : Robot or str
        A robot with closed-form inverse kinematics (:meth:`Robot.ik_all`).
    pose : array_like (4, 4), array_like (n,) or str
        The tool pose, or a configuration (or its name) whose tool pose is the target.
    path : str or Path, optional
        Save the figure there, whole or not at all.
    columns : int
        Panels per row.
    figsize : (float, float), optional
    dpi : int

    Returns
    -------
    IKSolutionsPlot

    >>> import kinedyn as kd
    >>> p = plot_ik_solutions(kd.load("puma560"), "nominal")
    >>> len(p.figure.axes), p.labels[1].splitlines()[:2]
    (8, ['shoulder right, elbow up', 'wrist flip'])
    """
    robot = as_robot(robot)
    if isinstance(columns, bool) or not isinstance(columns, (int, np.integer)) or columns < 1:
        raise ArgumentError(f"columns: expected a whole number >= 1, got {columns!r}")
    T = _target(robot, pose)
    solutions = tuple(kinematics.ik_all(robot, T))
    if not solutions:
        raise ArgumentError(f"pose: {robot.name} has no closed-form solution for this tool pose (out of reach?)")
    planar = is_planar(robot)
    Q = np.array([s.q for s in solutions])
    g = arm_geometry(robot, Q)
    size = g.size()
    lo, hi = g.extent()
    cols = min(int(columns), len(Q))
    rows = -(-len(Q) // cols)
    fig = new_figure(figsize or (3.1 * cols, 3.3 * rows + 0.6))
    labels = []
    wrist = max(robot.n - 2, 1)  # this frame turns round in a wrist flip (q4 + pi)
    for k, s in enumerate(solutions):
        ax = _draw.new_axes(fig, planar, (rows, cols, k + 1))
        draw_pose(ax, robot, g, k, planar)
        _draw.triad(ax, g.frames[k, wrist], 0.2 * size, planar, lw=2.2)
        mark_tool(ax, g.tool[k], planar, size=60)
        _draw.set_limits(ax, lo, hi, planar, pad=0.02)
        if not planar:
            ax.view_init(elev=22, azim=-60)
            ax.tick_params(labelsize=6, pad=0)
            for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
                axis.label.set_size(7)
        labels.append(_panel_title(s, robot))
        ax.set_title(labels[-1], fontsize=8)
    fig.suptitle(f"{robot.name}: {len(solutions)} closed-form inverse-kinematics solutions of one tool pose"
                 f" (triad: frame {wrist}, x red, y green, z blue; star: tool)", fontsize=10)
    fig.subplots_adjust(left=0.02, right=0.98, bottom=0.03, top=0.86, wspace=0.12, hspace=0.42)
    saved = save_figure(fig, path, dpi) if path is not None else None
    return IKSolutionsPlot(fig, saved, T, solutions, tuple(labels))
