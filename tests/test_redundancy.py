"""Redundancy resolution: solve_velocity(..., secondary=...) keeps the task motion and improves the objective."""

import numpy as np
import pytest

import kinedyn as kd
from conftest import random_q
from kinedyn.analysis import joint_limit_measure
from kinedyn.analysis.manipulability import manipulability_of
from kinedyn.cli import main
from kinedyn.errors import ArgumentError


def posture(q_ref):
    """The user's own objective phi = -|q - q_ref|^2 / 2: its gradient."""
    return lambda q: q_ref - q


@pytest.mark.parametrize("secondary", ["limits", "manipulability", "posture"])
def test_task_motion_unchanged_and_objective_improves(secondary, rng):
    """J qd is that of the plain solution to 1e-12; integrating the self-motion raises phi, the tool stays."""
    panda = kd.load("panda")
    q_ref = random_q(panda, rng, margin=0.3)
    objectives = {"limits": lambda q: joint_limit_measure(panda, q),
                  "manipulability": lambda q: manipulability_of(panda, q),
                  "posture": lambda q: -0.5 * np.sum((q - q_ref) ** 2)}
    sec = posture(q_ref) if secondary == "posture" else secondary
    phi = objectives[secondary]
    for q in random_q(panda, rng, size=4, margin=0.3):
        twist = rng.normal(size=6)
        plain = panda.solve_velocity(q, twist)
        sol = panda.solve_velocity(q, twist, secondary=sec, secondary_gain=3.0)
        J = panda.jacobian(q)
        assert np.abs(J @ sol.qd - J @ plain.qd).max() < 1e-12
        assert np.abs(J @ sol.secondary_qd).max() < 1e-12
        np.testing.assert_allclose(sol.qd - sol.secondary_qd, plain.qd, atol=1e-14)
        assert sol.secondary == ("function" if secondary == "posture" else secondary) and sol.secondary_gain == 3.0
        assert sol.objective_rate == pytest.approx(sol.secondary_gradient @ sol.secondary_qd, abs=1e-15)
        assert sol.objective_rate >= 0.0
        # the projected gradient: the null-space component of grad phi, times the gain
        N = sol.nullspace
        np.testing.assert_allclose(sol.secondary_qd, 3.0 * N @ (N.T @ sol.secondary_gradient), atol=1e-14)
    q = random_q(panda, rng, margin=0.3)
    T0, start = panda.fk(q), phi(q)
    for _ in range(20):   # the self-motion alone (twist 0), small explicit steps
        q = q + 0.01 * panda.solve_velocity(q, np.zeros(6), secondary=sec, secondary_gain=3.0).qd
    assert phi(q) > start
    assert np.abs(panda.fk(q)[:3, 3] - T0[:3, 3]).max() < 1e-4     # first-order steps: drift O(h^2)


def test_gradients_of_the_named_objectives_are_those_of_their_measures(rng):
    """The 'limits' and 'manipulability' gradients used are the finite differences of the measures."""
    panda = kd.load("panda")
    q = random_q(panda, rng, margin=0.3)
    h = 1e-6
    for name, f in (("limits", lambda x: joint_limit_measure(panda, x)),
                    ("manipulability", lambda x: manipulability_of(panda, x))):
        g = panda.solve_velocity(q, np.zeros(6), secondary=name).secondary_gradient
        fd = [(f(q + h * e) - f(q - h * e)) / (2 * h) for e in np.eye(7)]
        np.testing.assert_allclose(g, fd, atol=1e-8)


def test_joint_limit_measure_closed_form():
    """Siciliano eq. 3.55: 0 at mid-range, -1/8 at the limits; unlimited joints are left out."""
    panda = kd.load("panda")
    lo, hi = panda.qlim
    q = (lo + hi) / 2
    q[2] = hi[2]
    assert joint_limit_measure(panda, q) == pytest.approx(-1 / (2 * 7) * 0.25, abs=1e-15)
    np.testing.assert_allclose(joint_limit_measure(panda, np.array([lo, hi])), [-0.125, -0.125], atol=1e-15)
    with pytest.raises(ArgumentError, match="no joint with finite limits"):
        joint_limit_measure(kd.Robot.from_dh([{"a": 1.0}, {"a": 1.0}]), [0.0, 0.0])
    half = kd.Robot.from_dh([{"a": 1.0, "qlim": [-1.0, 3.0]}, {"a": 1.0}])     # joint 2 unlimited: left out
    assert joint_limit_measure(half, [3.0, 100.0]) == pytest.approx(-1 / 8, abs=1e-15)


def test_weighted_secondary_is_the_weighted_projection(rng):
    """With joint weights W the self-motion is the W-nearest null-space motion to W^-1 k grad phi."""
    panda = kd.load("panda")
    W = np.diag(rng.uniform(0.5, 3.0, size=7))
    q = random_q(panda, rng, margin=0.3)
    sol = panda.solve_velocity(q, rng.normal(size=6), weights=np.diag(W), secondary="limits", secondary_gain=50.0)
    N, z, d = sol.nullspace, 50.0 * sol.secondary_gradient, sol.secondary_qd
    assert np.abs(panda.jacobian(q) @ d).max() < 1e-12
    # optimality: W d - z is orthogonal to every self-motion (d minimises |d - W^-1 z|_W on the null space)
    assert np.abs(N.T @ (W @ d - z)).max() < 1e-13 * max(1.0, np.abs(z).max())


