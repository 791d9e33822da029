"""Closed-form inverse kinematics: every solution reproduces the pose, all are found, singular and unreachable cases."""

import numpy as np
import pytest
from conftest import past_the_limits, random_q

import kinedyn as kd
from kinedyn import errors, spatial
from kinedyn.kinematics.ik import parse_mask

CLOSED = {"planar2r": 2, "planar3r": 2, "scara": 2, "puma560": 8, "ur5": 8}


def wrapped(d, types):
    """Joint differences with revolute ones taken modulo a full turn."""
    d = np.array(d, dtype=float)
    rev = np.array([t == "R" for t in types])
    d[..., rev] = np.remainder(d[..., rev] + np.pi, 2 * np.pi) - np.pi
    return d


def reproduces(robot, q, T, mask, tol=1e-9):
    """fk(q) equals T over the mask components (positions, and rotation angle via scipy)."""
    from scipy.spatial.transform import Rotation

    w = parse_mask(mask)[0] > 0
    with past_the_limits():            # the closed form returns branches outside the limits too
        F = kd.kinematics.fk(robot, q)
    dp = (T[:3, 3] - F[:3, 3])[w[:3]]
    rv = Rotation.from_matrix(T[:3, :3] @ F[:3, :3].T).as_rotvec()[w[3:]]
    return bool(np.all(np.abs(dp) <= tol) and np.all(np.abs(rv) <= tol))


@pytest.mark.parametrize("name", sorted(CLOSED))
def test_every_solution_reproduces_the_pose_and_all_are_found(name, rng):
    """Random poses: each solution reaches T, the solutions are distinct, and the q that made T is one of them."""
    robot = kd.load(name)
    counts = []
    for q in random_q(robot, rng, size=60):
        T = robot.fk(q)
        sols = robot.ik_all(T)
        counts.append(len(sols))
        assert 1 <= len(sols) <= CLOSED[name]
        for s in sols:
            assert reproduces(robot, s.q, T, sols.mask), s
            lo, hi = robot.qlim
            assert s.within_limits == bool(np.all((s.q >= lo - 1e-12) & (s.q <= hi + 1e-12)))
        Q = sols.q
        for i in range(len(Q)):
            for j in range(i):
                assert np.abs(wrapped(Q[i] - Q[j], robot.joint_types)).max() > 1e-6
        assert np.abs(wrapped(Q - q, robot.joint_types)).max(axis=1).min() < 1e-7
    assert np.mean(np.array(counts) == CLOSED[name]) >= (0.5 if name == "ur5" else 1.0)


@pytest.mark.parametrize("name", ["puma560", "ur5"])
def test_numerical_solutions_are_among_the_closed_form_ones(name, rng):
    """Every solution the numerical solver finds from random starts is one of the closed-form solutions."""
    robot = kd.load(name)
    for q in random_q(robot, rng, size=3):
        T = robot.fk(q)
        Q = robot.ik_all(T).q
        starts = random_q(robot, rng, size=40)
        sol = robot.ik(np.repeat(T[None], 40, axis=0), q0=starts, restarts=0, joint_limits=False)
        assert sol.success.sum() >= 10
        for qn in sol.q[sol.success]:
            assert np.abs(wrapped(Q - qn, robot.joint_types)).max(axis=1).min() < 1e-6


def test_puma_labels_match_the_geometry():
    """Shoulder right: reach along x1 (offset to the right); elbow up: above the shoulder-wrist line; flip: q5 > 0."""
    puma = kd.load("puma560")
    T = puma.fk(puma.configs["nominal"])
    sols = puma.ik_all(T)
    assert len({s.label for s in sols}) == 8
    for s in sols:
        with past_the_limits():                   # some branches are outside the limits
            F = kd.kinematics.fk_all(puma, s.q)
        shoulder, elbow, wrist = F[1][:3, 3], F[2][:3, 3], F[4][:3, 3]
        reach = (wrist - shoulder) @ F[1][:3, 0]
        assert ("shoulder right" in s.label) == (reach > 0)
        # above the line: the elbow's height against the line's height at the elbow's horizontal distance
        h = np.array([*(wrist - shoulder)[:2], 0.0])
        h /= np.linalg.norm(h)
        x_e, x_w = (elbow - shoulder) @ h, (wrist - shoulder) @ h
        above = (elbow - shoulder)[2] > (wrist - shoulder)[2] * x_e / x_w
        assert ("elbow up" in s.label) == above
        assert ("wrist flip" in s.label) == (s.q[4] > 0)
    nominal = [s for s in sols if np.allclose(s.q, puma.configs["nominal"])]
    assert [s.label for s in nominal] == ["shoulder right, elbow up, wrist flip"]


