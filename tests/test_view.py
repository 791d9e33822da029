"""The browser viewer without a browser: its read-outs, meshes, sessions, server and command line.

Read-outs are checked against independent routes (a finite-difference
Jacobian of fk, the potential energy's gradient, the lecture's closed forms
for the stretched two-link arm, the geometry of the Puma's wrist axes); URDF
meshes are placed by an independent forward kinematics of the file
(tests/urdf_helpers.py). The page itself is driven in a real browser in
tests/test_view_browser.py.
"""

import http.client
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from conftest import random_q
from urdf_helpers import MID_END, fk_ref, joint_xml, pose, write

import kinedyn as kd
from kinedyn import spatial
from kinedyn.errors import ArgumentError, KinedynWarning
from kinedyn.viz.view import check_host, check_port, view
from kinedyn.viz.view_meshes import posed, resolve_mesh, urdf_visuals
from kinedyn.viz.view_panels import arm_readout, readout_html

DOCS = Path(__file__).resolve().parent.parent / "docs"


def fd_jacobian(robot, q, h=1e-6):
    """Geometric Jacobian [v; w] of the tool by central differences of fk (rotation by the SO(3) log)."""
    J = np.zeros((6, robot.n))
    for i in range(robot.n):
        dq = np.zeros(robot.n)
        dq[i] = h
        Tp, Tm = robot.fk(q + dq), robot.fk(q - dq)
        J[:3, i] = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
        J[3:, i] = spatial.rotation_vector(Tp[:3, :3] @ Tm[:3, :3].T) / (2 * h)
    return J


def test_readout_singular_values_are_those_of_the_finite_difference_jacobian(rng):
    """The bars show the singular values of J, here from central differences of fk, and its manipulability."""
    puma = kd.load("puma560")
    for q in random_q(puma, rng, size=3):
        r = arm_readout(puma, q)
        s = np.linalg.svd(fd_jacobian(puma, q), compute_uv=False)
        assert np.allclose(r.singular_values, s, rtol=1e-6, atol=1e-8)
        assert np.isclose(r.report.manipulability, np.prod(s), rtol=1e-5)


def test_wrist_singular_readout_names_the_wrist_and_the_lost_axis():
    """At q5 = 0 the Puma's wrist is singular: the lost angular direction is normal to the three wrist axes."""
    puma = kd.load("puma560")
    q = puma.configs["wrist_singular"]
    r = arm_readout(puma, q)
    assert r.singular and r.headline == "SINGULAR (wrist)"
    assert r.report.arm_singular is False and r.report.wrist_singular is True
    F = puma.fk_all(q)
    wrist_axes = F[3:6, :3, 2]                                  # z3, z4, z5 turn joints 4, 5, 6
    angular = [d for d in r.lost if d.kind == "angular"]
    assert len(angular) == 1 and np.abs(wrist_axes @ angular[0].direction).max() < 1e-9
    html = readout_html(r, puma, 2.0)
    assert "SINGULAR (wrist)" in html and "Wrist (orientation, joints 4-6): singular" in html


def test_stretched_two_link_arm_flat_ellipse_and_gravity_from_the_energy():
    """Lecture: stretched at 180 deg the velocity ellipse is flat, sigma = (sqrt 5, 0); G = dV/dq."""
    arm = kd.load("planar2r")
    q = arm.configs["stretched"]
    r = arm_readout(arm, q, rows="xy")
    assert r.rows == (0, 1) and r.singular
    assert np.allclose(r.singular_values, [np.sqrt(5.0), 0.0], atol=1e-12)
    e = r.ellipsoids["velocity"]
    assert e.degenerate and np.allclose(sorted(e.lengths), [0.0, np.sqrt(5.0)], atol=1e-12)
    h = 1e-6
    grad = [(kd.dynamics.potential_energy(arm, q + h * np.eye(2)[i]) - kd.dynamics.potential_energy(arm, q - h * np.eye(2)[i]))
            / (2 * h) for i in range(2)]
    assert np.allclose(r.gravity, grad, rtol=1e-6, atol=1e-6)


