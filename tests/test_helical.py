"""The helical (screw) joint: model, robot files, kinematics, dynamics, IK, Lagrange, URDF refusal, CLI.

The Pinocchio oracle over random chains mixing R, P and H joints is in ``tests/test_pinocchio.py``
(``helical*`` cases, ``pin.JointModelHelicalUnaligned``); here Pinocchio's axis-aligned
``JointModelHX/HY/HZ`` are a second, independent construction of a helical chain.
"""

import json
import pickle
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from scipy.spatial.transform import Rotation

import kinedyn as kd
import pinocchio as pin
from kinedyn.cli import main
from kinedyn.errors import ModelError
from kinedyn.kinematics.ik_closed import NoClosedFormError
from kinedyn.model import Joint, Link
from kinedyn.model.joint import BOUNDS

from pin_helpers import model_of

SCREW = str(Path(__file__).resolve().parent.parent / "examples" / "screw.yaml")


def _transform(rng, scale=0.3):
    T = np.eye(4)
    T[:3, :3] = Rotation.from_rotvec(rng.normal(size=3)).as_matrix()
    T[:3, 3] = rng.uniform(-scale, scale, 3)
    return T


def _chain(rng, types="HRPH", masses=True, unit_axes=False):
    """A chain of the given joint types: arbitrary axes (or x, y, z), placements, offsets, pitches, base, tool,
    masses."""
    joints, links = [], []
    for i, t in enumerate(types):
        A = rng.normal(size=(3, 3))
        axis = np.eye(3)[rng.integers(3)] if unit_axes else rng.normal(size=3)
        joints.append(Joint(f"j{i + 1}", t, origin=_transform(rng), axis=axis,
                            offset=rng.uniform(-0.5, 0.5), frame=_transform(rng),
                            pitch=rng.uniform(0.02, 0.2) * rng.choice([-1, 1]) if t == "H" else 0.0))
        links.append(Link(f"l{i + 1}", mass=rng.uniform(0.5, 2.0) if masses else 0.0,
                          com=rng.uniform(-0.2, 0.2, 3), inertia=A @ A.T * 0.01 + 0.01 * np.eye(3)))
    return kd.Robot(joints, links, base=_transform(rng, 1.0), tool=_transform(rng), name="screws")


def _screw_motion(axis, pitch, th):
    """Rotation ``th`` about the unit ``axis`` and translation ``pitch * th`` along it (scipy's rotation)."""
    T = np.eye(4)
    T[:3, :3] = Rotation.from_rotvec(axis * th).as_matrix()
    T[:3, 3] = pitch * th * axis
    return T


def test_joint_pitch_rules():
    """A helical joint needs a non-zero bounded pitch; R and P refuse one; pitch is in ==, pickle and repr."""
    with pytest.raises(ModelError, match="pitch 0 is revolute"):
        Joint("s", "H")
    with pytest.raises(ModelError, match="only a helical joint"):
        Joint("r", "R", pitch=0.1)
    with pytest.raises(ModelError, match="only a helical joint"):
        Joint("p", "P", pitch=0.1)
    with pytest.raises(ModelError, match="'s': pitch: expected a finite number"):
        Joint("s", "H", pitch=np.nan)
    with pytest.raises(ModelError, match="beyond the bound"):
        Joint("s", "H", pitch=2 * BOUNDS["pitch"])
    with pytest.raises(ModelError, match="'H' \\(helical\\)"):
        Joint("x", "X")
    a, b = Joint("s", "H", pitch=0.01), Joint("s", "H", pitch=0.02)
    assert a != b and a == Joint("s", "H", pitch=0.01)
    assert pickle.loads(pickle.dumps(a, protocol=5)) == a
    assert "H," in repr(a) and "pitch=0.01 m/rad" in repr(a)


def test_fk_is_the_screw_motion():
    """One helical joint: fk = base @ origin @ (rotation th about the axis, slide pitch * th) @ frame @ tool."""
    rng = np.random.default_rng(3)
    robot = _chain(rng, "H", masses=False)
    j = robot.joints[0]
    for q in rng.uniform(-3, 3, 4):
        ref = robot.base @ j.origin @ _screw_motion(j.axis, j.pitch, q + j.offset) @ j.frame @ robot.tool
        assert np.abs(robot.fk([q]) - ref).max() < 1e-12
    # a full turn of the screw moves the tool by 2 pi * pitch along the (world) axis and turns it back
    q = 0.3
    z = (robot.base @ j.origin)[:3, :3] @ j.axis
    step = robot.fk([q + 2 * np.pi])[:3, 3] - robot.fk([q])[:3, 3]
    assert np.abs(step - 2 * np.pi * j.pitch * z).max() < 1e-12


