"""URDF branches off the chain keep their mass: held at q = 0 and merged, checked against Pinocchio's whole tree."""

import numpy as np
import pinocchio as pin
import pytest

import kinedyn as kd
from kinedyn.cli import main
from kinedyn.errors import ModelError
from urdf_helpers import joint, link_xml, robot_xml, write

#: A three-joint arm with a hand (two fingers on prismatic joints, one a mimic) below the tip, a pan-tilt
#: camera on a side branch off link 1, and a fan turning on the base.
JOINTS = [
    joint("j1", "revolute", "base", "l1", xyz=(0, 0, 0.3)),
    joint("j2", "revolute", "l1", "l2", xyz=(0, 0.05, 0.2), axis=(0, 1, 0)),
    joint("j3", "revolute", "l2", "l3", xyz=(0.4, 0, 0), axis=(0, 1, 0)),
    joint("flange", "fixed", "l3", "hand", xyz=(0.3, 0, 0), rpy=(0, 1.5707963267948966, 0)),
    joint("finger_joint1", "prismatic", "hand", "finger1", xyz=(0, 0.02, 0.06), axis=(0, 1, 0), lower=0, upper=0.04),
    joint("finger_joint2", "prismatic", "hand", "finger2", xyz=(0, -0.02, 0.06), axis=(0, -1, 0), lower=0,
          upper=0.04, extra='<mimic joint="finger_joint1"/>'),
    joint("pan", "revolute", "l1", "cam1", xyz=(0.05, 0, 0.15), rpy=(0.2, 0, 0)),
    joint("tilt", "revolute", "cam1", "cam2", xyz=(0, 0, 0.04), axis=(1, 0, 0)),
    joint("lens_mount", "fixed", "cam2", "lens", xyz=(0.03, 0, 0)),
    joint("fan_axle", "revolute", "base", "fan", xyz=(0.1, 0, 0.05)),
]


def inertia(m, a):
    return (m * a, 0.0, 0.0, m * a * 1.3, 0.0, m * a * 0.7)


LINKS = ["base",
         link_xml("l1", 3.0, (0, 0, 0.1), inertia=inertia(3.0, 0.01)),
         link_xml("l2", 2.0, (0.2, 0, 0), inertia=inertia(2.0, 0.02)),
         link_xml("l3", 1.5, (0.15, 0, 0), (0.1, 0.2, 0.3), inertia=inertia(1.5, 0.01)),
         link_xml("hand", 0.7, (0, 0, 0.03), inertia=inertia(0.7, 0.002)),
         link_xml("finger1", 0.05, (0, 0.01, 0.02), inertia=inertia(0.05, 1e-4)),
         link_xml("finger2", 0.05, (0, -0.01, 0.02), inertia=inertia(0.05, 1e-4)),
         link_xml("cam1", 0.3, (0, 0, 0.02), inertia=inertia(0.3, 1e-3)),
         link_xml("cam2", 0.2, (0.01, 0, 0), (0.3, 0, 0), inertia=inertia(0.2, 1e-3)),
         link_xml("lens", 0.1, (0.02, 0, 0), inertia=inertia(0.1, 1e-4)),
         link_xml("fan", 0.5, (0.0, 0.02, 0), inertia=inertia(0.5, 1e-3))]


@pytest.fixture
def tree(tmp_path):
    """The URDF file and its text."""
    text = robot_xml(LINKS, JOINTS)
    return write(tmp_path, text), text


def test_branches_are_merged_and_reported(tree):
    """The fingers go into the last link, the camera into link 1, the fan stays with the base; nothing dropped."""
    path, _ = tree
    robot = kd.load(path, tip="hand")
    assert robot.joint_names == ("j1", "j2", "j3")
    assert robot.extras["dropped_joints"] == []
    assert robot.extras["merged_branches"] == [
        "finger_joint1 (prismatic, held at 0) → link l3", "finger_joint2 (prismatic, held at 0) → link l3",
        "pan (revolute, held at 0) → link l1", "tilt (revolute, held at 0) → link l1",
        "fan_axle (revolute, held at 0) → base (no dynamics)"]
    assert "lens_mount → link l1" in robot.extras["merged_fixed_joints"]
    masses = [link.mass for link in robot.links]
    np.testing.assert_allclose(masses, [3.0 + 0.3 + 0.2 + 0.1, 2.0, 1.5 + 0.7 + 0.05 + 0.05], atol=1e-14)


def test_merged_tree_dynamics_match_pinocchio_on_the_whole_tree(tree, rng):
    """rnea, M(q) and the centre of mass of Pinocchio's whole tree with the branch joints held at 0 and at rest."""
    path, text = tree
    robot = kd.load(path, tip="hand")
    model = pin.buildModelFromXML(text)
    model.gravity = pin.Motion(np.r_[robot.gravity, 0.0, 0.0, 0.0])
    data = model.createData()
    chain = [model.joints[model.getJointId(name)].idx_v for name in robot.joint_names]
    for _ in range(3):
        q, qd, qdd = rng.uniform(-1, 1, 3), rng.normal(size=3), rng.normal(size=3)
        Q, V, A = np.zeros(model.nq), np.zeros(model.nv), np.zeros(model.nv)
        Q[chain], V[chain], A[chain] = q, qd, qdd
        np.testing.assert_allclose(robot.rnea(q, qd, qdd, friction=False), pin.rnea(model, data, Q, V, A)[chain],
                                   atol=1e-12)
        M = pin.crba(model, data, Q)
        M = np.triu(M) + np.triu(M, 1).T
        np.testing.assert_allclose(robot.inertia(q), M[np.ix_(chain, chain)], atol=1e-13)
        fan = model.getJointId("fan_axle")                 # the base branch does not move: leave it out
        pin.centerOfMass(model, data, Q)
        c_all, m_all, m_fan = data.com[0].copy(), data.mass[0], model.inertias[fan].mass
        fan_com = data.oMi[fan].act(model.inertias[fan].lever)
        assert m_all - m_fan == pytest.approx(sum(link.mass for link in robot.links), abs=1e-12)
        ref = (m_all * c_all - m_fan * fan_com) / (m_all - m_fan)
        np.testing.assert_allclose(robot.com(q), ref, atol=1e-13)


def test_a_merged_branch_must_be_a_rigid_body(tmp_path):
    """A finger with a negative mass is now part of the dynamics: a ModelError naming it."""
    links = [x if "finger1" not in x else link_xml("finger1", -0.05) for x in LINKS]
    with pytest.raises(ModelError, match="link 'finger1': mass must be >= 0"):
        kd.load(write(tmp_path, robot_xml(links, JOINTS)), tip="hand")


def test_cli_info_lists_the_merged_branches(tree, capsys):
    """kinedyn info shows where each branch went."""
    path, _ = tree
    code = main(["info", str(path), "--tip", "hand"])
    out, _ = capsys.readouterr()
    assert code == 0 and "merged branches: finger_joint1 (prismatic, held at 0) → link l3" in out
    assert "fan_axle (revolute, held at 0) → base (no dynamics)" in out