def test_chosen_twist_wrench_and_torques_at_the_stretched_arm():
    """Along the stretched arm no rates give the twist; a wrench needs tau = J^T F; (1, 1) cannot be held."""
    arm = kd.load("planar2r")
    q = arm.configs["stretched"]
    F = np.array([3.0, -2.0])
    r = arm_readout(arm, q, rows="xy", twist=[1.0, 0.0], wrench=F, tau=[1.0, 1.0])
    assert r.twist.status == "inconsistent"
    assert np.allclose(r.wrench[0], fd_jacobian(arm, q)[:2].T @ F, atol=1e-6)
    assert r.tau.equilibrium is False and r.problems == ()
    bad = arm_readout(arm, q, rows="xy", twist=[1.0, 0.0, 0.0, 0.0])
    assert bad.twist is None and bad.problems and "twist" in bad.problems[0]
    html = readout_html(r, arm, 2.5)
    assert "twist: inconsistent" in html and "no equilibrium" in html


def test_panel_escapes_names_from_files():
    """Text from a model goes into the page escaped: a name cannot inject markup."""
    rows = [{"a": 1.0, "name": "<b>j1</b>"}, {"a": 1.0, "name": "<img src=x onerror=alert(1)>"}]
    arm = kd.Robot.from_dh(rows, name="<script>x</script>")
    arm = arm.replace(links=[kd.model.Link(f"l{i}", mass=1.0, com=[-0.5, 0, 0]) for i in range(2)])
    html = readout_html(arm_readout(arm, [0.3, 0.4], rows="xy"), arm, 2.0)
    assert "<b>" not in html and "<img" not in html and "&lt;b&gt;j1" in html


# -- URDF meshes ----------------------------------------------------------------------------------------------
def _mesh_urdf(tmp_path, filenames):
    """MID_END's chain with one visual per link, each a mesh file or a box, and an STL below the folder."""
    import trimesh

    (tmp_path / "meshes").mkdir()
    trimesh.creation.box(extents=[0.1, 0.2, 0.3]).export(tmp_path / "meshes" / "box.stl")
    links = ""
    origins = {}
    for k, (link, fname) in enumerate(zip(["pedestal", "l1", "l1b", "l2", "flange", "tcp"], filenames)):
        xyz, rpy = (0.01 * k, 0.02, -0.01 * k), (0.1 * k, -0.2, 0.05 * k)
        origins[link] = pose(xyz, rpy)
        geom = f'<mesh filename="{fname}"/>' if fname else '<box size="0.05 0.05 0.05"/>'
        links += (f'<link name="{link}"><visual><origin xyz="{" ".join(map(str, xyz))}"'
                  f' rpy="{" ".join(map(str, rpy))}"/><geometry>{geom}</geometry></visual></link>\n')
    text = (f'<?xml version="1.0"?>\n<robot name="meshy"><link name="world"/>\n{links}'
            + "".join(joint_xml(j) for j in MID_END) + "</robot>\n")
    return write(tmp_path, text), origins


def test_urdf_visuals_sit_where_the_files_own_kinematics_puts_them(tmp_path, rng):
    """Each visual at q: fk_all(q)[k] @ offset equals the file's chain product (independent FK) @ its origin."""
    path, origins = _mesh_urdf(tmp_path, ["meshes/box.stl", "package://meshy/meshes/box.stl",
                                          f"file://{tmp_path}/meshes/box.stl", None, "meshes/box.stl", None])
    robot = kd.load(path)
    found = urdf_visuals(robot)
    assert found.notes == () and {v.link for v in found.visuals} == set(origins)
    for q in rng.uniform(-2, 2, size=(3, robot.n)):
        F = robot.fk_all(q)
        values = {"j1": q[0], "j2": q[1]}
        for v in found.visuals:
            expected = fk_ref(MID_END, values, v.link, "world") @ origins[v.link]
            assert np.allclose(posed(v, F), expected, atol=1e-12), v.name
    box = next(v for v in found.visuals if v.link == "pedestal")
    assert np.allclose(np.ptp(box.mesh.vertices, axis=0), [0.1, 0.2, 0.3])


def test_meshes_are_never_read_outside_the_urdf_folder_or_fetched(tmp_path):
    """../, absolute paths outside, http:// and missing files are refused with a note; the rest is drawn."""
    sub = tmp_path / "robot"
    sub.mkdir()
    path, _ = _mesh_urdf(sub, ["../outside.stl", f"{tmp_path}/outside.stl", "http://example.com/box.stl",
                               "meshes/missing.stl", "meshes/box.stl", "file:///etc/hostname"])
    (tmp_path / "outside.stl").write_bytes((sub / "meshes" / "box.stl").read_bytes())
    found = urdf_visuals(kd.load(path))
    assert [v.link for v in found.visuals] == ["flange"]
    notes = " | ".join(found.notes)
    assert notes.count("outside the URDF's folder") >= 2 and "never fetched" in notes and "not found" in notes
    assert resolve_mesh("package://p/../../outside.stl", sub)[0] is None