def test_jacobian_columns_match_finite_differences_and_the_screw_formula():
    """J of a mixed R/P/H chain: central differences of fk, and the column [z x (p - o) + h z; z] from fk_all."""
    rng = np.random.default_rng(5)
    robot = _chain(rng, "HRPHR", masses=False)
    q = rng.uniform(-1, 1, robot.n)
    J = robot.jacobian(q)
    eps = 1e-6
    for i in range(robot.n):
        dq = np.zeros(robot.n)
        dq[i] = eps
        Tp, Tm = robot.fk(q + dq), robot.fk(q - dq)
        v = (Tp[:3, 3] - Tm[:3, 3]) / (2 * eps)
        w = Rotation.from_matrix(Tp[:3, :3] @ Tm[:3, :3].T).as_rotvec() / (2 * eps)
        assert np.abs(J[:, i] - np.r_[v, w]).max() < 1e-8, i
    frames, p = robot.fk_all(q), robot.fk(q)[:3, 3]
    for i, j in enumerate(robot.joints):
        F = frames[i] @ j.origin                      # joint frame i at q_i = 0: its axis through its origin
        z, o = F[:3, :3] @ j.axis, F[:3, 3]
        col = {"R": np.r_[np.cross(z, p - o), z], "P": np.r_[z, 0, 0, 0],
               "H": np.r_[np.cross(z, p - o) + j.pitch * z, z]}[j.type]
        assert np.abs(J[:, i] - col).max() < 1e-12, i


def test_hessian_and_com_jacobian_match_finite_differences():
    """The kinematic Hessian and the centre-of-mass Jacobian of a helical chain: central differences."""
    rng = np.random.default_rng(8)
    robot = _chain(rng, "RHPH")
    q, eps = rng.uniform(-1, 1, robot.n), 1e-6
    H = robot.hessian(q)
    for i in range(robot.n):
        dq = np.zeros(robot.n)
        dq[i] = eps
        dJ = (robot.jacobian(q + dq) - robot.jacobian(q - dq)) / (2 * eps)
        assert np.abs(H[i] - dJ).max() < 1e-7, i
        dc = (robot.com(q + dq) - robot.com(q - dq)) / (2 * eps)
        assert np.abs(robot.com_jacobian(q)[:, i] - dc).max() < 1e-8, i


def test_axis_aligned_helical_joints_match_pinocchio_hx_hy_hz():
    """A chain of helical joints about x, y, z equals Pinocchio's JointModelHX/HY/HZ: fk, J, rnea, crba, aba."""
    rng = np.random.default_rng(13)
    axes = np.eye(3)
    joints, links = [], []
    model = pin.Model()
    model.gravity = pin.Motion(np.r_[0, 0, -9.81, 0, 0, 0])
    parent = 0
    for i, (k, pitch) in enumerate(zip((0, 1, 2, 2), (0.05, -0.1, 0.2, 0.03))):
        T = _transform(rng)
        A = rng.normal(size=(3, 3))
        link = Link(f"l{i}", mass=rng.uniform(0.5, 2.0), com=rng.uniform(-0.2, 0.2, 3),
                    inertia=A @ A.T * 0.01 + 0.01 * np.eye(3))
        joints.append(Joint(f"h{i}", "H", origin=T, axis=axes[k], pitch=pitch))
        links.append(link)
        jm = (pin.JointModelHX, pin.JointModelHY, pin.JointModelHZ)[k](pitch)
        parent = model.addJoint(parent, jm, pin.SE3(T[:3, :3], T[:3, 3]), f"h{i}")
        model.appendBodyToJoint(parent, pin.Inertia(link.mass, link.com, link.inertia), pin.SE3.Identity())
    robot = kd.Robot(joints, links)
    data = model.createData()
    for _ in range(3):
        q, qd, qdd = (rng.normal(size=4) for _ in range(3))
        pin.forwardKinematics(model, data, q)
        assert np.abs(robot.fk(q) - data.oMi[4].homogeneous).max() < 1e-12
        Jp = pin.computeJointJacobian(model, data, q, 4)          # in joint 4's frame (LOCAL)
        assert np.abs(robot.jacobian(q, frame="end") - Jp).max() < 1e-12
        assert np.abs(robot.rnea(q, qd, qdd) - pin.rnea(model, data, q, qd, qdd)).max() < 1e-10
        assert np.abs(robot.inertia(q) - pin.crba(model, data, q)).max() < 1e-12
        tau = rng.normal(size=4)
        assert np.abs(robot.fdyn(q, qd, tau) - pin.aba(model, data, q, qd, tau)).max() < 1e-9


