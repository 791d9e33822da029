"""The viewer's page for a serial arm: joint sliders, named configurations, the tool gizmo, live read-outs.

:class:`ArmSession` owns the page of one robot on a viser server. Every
change (a slider, a configuration button, a drag of the tool gizmo, a
playback frame, or :meth:`ArmSession.set_q` from Python) sets ``session.q``
and asks the session's :class:`~kinedyn.viz.view.Worker` for one refresh:
the read-outs of :func:`~kinedyn.viz.view_panels.arm_readout` at ``q``,
the scene moved (:class:`~kinedyn.viz.view_scene.ArmScene`), the sliders
and the gizmo brought to ``q``. A burst of events costs one refresh (the
latest wins). Dragging the gizmo solves :func:`kinedyn.kinematics.ik` from
the current configuration (no restarts, so the arm keeps its branch); when
the pose cannot be reached the arm goes to the closest configuration found
and the panel says why ("target out of reach: ...", "stalled at a joint limit ...").
"""

from __future__ import annotations

import threading

import numpy as np

from .. import kinematics
from ..errors import ArgumentError, KinedynError
from ..kinematics import ik
from ._geometry import arm_geometry
from .view_worker import Worker, aim_camera
from .view_panels import GREEN, RED, arm_readout, esc, para, readout_html
from .view_scene import ArmScene, matrix_of, wxyz_of

__all__ = ["ArmSession", "planar_rows", "slider_range"]


def planar_rows(robot):
    """The task rows for a planar arm (revolute axes along z, motion in the base x-y plane), else None.

    >>> import kinedyn as kd
    >>> planar_rows(kd.load("planar2r")), planar_rows(kd.load("planar3r")), planar_rows(kd.load("puma560"))
    ('xy', 'xy wz', None)
    """
    rng = np.random.default_rng(7)
    lo, hi = robot.qlim
    lo = np.where(np.isfinite(lo), lo, -np.pi)
    hi = np.where(np.isfinite(hi), hi, np.pi)
    g = arm_geometry(robot, rng.uniform(lo, hi, size=(8, robot.n)))
    revolute = np.array([t == "R" for t in robot.joint_types])
    az = np.abs(g.axes[..., 2])
    planar = (np.all(az[:, revolute] > 1 - 1e-9) and np.all(az[:, ~revolute] < 1e-9)
              and np.ptp(g.polyline[..., 2]) <= 1e-9 * g.size())
    if not planar:
        return None
    return "xy" if robot.n <= 2 else "xy wz"


def slider_range(robot, i: int, size: float) -> tuple[float, float]:
    """Limits of joint ``i``'s slider (SI units): the joint limits, or ±π (±the arm's size) where unlimited."""
    lo, hi = robot.qlim[:, i]
    default = size if robot.joint_types[i] == "P" else np.pi   # revolute and helical joints: an angle
    return (float(lo) if np.isfinite(lo) else -default, float(hi) if np.isfinite(hi) else default)


def _on_step(value: float, step: float) -> float:
    """``value`` rounded to the slider's step (what the slider shows; the session keeps the exact value)."""
    digits = max(0, int(-np.floor(np.log10(step)))) if step > 0 else 6
    return round(float(value), digits)


def parse_vector(text: str, name: str):
    """Comma- or space-separated numbers, or None for an empty field."""
    text = (text or "").strip()
    if not text:
        return None
    try:
        v = np.array([float(x) for x in text.replace(",", " ").split()])
    except ValueError:
        raise ArgumentError(f"{name}: expected comma-separated numbers, got {text!r}") from None
    if not np.isfinite(v).all():
        raise ArgumentError(f"{name}: expected finite numbers, got {text!r}")
    return v


def initial_q(robot, q):
    """The first configuration: ``q`` (array or configuration name), else ``ready`` if there is one, else zero."""
    from .._validate import as_q

    if q is None:
        q = "ready" if "ready" in robot.configs else "zero"
    Q, batched = as_q(robot, q)
    if batched:
        raise ArgumentError(f"q: expected one configuration ({robot.n},), got a batch of {len(Q)}")
    return Q[0].copy()


