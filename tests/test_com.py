"""Centre of mass and its Jacobian: Pinocchio, finite differences, gravity torques, closed forms."""

import numpy as np
import pinocchio as pin
import pytest

import kinedyn as kd
from conftest import random_q
from kinedyn.errors import ModelError, ShapeError
from pin_helpers import model_of


@pytest.mark.parametrize("name", kd.models())
def test_com_and_its_jacobian_match_pinocchio(name, rng):
    """pin.centerOfMass and pin.jacobianCenterOfMass on a model from the same parameters, batch and single."""
    robot = kd.load(name)
    model, data, _ = model_of(robot)
    Q = random_q(robot, rng, size=3)
    C, J = robot.com(Q), robot.com_jacobian(Q)
    assert C.shape == (3, 3) and J.shape == (3, 3, robot.n)
    for q, c, Jc in zip(Q, C, J):
        np.testing.assert_allclose(c, pin.centerOfMass(model, data, q), atol=1e-14)
        np.testing.assert_allclose(Jc, pin.jacobianCenterOfMass(model, data, q), atol=1e-13)
        np.testing.assert_allclose(robot.com(q), c, atol=1e-15)
        np.testing.assert_allclose(robot.com_jacobian(q), Jc, atol=1e-15)


def test_com_jacobian_is_the_derivative_and_gives_the_gravity_torques(robot, rng):
    """J_com = d com / dq (central differences), and -M J_com^T g = G(q) (rotor inertia has no weight)."""
    q = random_q(robot, rng)
    h = 1e-6
    fd = np.array([(robot.com(q + h * e) - robot.com(q - h * e)) / (2 * h) for e in np.eye(robot.n)]).T
    J = robot.com_jacobian(q)
    np.testing.assert_allclose(J, fd, atol=1e-9)
    mass = sum(link.mass for link in robot.links)
    np.testing.assert_allclose(-mass * J.T @ robot.gravity, robot.gravity_torques(q), atol=1e-10)


def test_two_link_arm_closed_form(rng):
    """Uniform rods: com = ((l1/2 + l1) c1 + (l2/2) c12, ...) / 2 for two 1 kg, 1 m links."""
    arm = kd.load("planar2r")
    for q1, q2 in rng.uniform(-3, 3, size=(3, 2)):
        c1, s1, c12, s12 = np.cos(q1), np.sin(q1), np.cos(q1 + q2), np.sin(q1 + q2)
        ref = np.array([(0.5 * c1 + c1 + 0.5 * c12) / 2, (0.5 * s1 + s1 + 0.5 * s12) / 2, 0.0])
        np.testing.assert_allclose(arm.com([q1, q2]), ref, atol=1e-15)


def test_com_errors():
    """A massless arm has no centre of mass; a wrong q shape is named."""
    bare = kd.Robot.from_dh([{"a": 1.0}, {"a": 1.0}])
    with pytest.raises(ModelError, match="no link has mass"):
        bare.com([0.0, 0.0])
    with pytest.raises(ModelError, match="no link has mass"):
        bare.com_jacobian([0.0, 0.0])
    with pytest.raises(ShapeError, match=r"q: expected shape \(6,\)"):
        kd.load("ur5").com(np.zeros(3))
