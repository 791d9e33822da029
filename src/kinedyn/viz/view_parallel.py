"""The viewer's page for a parallel mechanism: actuated-joint sliders, the platform, its assembly mode, both singularities.

:class:`MechanismSession` draws every leg as a stick figure (actuated joints
red) and the platform (a ball for a point platform, the polygon of the legs'
tips and its frame for a rigid one). A slider per actuated joint; moving one
solves the forward position problem (:func:`kinedyn.parallel.solve_fk`)
from the current configuration, so the mechanism stays in its assembly mode
by continuation; where it cannot assemble, it stays put and the panel says
why. The assembly modes for the current actuated values are found in the
background (:func:`kinedyn.parallel.assembly_modes`, once the sliders rest)
and the one shown is named; a button switches to the next. On every change
the panel shows :func:`kinedyn.parallel.singularity`: the inverse condition
numbers of ``A`` (parallel singularity: the platform gains an uncontrolled
motion) and ``B`` (serial: it loses one) as bars, a warning as either comes
near, and the report in words; the uncontrolled or lost platform motions are
drawn as arrows at the platform.
"""

from __future__ import annotations

import threading
import time

import numpy as np

from .. import kinematics
from ..errors import ArgumentError
from ..parallel import assembly_modes, platform_pose, singularity, solve_fk
from .view_worker import Worker, aim_camera
from .view_panels import GREEN, NEAR, ORANGE, RED, bar, esc, para, section
from .view_arm import _on_step
from .view_scene import LOST_ANGULAR, LOST_LINEAR, ArmScene

__all__ = ["MechanismSession", "mechanism_q"]

ACTUATED = (208, 52, 44)
PASSIVE = (236, 140, 30)
#: The sliders must rest this long (s) before the assembly modes are searched again.
MODES_DELAY = 0.4


def mechanism_q(mech, q) -> np.ndarray:
    """A closed configuration (n,) from ``q``: a configuration name, all joints (n,), or the actuated ones (a,)."""
    a = len(mech.actuated)
    if q is None:
        if mech.configs:
            return np.array(mech.configs[next(iter(mech.configs))], dtype=float)
        q = np.zeros(a)
    if isinstance(q, str):
        return np.array(mech.config(q), dtype=float)
    from .._validate import as_float_array, check_finite

    v = check_finite(as_float_array(q, "q"), "q")
    if v.shape == (mech.n,):
        return v.copy()
    if v.shape != (a,):
        raise ArgumentError(f"q: expected the {a} actuated joint values, all {mech.n} joint values, or a configuration"
                            f" name of {mech.name}, got shape {v.shape}")
    sol = solve_fk(mech, v)
    if not sol.success:
        raise ArgumentError(f"q: {mech.name} does not assemble at the actuated values {v.tolist()}: {sol.reason}")
    return np.array(sol.q, dtype=float)


def _wrapped_distance(types: str, a, b) -> float:
    d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    revolute = np.array([t == "R" for t in types])
    d[revolute] = (d[revolute] + np.pi) % (2 * np.pi) - np.pi
    return float(np.linalg.norm(d))