def test_unaligned_helper_is_pinocchios_helical_joint():
    """The oracle helper builds pin.JointModelHelicalUnaligned with our axis and pitch (the oracle itself)."""
    robot = _chain(np.random.default_rng(2), "HRH")
    model, _, _ = model_of(robot)
    helical = [model.joints[k + 1] for k, t in enumerate(robot.joint_types) if t == "H"]
    assert [j.shortname() for j in helical] == ["JointModelHelicalUnaligned"] * 2


def test_lagrange_matches_newton_euler_on_a_helical_chain():
    """Symbolic Euler–Lagrange M, C, G of an H-R-H-P DH chain equal crba, the Coriolis matrix and gravity."""
    rng = np.random.default_rng(21)
    rows = [{"type": "H", "pitch": 0.05, "a": 0.3, "alpha": "pi/2", "d": 0.1, "theta": 0.2},
            {"type": "R", "a": 0.4, "d": -0.1},
            {"type": "H", "pitch": -0.02, "alpha": "-pi/2", "a": 0.1},
            {"type": "P", "alpha": "pi/2", "d": 0.3}]
    for row in rows:
        row.update(mass=rng.uniform(0.5, 2.0), com=[0.1, -0.05, 0.02], inertia={"xx": 0.02, "yy": 0.03, "zz": 0.01})
    robot = kd.Robot.from_dh(rows, gravity=[0.5, -1.0, -9.81], name="screws")
    model = kd.lagrange(robot, simplify=False)
    assert "H" in robot.joint_types and model.q[0] in model.M.free_symbols | model.G.free_symbols
    f = model.numeric()
    for _ in range(2):
        q, qd, qdd = (rng.normal(size=robot.n) for _ in range(3))
        assert np.abs(f.M(q) - robot.inertia(q)).max() < 1e-10
        assert np.abs(f.C(q, qd) - robot.coriolis(q, qd)).max() < 1e-10
        assert np.abs(f.G(q) - robot.gravity_torques(q)).max() < 1e-10
        assert np.abs(f.tau(q, qd, qdd) - robot.rnea(q, qd, qdd, friction=False)).max() < 1e-10


def test_lagrange_pitch_enters_the_potential_energy():
    """A lone vertical screw lifting mass m by pitch per radian: G = m g h exactly, M = I_zz + m h²."""
    m, h, izz = 2.0, 0.05, 0.3
    robot = kd.Robot([Joint("s", "H", pitch=h)], [Link("nut", mass=m, inertia=np.diag([0.1, 0.1, izz]))])
    model = kd.lagrange(robot, simplify=True)
    g = sp.Rational(981, 100)
    assert sp.simplify(model.G[0] - sp.nsimplify(m * h) * g) == 0
    assert sp.simplify(model.M[0, 0] - sp.nsimplify(izz + m * h * h)) == 0
    assert abs(robot.gravity_torques([0.7])[0] - m * h * 9.81) < 1e-12


