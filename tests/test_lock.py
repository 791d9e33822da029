"""Reduced models: robot.lock against the full robot with those joints held, and Pinocchio's buildReducedModel."""

import pickle

import numpy as np
import pinocchio as pin
import pytest

import kinedyn as kd
from conftest import random_q
from kinedyn.cli import main
from kinedyn.errors import ArgumentError
from pin_helpers import model_of


def held(robot, q, locked, rng):
    """Full-robot rates and accelerations with the locked joints at rest."""
    qd, qdd = rng.normal(size=robot.n), rng.normal(size=robot.n)
    qd[locked], qdd[locked] = 0.0, 0.0
    return qd, qdd


@pytest.mark.parametrize("name", ["puma560", "panda", "stanford", "scara", "ur5"])
def test_reduced_robot_is_the_full_one_with_those_joints_held(name, rng):
    """fk of every remaining frame, rnea (friction on) and M(q) equal the full robot's on the free joints."""
    robot = kd.load(name)
    for _ in range(3):
        locked = sorted(rng.choice(robot.n, size=rng.integers(1, robot.n), replace=False).tolist())
        free = [i for i in range(robot.n) if i not in locked]
        q = random_q(robot, rng)
        red = robot.lock(locked, q)
        assert red.n == len(free) and red.joint_names == tuple(robot.joint_names[i] for i in free)
        qf = q[free]
        np.testing.assert_allclose(red.fk(qf), robot.fk(q), atol=1e-13)
        for k, i in enumerate(free, start=1):
            np.testing.assert_allclose(red.fk(qf, link=k), robot.fk(q, link=i + 1), atol=1e-13)
        qd, qdd = held(robot, q, locked, rng)
        np.testing.assert_allclose(red.rnea(qf, qd[free], qdd[free]), robot.rnea(q, qd, qdd)[free], atol=1e-10)
        np.testing.assert_allclose(red.inertia(qf), robot.inertia(q)[np.ix_(free, free)], atol=1e-12)
        lost = sum(robot.links[i].mass for i in range(min(free)))           # links welded to the base leave
        assert sum(k.mass for k in red.links) == pytest.approx(sum(k.mass for k in robot.links) - lost, abs=1e-12)
        if lost == 0:                                                       # otherwise every mass is merged
            np.testing.assert_allclose(red.com(qf), robot.com(q), atol=1e-13)


@pytest.mark.parametrize("name", ["puma560", "panda", "stanford"])
def test_reduced_robot_matches_pinocchio_build_reduced_model(name, rng):
    """pin.buildReducedModel of the same model: frame poses, rnea and crba (no friction in Pinocchio)."""
    robot = kd.load(name)
    model, data, ids = model_of(robot)
    locked = [1, robot.n - 2] if name != "stanford" else [2, 4]     # the Stanford arm's prismatic joint too
    free = [i for i in range(robot.n) if i not in locked]
    q = random_q(robot, rng)
    red = robot.lock(locked, q)
    rmodel = pin.buildReducedModel(model, [i + 1 for i in locked], q)
    rdata = rmodel.createData()
    qf = q[free]
    pin.framesForwardKinematics(rmodel, rdata, qf)
    np.testing.assert_allclose(red.fk(qf), rdata.oMf[rmodel.getFrameId("tool")].homogeneous, atol=1e-13)
    for k, i in enumerate(free, start=1):
        np.testing.assert_allclose(red.fk(qf, link=k), rdata.oMf[rmodel.getFrameId(f"link{i + 1}")].homogeneous,
                                   atol=1e-13)
    qd, qdd = rng.normal(size=len(free)), rng.normal(size=len(free))
    np.testing.assert_allclose(red.rnea(qf, qd, qdd, friction=False), pin.rnea(rmodel, rdata, qf, qd, qdd), atol=1e-10)
    M = pin.crba(rmodel, rdata, qf)
    np.testing.assert_allclose(red.inertia(qf), np.triu(M) + np.triu(M, 1).T, atol=1e-12)


def test_lock_by_name_by_values_and_what_it_keeps():
    """Names or indices, a whole q or the locked values, a configuration name; configs, extras, files, pickles."""
    panda = kd.load("panda")
    q = panda.configs["ready"]
    a = panda.lock(["panda_joint7", "panda_joint1"], q)
    b = panda.lock([0, 6], [q[0], q[6]])
    c = panda.lock([6, 0], "ready")
    d = panda.lock([6, 0], [q[6], q[0]])                 # values in the order the joints are given
    assert a == b == c == d and a.n == 5 and a.convention == "general"
    np.testing.assert_array_equal(a.configs["ready"], q[1:6])
    notes = a.extras["locked_joints"]
    assert notes[0].startswith("panda_joint1 = 0 rad: link1 merged into the base (no dynamics)")
    assert "panda_joint7 = 0.785398 rad: link7 merged into link6" in notes[1]
    again = kd.load(_roundtrip(a))
    np.testing.assert_allclose(again.fk(q[1:6]), a.fk(q[1:6]), atol=1e-12)
    assert pickle.loads(pickle.dumps(a, protocol=5)) == a
    assert kd.load("puma560").lock(3, 0.4).n == 5


def _roundtrip(robot):
    import tempfile
    from pathlib import Path

    path = Path(tempfile.mkdtemp()) / "locked.yaml"
    robot.to_yaml(path)
    return str(path)


def test_lock_bad_input():
    """Unknown or repeated joints, all of them, wrong value shapes, NaN, values outside the limits."""
    puma = kd.load("puma560")
    q = puma.configs["nominal"]
    for joints, values, match in ((["elbow9"], q, "has no joint 'elbow9'"), ([1, 1], q, "locked once"),
                                  (list(range(6)), q, "leaves no chain"), ([], q, "at least one"),
                                  ([7], q, r"indices 0..5"), ([True], q, "indices"), ([1], [0.1, 0.2], "shape"),
                                  ([1], [np.nan], "finite"), ([1], [5.0], "outside its limits")):
        with pytest.raises(ArgumentError, match=match):
            puma.lock(joints, values)
    with pytest.raises(ArgumentError, match="no configuration"):
        puma.lock([1], "sideways")


def test_cli_lock(capsys):
    """--lock NAME=VALUE / NUMBER=VALUE on info and dynamics; bad pairs are one-line errors."""
    code = main(["info", "puma560", "--lock", "wrist1=0,6=10", "--deg"])
    out, _ = capsys.readouterr()
    assert code == 0 and "4 joints RRRR" in out and "wrist3 = 0.174533 rad: link6 merged into link5" in out
    code = main(["dynamics", "puma560", "--lock", "wrist1=0,wrist2=0,wrist3=0", "--q", "0,0.5,-0.5", "--json"])
    out, _ = capsys.readouterr()
    import json

    puma = kd.load("puma560")
    assert code == 0
    np.testing.assert_allclose(json.loads(out)["tau"], puma.rnea([0, 0.5, -0.5, 0, 0, 0], np.zeros(6), np.zeros(6))[:3],
                               atol=1e-10)
    for bad, match in (("wrist1", "NAME=VALUE"), ("9=0", "not in 1..6"), ("wrist1=x", "expected a number"),
                       ("hand=0", "has no joint 'hand'")):
        code = main(["info", "puma560", "--lock", bad])
        _, err = capsys.readouterr()
        assert code == 2 and match in err and err.count("\n") == 1