def test_planar_elbow_up_and_down():
    """The lecture's two-link arm reaching (1, 1): elbow at (0, 1) is up, at (1, 0) down."""
    arm = kd.load("planar2r")
    T = np.eye(4)
    T[:2, 3] = [1.0, 1.0]
    sols = arm.ik_all(T)
    by_label = {s.label: s.q for s in sols}
    assert np.allclose(by_label["elbow up"], [np.pi / 2, -np.pi / 2])
    assert np.allclose(by_label["elbow down"], [0.0, np.pi / 2])


def test_planar_stretched_folded_and_out_of_reach():
    """Stretched: 1 solution; folded onto the shoulder: q1 free; beyond 2 m or inside the hole: none."""
    arm = kd.load("planar2r")
    one = arm.ik_all(arm.fk([0.4, 0.0]))
    assert len(one) == 1 and one[0].label == "elbow straight" and np.allclose(one[0].q, [0.4, 0.0])
    folded = arm.ik_all(arm.fk(arm.configs["folded"]))
    assert len(folded) == 1 and folded[0].free_joint == 1
    for q1 in (-2.0, 0.5, 3.0):                  # q1 really is free: the tip stays on the shoulder
        assert np.allclose(arm.fk([q1, folded[0].q[1]])[:3, 3], 0.0, atol=1e-12)
    far = np.eye(4)
    far[0, 3] = 2.5
    none = arm.ik_all(far)
    assert len(none) == 0 and not none.reachable and none.reason.startswith("out of reach")
    short = kd.Robot.from_dh([{"a": 1.0}, {"a": 0.5}], name="short")
    hole = np.eye(4)
    hole[0, 3] = 0.2                             # |a1 - a2| = 0.5: inside the unreachable hole
    assert len(short.ik_all(hole)) == 0


def test_puma_wrist_singularity_frees_one_joint(rng):
    """q5 = 0: only q4 + q6 counts, q4 is free; q5 = 180 deg: only q6 - q4 counts."""
    puma = kd.load("puma560")
    for q5, moves in ((0.0, (1.0, -1.0)), (np.pi, (1.0, 1.0))):
        q = puma.configs["nominal"].copy()
        q[3], q[4], q[5] = 0.3, q5, -0.7
        with past_the_limits():                   # q5 = 180 deg is past the Puma's wrist limit
            T = kd.kinematics.fk(puma, q)
        sols = puma.ik_all(T)
        single = [s for s in sols if s.free_joint]
        assert single and all(s.free_joint == 4 and "free" in s.note for s in single)
        for s in single:
            assert s.q[3] == 0.0 and "wrist singular" in s.label
            for delta in (0.4, -1.3):            # moving q4 and q6 together keeps the pose
                moved = s.q + delta * np.array([0, 0, 0, moves[0], 0, moves[1]])
                assert reproduces(puma, moved, T, "all")
    assert "q4 is free" in puma.ik_all(puma.fk(puma.configs["wrist_singular"])).reason


def test_ur5_wrist_singularity_and_stretched_arm():
    """UR5 at q = 0 (q5 = 0: joint 6 free, elbow straight): every solution still reaches the pose."""
    ur5 = kd.load("ur5")
    for name in ("zero", "stretched"):
        T = ur5.fk(ur5.configs[name])
        sols = ur5.ik_all(T)
        assert len(sols) >= 1 and all(reproduces(ur5, s.q, T, "all") for s in sols)
        assert np.abs(wrapped(sols.q - ur5.configs[name], ur5.joint_types)).max(axis=1).min() < 1e-7 or \
            any(s.free_joint == 6 for s in sols)
    zero = ur5.ik_all(ur5.fk(ur5.configs["zero"]))
    assert any(s.free_joint == 6 and abs(s.q[4]) < 1e-12 for s in zero)


@pytest.mark.parametrize("name", ["puma560", "ur5", "scara", "planar3r"])
def test_unreachable_poses_have_no_solution(name):
    """A pose 3 m away has no closed-form solution, and the reason says so."""
    robot = kd.load(name)
    T = np.eye(4)
    T[0, 3] = 3.0
    sols = robot.ik_all(T)
    assert len(sols) == 0 and sols.reason.startswith("out of reach")