def test_ik_on_a_helical_chain():
    """Numerical IK reaches poses of the screw arm, also beyond half a turn of the screw (no 2 pi wrapping)."""
    robot = kd.load(SCREW)
    rng = np.random.default_rng(4)
    lo, hi = robot.qlim
    assert robot.task_labels == ("vx", "vy", "vz")          # three joints: the tool's position
    for q in [np.array([5.0, 0.4, -0.6]), *rng.uniform(lo * 0.9, hi * 0.9, (3, robot.n))]:
        T = robot.fk(q)
        sol = robot.ik(T, q0=q + rng.normal(scale=0.05, size=robot.n))
        assert sol.success, sol
        assert np.abs(robot.fk(sol.q)[:3, 3] - T[:3, 3]).max() < 1e-9
    sol = robot.ik(robot.fk([5.0, 0.4, -0.6]), q0=[4.9, 0.4, -0.6])
    assert abs(sol.q[0] - 5.0) < 1e-7           # the screw's height fixes its angle: 5 rad, not 5 - 2 pi
    with pytest.raises(NoClosedFormError, match="'screw' is helical"):
        robot.ik_all(robot.fk(robot.configs["ready"]))
    arm = kd.load("planar2r")                      # its DH table has a closed form; with a screw shoulder, none
    j = arm.joints[0]
    screwed = arm.replace(joints=(Joint(j.name, "H", origin=j.origin, frame=j.frame, dh=j.dh, pitch=0.01),
                                  arm.joints[1]))
    from kinedyn.kinematics.ik_closed import family_of
    assert family_of(arm) is not None and family_of(screwed) is None
    with pytest.raises(NoClosedFormError, match="'shoulder' is helical"):
        screwed.ik_all(screwed.fk([0.3, 0.4]))


def test_limits_and_sampling_treat_a_helical_q_as_an_angle():
    """random_q draws an unlimited helical joint from [-pi, pi]; the limit message speaks radians."""
    robot = kd.Robot([Joint("s", "H", pitch=0.01), Joint("p", "P", qlim=[0, 1])])
    Q = robot.random_q(2000, seed=0)
    assert -np.pi <= Q[:, 0].min() < -3.0 and 3.0 < Q[:, 0].max() <= np.pi
    from kinedyn.model.limits import limit_message
    screw = kd.load(SCREW)
    assert "= 7 rad is outside its limits" in limit_message(screw, [7.0, 0, 0])


def test_lock_a_helical_joint():
    """Locking the screw at q1 gives the same tool pose, the same other Jacobian columns and torques."""
    robot = kd.load(SCREW)
    q = np.array([1.3, 0.2, -0.5])
    locked = robot.lock([0], q)
    assert np.abs(locked.fk(q[1:]) - robot.fk(q)).max() < 1e-12
    assert np.abs(locked.jacobian(q[1:]) - robot.jacobian(q)[:, 1:]).max() < 1e-12
    qd, qdd = np.array([0.0, 0.3, -0.2]), np.array([0.0, 0.5, 0.1])
    assert np.abs(locked.rnea(q[1:], qd[1:], qdd[1:]) - robot.rnea(q, qd, qdd)[1:]).max() < 1e-12


def test_robot_file_round_trip_and_spellings(tmp_path):
    """type: helical / H with pitch: loads, writes back and reloads equal, with identical compiled arrays."""
    robot = kd.load(SCREW)
    assert robot.joint_types == "HRR" and robot.joints[0].pitch == pytest.approx(0.02 / (2 * np.pi), rel=1e-15)
    back = kd.load(robot.to_yaml(tmp_path / "s.yaml"))
    assert back == robot and np.array_equal(back._kd, robot._kd)
    text = (tmp_path / "s.yaml").read_text()
    short = tmp_path / "h.yaml"
    short.write_text(text.replace("type: H", "type: helical") if "type: H" in text else text)
    assert kd.load(short) == robot
    chain = _chain(np.random.default_rng(9), "HPRH", unit_axes=True)   # (a normalised random axis may move 1 ulp)
    assert kd.load(chain.to_yaml(tmp_path / "c.yaml")) == chain
    assert pickle.loads(pickle.dumps(chain, protocol=5)) == chain


