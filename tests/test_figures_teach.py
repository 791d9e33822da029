"""Figures that teach: what the 2R, Puma IK, pick-and-place, trajectory and five-bar figures show (structure, not pixels)."""

import itertools
import re
from pathlib import Path

import numpy as np
import pytest
import yaml
from conftest import past_the_limits

import kinedyn as kd
import kinedyn.viz as viz
from kinedyn.trajectory import joint
from kinedyn.viz import _draw

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(autouse=True)
def _close_figures():
    """Figures that pyplot manages (when another module imported it) are released after each test."""
    yield
    viz._backend.close("all")


@pytest.fixture(scope="module")
def pick_and_place():
    """The lecture's scenario checked with the 1->2 lift as a joint motion and as a translation."""
    from kinedyn.trajectory.lecture import PICK_AND_PLACE
    from kinedyn.trajectory.scenario import check_scenario, parse_scenario

    sc = parse_scenario(yaml.safe_load(PICK_AND_PLACE), "pick_and_place.yaml")
    return {m: check_scenario(sc.with_motion(0, m, duration=None)) for m in ("joint", "translate")}


def _lost_annotations(ax, color):
    return [a for a in ax.texts if getattr(a, "arrow_patch", None) is not None
            and np.allclose(a.arrow_patch.get_edgecolor()[:3], _hex(color))]


def _hex(color):
    from matplotlib.colors import to_rgb

    return to_rgb(color)


def test_2r_singular_figure_arrow_off_the_link_open_strip_common_scale():
    """Stretched 2R (l1 = l2 = 1): J = [[0, 0], [2, 1]], s = (sqrt 5, 0); lost vx drawn beside the link, force strip open."""
    p = viz.plot_arm("planar2r", "stretched", ellipsoids=True)
    ax = p.figure.axes[0]
    vel, force = p.ellipsoids
    size = 2.0                                                       # the stick figure spans x = 0..2 m
    assert vel.scale == force.scale == pytest.approx(0.3 * size / np.sqrt(5.0))   # one scale: sqrt 5 -> 30 %
    labels = p.figure.legends[0].get_texts()
    assert any(f"{vel.scale:.3g} m of the figure" in t.get_text() and "both ellipses" in t.get_text() for t in labels)
    # the lost direction (x) is drawn parallel to the link, clear of it (the link is the segment y = 0, x in [0, 2])
    (arrow,) = _lost_annotations(ax, _draw.LOST_LINEAR)
    (x0, y0), (x1, y1) = arrow.xyann, arrow.xy
    assert y0 == pytest.approx(y1) and abs(x1 - x0) > 0.3 and abs(y0) >= 0.1 * size
    # the tool is marked at fk
    (tool,) = [c for c in ax.collections if c.get_label() == "tool"]
    np.testing.assert_allclose(tool.get_offsets()[0], kd.load("planar2r").fk("stretched")[:2, 3], atol=1e-12)
    # the force ellipse is an open strip along x: straight edges at y = +-scale / sqrt 5, no closed curve
    edges = [ln for ln in ax.get_lines() if str(ln.get_label()).startswith("force")]
    assert edges and "open" in edges[0].get_label()
    for line in ax.get_lines():
        x, y = line.get_data()
        if line.get_color() == _draw.FORCE and len(x) > 2:
            raise AssertionError("the unbounded force ellipse is drawn as a closed curve")
    strip = [ln for ln in ax.get_lines() if ln.get_color() == _draw.FORCE and len(ln.get_xdata()) == 2
             and np.ptp(ln.get_ydata()) == 0]
    ys = sorted({round(float(ln.get_ydata()[0]), 12) for ln in strip})
    np.testing.assert_allclose(ys, np.array([-1, 1]) * force.scale / np.sqrt(5.0), atol=1e-12)


def test_plot_arm_titles_name_the_robot():
    """A title passed without the robot's name gets it in front; the default names it too."""
    puma = kd.load("puma560")
    assert viz.plot_arm(puma, "nominal", title="eight").figure.axes[0].get_title().startswith("puma560: eight")
    assert viz.plot_arm(puma, "nominal").figure.axes[0].get_title().startswith("puma560")


def test_puma_ik_solutions_eight_labelled_panels():
    """One panel per branch: shoulder x elbow x wrist (2 x 2 x 2), each reaching the target (checked by fk)."""
    puma = kd.load("puma560")
    T = puma.fk(puma.configs["nominal"])
    p = viz.plot_ik_solutions(puma, T)
    assert len(p.figure.axes) == 8 and "puma560" in p.figure._suptitle.get_text()
    titles = [ax.get_title() for ax in p.figure.axes]
    wanted = {f"shoulder {s}, elbow {e}\nwrist {w}" for s, e, w in
              itertools.product(("left", "right"), ("up", "down"), ("flip", "no-flip"))}
    assert {"\n".join(t.splitlines()[:2]) for t in titles} == wanted
    with past_the_limits():    # some of the 8 branches are outside the Puma's limits
        for s in p.solutions:
            np.testing.assert_allclose(kd.kinematics.fk(puma, s.q), T, atol=1e-9)
        # flip pairs have the same links but frame 4 turned round: its z (joint 5's axis) reverses
        F = np.array([kd.kinematics.fk_all(puma, s.q)[4] for s in p.solutions])
    for a, b in zip(F[0::2], F[1::2]):
        assert a[:3, 2] @ b[:3, 2] == pytest.approx(-1.0, abs=1e-9)