def test_no_self_motion_left_and_a_link_task(rng):
    """A regular six-joint arm has no self-motion: secondary_qd is 0; joints after the link stay at zero."""
    puma = kd.load("puma560")
    q = random_q(puma, rng, margin=0.2)
    sol = puma.solve_velocity(q, rng.normal(size=6), secondary="limits", secondary_gain=100.0)
    assert sol.status == "unique" and np.all(sol.secondary_qd == 0) and sol.objective_rate == 0.0
    assert "No self-motion is left here" in sol.explain()
    panda = kd.load("panda")
    q = random_q(panda, rng, margin=0.3)
    sol = panda.solve_velocity(q, rng.normal(size=3), link=5, rows="v", secondary="manipulability")
    assert np.all(sol.qd[5:] == 0) and np.all(sol.secondary_qd[5:] == 0) and sol.objective_rate >= 0
    assert np.abs(panda.jacobian(q, link=5)[:3] @ sol.secondary_qd[:5]).max() < 1e-12
    assert "secondary manipulability" in repr(sol) and sol.to_dict()["secondary"] == "manipulability"


def test_batch_and_singular_configuration(rng):
    """A batch gives one solution each; at the stretched planar arm the manipulability step leaves the singularity."""
    panda = kd.load("panda")
    Q = random_q(panda, rng, size=3, margin=0.3)
    sols = panda.solve_velocity(Q, np.zeros(6), secondary="limits")
    for q, s in zip(Q, sols):
        np.testing.assert_array_equal(s.qd, panda.solve_velocity(q, np.zeros(6), secondary="limits").qd)
    arm = kd.load("planar3r")
    q = arm.configs["stretched"]
    sol = arm.solve_velocity(q, [0.0, 1.0], rows="xy", secondary="manipulability")   # 3 joints, 2 rows
    w0 = manipulability_of(arm, q, rows="xy")
    assert abs(w0) < 1e-15 and sol.objective_rate > 0
    assert manipulability_of(arm, q + 1e-3 * sol.secondary_qd, rows="xy") > 1e-6


def test_secondary_bad_input():
    """Unknown objectives, functions returning the wrong shape, a bad gain: clear errors."""
    panda = kd.load("panda")
    q = panda.configs["ready"]
    with pytest.raises(ArgumentError, match="secondary: expected 'manipulability', 'limits' or a function"):
        panda.solve_velocity(q, np.zeros(6), secondary="elbow")
    with pytest.raises(ArgumentError, match=r"shape \(7,\), got shape \(3,\)"):
        panda.solve_velocity(q, np.zeros(6), secondary=lambda q: np.zeros(3))
    with pytest.raises(ArgumentError, match="non-finite"):
        panda.solve_velocity(q, np.zeros(6), secondary=lambda q: np.full(7, np.nan))
    with pytest.raises(ArgumentError, match="secondary_gain"):
        panda.solve_velocity(q, np.zeros(6), secondary="limits", secondary_gain=float("inf"))
    with pytest.raises(ArgumentError, match="frame='base'"):
        panda.solve_velocity(q, np.zeros(3), rows="v", frame="end", secondary="manipulability")
    with pytest.raises(ArgumentError, match="no joint with finite limits"):
        kd.Robot.from_dh([{"a": 1.0}] * 3).solve_velocity([0.1, 0.2, 0.3], [0.0, 1.0], rows="xy", secondary="limits")


def test_cli_velocity_secondary(capsys):
    """kinedyn velocity --secondary limits --gain: the table shows the added self-motion; --json carries it."""
    code = main(["velocity", "panda", "--q", "ready", "--twist", "0.1,0,0,0,0,0", "--secondary", "limits",
                 "--gain", "100", "--json"])
    out, _ = capsys.readouterr()
    import json

    sol = json.loads(out)["solution"]
    assert code == 0 and sol["secondary"] == "limits" and sol["objective_rate"] > 0
    J = kd.load("panda").jacobian("ready")
    np.testing.assert_allclose(J @ np.array(sol["qd"]), [0.1, 0, 0, 0, 0, 0], atol=1e-12)
    code = main(["velocity", "panda", "--q", "ready", "--twist", "0.1,0,0,0,0,0", "--secondary", "limits"])
    out, _ = capsys.readouterr()
    assert code == 0 and "of which secondary" in out and "distance from the joint limits" in out
    code = main(["velocity", "panda", "--twist", "0,0,0,0,0,0", "--secondary", "posture"])
    _, err = capsys.readouterr()
    assert code == 2 and "--secondary: expected manipulability or limits" in err