@pytest.mark.parametrize("joint, message", [
    ("{name: s, type: helical, a: 1}", "joint 1 (s): pitch: a helical joint needs its pitch"),
    ("{name: s, type: helical, pitch: 0, a: 1}", "joint 1 (s): pitch: expected a non-zero pitch"),
    ("{name: s, type: helical, pitch: lots, a: 1}", "joint 1 (s): pitch: expected a number"),
    ("{name: s, type: helical, pitch: 1e9, a: 1}", "joint 1 (s): pitch: 1e+09 m/rad is beyond the bound"),
    ("{name: s, type: R, pitch: 0.1, a: 1}", "joint 1 (s): pitch: only a helical joint"),
    ("{name: s, type: screw, a: 1}", "joint 1 (s): type: expected R (revolute), P (prismatic) or H (helical"),
])
def test_bad_pitch_in_a_robot_file_names_file_joint_and_field(tmp_path, joint, message):
    """A bad pitch or type is a ModelError naming the file, the joint and the field."""
    path = tmp_path / "bad.yaml"
    path.write_text(f"kinedyn: 1\nname: bad\nconvention: standard\njoints:\n  - {joint}\n")
    with pytest.raises(ModelError) as err:
        kd.load(path)
    assert "bad.yaml" in str(err.value) and message in str(err.value), str(err.value)


def test_urdf_export_refuses_a_helical_joint(tmp_path, capsys):
    """to_urdf raises a ModelError naming the joint; `kinedyn urdf` says so in one line, exit 2, no file."""
    robot = kd.load(SCREW)
    with pytest.raises(ModelError, match="joint 'screw' is helical.*URDF"):
        robot.to_urdf(tmp_path / "x.urdf")
    out = tmp_path / "y.urdf"
    code = main(["urdf", SCREW, str(out)])
    stdout, stderr = capsys.readouterr()
    assert code == 2 and not out.exists()
    assert len(stderr.strip().splitlines()) == 1 and "helical" in stderr and "Traceback" not in stderr


def test_cli_info_shows_type_and_pitch(capsys):
    """`kinedyn info` shows the H type and the pitch column; --json carries type and pitch."""
    assert main(["info", SCREW]) == 0
    out = capsys.readouterr().out
    assert "pitch" in out and "0.0031831" in out and " H " in out
    assert main(["info", SCREW, "--json"]) == 0
    joints = json.loads(capsys.readouterr().out)["joints"]
    assert joints[0]["type"] == "H" and joints[0]["pitch"] == pytest.approx(0.02 / (2 * np.pi), rel=1e-15)
    assert "pitch" not in joints[1]


def test_batches_and_regressor_of_a_helical_chain():
    """Batched fk, jacobian, rnea, fdyn equal the single calls row by row; the regressor reproduces rnea."""
    rng = np.random.default_rng(17)
    robot = _chain(rng, "HRHP")
    Q, QD, QDD = (rng.normal(size=(4, robot.n)) for _ in range(3))
    T, J = robot.fk(Q), robot.jacobian(Q)
    tau, qdd = robot.rnea(Q, QD, QDD), robot.fdyn(Q, QD, QDD)
    for i in range(len(Q)):
        assert np.array_equal(T[i], robot.fk(Q[i])) and np.array_equal(J[i], robot.jacobian(Q[i]))
        assert np.abs(tau[i] - robot.rnea(Q[i], QD[i], QDD[i])).max() < 1e-12
        assert np.abs(qdd[i] - robot.fdyn(Q[i], QD[i], QDD[i])).max() < 1e-10
        Y = robot.regressor(Q[i], QD[i], QDD[i])
        assert np.abs(Y @ robot.dynamic_parameters() - tau[i]).max() < 1e-10


def test_whole_turn_wrapping_leaves_helical_joints_alone():
    """Parallel position solving and IK setup wrap revolute angles by whole turns, never a helical one."""
    from types import SimpleNamespace

    from kinedyn.kinematics.ik_task import setup
    from kinedyn.parallel.position import wrap_joints
    legs = SimpleNamespace(joint_types="RHR", qlim=np.array([[-np.inf, -np.inf, -1.0], [np.inf, np.inf, 1.0]]))
    q = wrap_joints(legs, [7.0, 7.0, 7.0 - 2 * np.pi])
    assert q[0] == pytest.approx(7.0 - 2 * np.pi) and q[1] == 7.0 and q[2] == pytest.approx(7.0 - 2 * np.pi)
    free = kd.Robot([Joint("r", "R"), Joint("h", "H", pitch=0.01), Joint("h2", "H", pitch=0.01, qlim=[-7, 7])])
    assert setup(free).lim[4].tolist() == [1.0, 0.0, 0.0]        # only the revolute joint may wrap (row 4)