def test_family_from_the_dh_structure_with_base_tool_and_offsets(rng):
    """A renamed Puma-type arm with other lengths, joint offsets, a base and a tool is still solved."""
    rows = [{"alpha": np.pi / 2, "d": 0.5, "theta": 0.2}, {"a": 0.6, "theta": -0.3},
            {"a": 0.05, "alpha": -np.pi / 2, "d": 0.1}, {"alpha": np.pi / 2, "d": 0.55, "theta": 0.4},
            {"alpha": -np.pi / 2}, {"d": 0.08, "a": 0.02, "alpha": 0.3}]
    base = spatial.xyz_rpy_to_transform([0.3, -0.2, 0.1], [0.1, 0.2, 0.3])
    tool = spatial.xyz_rpy_to_transform([0.0, 0.05, 0.12], [0.0, 0.4, 0.0])
    arm = kd.Robot.from_dh(rows, name="my-arm", base=base, tool=tool)
    for q in rng.uniform(-2.5, 2.5, size=(20, 6)):
        T = arm.fk(q)
        sols = arm.ik_all(T)
        assert sols.family.startswith("Puma") and len(sols) == 8
        assert all(reproduces(arm, s.q, T, "all") for s in sols)
        assert np.abs(wrapped(sols.q - q, arm.joint_types)).max(axis=1).min() < 1e-7


def test_scara_with_upward_quill(rng):
    """A SCARA whose quill points up (alpha2 = 0) is solved too."""
    arm = kd.Robot.from_dh([{"a": 0.4, "d": 0.3}, {"a": 0.3}, {"type": "P", "theta": 0.5},
                            {"d": 0.05}], name="up-scara")
    for q in rng.uniform(-1.5, 1.5, size=(10, 4)):
        T = arm.fk(q)
        sols = arm.ik_all(T)
        assert len(sols) == 2 and all(reproduces(arm, s.q, T, "xyz wz") for s in sols)
        assert np.abs(wrapped(sols.q - q, arm.joint_types)).max(axis=1).min() < 1e-7


def test_no_closed_form_points_to_ik():
    """Panda (7 joints) and Stanford (RRPRRR) raise an error that names robot.ik."""
    for name in ("panda", "stanford"):
        robot = kd.load(name)
        with pytest.raises(errors.ArgumentError, match=r"robot\.ik") as info:
            robot.ik_all(robot.fk(robot.configs["ready"]))
        assert isinstance(info.value, kd.kinematics.NoClosedFormError)


def test_bad_target_is_named():
    """A target that is not a rigid transform is refused, naming T."""
    puma = kd.load("puma560")
    with pytest.raises(errors.ShapeError, match="T"):
        puma.ik_all(np.eye(3))
    with pytest.raises(errors.ArgumentError, match="T"):
        puma.ik_all(2 * np.eye(4))


def test_results_print_and_serialise():
    """ClosedFormIK prints one line per solution and converts to a dict."""
    puma = kd.load("puma560")
    sols = puma.ik_all(puma.fk(puma.configs["nominal"]))
    assert repr(sols).count("ClosedFormSolution") == 8
    data = sols.to_dict()
    assert data["family"].startswith("Puma") and len(data["solutions"]) == 8
    assert {"q", "label", "within_limits", "free_joint"} <= set(data["solutions"][0])


@pytest.mark.parametrize("name", sorted(CLOSED))
def test_closed_form_read_off_the_geometry_of_a_urdf(name, rng, tmp_path):
    """The same arm written as URDF (no DH table) is recognised from its axes, with the same labelled solutions."""
    robot = kd.load(name)
    path = tmp_path / f"{name}.urdf"
    robot.to_urdf(path)
    urdf = kd.load(path)
    assert urdf.convention == "general"
    for q in random_q(robot, rng, size=10):
        T = urdf.fk(q)
        sols = urdf.ik_all(T)
        assert sols.family == robot.ik_all(T).family
        assert all(reproduces(urdf, s.q, T, sols.mask) for s in sols)
        assert np.abs(wrapped(sols.q - q, urdf.joint_types)).max(axis=1).min() < 1e-7
        mine = {s.label for s in robot.ik_all(robot.fk(q)) if np.abs(wrapped(s.q - q, robot.joint_types)).max() < 1e-7}
        theirs = {s.label for s in sols if np.abs(wrapped(s.q - q, urdf.joint_types)).max() < 1e-7}
        assert mine == theirs


def test_closed_form_of_a_modified_dh_arm(rng):
    """A Puma-type arm given in modified (Craig) DH parameters is solved in closed form too."""
    rows = [{"d": 0.6}, {"alpha": -np.pi / 2}, {"a": 0.45, "d": 0.12}, {"a": 0.03, "alpha": -np.pi / 2, "d": 0.4},
            {"alpha": np.pi / 2}, {"alpha": -np.pi / 2}]
    arm = kd.Robot.from_dh(rows, convention="modified", name="craig-puma",
                           tool=spatial.transform(translation=[0.0, 0.0, 0.1]))
    for q in rng.uniform(-2.5, 2.5, size=(10, 6)):
        T = arm.fk(q)
        sols = arm.ik_all(T)
        assert sols.family.startswith("Puma") and len(sols) == 8
        assert all(reproduces(arm, s.q, T, "all") for s in sols)
        assert np.abs(wrapped(sols.q - q, arm.joint_types)).max(axis=1).min() < 1e-7
