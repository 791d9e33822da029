"""Payloads: the loaded robot's dynamics against the unloaded one plus the payload's wrench, and Pinocchio."""

import json
import pickle

import numpy as np
import pinocchio as pin
import pytest

import kinedyn as kd
from conftest import random_q
from kinedyn.cli import main
from kinedyn.errors import ArgumentError
from kinedyn.model import Payload
from kinedyn.trajectory import Scene, joint
from kinedyn.trajectory.scenario import ScenarioError, check_scenario, parse_scenario
from pin_helpers import model_of, se3


def payload_wrench(robot, q, qd, qdd, m, c_tool, I_tool):
    """The wrench the payload applies to the last link at frame n's origin (base coordinates), by Newton-Euler.

    Independent of the composite inertia: the payload's com acceleration and the link's angular velocity
    and acceleration come from robot.acceleration / robot.velocity (the acceleration kernels).
    """
    n = robot.n
    point = (robot.tool @ np.r_[c_tool, 1.0])[:3]             # payload com in link n's frame
    acc = robot.acceleration(q, qd, qdd, link=n, point=point)
    w = robot.velocity(q, qd, link=n)[3:]
    T = robot.fk(q, link=n)
    R = T[:3, :3] @ robot.tool[:3, :3]
    I = R @ I_tool @ R.T
    p = T[:3, :3] @ point + T[:3, 3]
    f_on_payload = m * (acc[:3] - robot.gravity)
    n_on_payload = I @ acc[3:] + np.cross(w, I @ w)
    f = -f_on_payload
    moment = -n_on_payload + np.cross(p - T[:3, 3], f)
    F = np.zeros((n, 6))
    F[-1] = np.r_[f, moment]
    return F


@pytest.mark.parametrize("name", ["puma560", "panda", "stanford", "planar2r"])
def test_loaded_rnea_is_unloaded_rnea_plus_the_payload_wrench(name, rng):
    """rnea(with_payload) = rnea(unloaded, f_ext = the payload's gravity and inertial wrench), friction on."""
    robot = kd.load(name)
    m, c = 2.5, np.array([0.02, -0.03, 0.08])
    a, b, h = 0.1, 0.2, 0.3                                   # a box, turned at random
    R = kd.spatial.rotation_from_vector(rng.normal(size=3))
    I = R @ np.diag(m / 12 * np.array([b * b + h * h, a * a + h * h, a * a + b * b])) @ R.T
    loaded = robot.with_payload(m, c, I)
    for q in random_q(robot, rng, size=3):
        qd, qdd = rng.normal(size=robot.n), rng.normal(size=robot.n)
        ref = robot.rnea(q, qd, qdd, f_ext=payload_wrench(robot, q, qd, qdd, m, c, I))
        np.testing.assert_allclose(loaded.rnea(q, qd, qdd), ref, atol=1e-10)
    assert loaded.links[:-1] == robot.links[:-1] and loaded.joints == robot.joints
    assert loaded.links[-1].mass == pytest.approx(robot.links[-1].mass + m, abs=1e-14)


def test_payload_matches_pinocchio_with_an_appended_body(rng):
    """A Pinocchio model with the payload appended to the last joint: rnea and crba agree."""
    robot = kd.load("ur5").replace(tool=kd.spatial.xyz_rpy_to_transform([0.01, 0.0, 0.12], [0.3, -0.2, 0.5]))
    m, c, I = 1.7, np.array([0.0, 0.04, 0.05]), np.diag([0.004, 0.006, 0.003])
    loaded = robot.with_payload(m, c, I)
    model, data, _ = model_of(robot)
    B = np.asarray(robot.joints[-1].frame) @ np.asarray(robot.tool)      # tool frame in pin's last joint frame
    model.appendBodyToJoint(robot.n, se3(B).act(pin.Inertia(m, c, I)), pin.SE3.Identity())
    data = model.createData()
    for q in random_q(robot, rng, size=3):
        qd, qdd = rng.normal(size=6), rng.normal(size=6)
        np.testing.assert_allclose(loaded.rnea(q, qd, qdd, friction=False), pin.rnea(model, data, q, qd, qdd),
                                   atol=1e-10)
        M = pin.crba(model, data, q)
        M = np.triu(M) + np.triu(M, 1).T
        np.testing.assert_allclose(loaded.inertia(q), M, atol=1e-12)


def test_payload_forms_extras_and_travel():
    """A Payload object, principal moments or six entries; extras list each; a loaded robot pickles."""
    arm = kd.load("planar2r")
    a = arm.with_payload(Payload(1.0, [0.1, 0, 0], [1e-3, 2e-3, 2e-3]))
    b = arm.with_payload(1.0, [0.1, 0, 0], [1e-3, 2e-3, 2e-3, 0, 0, 0])
    assert a.links[-1] == b.links[-1] and len(a.extras["payloads"]) == 1
    two = a.with_payload(0.5)
    assert len(two.extras["payloads"]) == 2 and two.links[-1].mass == pytest.approx(arm.links[-1].mass + 1.5)
    back = pickle.loads(pickle.dumps(two, protocol=5))
    assert back == two and back.extras["payloads"] == two.extras["payloads"]
    assert "1 kg at [0.1, 0, 0] m (tool frame)" in repr(Payload(1.0, [0.1, 0, 0]))


