"""Drawing primitives shared by the arm figure and the animation: links, joints, arrows, ellipsoids, triads.

Every function takes an axes object and a ``planar`` flag: planar robots are
drawn in the x–y plane of a 2-D axes, the others in a 3-D axes.
"""

from __future__ import annotations

import numpy as np

LINK = "#2b4c7e"
JOINT_R = "#f2a541"
JOINT_P = "#7fb069"
AXIS = "#555555"
VELOCITY = "#1f77b4"
FORCE = "#2ca02c"
LOST_LINEAR = "#c0392b"
LOST_ANGULAR = "#8e44ad"
TRIAD = ("#d62728", "#2ca02c", "#1f77b4")


def new_axes(fig, planar: bool, position=111):
    """A 2-D axes with equal scales, or a 3-D axes; ``position`` as for ``add_subplot`` (``121`` or ``(2, 4, 1)``)."""
    position = tuple(position) if isinstance(position, (tuple, list)) else (position,)
    if planar:
        ax = fig.add_subplot(*position)
        ax.set_aspect("equal", adjustable="box")
        ax.grid(alpha=0.3)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        return ax
    ax = fig.add_subplot(*position, projection="3d")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    return ax


def set_limits(ax, lo, hi, planar: bool, pad: float = 0.08) -> None:
    """Axis limits around the box ``lo``..``hi`` with equal scales on every axis."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    centre = 0.5 * (lo + hi)
    half = 0.5 * float(max((hi - lo).max(), 1e-3)) * (1 + 2 * pad)
    if planar:
        ax.set_xlim(centre[0] - half, centre[0] + half)
        ax.set_ylim(centre[1] - half, centre[1] + half)
        return
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(max(centre[2] - half, lo[2] - pad * half), max(centre[2] - half, lo[2] - pad * half) + 2 * half)
    ax.set_box_aspect((1, 1, 1))


def _xy(points, planar):
    points = np.asarray(points)
    return (points[..., 0], points[..., 1]) if planar else (points[..., 0], points[..., 1], points[..., 2])


def links(ax, polyline, planar: bool, alpha: float = 1.0, lw: float = 4.0, color=LINK):
    """The links as one thick polyline; returns the line."""
    (line,) = ax.plot(*_xy(polyline, planar), color=color, lw=lw, alpha=alpha, solid_capstyle="round", zorder=3)
    return line


def joints(ax, points, types: str, planar: bool, alpha: float = 1.0, size: float = 60):
    """Joint markers (revolute and helical, which turn: round; prismatic: square); returns the two collections."""
    revolute = np.array([t != "P" for t in types])
    out = []
    for mask, marker, color in ((revolute, "o", JOINT_R), (~revolute, "s", JOINT_P)):
        p = points[mask]
        out.append(ax.scatter(*_xy(p, planar), s=size, marker=marker, color=color, edgecolor="k", linewidths=0.8,
                              alpha=alpha, zorder=4, depthshade=False) if not planar else
                   ax.scatter(*_xy(p, planar), s=size, marker=marker, color=color, edgecolor="k", linewidths=0.8,
                              alpha=alpha, zorder=4))
    return out


def arrow(ax, start, vec, planar: bool, color, lw: float = 2.0, label=None, style="-|>"):
    """An arrow from ``start`` along ``vec`` (3-vectors; planar: the x–y part)."""
    start, vec = np.asarray(start, float), np.asarray(vec, float)
    if planar:
        end = start[:2] + vec[:2]
        ann = ax.annotate("", xy=end, xytext=start[:2],
                          arrowprops=dict(arrowstyle=style, color=color, lw=lw, shrinkA=0, shrinkB=0), zorder=6)
        if label is not None:  # a proxy so the arrow appears in the legend
            ax.plot([], [], color=color, lw=lw, label=label)
        return ann
    return ax.quiver(*start, *vec, color=color, lw=lw, arrow_length_ratio=0.18, label=label)


def joint_axes(ax, points, axes, planar: bool, length: float):
    """Short arrows along the joint axes (3-D only: a planar arm's axes all point out of the page)."""
    if planar or not len(points):
        return None
    return ax.quiver(points[:, 0], points[:, 1], points[:, 2], axes[:, 0] * length, axes[:, 1] * length,
                     axes[:, 2] * length, color=AXIS, lw=1.6, arrow_length_ratio=0.3)


def triad(ax, T, length: float, planar: bool, alpha: float = 0.9, lw: float = 1.2):
    """The x (red), y (green), z (blue) axes of the frame ``T``."""
    o = T[:3, 3]
    for i in range(2 if planar else 3):
        v = T[:3, i] * length
        if planar:
            ax.plot([o[0], o[0] + v[0]], [o[1], o[1] + v[1]], color=TRIAD[i], lw=lw, alpha=alpha, zorder=5)
        else:
            ax.plot([o[0], o[0] + v[0]], [o[1], o[1] + v[1]], [o[2], o[2] + v[2]], color=TRIAD[i], lw=lw,
                    alpha=alpha)


def ellipse(ax, centre, axes2, lengths2, color, label=None, ls="-"):
    """A 2-D ellipse with unit axes (columns of the 2x2 ``axes2``) and semi-axes ``lengths2``."""
    t = np.linspace(0, 2 * np.pi, 121)
    pts = centre[:2, None] + axes2 @ (np.asarray(lengths2)[:, None] * np.stack([np.cos(t), np.sin(t)]))
    ax.fill(pts[0], pts[1], color=color, alpha=0.15, zorder=2)
    (line,) = ax.plot(pts[0], pts[1], color=color, lw=1.6, ls=ls, label=label, zorder=2)
    return line


def ellipsoid(ax, centre, axes3, lengths3, color, label=None):
    """A translucent 3-D ellipsoid with unit axes (columns of ``axes3``) and semi-axes ``lengths3``."""
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 25), np.linspace(0, np.pi, 13))
    sphere = np.stack([np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)])
    pts = np.einsum("ij,jkl->ikl", axes3 * np.asarray(lengths3)[None, :], sphere) + centre[:, None, None]
    surf = ax.plot_surface(pts[0], pts[1], pts[2], color=color, alpha=0.22, linewidth=0, shade=True)
    ax.plot_wireframe(pts[0], pts[1], pts[2], color=color, lw=0.35, alpha=0.45, rstride=3, cstride=3)
    if label is not None:
        ax.plot([], [], [], color=color, lw=6, alpha=0.4, label=label)
    return surf