def test_plot_ik_solutions_bad_input():
    """A pose of the wrong shape is named with the shapes it accepts."""
    with pytest.raises(kd.errors.ArgumentError, match=r"pose: expected a tool pose of shape \(4, 4\)"):
        viz.plot_ik_solutions("puma560", np.eye(3))


def test_pick_and_place_figure_zoom_depth_legends_obstacles(pick_and_place, tmp_path):
    """The joint lift: an inset on the table, the deepest depths written, legends outside, obstacles named, ur5 titled."""
    res = pick_and_place["joint"]
    rep = res.report
    fig = viz.plot_interference(rep, tmp_path / "pegs.png")
    heights, clearance = fig.axes
    (inset,) = heights.child_axes
    assert "ur5" in fig._suptitle.get_text()
    deepest = {}
    for e in rep.events:
        if e.kind == "penetrating" and e.depth > deepest.get(e.geometry, (0, None))[0]:
            deepest[e.geometry] = (e.depth, e.time_of_max_depth)
    texts = [t.get_text() for t in inset.texts]
    for name, (depth, t) in deepest.items():
        assert f"{name}: −{depth * 1e3:.3g} mm at {t:.2f} s" in texts
    assert "peg3: −16.3 mm" in " ".join(texts)                      # the lecture's number, as the report gives it
    zt = rep.samples.table_heights[0][1]
    lo, hi = inset.get_ylim()
    assert lo < zt - max(d for d, _ in deepest.values()) < zt < hi   # the zoom holds the table and the deepest peg
    fig.canvas.draw()
    for ax in (heights, clearance):
        box, leg = ax.get_window_extent(), ax.get_legend().get_window_extent()
        assert leg.x0 >= box.x1                                       # the legend is outside the axes
    labels = [t.get_text() for t in clearance.get_legend().get_texts()]
    assert all(" to " in lab for lab in labels) and any("fixture" in lab for lab in labels)
    # coinciding peg curves stay apart: each has its own dashes and markers
    pegs = [ln for ln in heights.get_lines() if str(ln.get_label()).startswith("peg")]
    assert len({(str(ln.get_linestyle()), ln.get_marker()) for ln in pegs}) == len(pegs) == 3


def test_nearest_obstacle_is_the_one_whose_distance_is_the_clearance(pick_and_place):
    """Where a peg is nearest the table, its clearance is its height above it (point-plane distance)."""
    s = pick_and_place["joint"].report.samples
    table = s.obstacles.index("table")
    zt = dict(s.table_heights)["table"]
    for i in range(len(s.heights)):
        at_table = s.nearest[i] == table
        assert at_table.any() and (~at_table).any()                  # the pegs pass over the fixture too
        np.testing.assert_allclose(s.clearance[i, at_table], s.heights[i, at_table] - zt, atol=1e-9)
        assert np.all(s.clearance[i, ~at_table] <= s.heights[i, ~at_table] - zt + 1e-9)


def test_translate_lift_inset_says_no_peg_goes_in(pick_and_place):
    """The translation touches only: the inset says so, and no depth is written."""
    fig = viz.plot_interference(pick_and_place["translate"].report)
    (inset,) = fig.axes[0].child_axes
    text = " ".join(t.get_text() for t in inset.texts)
    assert "no point below the table top" in text and " mm at " not in text


def test_example_comment_matches_what_the_check_produces(pick_and_place):
    """The depths and verdicts in examples/pick_and_place.yaml's comment are those the check computes."""
    comment = (ROOT / "examples" / "pick_and_place.yaml").read_text(encoding="utf-8").split("kinedyn_scenario")[0]
    comment = " ".join(line.lstrip("# ") for line in comment.splitlines())
    stated = {m.group(1): float(m.group(2)) for m in re.finditer(r"(peg\d) (\d+(?:\.\d+)?) mm", comment)}
    deepest = {}
    for e in pick_and_place["joint"].report.events:
        if e.kind == "penetrating":
            deepest[e.geometry] = max(deepest.get(e.geometry, 0.0), e.depth * 1e3)
    assert set(stated) == set(deepest)
    for name, mm in stated.items():
        assert mm == pytest.approx(deepest[name], abs=0.06), name
    assert '"touches"' in comment and pick_and_place["translate"].verdict == "touches"
    assert '"interferes"' in comment and pick_and_place["joint"].verdict == "interferes"