def test_payload_bad_input():
    """Negative or non-finite masses, a bad com, an inertia that is not a rigid body's: ArgumentError."""
    arm = kd.load("planar2r")
    for kwargs, match in ((dict(mass=-1.0), "mass: expected a finite number of kg >= 0"),
                          (dict(mass=float("nan")), "mass"), (dict(mass="heavy"), "mass"),
                          (dict(mass=1.0, com=[0, 0]), "com: expected 3 finite numbers"),
                          (dict(mass=1.0, inertia=[1.0, -1.0, 1.0]), "positive semi-definite"),
                          (dict(mass=1.0, inertia=[1.0, 0.1, 0.1]), "triangle inequality"),
                          (dict(mass=1.0, inertia=[[1, 2, 0], [0, 1, 0], [0, 0, 1]]), "symmetric"),
                          (dict(mass=1.0, inertia=np.eye(2)), "inertia: expected a .3, 3. tensor")):
        with pytest.raises(ArgumentError, match=match):
            arm.with_payload(**kwargs)
    with pytest.raises(ArgumentError, match="give a Payload alone"):
        arm.with_payload(Payload(1.0), [0, 0, 0])


def test_interference_torques_include_the_payload():
    """A heavy payload makes a motion the bare UR5 can drive violate its torque limits; the note says so."""
    ur5 = kd.load("ur5")
    traj = joint(["zero", "ready"], times=[0.0, 1.5], robot=ur5)
    bare = kd.check_interference(ur5, traj, Scene([]), dt=0.01)
    assert not [v for v in bare.violations if v.kind == "torque"] and "no payload" in bare.torque_note
    heavy = kd.check_interference(ur5, traj, Scene([]), dt=0.01, payload=(40.0, [0, 0, 0.3]))
    torque = [v for v in heavy.violations if v.kind == "torque"]
    assert heavy.verdict == "violates limits" and torque and "payload 40 kg" in heavy.torque_note
    t = traj.sample_times(0.01)
    Q, QD, QDD = traj.sample(t)
    tau = np.array([ur5.rnea(q, qd, qdd, f_ext=payload_wrench(ur5, q, qd, qdd, 40.0, np.array([0, 0, 0.3]),
                                                              np.zeros((3, 3)))) for q, qd, qdd in zip(Q, QD, QDD)])
    for v in torque:
        k = int(np.argmin(np.abs(t - v.time_of_worst)))
        assert v.worst == pytest.approx(tau[k, v.joint - 1], rel=1e-9)
    with pytest.raises(ArgumentError, match="payload: expected a Payload"):
        kd.check_interference(ur5, traj, Scene([]), payload="heavy")


def test_scenario_block_mass_is_the_payload():
    """The example's block (0.4 kg) is the scenario's payload and enters its torque check; bad fields are named."""
    import yaml

    from kinedyn.trajectory.lecture import PICK_AND_PLACE

    data = yaml.safe_load(PICK_AND_PLACE)
    sc = parse_scenario(data, "pick.yaml")
    assert sc.payload.mass == 0.4 and sc.payload.com.tolist() == [0, 0, 0.03]
    np.testing.assert_allclose(np.diag(sc.payload.inertia), [3.9e-4, 3.9e-4, 6.7e-4])
    assert sc.with_motion(0, "joint").payload is sc.payload
    result = check_scenario(sc)
    assert "payload 0.4 kg" in result.report.torque_note
    for block, match in (({"pegs": data["block"]["pegs"], "mass": -2}, "block: mass"),
                         ({"pegs": data["block"]["pegs"], "com": [0, 0, 1]}, "block.com: needs block.mass"),
                         ({"pegs": data["block"]["pegs"], "mass": 1, "inertia": [1, 2]}, "block.inertia")):
        with pytest.raises(ScenarioError, match=match):
            parse_scenario({**data, "block": block}, "pick.yaml")


def test_cli_dynamics_payload_is_the_wrench_of_its_weight(capsys):
    """At rest, --payload M,c equals --wrench of its weight at the tool point (moment about frame n)."""
    ur5 = kd.load("ur5")
    q = ur5.configs["ready"]
    c = np.array([0.0, 0.05, 0.1])
    code = main(["dynamics", "ur5", "--q", "ready", "--payload", "3," + ",".join(map(str, c)), "--json"])
    out, _ = capsys.readouterr()
    loaded = json.loads(out)
    F = payload_wrench(ur5, q, np.zeros(6), np.zeros(6), 3.0, c, np.zeros((3, 3)))[-1]
    code2 = main(["dynamics", "ur5", "--q", "ready", "--wrench", ",".join(repr(float(x)) for x in F), "--json"])
    out2, _ = capsys.readouterr()
    assert code == code2 == 0
    np.testing.assert_allclose(loaded["tau"], json.loads(out2)["tau"], atol=1e-9)
    assert loaded["payloads"] == ["3 kg at [0, 0.05, 0.1] m (tool frame), inertia diag [0, 0, 0] kg m²"]
    code = main(["dynamics", "ur5", "--q", "ready", "--payload", "3,1"])
    _, err = capsys.readouterr()
    assert code == 2 and "--payload: expected MASS" in err
    code = main(["dynamics", "ur5", "--payload", "-3"])
    _, err = capsys.readouterr()
    assert code == 2 and "--payload: mass" in err
    code = main(["dynamics", "ur5", "--q", "ready", "--payload", "2"])
    out, _ = capsys.readouterr()
    assert code == 0 and "payload held at the tool: 2 kg" in out
