"""The 3-D scene of a serial arm in the viewer: floor, base and tool frames, links, joints and axes, ellipsoids, arrows.

Links are capsules along the stick figure of :func:`~kinedyn.viz._geometry.arm_geometry`
(the DH common normals and joint offsets, one cylinder per segment and a
ball at each corner), joints are short thick cylinders along their axes
(orange: revolute, purple: prismatic) with the axis drawn through them as a
thin line. A URDF's visual meshes, when it has them, are drawn on the link
frames instead (:mod:`.view_meshes`), with the joint axes; a switch brings the stick figure back. On the tool
go its frame, the translational velocity ellipsoid (green) and force
ellipsoid (orange) scaled to the arm's size, and at a singularity the lost
directions as double arrows (red: linear, purple: angular).

Every node is made once and moved on each change (one batched message per
kind of part), inside ``server.atomic()`` so the page never shows half an update.
"""

from __future__ import annotations

import numpy as np

from ._geometry import arm_geometry

__all__ = ["ArmScene", "wxyz_of", "matrix_of", "segment_instances", "ellipsoid_placement", "arm_size"]

LINK = (168, 176, 186)
REVOLUTE = (236, 140, 30)
PRISMATIC = (142, 68, 173)
AXIS = (60, 60, 60)
VELOCITY = (46, 155, 79)
FORCE = (224, 138, 0)
LOST_LINEAR = (208, 52, 44)
LOST_ANGULAR = (142, 68, 173)
#: Drawn semi-axes of the ellipsoids (largest bounded one) and lost-direction arrows, as fractions of the arm's size.
ELLIPSOID_SIZE = 0.18
ARROW_SIZE = 0.4
#: An unbounded force axis is drawn this many times the largest bounded one.
UNBOUNDED_DRAWN = 1.8


def wxyz_of(R) -> np.ndarray:
    """The unit quaternion ``[w, x, y, z]`` of a rotation matrix (Shepperd's method).

    >>> wxyz_of(np.eye(3))
    array([1., 0., 0., 0.])
    """
    R = np.asarray(R, dtype=float)
    tr = np.trace(R)
    i = int(np.argmax([tr, R[0, 0], R[1, 1], R[2, 2]]))
    if i == 0:
        s = 2.0 * np.sqrt(max(1.0 + tr, 1e-300))
        q = [0.25 * s, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s]
    elif i == 1:
        s = 2.0 * np.sqrt(max(1.0 + R[0, 0] - R[1, 1] - R[2, 2], 1e-300))
        q = [(R[2, 1] - R[1, 2]) / s, 0.25 * s, (R[0, 1] + R[1, 0]) / s, (R[0, 2] + R[2, 0]) / s]
    elif i == 2:
        s = 2.0 * np.sqrt(max(1.0 + R[1, 1] - R[0, 0] - R[2, 2], 1e-300))
        q = [(R[0, 2] - R[2, 0]) / s, (R[0, 1] + R[1, 0]) / s, 0.25 * s, (R[1, 2] + R[2, 1]) / s]
    else:
        s = 2.0 * np.sqrt(max(1.0 + R[2, 2] - R[0, 0] - R[1, 1], 1e-300))
        q = [(R[1, 0] - R[0, 1]) / s, (R[0, 2] + R[2, 0]) / s, (R[1, 2] + R[2, 1]) / s, 0.25 * s]
    q = np.array(q)
    q /= np.linalg.norm(q)
    return q if q[0] >= 0 else -q


def matrix_of(wxyz) -> np.ndarray:
    """The rotation matrix of a quaternion ``[w, x, y, z]`` (normalised first).

    >>> R = matrix_of(wxyz_of([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]))
    >>> R.round(12) + 0.0
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    w, x, y, z = np.asarray(wxyz, dtype=float) / np.linalg.norm(wxyz)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def _z_to(d: np.ndarray) -> np.ndarray:
    """Quaternions (N, 4) turning +z onto the unit directions ``d`` (N, 3) (any turn for a zero direction)."""
    out = np.zeros((len(d), 4))
    z = np.array([0.0, 0.0, 1.0])
    for i, u in enumerate(d):
        c = float(np.clip(u @ z, -1.0, 1.0))
        axis = np.cross(z, u)
        s = np.linalg.norm(axis)
        if s < 1e-12:
            out[i] = [1.0, 0.0, 0.0, 0.0] if c > 0 else [0.0, 1.0, 0.0, 0.0]
            continue
        half = 0.5 * np.arctan2(s, c)
        out[i] = np.r_[np.cos(half), np.sin(half) * axis / s]
    return out


def segment_instances(a, b, radius: float):
    """Positions, quaternions and per-axis scales placing a unit z-cylinder (radius 1, height 1) from ``a`` to ``b``.

    >>> p, q, s = segment_instances([[0, 0, 0]], [[0, 0, 2.0]], 0.1)
    >>> p[0], s[0]
    (array([0., 0., 1.]), array([0.1, 0.1, 2. ]))
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    d = b - a
    length = np.linalg.norm(d, axis=1)
    unit = np.divide(d, length[:, None], out=np.zeros_like(d), where=length[:, None] > 1e-12)
    scales = np.column_stack([np.full(len(a), radius), np.full(len(a), radius), length])
    return 0.5 * (a + b), _z_to(unit), scales