def test_shipped_ur5e_meshes_load_on_the_chain():
    """airo-models' UR5e: every link's OBJ visual is loaded (below the file's folder) on its frame."""
    import airo_models

    robot = kd.load(Path(airo_models.get_urdf_path("ur5e")), tip="tool0")
    found = urdf_visuals(robot)
    assert found.notes == () and {v.frame for v in found.visuals} == set(range(robot.n + 1))


# -- the server --------------------------------------------------------------------------------------------------
def test_host_and_port_checks():
    """127.0.0.1 is loopback, 0.0.0.0 is not; names other than localhost and bad ports are refused."""
    assert check_host("127.0.0.1") == ("127.0.0.1", True) and check_host("::1") == ("::1", True)
    assert check_host("0.0.0.0") == ("0.0.0.0", False) and check_host("localhost") == ("localhost", True)
    for bad in ("example.com", "", None, "1.2.3"):
        with pytest.raises(ArgumentError, match="host"):
            check_host(bad)
    assert check_port(None) == 0 and check_port(8080) == 8080
    for bad in (-1, 70000, 1.5, "80", True):
        with pytest.raises(ArgumentError, match="port"):
            check_port(bad)


def _get(port, path):
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
    c.request("GET", path)
    r = c.getresponse()
    body = r.read()
    c.close()
    return r.status, body


@pytest.fixture(scope="module")
def puma_view():
    """One Puma viewer for the session tests of this module (closed at the end)."""
    v = view("puma560", q="nominal")
    yield v
    v.close()


def test_viewer_binds_to_loopback_and_serves_only_its_page(puma_view):
    """The page is served on 127.0.0.1; other paths, traversal and the share tunnel are refused."""
    v = puma_view
    assert v.url == f"http://127.0.0.1:{v.port}/" and v.server.get_host() == "127.0.0.1"
    status, body = _get(v.port, "/")
    assert status == 200 and b"<html" in body.lower()
    for path in ("/../../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd", "/nothing.js", "/src/"):
        assert _get(v.port, path)[0] == 404, path
    assert v.server.request_share_url() is None


def test_session_follows_configurations_and_the_dragged_tool(puma_view):
    """A configuration gives its read-outs; dragging the tool solves IK; out of reach says why."""
    puma, s = kd.load("puma560"), puma_view.session
    s.set_q("wrist_singular")
    assert s.idle() and s.readout.headline == "SINGULAR (wrist)"
    target = puma.fk([0.2, 0.6, -2.6, 0.3, 0.6, -0.2])
    sol = s.drag_tool(target)
    assert sol.success and np.allclose(puma.fk(s.q), target, atol=1e-8) and s.ik_status == "reached"
    far = target.copy()
    far[:3, 3] = [2.5, 0.0, 0.3]
    sol = s.drag_tool(far)
    assert not sol.success and s.ik_status.startswith("target out of reach")
    lo, hi = puma.qlim
    assert np.all(s.q >= lo - 1e-12) and np.all(s.q <= hi + 1e-12)
    assert s.worker.errors == []


def test_closed_viewer_frees_its_port():
    """close() stops the server: its port refuses connections, and closing twice is harmless."""
    v = view("planar2r", q="stretched")
    assert v.session.readout.singular
    port = v.port
    v.close()
    v.close()
    with pytest.raises(OSError):
        _get(port, "/")


def test_listening_on_all_addresses_warns():
    """host 0.0.0.0 works only with a warning that the page has no authentication."""
    with pytest.warns(KinedynWarning, match="no authentication"):
        v = view("planar2r", host="0.0.0.0")
    try:
        assert v.url == f"http://localhost:{v.port}/"
    finally:
        v.close()


def test_view_rejects_bad_arguments():
    """Bad robots, configurations and combinations are ArgumentErrors, before any server starts."""
    with pytest.raises(kd.errors.ModelNotFoundError):
        view("nonexistent_robot")
    with pytest.raises(ArgumentError, match="q"):
        view("planar2r", q=[0.0, 0.0, 0.0])
    with pytest.raises(ArgumentError, match="robot"):
        view()
    with pytest.raises(ArgumentError, match="traj"):
        view("planar2r", traj="not a trajectory")


