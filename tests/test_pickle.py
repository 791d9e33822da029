"""Models travel: pickle (protocol 5), deepcopy and cloudpickle rebuild an equal model with bit-identical results."""

import copy
import pickle
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import cloudpickle
import numpy as np
import pytest

import kinedyn as kd
from conftest import ROBOTS, random_q

MECHANISMS = kd.mechanisms()
ROUND_TRIPS = {
    "pickle5": lambda obj: pickle.loads(pickle.dumps(obj, protocol=5)),
    "deepcopy": copy.deepcopy,
    "cloudpickle": lambda obj: cloudpickle.loads(cloudpickle.dumps(obj)),
}


def _ur5e():
    import airo_models

    return kd.load(Path(airo_models.get_urdf_path("ur5e")))


def _results(robot, q):
    """Kinematics and dynamics of ``robot`` at the batch ``q``: what a copy must reproduce bit for bit."""
    qd = np.cos(q)
    return [robot.fk(q), robot.fk_all(q[0]), robot.jacobian(q), robot.rnea(q, qd, qd),
            robot.inertia(q), robot.fdyn(q, qd, qd)]


@pytest.mark.parametrize("trip", ROUND_TRIPS)
@pytest.mark.parametrize("name", ROBOTS + ["ur5e.urdf"])
def test_robot_round_trip(name, trip, rng):
    """Every built-in robot and a URDF robot come back equal, of the same class, with the same bits."""
    robot = _ur5e() if name == "ur5e.urdf" else kd.load(name)
    copy_ = ROUND_TRIPS[trip](robot)
    assert copy_ == robot and type(copy_) is type(robot)
    assert copy_ is not robot and copy_.joints[0] is not robot.joints[0]
    assert copy_.joints[0].origin.flags.writeable is False
    q = random_q(robot, rng, size=5)
    for a, b in zip(_results(robot, q), _results(copy_, q)):
        assert np.array_equal(a, b)


@pytest.mark.parametrize("trip", ROUND_TRIPS)
@pytest.mark.parametrize("name", MECHANISMS)
def test_mechanism_round_trip(name, trip):
    """Every built-in mechanism comes back equal, and solves its position problem to the same bits."""
    mech = kd.load_mechanism(name)
    copy_ = ROUND_TRIPS[trip](mech)
    assert copy_ == mech and type(copy_) is type(mech)
    q = next(iter(mech.configs.values()))
    assert np.array_equal(copy_.legs[0].chain.fk(q[:mech.legs[0].n]), mech.legs[0].chain.fk(q[:mech.legs[0].n]))


def _tool_and_torques(robot, q):
    return robot.fk(q), robot.rnea(q, q, q)


def test_process_pool(rng):
    """A robot sent to worker processes computes the same bits there as here."""
    robot = kd.load("puma560")
    q = random_q(robot, rng, size=3)
    with ProcessPoolExecutor(max_workers=2) as pool:
        remote = list(pool.map(_tool_and_torques, [robot] * 3, q))
    for qi, (T, tau) in zip(q, remote):
        assert np.array_equal(T, robot.fk(qi)) and np.array_equal(tau, robot.rnea(qi, qi, qi))


def test_joint_round_trip_keeps_dh():
    """A joint's DH row (a read-only mapping) survives the round trip and stays read-only."""
    joint = kd.load("puma560").joints[1]
    copy_ = pickle.loads(pickle.dumps(joint, protocol=5))
    assert copy_ == joint and dict(copy_.dh) == dict(joint.dh)
    with pytest.raises(TypeError):
        copy_.dh["a"] = 1.0
