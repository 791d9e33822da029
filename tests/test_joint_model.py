"""The joint model ``_kernels.joint_model``: the one place of the per-type cases, and no silent default type."""

import numpy as np
from numba import njit
from scipy.spatial.transform import Rotation

import kinedyn as kd
from kinedyn import spatial
from kinedyn._kernels import abi, load
from kinedyn.model import Joint, Link

load("kinematics")
from kinedyn._kernels.joint_model import joint_axis, joint_pose, next_pose, point_column, subspace  # noqa: E402
from kinedyn._kernels.pose_ops import read_pose  # noqa: E402


def _mixed_chain(rng):
    """Revolute, prismatic and helical joints with arbitrary axes and placements (and z-axis ones: the fast path)."""
    joints, links = [], []
    for i, (kind, axis) in enumerate([("R", [0, 0, 1]), ("P", rng.normal(size=3)), ("R", rng.normal(size=3)),
                                      ("P", [0, 0, 1]), ("R", rng.normal(size=3)), ("H", rng.normal(size=3)),
                                      ("H", [0, 0, 1])]):
        origin = spatial.transform(Rotation.from_rotvec(rng.normal(size=3)).as_matrix(), rng.uniform(-0.3, 0.3, 3))
        joints.append(Joint(f"j{i + 1}", kind, origin=origin, axis=axis, offset=rng.uniform(-0.5, 0.5),
                            pitch=rng.uniform(0.01, 0.2) if kind == "H" else 0.0))
        links.append(Link(f"l{i + 1}", mass=1.0, com=[0.0, 0.0, 0.1], inertia=0.01 * np.eye(3)))
    return kd.Robot(joints, links, name="mixed")


@njit
def _columns(kin, q, px, py, pz, S, C, O):
    """Per joint: the subspace, the Jacobian column at p, the link poses (the joint model's own sweep)."""
    n = kin.shape[0] - 2
    T = read_pose(kin, n, 0)
    for i in range(n):
        J = joint_pose(kin, i, T)
        s = subspace(kin, i, J)
        zx, zy, zz = joint_axis(kin, i, J)
        c = point_column(kin, i, zx, zy, zz, J[9], J[10], J[11], px, py, pz)
        for r in range(6):
            S[i, r] = s[r]
            C[i, r] = c[r]
        T = next_pose(kin, i, J, q[i])
        for r in range(12):
            O[i, r] = T[r]


def test_column_is_the_subspace_moved_to_the_point(rng):
    """Each type's Jacobian column at p is its motion subspace (at the world origin) moved to p: [s_u + s_w x p; s_w]."""
    robot = _mixed_chain(rng)
    q, p = rng.uniform(-1, 1, robot.n), rng.normal(size=3)
    S, C, O = np.empty((robot.n, 6)), np.empty((robot.n, 6)), np.empty((robot.n, 12))
    _columns(robot._kin, q, *p, S, C, O)
    moved = np.hstack([S[:, 3:] + np.cross(S[:, :3], p), S[:, :3]])
    np.testing.assert_allclose(C, moved, rtol=0, atol=1e-14)
    frames = robot.fk_all(q)                                              # the kinematics entry point
    np.testing.assert_allclose(O[:, 9:], frames[1:, :3, 3], rtol=0, atol=1e-14)
    for i, j in enumerate(robot.joints):                                  # closed forms, per type
        F = frames[i] @ j.origin                                          # joint i's frame at q_i = 0
        z, o = F[:3, :3] @ j.axis, F[:3, 3]
        expected = {"R": np.r_[z, np.cross(o, z)], "P": np.r_[0, 0, 0, z],
                    "H": np.r_[z, np.cross(o, z) + j.pitch * z]}[j.type]
        np.testing.assert_allclose(S[i], expected, rtol=0, atol=1e-13)


def test_an_unknown_type_code_is_never_another_type():
    """A type code the joint model does not know makes every kernel report a non-finite result, not a value."""
    robot = kd.load("ur5")
    bad = robot._kd.copy()
    bad[2, abi.TYPE] = 7.0                                             # neither REVOLUTE, PRISMATIC nor HELICAL
    K, D = load("kinematics"), load("dynamics")
    q = np.full(6, 0.3)
    assert K.fk(robot._kin, q, 7, np.empty((4, 4))) == abi.OK
    assert K.fk(bad, q, 7, np.empty((4, 4))) == abi.OVERFLOW
    assert K.jacobian(bad, q, 7, np.empty((6, 6))) == abi.OVERFLOW
    assert D.rnea(bad, q, q, q, np.empty(6)) == abi.OVERFLOW
    assert D.crba(bad, q, np.empty((6, 6))) == abi.OVERFLOW
    assert D.aba(bad, q, q, q, np.empty(6)) != abi.OK