def ellipsoid_placement(e, size: float):
    """Quaternion and semi-axes (3,) of a drawn ellipsoid: the largest bounded semi-axis is ``ELLIPSOID_SIZE * size``.

    A planar ellipse (two rows) gets a thin third axis along z; a flat axis a
    sliver; an unbounded one ``UNBOUNDED_DRAWN`` times the largest bounded one.
    """
    m = len(e.lengths)
    axes = np.eye(3)
    axes[:m, :m] = e.axes
    lengths = np.zeros(3)
    lengths[:m] = e.lengths
    finite = lengths[:m][np.isfinite(lengths[:m]) & (lengths[:m] > 0)]
    target = ELLIPSOID_SIZE * size
    scale = target / finite.max() if finite.size else 0.0
    drawn = np.where(np.isfinite(lengths), lengths * scale, UNBOUNDED_DRAWN * target)
    drawn[m:] = 0.0
    drawn = np.maximum(drawn, 0.004 * size)   # a flat axis is drawn as a sliver, not as nothing
    if np.linalg.det(axes) < 0:
        axes[:, 2] = -axes[:, 2]
    return wxyz_of(axes), drawn


def arm_size(robot) -> float:
    """A length that sets the scale of the scene: the extent of the stick figure over the named configurations."""
    g = arm_geometry(robot, np.array([robot.configs[k] for k in robot.configs]))
    return g.size()


def _unit_meshes():
    import trimesh

    cyl = trimesh.creation.cylinder(radius=1.0, height=1.0, sections=20)
    ball = trimesh.creation.icosphere(subdivisions=2, radius=1.0)
    return cyl, ball