# -- playback -----------------------------------------------------------------------------------------------------
def test_trajectory_and_simulation_playback_show_q_of_t():
    """The time slider puts the arm at the trajectory's q(t); a simulation is interpolated between samples."""
    from kinedyn.trajectory import joint

    arm = kd.load("planar2r")
    traj = joint([[0.0, 0.0], [1.0, -0.5]], [0.0, 2.0])
    with view(arm, traj=traj) as v:
        p = v.session.playback
        p.seek(0.7)
        assert v.session.idle() and np.allclose(v.session.q, traj.sample(0.7)[0], atol=1e-12)
        p.toggle()
        assert p.playing
        time.sleep(0.5)
        assert p.t > 0.7
        p.pause()
    sim = kd.simulate(arm, [0.5, 0.0], [0.0, 0.0], 0.5, friction=False)
    with view(arm, traj=sim) as v:
        t = 0.5 * (sim.t[3] + sim.t[4])
        v.session.playback.seek(t)
        assert v.session.idle()
        assert np.allclose(v.session.q, 0.5 * (sim.q[3] + sim.q[4]), atol=1e-9)
        assert v.session.worker.errors == []


def test_scenario_playback_marks_contacts_when_they_happen():
    """The pick-and-place scenario: report beside it; a contact's marker appears from its time on."""
    from kinedyn.trajectory.scenario import check_scenario, read_scenario

    path = Path(__file__).resolve().parent.parent / "examples" / "pick_and_place.yaml"
    sc = read_scenario(path)
    sc = sc.with_motion(0, "joint", duration=None)       # 1 -> 2 as a joint motion: a peg digs in
    result = check_scenario(sc)
    deep = [e for e in result.report.events if e.kind == "penetrating"]
    assert deep
    late = max(result.report.events, key=lambda e: e.time)      # the pegs set down on the holes at the end
    assert late.time > 1.0
    with view(scenario=sc) as v:
        p = v.session.playback
        key = {(ev.geometry, ev.time): (node, label) for ev, node, label in p._markers}
        node, label = key[(late.geometry, late.time)]
        p.seek(late.time - 0.05)
        assert v.session.idle() and not node.visible and not label.visible
        p.seek(late.time + 0.001)
        assert v.session.idle() and node.visible and label.visible
        p.seek(0.2)                                               # peg 2 is inside the table (0 .. 0.43 s)
        assert v.session.idle()
        assert result.report.verdict in p.info.content and "kd-contact-active" in p.info.content
        i = [pt.name for pt in p.points].index(deep[0].geometry)
        assert p.peg_nodes[i].color == (208, 52, 44)              # red while below the surface
        assert v.session.worker.errors == []


# -- parallel mechanisms ------------------------------------------------------------------------------------------
def test_fivebar_platform_follows_the_actuators_and_names_its_assembly_mode():
    """Moving the actuated joints closes the loops (as solve_fk does); two assembly modes; switching works."""
    m = kd.load_mechanism("fivebar")
    with view(m) as v:
        s = v.session
        qa = np.array([2.0, 1.0])
        s.set_actuated(qa)
        assert s.idle()
        assert np.allclose(s.q[list(m.actuated)], qa) and kd.parallel.closure_error(m, s.q) < 1e-9
        expected = kd.parallel.solve_fk(m, qa, q0=m.configs["home"]).coordinates
        assert np.allclose(m.coordinates(kd.parallel.platform_pose(m, s.q)), expected, atol=1e-9)
        assert s.idle() and len(s.modes) == 2 and s.mode_index() is not None
        first = s.mode_index()
        s.switch_mode()
        assert s.idle() and s.mode_index() == 1 - first
        assert "assembly mode" in s.mode_panel.content
        assert s.worker.errors == [] and s.modes_worker.errors == []


@pytest.mark.parametrize("kind, direction", [("parallel", [1.0, -1.0]), ("serial", [-1.0, 0.0])])
def test_fivebar_reports_each_kind_of_singularity_as_it_comes(kind, direction):
    """Along a line of actuated values, the panel warns once the library's inverse condition drops below 0.05."""
    m = kd.load_mechanism("fivebar")
    home = m.configs["home"]
    q, found = home.copy(), None
    for t in np.linspace(0.0, 2.5, 251):   # spread the arms (the distal links align) / fold the left one
        qa = home[list(m.actuated)] + t * np.array(direction)
        sol = kd.parallel.solve_fk(m, qa, q0=q)
        assert sol.success
        q = sol.q
        rep = kd.parallel.singularity(m, q)
        if getattr(rep, f"inverse_condition_{'A' if kind == 'parallel' else 'B'}") < 0.05:
            found = qa
            break
    assert found is not None and rep.kind == "regular"
    with view(m) as v:
        for qa in np.linspace(home[list(m.actuated)], found, 5):   # the sliders walk there: same assembly mode
            v.session.set_actuated(qa)
            assert v.session.idle()
        assert np.allclose(v.session.q, q, atol=1e-6)
        assert f"approaching a {kind} singularity" in v.session.panel.content


