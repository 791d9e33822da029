"""Plots of joint trajectories (q, q̇, q̈, τ over time) and of interference reports (peg heights, contacts).

matplotlib is imported only when a function is called; figures follow the
rules of :mod:`._backend` (headless by default, a user's backend never
changed). With ``path``, the figure is saved whole or not at all; the figure
is returned.
"""

from __future__ import annotations

import numpy as np

from .. import dynamics
from ._backend import new_figure, save_figure
from .interference_plot import _segments, plot_interference

__all__ = ["plot_trajectory", "plot_interference"]


def _figure(rows: int, height: float):
    """A figure of ``rows`` stacked axes sharing x (see :mod:`._backend`), and the colour cycle."""
    import matplotlib

    fig = new_figure((9, height))
    axes = np.atleast_1d(fig.subplots(rows, 1, sharex=True))
    return fig, axes, matplotlib.rcParams["axes.prop_cycle"].by_key()["color"]


#: Line styles of the joints in turn: curves that coincide stay distinguishable.
JOINT_DASHES = ("-", "--", "-.", ":", (0, (5, 1, 1, 1, 1, 1)), (0, (8, 2)), (0, (1, 1)))
JOINT_MARKERS = ("o", "s", "^", "D", "v", "P", "X")


def units(types: str, order: int) -> str:
    """SI unit of the joint coordinates' ``order``-th derivative (0 position, 3 force/torque).

    >>> units("RRR", 2), units("RRP", 3), units("PP", 1)
    ('rad/s²', 'N·m or N', 'm/s')
    """
    rev = ("rad", "rad/s", "rad/s²", "N·m")[order]
    pri = ("m", "m/s", "m/s²", "N")[order]
    kinds = set(types)
    return rev if kinds <= {"R", "H"} else pri if kinds <= {"P"} else f"{rev} or {pri}"   # helical q: an angle


def _limits(ax, r, robot, data, colors):
    """The joint limits of row ``r`` (q, q̇, -, τ) dashed in each joint's colour; returns whether any is finite.

    Torque limits are always drawn (the axis grows to show them); position and
    velocity limits only when the motion comes within half of them.
    """
    bounds = {0: robot.qlim, 1: np.array([-robot.qd_max, robot.qd_max]),
              3: np.array([-robot.tau_max, robot.tau_max])}.get(r)
    if bounds is None:
        return False
    drawn = False
    for j in range(robot.n):
        for b in bounds[:, j]:
            near = abs(b) <= 1.5 * max(np.abs(data[:, j]).max(), 1e-9)
            if np.isfinite(b) and (r == 3 or near):
                ax.axhline(b, color=colors[j % len(colors)], lw=1.0, ls=(0, (6, 3)), alpha=0.8)
                drawn = True
    if r == 3 and drawn:  # the torque limits' values, once each, at the right end
        for b in np.unique(bounds[np.isfinite(bounds)]):
            ax.text(1.0, b, f" {b:+.3g}", transform=ax.get_yaxis_transform(), fontsize=6, color="0.3",
                    va="center", ha="left")
    return drawn


def plot_trajectory(traj, path=None, robot=None, torque: bool = False, limits: bool = True, dt=None):
    """q, q̇, q̈ (and τ = rnea(q, q̇, q̈) with ``torque``) of every joint over time.

    With ``robot`` and ``limits``, the limits are drawn dashed in each joint's
    colour: the torque limits always (or "no torque limits in the model" is
    written on the τ panel), position and velocity limits where the motion
    comes near them. Units are SI (rad, rad/s, rad/s², N·m; m, m/s, m/s², N for
    prismatic joints); each joint has its own dashes and markers, so curves
    that coincide stay apart; the title names the robot.

    >>> from kinedyn.trajectory import joint
    >>> fig = plot_trajectory(joint([[0.0, 0.0], [1.0, -0.5], [0.5, 0.5]], method="cubic"))
    >>> len(fig.axes), fig.axes[2].get_ylabel()
    (3, 'q̈ (rad/s² or m/s²)')
    """
    from ..errors import ArgumentError

    if robot is not None and robot.n != traj.n:
        raise ArgumentError(f"robot: {robot.name} has {robot.n} joints, the trajectory {traj.n}")
    t = traj.sample_times(traj.duration / 1000.0 if dt is None else dt)
    q, qd, qdd = traj.sample(t)
    types = robot.joint_types if robot is not None else "RP"
    rows = [("q", q), ("q̇", qd), ("q̈", qdd)]
    if torque:
        if robot is None:
            raise ArgumentError("torque: needs the robot (robot=...) to compute inverse dynamics")
        rows.append(("τ", np.asarray(dynamics.rnea(robot, q, qd, qdd))))
    names = [j.name for j in robot.joints] if robot is not None else [f"q{i + 1}" for i in range(traj.n)]
    fig, axes, colors = _figure(len(rows), 2.2 * len(rows) + 0.6)
    step = max(len(t) // 12, 1)
    for r, (ax, (label, data)) in enumerate(zip(axes, rows)):
        for j in range(traj.n):
            ax.plot(t, data[:, j], color=colors[j % len(colors)], lw=1.4, ls=JOINT_DASHES[j % len(JOINT_DASHES)],
                    marker=JOINT_MARKERS[j % len(JOINT_MARKERS)], ms=4, mfc="none",
                    markevery=((j * step) // max(traj.n, 1), step), label=names[j])
        if limits and robot is not None:
            drawn = _limits(ax, r, robot, data, colors)
            if r == 3 and not drawn:
                ax.set_title("no torque limits in the model", loc="right", fontsize=7, color="0.35")
        _segments(ax, traj.times, traj.labels if len(traj.labels) > 1 else None, top=r == 0)
        ax.set_ylabel(f"{label} ({units(types, r)})")
        ax.grid(alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    if limits and robot is not None:
        from matplotlib.lines import Line2D

        handles.append(Line2D([], [], color="0.4", lw=1.0, ls=(0, (6, 3))))
        labels.append("limits (joint's colour)")
    axes[0].legend(handles, labels, fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False,
                   borderaxespad=0.0)
    axes[-1].set_xlabel("t (s)")
    who = f"{robot.name}: " if robot is not None else ""
    fig.suptitle(f"{who}{traj.method} trajectory, {traj.duration:.3g} s", y=0.99)
    fig.subplots_adjust(right=0.8, top=1.0 - 0.75 / fig.get_figheight())
    if path is not None:
        save_figure(fig, path)
    return fig