class ArmScene:
    """The arm's nodes under ``prefix`` on a viser server; :meth:`update` moves them to ``q``."""

    def __init__(self, server, robot, q, prefix: str = "/arm", visuals=None, floor: bool = True, frames: bool = True,
                 size: float | None = None, joint_colors=None):
        self.server, self.robot, self.prefix = server, robot, prefix
        self.size = size = float(size) if size is not None else arm_size(robot)
        self.radius = 0.03 * size
        self.visuals = visuals
        self.prismatic = np.array([t == "P" for t in robot.joint_types])
        g = arm_geometry(robot, q)
        cyl, ball = _unit_meshes()
        scene = server.scene
        self.floor = None
        if floor:
            lo, hi = g.extent()
            z0 = min(0.0, float(g.frames[0, 0, 2, 3]))
            width = 2.0 * size
            cell = 10 ** np.floor(np.log10(width / 4)) / 2
            self.floor = scene.add_grid("/floor", width=width, height=width, cell_size=float(cell), section_size=float(5 * cell),
                           position=(0.0, 0.0, z0), plane_color=(250, 250, 250), plane_opacity=0.6)
        axes = 0.12 * size
        self.base = scene.add_frame(f"{prefix}/base_frame", axes_length=axes, axes_radius=axes / 20, visible=frames)
        self.tool = scene.add_frame(f"{prefix}/tool_frame", axes_length=axes, axes_radius=axes / 20, visible=frames)
        r = self.radius
        self.link_radius = r
        nseg = g.polyline.shape[1] - 1
        p, w, s = self._segments(g, r)
        self.links = scene.add_batched_meshes_simple(
            f"{prefix}/links", cyl.vertices, cyl.faces, batched_wxyzs=w, batched_positions=p, batched_scales=s,
            batched_colors=LINK, lod="off")
        pts = g.polyline[0]
        self.corners = scene.add_batched_meshes_simple(
            f"{prefix}/corners", ball.vertices, ball.faces, batched_wxyzs=np.tile([1.0, 0, 0, 0], (len(pts), 1)),
            batched_positions=pts, batched_scales=np.full(len(pts), r), batched_colors=LINK, lod="off")
        colors = np.array(joint_colors if joint_colors is not None else
                          [PRISMATIC if p_ else REVOLUTE for p_ in self.prismatic], dtype=np.uint8)
        jp, jw, js = self._joints(g)
        self.joints = scene.add_batched_meshes_simple(
            f"{prefix}/joints", cyl.vertices, cyl.faces, batched_wxyzs=jw, batched_positions=jp, batched_scales=js,
            batched_colors=colors, lod="off")
        self.axes = scene.add_line_segments(f"{prefix}/joint_axes", self._axis_points(g), AXIS,
                                            thickness=0.004 * size)
        self.meshes = []
        if visuals:
            for v in visuals:
                name = f"{prefix}/mesh/{len(self.meshes)}"
                if v.color is not None or getattr(v.mesh.visual, "kind", None) is None:
                    h = scene.add_mesh_simple(name, np.asarray(v.mesh.vertices), np.asarray(v.mesh.faces),
                                              color=v.color or (200, 200, 205))
                else:
                    h = scene.add_mesh_trimesh(name, v.mesh)
                self.meshes.append((v, h))
        self.show_meshes(bool(self.meshes))
        self.velocity = scene.add_icosphere(f"{prefix}/velocity_ellipsoid", radius=1.0, color=VELOCITY, opacity=0.22,
                                            subdivisions=3)
        self.force = scene.add_icosphere(f"{prefix}/force_ellipsoid", radius=1.0, color=FORCE, opacity=0.18,
                                         subdivisions=3)
        self.lost = None
        self.label = scene.add_label(f"{prefix}/singular_label", "SINGULAR", visible=False)
        self.nseg = nseg

    def show_meshes(self, on: bool) -> None:
        """Meshes (with the joint axes), or the stick figure of capsules and joints."""
        on = bool(on and self.meshes)
        for _v, h in self.meshes:
            h.visible = on
        for node in (self.links, self.corners, self.joints):
            node.visible = not on

    def _segments(self, g, r):
        pts = g.polyline[0]
        return segment_instances(pts[:-1], pts[1:], r)

    def _joints(self, g):
        h = 1.2 * self.radius
        a = g.joints[0] - h * g.axes[0]
        b = g.joints[0] + h * g.axes[0]
        return segment_instances(a, b, 1.25 * self.radius)

    def _axis_points(self, g):
        L = 0.18 * self.size
        return np.stack([g.joints[0] - L * g.axes[0], g.joints[0] + L * g.axes[0]], axis=1)

    def update(self, q, readout=None, ellipsoids: bool = True) -> None:
        """Move every node to configuration ``q``; draw the read-out's ellipsoids and lost directions."""
        g = arm_geometry(self.robot, q)
        F = g.frames[0]
        with self.server.atomic():
            p, w, s = self._segments(g, self.link_radius)
            self.links.batched_positions, self.links.batched_wxyzs, self.links.batched_scales = p, w, s
            self.corners.batched_positions = g.polyline[0]
            jp, jw, js = self._joints(g)
            self.joints.batched_positions, self.joints.batched_wxyzs, self.joints.batched_scales = jp, jw, js
            self.axes.points = self._axis_points(g)
            self.base.position, self.base.wxyz = F[0, :3, 3], wxyz_of(F[0, :3, :3])
            T = F[-1]
            self.tool.position, self.tool.wxyz = T[:3, 3], wxyz_of(T[:3, :3])
            for v, h in self.meshes:
                P = F[v.frame] @ v.offset
                h.position, h.wxyz = P[:3, 3], wxyz_of(P[:3, :3])
            self._analysis(T[:3, 3], readout, ellipsoids)

    def _analysis(self, tool, readout, ellipsoids: bool) -> None:
        for kind, node in (("velocity", self.velocity), ("force", self.force)):
            e = None if readout is None else readout.ellipsoids.get(kind)
            node.visible = bool(ellipsoids and e is not None)
            if node.visible:
                wxyz, drawn = ellipsoid_placement(e, self.size)
                node.position, node.wxyz, node.scale = tool, wxyz, tuple(float(x) for x in drawn)
        lost = () if readout is None else readout.lost
        self.label.visible = bool(readout is not None and readout.singular)
        if self.label.visible:
            self.label.position = tool + np.array([0.0, 0.0, 0.12 * self.size])
            self.label.text = readout.headline
        if not lost:
            if self.lost is not None:
                self.lost.visible = False
            return
        L = ARROW_SIZE * self.size
        pts, colors = [], []
        for d in lost:
            for sign in (1.0, -1.0):
                pts.append([d.origin, d.origin + sign * L * d.direction])
                colors.append(LOST_LINEAR if d.kind == "linear" else LOST_ANGULAR)
        pts, colors = np.array(pts, dtype=np.float32), np.array(colors, dtype=np.uint8)
        if self.lost is None:
            self.lost = self.server.scene.add_arrows(
                f"{self.prefix}/lost_directions", pts, colors, shaft_radius=0.016 * self.size,
                head_radius=0.04 * self.size, head_length=0.08 * self.size)
        else:
            self.lost.points, self.lost.colors, self.lost.visible = pts, colors, True