def test_trajectory_figure_units_limits_and_styles():
    """UR5 (torque limits 150/28 N·m in its robot file): τ in N·m with ±limits drawn; the Puma (none) says so."""
    ur5 = kd.load("ur5")
    traj = joint([ur5.configs["zero"], ur5.configs["ready"]], times=[0.0, 1.0])
    fig = viz.plot_trajectory(traj, robot=ur5, torque=True, dt=0.01)
    axes = fig.axes
    assert "ur5" in fig._suptitle.get_text()
    assert [ax.get_ylabel() for ax in axes] == ["q (rad)", "q̇ (rad/s)", "q̈ (rad/s²)", "τ (N·m)"]
    flat = {round(float(ln.get_ydata()[0]), 9) for ln in axes[3].get_lines()
            if len(ln.get_ydata()) == 2 and np.ptp(ln.get_ydata()) == 0}
    assert {150.0, -150.0, 28.0, -28.0} <= flat
    joints = [ln for ln in axes[0].get_lines() if ln.get_label() in [j.name for j in ur5.joints]]
    assert len({(str(ln.get_linestyle()), ln.get_marker()) for ln in joints}) == ur5.n
    puma = kd.load("puma560")
    fig = viz.plot_trajectory(joint([puma.configs["ready"], puma.configs["nominal"]], times=[0.0, 1.0]),
                              robot=puma, torque=True, dt=0.01)
    assert fig.axes[3].get_title(loc="right") == "no torque limits in the model"


def test_fivebar_figure_marks_actuated_joints_and_p():
    """The five-bar's file puts the actuated base joints at (0, 0) and (0.5, 0) and P at (0.25, 0.7) at home."""
    p = viz.plot_mechanism("fivebar", "home")
    np.testing.assert_allclose(p.actuated[:, :2], [[0.0, 0.0], [0.5, 0.0]], atol=1e-12)
    np.testing.assert_allclose(p.tips[:, :2], [[0.25, 0.7], [0.25, 0.7]], atol=1e-9)
    ax = p.figure.axes[0]
    assert "fivebar" in ax.get_title()
    assert "P" in [t.get_text() for t in ax.texts]
    assert [t.get_text() for t in ax.texts].count("actuated") == 2


def test_cli_plot_states_the_common_scale(capsys, tmp_path):
    """`kinedyn plot planar2r --q stretched --ellipsoids`: one scale, 0.3 x 2 m / sqrt 5 = 0.268 m per unit."""
    from kinedyn.cli import main

    code = main(["plot", "planar2r", "--q", "stretched", "--ellipsoids", "--out", str(tmp_path / "arm.png")])
    out = capsys.readouterr().out
    assert code == 0
    assert f"both drawn at one scale: 1 unit = {0.6 / np.sqrt(5.0):.3g} m of the figure" in out
    assert "open strip" in out


def test_interference_figure_of_a_link_going_in_and_of_a_scene_without_points():
    """A link capsule's depth is written on the clearance panel; with no attached points there is one panel."""
    from types import SimpleNamespace

    from kinedyn.trajectory.report import ContactEvent, InterferenceSamples

    t = np.linspace(0.0, 1.0, 101)
    dip = 0.05 - 0.08 * np.sin(np.pi * t)                             # the link goes 30 mm into the table
    event = ContactEvent(time=float(np.arcsin(5 / 8) / np.pi), end=float(1 - np.arcsin(5 / 8) / np.pi),
                         geometry="link 2-3", geometry_kind="link", obstacle="table", depth=0.03,
                         time_of_max_depth=0.5, approach_speed=0.1, kind="penetrating", segment="a")
    for names, kinds, heights in ((("peg", "link 2-3"), ("point", "link"), np.full((1, 101), 0.2)),
                                  (("link 2-3",), ("link",), np.zeros((0, 101)))):
        clearance = np.vstack([heights, dip[None]])
        s = InterferenceSamples(t, names, kinds, clearance, heights, (("table", 0.0),), np.array([0.0, 1.0]),
                                ("a",), ("table",), np.zeros(clearance.shape, dtype=int), "ur5")
        report = SimpleNamespace(samples=s, events=(event,), verdict="interferes")
        fig = viz.plot_interference(report)
        assert len(fig.axes) == len(heights) + 1 and fig._suptitle.get_text().startswith("ur5: ")
        assert "link 2-3: −30 mm at 0.50 s" in [a.get_text() for a in fig.axes[-1].texts]


def test_3d_unbounded_force_axis_is_an_open_tube():
    """Stretched Puma: the wrist centre loses one linear direction, so the force ellipsoid is an open tube along it."""
    p = viz.plot_arm("puma560", "stretched", ellipsoids=True)
    force = p.ellipsoids[1]
    assert np.isinf(force.lengths).sum() == 1
    (arm_lost,) = [a for a in p.lost if a.kind == "linear"]
    free = force.axes[:, np.isinf(force.lengths)][:, 0]
    assert abs(free @ arm_lost.direction) == pytest.approx(1.0, abs=1e-6)   # unbounded along the lost direction
    labels = [t.get_text() for t in p.figure.legends[0].get_texts()]
    assert any(lab.startswith("force ellipsoid") and "open" in lab for lab in labels)