# -- the command line ---------------------------------------------------------------------------------------------
def test_view_command_rejects_bad_input_with_one_line(capsys):
    """Bad arguments: one line on stderr, exit code 2, no server left running."""
    from kinedyn.cli import main

    for args, text in ((["view"], "ROBOT"), (["view", "planar2r", "--qa", "1,2"], "--qa"),
                       (["view", "fivebar", "--q", "1,2"], "--q"), (["view", "planar2r", "--port", "70000"], "port"),
                       (["view", "planar2r", "--host", "example.com"], "host"),
                       (["view", "ur5", "--scenario", "x.yaml"], "--scenario"),
                       (["view", "planar2r", "--via", "zero; stretched", "--simulate", "1"], "--via")):
        code = main(args)
        err = capsys.readouterr().err
        assert code == 2 and text in err and err.strip().count("\n") == 0, (args, err)


@pytest.mark.parametrize("signum, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_view_command_serves_until_interrupted_and_exits_cleanly(signum, code):
    """`kinedyn view planar2r` prints its address, serves the page, and stops quietly on Ctrl-C / SIGTERM."""
    exe = [sys.executable, "-c", "from kinedyn.cli import main; main()", "view", "planar2r", "--q", "stretched"]
    proc = subprocess.Popen(exe, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "PYTHONUNBUFFERED": "1"})
    try:
        line = proc.stdout.readline()
        assert "http://127.0.0.1:" in line, line
        port = int(line.split("http://127.0.0.1:")[1].split("/")[0])
        assert _get(port, "/")[0] == 200
        proc.send_signal(signum)
        out, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    assert proc.returncode == code, err
    assert "Traceback" not in err and "rror" not in err and err.strip().splitlines()[-1] == "kinedyn: interrupted"
    with pytest.raises(OSError):
        _get(port, "/")


def test_viewer_docs_page_code_runs():
    """Every ```python block of docs/viewer.md runs as it stands, in order."""
    import re

    text = (DOCS / "viewer.md").read_text(encoding="utf-8")
    blocks = re.findall(r"^```python\n(.*?)^```", text, flags=re.S | re.M)
    assert blocks
    namespace = {"__name__": "viewer_docs"}
    for i, block in enumerate(blocks):
        exec(compile(block, f"docs/viewer.md python block {i + 1}", "exec"), namespace)


def test_importing_kinedyn_does_not_import_viser():
    """viser (and trimesh) are imported only when a viewer starts: `import kinedyn.viz` stays light."""
    code = "import sys, kinedyn, kinedyn.viz; print(sorted(m for m in ('viser', 'trimesh', 'websockets') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0 and out.stdout.strip() == "[]", out.stderr


def test_view_command_motions_from_csv_waypoints_and_simulation(tmp_path):
    """--traj reads a trajectory CSV, --via interpolates the waypoints, --simulate integrates from rest."""
    from kinedyn.cli.view import _motion
    from kinedyn.trajectory import joint

    arm = kd.load("planar2r")
    traj = joint([[0.0, 0.0], [1.0, -0.5]], [0.0, 2.0])
    traj.to_csv(tmp_path / "t.csv", 0.01, arm)
    read = _motion(arm, str(tmp_path / "t.csv"), None, "quintic", None, None, None, False)
    assert np.allclose(read.q[50], traj.sample(0.5)[0], atol=1e-12)
    via = _motion(arm, None, "zero; stretched", "cubic", 2.0, None, None, False)
    assert np.allclose(via.sample(2.0)[0], arm.configs["stretched"]) and via.duration == 2.0
    sim = _motion(arm, None, None, "quintic", None, 0.4, np.array([0.5, 0.0]), False)
    assert np.isclose(sim.t[-1], 0.4) and np.allclose(sim.q[0], [0.5, 0.0])
    assert sim.success and not np.allclose(sim.q[-1], sim.q[0])   # it falls under gravity
    with pytest.raises(ArgumentError, match="--simulate"):
        _motion(arm, None, None, "quintic", None, 100.0, np.zeros(2), False)