class MechanismSession:
    """The page of one mechanism; ``q`` (all joints) is its configuration, ``readout`` the last singularity report."""

    def __init__(self, server, mech, q=None, degrees: bool = True):
        self.server, self.mech = server, mech
        self.q = mechanism_q(mech, q)
        self.act = list(mech.actuated)
        self.readout = None
        self.position = None
        self.modes, self._modes_qa = None, None
        self._lock = threading.RLock()
        self._syncing = False
        self.worker, self.modes_worker = Worker(), Worker("kinedyn-view-modes")
        self.worker.on_error = self.modes_worker.on_error = self._show_error
        legs = mech.split(self.q)
        from ._geometry import arm_geometry

        self.size = size = max(arm_geometry(leg.chain, ql).size() for leg, ql in zip(mech.legs, legs))
        self.legs = []
        for k, (leg, ql) in enumerate(zip(mech.legs, legs)):
            colors = [ACTUATED if i in leg.actuated else PASSIVE for i in range(leg.n)]
            self.legs.append(ArmScene(server, leg.chain, ql, prefix=f"/legs/{k}", floor=(k == 0), frames=False,
                                      size=size, joint_colors=colors))
        scene = server.scene
        self.platform_ball = scene.add_icosphere("/platform/point", radius=0.05 * size, color=(46, 111, 208))
        self.platform_frame = scene.add_frame("/platform/frame", axes_length=0.15 * size, axes_radius=0.007 * size,
                                              visible=mech.platform == "rigid")
        self.platform_edges = scene.add_line_segments("/platform/edges", np.zeros((1, 2, 3)), (46, 111, 208),
                                                      thickness=0.02 * size, visible=False)
        self.arrows = None
        pts = np.concatenate([arm_geometry(leg.chain, ql).polyline[0] for leg, ql in zip(mech.legs, legs)])
        aim_camera(server, pts.min(axis=0), pts.max(axis=0))
        self._build_gui(degrees)

    def _build_gui(self, degrees: bool) -> None:
        gui, mech = self.server.gui, self.mech
        gui.add_html(para(f"{mech.name}: {len(mech.legs)} legs, {mech.n} joints, {len(self.act)} actuated, "
                          f"{mech.dof} DOF ({'planar' if mech.planar else 'spatial'}, {mech.platform} platform)"))
        self.status = gui.add_html("")
        with gui.add_folder("Actuated joints"):
            self.degrees = gui.add_checkbox("degrees", initial_value=bool(degrees))
            self.sliders = []
            lim = mech.qlim
            for j in self.act:
                revolute = mech.joint_types[j] != "P"   # an angle (revolute or helical)
                lo, hi = lim[:, j]
                default = np.pi if revolute else self.size
                lo = float(lo) if np.isfinite(lo) else -default
                hi = float(hi) if np.isfinite(hi) else default
                s = gui.add_slider(mech.joint_names[j][:24], min=lo, max=hi, step=1e-3, initial_value=float(self.q[j]))
                s.on_update(lambda _e: self._slider_moved())
                self.sliders.append((s, j, lo, hi, revolute))
            self._set_units()
            self.degrees.on_update(lambda _e: self._set_units())
        if mech.configs:
            with gui.add_folder("Configurations"):
                for name in mech.configs:
                    b = gui.add_button(name)
                    b.on_click(lambda _e, name=name: self.set_q(name))
        with gui.add_folder("Assembly mode"):
            self.mode_panel = gui.add_html("")
            self.next_mode = gui.add_button("next assembly mode", hint="Same actuated joints, another assembly")
            self.next_mode.on_click(lambda _e: self.switch_mode())
        with gui.add_folder("Read-outs"):
            self.panel = gui.add_html("")

    # -- sliders -----------------------------------------------------------------------------------------------
    def _factor(self, revolute: bool) -> float:
        return 180.0 / np.pi if revolute and self.degrees.value else 1.0

    def _set_units(self) -> None:
        self._syncing = True
        try:
            for s, j, lo, hi, revolute in self.sliders:
                f = self._factor(revolute)
                s.min, s.max = lo * f, hi * f
                s.step = 0.1 if f != 1.0 else 1e-3
                s.value = _on_step(float(np.clip(self.q[j] * f, lo * f, hi * f)), s.step)
        finally:
            self._syncing = False

    def _slider_values(self) -> np.ndarray:
        return np.array([float(s.value) / self._factor(rev) for s, _j, _lo, _hi, rev in self.sliders])

    def _slider_moved(self) -> None:
        if self._syncing:
            return
        qa = self._slider_values()
        self.worker.submit(lambda: self._solve(qa))

    def set_actuated(self, qa) -> None:
        """Move the actuated joints to ``qa`` (a,): the platform follows by the position solution."""
        qa = np.asarray(qa, dtype=float).reshape(len(self.act))
        self.worker.submit(lambda: self._solve(qa))

    def set_q(self, q) -> None:
        """Go to a closed configuration (a name, all joints, or the actuated ones)."""
        q = mechanism_q(self.mech, q)
        with self._lock:
            self.q = q
        self.worker.submit(self._refresh)

    def idle(self, timeout: float = 30.0) -> bool:
        return self.worker.idle(timeout) and self.modes_worker.idle(timeout) and self.worker.idle(timeout)

    # -- solving -------------------------------------------------------------------------------------------------
    def _solve(self, qa) -> None:
        with self._lock:
            q0 = self.q.copy()
        sol = solve_fk(self.mech, qa, q0=q0)
        self.position = sol
        if sol.success:
            with self._lock:
                self.q = np.array(sol.q, dtype=float)
        self._refresh(moved=sol)

    def _refresh(self, moved=None) -> None:
        with self._lock:
            q = self.q.copy()
        rep = singularity(self.mech, q)
        legs = self.mech.split(q)
        tips = []
        with self.server.atomic():
            for scene, ql in zip(self.legs, legs):
                scene.update(ql)
                tips.append(kinematics.fk(scene.robot, ql)[:3, 3])
        pose = platform_pose(self.mech, q)
        self._draw_platform(pose, np.array(tips), rep)
        self.readout = rep
        self.panel.content = self._panel_html(pose, rep, moved)
        if moved is None or moved.success:
            self._sync_sliders(q)
        self._ask_modes(q)

    def _sync_sliders(self, q) -> None:
        self._syncing = True
        try:
            for s, j, lo, hi, rev in self.sliders:
                f = self._factor(rev)
                v = float(np.clip(q[j] * f, lo * f, hi * f))
                if abs(float(s.value) - v) > 0.5 * s.step:
                    s.value = _on_step(v, s.step)
        finally:
            self._syncing = False

    def _draw_platform(self, pose, tips, rep) -> None:
        with self.server.atomic():
            from .view_scene import wxyz_of

            self.platform_ball.position = pose[:3, 3]
            self.platform_frame.position, self.platform_frame.wxyz = pose[:3, 3], wxyz_of(pose[:3, :3])
            if self.mech.platform == "rigid" and len(tips) > 1:
                ring = np.stack([tips, np.roll(tips, -1, axis=0)], axis=1)
                self.platform_edges.points, self.platform_edges.visible = ring, True
            arrows = self._motion_arrows(pose[:3, 3], rep)
            if self.arrows is not None:
                self.arrows.visible = False
            if arrows is not None:
                pts, colors = arrows
                if self.arrows is None:
                    self.arrows = self.server.scene.add_arrows("/platform/motions", pts, colors,
                                                               shaft_radius=0.012 * self.size,
                                                               head_radius=0.03 * self.size,
                                                               head_length=0.06 * self.size)
                else:
                    self.arrows.points, self.arrows.colors, self.arrows.visible = pts, colors, True

    def _motion_arrows(self, centre, rep):
        """Arrows for the uncontrolled (parallel) and lost (serial) platform twists: their linear parts."""
        names = list(rep.twist_names)
        pts, colors = [], []
        L = 0.3 * self.size
        for basis, color in ((rep.uncontrolled, LOST_LINEAR), (rep.lost, LOST_ANGULAR)):
            for u in np.asarray(basis).T:
                v = np.zeros(3)
                for c, name in zip(u, names):
                    if name in ("vx", "vy", "vz"):
                        v["xyz".index(name[1])] = c
                if np.linalg.norm(v) < 1e-9:
                    continue
                v /= np.linalg.norm(v)
                for sgn in (1.0, -1.0):
                    pts.append([centre, centre + sgn * L * v])
                    colors.append(color)
        if not pts:
            return None
        return np.array(pts, dtype=np.float32), np.array(colors, dtype=np.uint8)

    # -- assembly modes --------------------------------------------------------------------------------------------
    def _ask_modes(self, q) -> None:
        qa = q[self.act].copy()
        if self._modes_qa is not None and np.allclose(self._modes_qa, qa, atol=1e-12, rtol=0):
            self.mode_panel.content = self._mode_html(q)
            return
        self._wanted_qa = qa
        self.mode_panel.content = para("assembly modes: searching ...", "kd-mode")

        def job():
            time.sleep(MODES_DELAY)
            if not np.array_equal(self._wanted_qa, qa):
                return  # the sliders moved on; a later job searches
            modes = assembly_modes(self.mech, qa, starts=8, seed=0, q0=q)
            self.modes, self._modes_qa = modes, qa
            with self._lock:
                current = self.q.copy()
            if np.allclose(current[self.act], qa, atol=1e-12, rtol=0):
                self.mode_panel.content = self._mode_html(current)

        self.modes_worker.submit(job)

    def mode_index(self, q=None):
        """The index of the current (or ``q``'s) assembly mode among ``self.modes``, or None."""
        q = self.q if q is None else q
        if self.modes is None or not len(self.modes):
            return None
        d = [_wrapped_distance(self.mech.joint_types, s.q, q) for s in self.modes.solutions]
        i = int(np.argmin(d))
        return i if d[i] < 1e-5 * max(1.0, self.mech.scale) + 1e-6 else None

    def _mode_html(self, q) -> str:
        if self.modes is None:
            return ""
        i = self.mode_index(q)
        names = self.mech.coordinate_names
        rows = []
        for k, s in enumerate(self.modes.solutions):
            where = ", ".join(f"{n} {c:.3g}" for n, c in zip(names, s.coordinates))
            rows.append(para(f"{'▶ ' if k == i else ''}mode {k + 1}: platform at {where}",
                             "kd-mode-row" + (" kd-mode-current" if k == i else ""), GREEN if k == i else None))
        head = (f"assembly mode {i + 1} of {len(self.modes)}" if i is not None
                else f"{len(self.modes)} assembly modes found; the one shown is not among them")
        return para(head, "kd-mode") + "".join(rows)

    def switch_mode(self) -> None:
        """Go to the next assembly mode found for the current actuated joint values."""
        def job():
            with self._lock:
                q = self.q.copy()
            qa = q[self.act]
            modes = self.modes if self._modes_qa is not None and np.allclose(self._modes_qa, qa) else \
                assembly_modes(self.mech, qa, starts=8, seed=0, q0=q)
            self.modes, self._modes_qa = modes, qa.copy()
            if len(modes) < 2:
                return
            i = self.mode_index(q)
            nxt = modes.solutions[0 if i is None else (i + 1) % len(modes)]
            with self._lock:
                self.q = np.array(nxt.q, dtype=float)
            self._refresh()

        self.worker.submit(job)

    # -- panel ------------------------------------------------------------------------------------------------------
    def _panel_html(self, pose, rep, moved) -> str:
        parts = []
        if moved is not None and not moved.success:
            parts.append(para(f"cannot assemble at these actuated values: {moved.reason}", "kd-position", RED))
        kind = rep.kind
        near = [name for name, ic in (("parallel", rep.inverse_condition_A), ("serial", rep.inverse_condition_B))
                if ic < NEAR and not getattr(rep, name)]
        color = RED if kind != "regular" else ORANGE if near else GREEN
        head = {"regular": "regular", "serial": "SERIAL SINGULARITY", "parallel": "PARALLEL SINGULARITY",
                "both": "SERIAL AND PARALLEL SINGULARITY"}[kind]
        if near and kind == "regular":
            head = "approaching a " + " and a ".join(near) + " singularity"
        parts.append(f'<div class="kd-headline" style="font-weight:700;font-size:14px;color:{color};margin:4px 0">'
                     f'{esc(head)}</div>')
        bars = (bar("A", rep.inverse_condition_A, f"{rep.inverse_condition_A:.3g}",
                    RED if rep.parallel else ORANGE if rep.inverse_condition_A < NEAR else GREEN, "kd-cond-A")
                + bar("B", rep.inverse_condition_B, f"{rep.inverse_condition_B:.3g}",
                      RED if rep.serial else ORANGE if rep.inverse_condition_B < NEAR else GREEN, "kd-cond-B"))
        bars += para("inverse condition numbers: A (parallel: the platform gains a motion), B (serial: it loses one);"
                     " 0 at the singularity", color="#666")
        parts.append(section("singularities (Gosselin-Angeles)", bars, "kd-conditions"))
        parts.append(section("report", para(rep.explain(), "kd-explain"), "kd-singularity"))
        coords = ", ".join(f"{n} {c:.4g}" for n, c in zip(self.mech.coordinate_names,
                                                         self.mech.coordinates(pose)))
        parts.append(section("platform", para(coords, "kd-platform"), "kd-platform-section"))
        return "".join(parts)

    def _show_error(self, err) -> None:
        self.status.content = para(f"error: {type(err).__name__}: {err}", "kd-error", RED)

    # -- life ----------------------------------------------------------------------------------------------------
    def start(self) -> None:
        self._refresh()

    def close(self) -> None:
        self.worker.stop()
        self.modes_worker.stop()