class ArmSession:
    """The page of one serial robot; ``q`` is its configuration, ``readout`` the last read-outs."""

    def __init__(self, server, robot, q=None, meshes: bool = True, degrees: bool = True):
        from .view_meshes import urdf_visuals

        self.server, self.robot = server, robot
        self.q = initial_q(robot, q)
        self.rows = planar_rows(robot)
        self.readout = None
        self.ik_status = ""
        self.playback = None
        self._lock = threading.RLock()
        self._syncing = False
        self._dragging = False
        self.worker = Worker()
        self.worker.on_error = self._show_error
        found = urdf_visuals(robot) if meshes else None
        self.notes = found.notes if found is not None else ()
        self.scene = ArmScene(server, robot, self.q, visuals=found.visuals if found else None)
        self.sv_scale = self._reference_scale()
        g = arm_geometry(robot, np.array([robot.configs[k] for k in robot.configs] + [self.q]))
        aim_camera(server, *g.extent())
        self.revolute = np.array([t != "P" for t in robot.joint_types])   # angles: revolute and helical
        self._build_gui(degrees)

    # -- set-up -------------------------------------------------------------------------------------------------
    def _reference_scale(self) -> float:
        """The largest singular value over the named configurations: a full bar."""
        from ..analysis import singularity

        Q = np.array([self.robot.configs[k] for k in self.robot.configs])
        return float(max(r.singular_values[0] for r in singularity(self.robot, Q, rows=self.rows)))

    def _build_gui(self, degrees: bool) -> None:
        gui, robot = self.server.gui, self.robot
        gui.add_html(f'<div style="font-size:12px;color:#444">{esc(robot.name)}: {robot.n} joints'
                     f' ({esc(robot.joint_types)}){" · " + esc(robot.description[:160]) if robot.description else ""}</div>')
        self.status = gui.add_html("")
        with gui.add_folder("Joints"):
            self.degrees = gui.add_checkbox("degrees", initial_value=bool(degrees),
                                            hint="Revolute joints in degrees (off: radians)")
            self.sliders = []
            for i in range(robot.n):
                lo, hi = slider_range(robot, i, self.scene.size)
                s = gui.add_slider(self._label(i), min=lo, max=hi, step=1e-3, initial_value=float(self.q[i]))
                s.on_update(lambda _e, i=i: self._slider_moved(i))
                self.sliders.append(s)
            self._set_units()
            self.degrees.on_update(lambda _e: self._units_changed())
        with gui.add_folder("Configurations"):
            self.config_buttons = {}
            for name in robot.configs:
                b = gui.add_button(name, hint=f"Go to the configuration {name!r}")
                b.on_click(lambda _e, name=name: self.set_q(robot.configs[name]))
                self.config_buttons[name] = b
        with gui.add_folder("Tool"):
            self.show_gizmo = gui.add_checkbox("drag the tool (IK)", initial_value=True)
            self.show_ellipsoids = gui.add_checkbox("ellipsoids", initial_value=True,
                                                    hint="Velocity (green) and force (orange) ellipsoids of the tool")
            self.show_gizmo.on_update(lambda _e: self._gizmo_visibility())
            self.show_ellipsoids.on_update(lambda _e: self.refresh())
            if self.scene.meshes:
                self.show_meshes = gui.add_checkbox("meshes", initial_value=True,
                                                    hint="The URDF's meshes (off: the stick figure)")
                self.show_meshes.on_update(lambda _e: self._mesh_visibility())
            self.ik_panel = gui.add_html("")
        with gui.add_folder("Read-outs"):
            self.panel = gui.add_html("")
        with gui.add_folder("Twist, wrench, torques", expand_by_default=False):
            labels = ", ".join(("vx", "vy", "vz", "wx", "wy", "wz") if self.rows is None else self.rows.split())
            self.twist_text = gui.add_text("twist", initial_value="", hint=f"[v; w] of the tool: {labels}")
            self.wrench_text = gui.add_text("wrench", initial_value="",
                                            hint="[f; m] the tool exerts on the environment (tau = J^T F)")
            self.tau_text = gui.add_text("torques", initial_value="", hint="Joint torques: can they be held?")
            for t in (self.twist_text, self.wrench_text, self.tau_text):
                t.on_update(lambda _e: self.refresh())
        T = kinematics.fk(self.robot, self.q)
        self.gizmo = self.server.scene.add_transform_controls(
            "/tool_gizmo", scale=0.22 * self.scene.size, position=T[:3, 3], wxyz=wxyz_of(T[:3, :3]),
            depth_test=False, line_width=2.0)
        self.gizmo.on_update(self._gizmo_moved)

    def _label(self, i: int) -> str:
        return f"{i + 1} {self.robot.joint_names[i]}"[:24]

    # -- units -------------------------------------------------------------------------------------------------
    def _factor(self, i: int) -> float:
        return 180.0 / np.pi if self.revolute[i] and self.degrees.value else 1.0

    def _set_units(self) -> None:
        self._syncing = True
        try:
            for i, s in enumerate(self.sliders):
                lo, hi = slider_range(self.robot, i, self.scene.size)
                f = self._factor(i)
                if f != 1.0:
                    step = 0.1
                else:
                    step = 1e-3 if self.revolute[i] else 10 ** np.floor(np.log10(max(hi - lo, 1e-6) / 1000))
                s.min, s.max, s.step = lo * f, hi * f, float(step)
                s.value = _on_step(float(np.clip(self.q[i] * f, lo * f, hi * f)), float(step))
        finally:
            self._syncing = False

    def _units_changed(self) -> None:
        with self._lock:
            self._set_units()

    # -- events ------------------------------------------------------------------------------------------------
    def _slider_moved(self, i: int) -> None:
        if self._syncing:
            return
        value = float(self.sliders[i].value) / self._factor(i)
        with self._lock:
            if abs(value - self.q[i]) <= 1e-12:
                return
            q = self.q.copy()
            q[i] = value
            self.q = q
        if self.playback is not None:
            self.playback.pause()
        self.refresh()

    def set_q(self, q) -> None:
        """Go to configuration ``q`` ((n,) or a configuration name): sliders, scene and read-outs follow."""
        q = initial_q(self.robot, q)
        with self._lock:
            self.q = q
        self.refresh()

    def refresh(self) -> None:
        """Ask for one refresh of the page at the current ``q`` (asynchronous; see :meth:`idle`)."""
        self.worker.submit(self._refresh)

    def idle(self, timeout: float = 30.0) -> bool:
        """Wait until every requested refresh is done."""
        return self.worker.idle(timeout)

    def _inputs(self):
        values, problems = {}, []
        for key, field in (("twist", self.twist_text), ("wrench", self.wrench_text), ("tau", self.tau_text)):
            try:
                values[key] = parse_vector(field.value, key)
            except ArgumentError as err:
                values[key] = None
                problems.append(str(err))
        return values, problems

    def _refresh(self) -> None:
        with self._lock:
            q = self.q.copy()
        values, problems = self._inputs()
        r = arm_readout(self.robot, q, self.rows, **values)
        if problems:
            from dataclasses import replace

            r = replace(r, problems=tuple(problems) + r.problems)
        self.scene.update(q, r, ellipsoids=self.show_ellipsoids.value)
        self.panel.content = readout_html(r, self.robot, self.sv_scale)
        self._sync_sliders(q)
        if not self._dragging:
            T = kinematics.fk(self.robot, q)
            self.gizmo.position, self.gizmo.wxyz = T[:3, 3], wxyz_of(T[:3, :3])
        self.ik_panel.content = para(self.ik_status, "kd-ik",
                                     GREEN if self.ik_status.startswith("reached") else RED) if self.ik_status else ""
        self.status.content = "".join(para(n, color="#777") for n in self.notes)
        with self._lock:
            self.readout = r
        if self.playback is not None:
            self.playback.refreshed(q)

    def _sync_sliders(self, q) -> None:
        self._syncing = True
        try:
            for i, s in enumerate(self.sliders):
                v = float(np.clip(q[i] * self._factor(i), s.min, s.max))
                if abs(float(s.value) - v) > 0.5 * s.step:
                    s.value = _on_step(v, s.step)
        finally:
            self._syncing = False

    def _show_error(self, err) -> None:
        text = str(err) if isinstance(err, KinedynError) else f"{type(err).__name__}: {err}"
        self.status.content = para(f"error: {text}", "kd-error", RED)

    # -- the tool gizmo -------------------------------------------------------------------------------------------
    def _gizmo_moved(self, event) -> None:
        phase = getattr(event, "phase", "update")
        if phase == "start":
            self._dragging = True
            return
        T = np.eye(4)
        T[:3, :3] = matrix_of(self.gizmo.wxyz)
        T[:3, 3] = np.asarray(self.gizmo.position, dtype=float)
        if phase == "end":
            self._dragging = False
        self.worker.submit(lambda: self._follow(T))

    def drag_tool(self, T, timeout: float = 60.0) -> object:
        """Move the tool towards the pose ``T`` (4, 4) by inverse kinematics, as dragging the gizmo does.

        Returns the :class:`~kinedyn.kinematics.IKSolution`; the arm goes to its ``q``
        (the closest configuration found when the pose cannot be reached).
        """
        from .._validate import as_transform

        T = as_transform(T, "T")
        out = []
        self.worker.submit(lambda: out.append(self._follow(T)))
        if not self.idle(timeout) or not out:
            raise KinedynError("drag_tool: the viewer did not finish the inverse kinematics: "
                               + (self.worker.errors[-1] if self.worker.errors else "time-out"))
        return out[0]

    def _follow(self, T):
        with self._lock:
            q0 = self.q.copy()
        sol = ik(self.robot, T, q0=q0, restarts=0)
        self.ik_status = "reached" if sol.success else str(sol.reason)
        with self._lock:
            self.q = np.array(sol.q, dtype=float)
        self._refresh()
        return sol

    def _gizmo_visibility(self) -> None:
        self.gizmo.visible = bool(self.show_gizmo.value)

    def _mesh_visibility(self) -> None:
        self.scene.show_meshes(self.show_meshes.value)

    # -- life ------------------------------------------------------------------------------------------------------
    def attach(self, playback) -> None:
        self.playback = playback

    def start(self) -> None:
        """Draw the first configuration now (this compiles the kernels on a first run); start the playback clock."""
        self._refresh()
        if self.playback is not None:
            self.playback.start()

    def close(self) -> None:
        if self.playback is not None:
            self.playback.close()
        self.worker.stop()
