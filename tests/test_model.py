"""Robot models: builders, robot files (round trip and errors), built-in robots, bad input."""

import numpy as np
import pytest
from conftest import random_q

import kinedyn as kd
from kinedyn import spatial
from kinedyn.errors import ArgumentError, ModelError, ModelNotFoundError, NonFiniteError, ShapeError
from kinedyn.model import Joint, Link

GOOD = """
kinedyn: 1
name: twolink
convention: standard
joints:
  - {name: shoulder, type: R, a: 1.0, alpha: 0, d: 0, theta: 0, qlim: [-180deg, 180deg],
     link: {mass: 1.0, com: [-0.5, 0, 0], inertia: {xx: 0, yy: 0.0833, zz: 0.0833}}}
  - {name: elbow, type: R, a: 1.0, alpha: 0, d: 0, theta: 0, qlim: [-pi, pi]}
configs:
  ready: [0, 90deg]
"""


def write(tmp_path, text, name="robot.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_every_builtin_robot_round_trips_through_a_robot_file(robot, tmp_path, rng):
    """to_yaml then load gives an equal robot with identical poses and compiled arrays."""
    path = robot.to_yaml(tmp_path / f"{robot.name}.yaml")
    again = kd.load(path)
    assert again == robot
    np.testing.assert_array_equal(again._kin, robot._kin)
    np.testing.assert_array_equal(again._dyn, robot._dyn)
    Q = random_q(robot, rng, size=5)
    np.testing.assert_array_equal(again.fk(Q), robot.fk(Q))


def test_general_robot_with_arbitrary_transforms_round_trips(tmp_path, rng):
    """A general-form robot (rotated origins, axes, base and tool) survives to_yaml and load exactly."""
    A, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    A *= np.sign(np.linalg.det(A))
    joints = [Joint("a", "R", origin=spatial.transform(A, [0.1, 0.2, 0.3]), axis=[1, 2, 3], offset=0.3,
                    qlim=[-1, 1], qd_max=2.0, tau_max=10.0, motor_inertia=1e-4, gear=50.0, viscous=1e-3,
                    coulomb=[0.1, -0.2]),
              Joint("b", "P", origin=spatial.xyz_rpy_to_transform([0, 0, 0.5], [0.1, 0.2, 0.3]), axis=[0, 1, 0])]
    links = [Link("l1", 2.0, [0.1, 0, 0], np.diag([0.1, 0.2, 0.25])), Link("l2", 1.0)]
    robot = kd.Robot(joints, links, base=spatial.transform(A), tool=spatial.transform(A.T, [0, 0, 0.1]),
                     name="general", configs={"home": [0.2, 0.1]})
    again = kd.load(robot.to_yaml(tmp_path / "general.yaml"))
    assert again == robot
    np.testing.assert_array_equal(again.fk([0.3, 0.2]), robot.fk([0.3, 0.2]))


def test_half_limited_joints_round_trip_and_files_get_the_usual_permissions(tmp_path):
    """A joint limited on one side only (URDF without upper=) survives to_yaml; files are not owner-only."""
    import os

    arm = kd.Robot([Joint("q1", "R", qlim=[-1.0, np.inf]), Joint("q2", "P", qlim=[-np.inf, 0.5])], name="half")
    path = arm.to_yaml(tmp_path / "half.yaml")
    assert kd.load(path) == arm
    np.testing.assert_array_equal(kd.load(path).qlim, [[-1.0, -np.inf], [np.inf, 0.5]])
    mask = os.umask(0o077)
    os.umask(mask)
    assert path.stat().st_mode & 0o777 == 0o666 & ~mask
    path.chmod(0o640)                                # rewriting a file keeps its permissions
    arm.to_yaml(path)
    assert path.stat().st_mode & 0o777 == 0o640


def test_dh_conventions_need_dh_rows():
    """A model declared standard or modified DH must have DH rows to write back; otherwise a ModelError."""
    with pytest.raises(ModelError, match="convention: 'standard' needs every joint built from a DH row"):
        kd.Robot([Joint("q1", "R")], convention="standard")


def test_robot_file_reads_angles_and_names(tmp_path):
    """Angle strings ('90deg', 'pi') are radians; names, limits, links and configs are read."""
    robot = kd.load(write(tmp_path, GOOD))
    assert robot.name == "twolink" and robot.joint_names == ("shoulder", "elbow")
    np.testing.assert_allclose(robot.qlim, [[-np.pi, -np.pi], [np.pi, np.pi]])
    np.testing.assert_allclose(robot.configs["ready"], [0.0, np.pi / 2])
    assert robot.links[0].mass == 1.0 and robot.links[0].inertia[2, 2] == 0.0833
    np.testing.assert_allclose(robot.fk("ready")[:3, 3], [1.0, 1.0, 0.0], atol=1e-15)


@pytest.mark.parametrize("text, message", [
    ("kinedyn: 1\njoints: [\n", "not valid YAML"),
    ("- just\n- a list\n", "mapping at the top level"),
    ("kinedyn: 2\njoints: [{a: 1}]\n", "format version"),
    ("kinedyn: 1\njoints: []\n", "joints: expected a non-empty list"),
    ("kinedyn: 1\nwheels: 4\njoints: [{a: 1}]\n", "unknown top-level fields"),
    ("kinedyn: 1\njoints: [{a: 1}, {name: elbow, a: one}]\n", "joint 2 (elbow): a: expected a number"),
    ("kinedyn: 1\njoints: [{name: j, type: X}]\n", "joint 1 (j): type"),
    ("kinedyn: 1\njoints: [{name: j, alpha: pi/zero}]\n", "joint 1 (j): alpha"),
    ("kinedyn: 1\njoints: [{name: j, alpha: pi/0}]\n", "joint 1 (j): alpha: expected a number, got 'pi/0'"),
    ("kinedyn: 1\njoints: [{name: j}]\ntool: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, .nan], [0, 0, 0, 1]]\n",
     "tool[2][3]: expected a finite number"),
    ("kinedyn: 1\njoints: [{name: j, colour: red}]\n", "joint 1 (j): unknown fields ['colour']"),
    ("kinedyn: 1\njoints: [{name: j, link: {mass: -1}}]\n", "joint 1 (j): link.mass"),
    ("kinedyn: 1\njoints: [{name: j, link: {mass: 1, inertia: {xx: 1, yy: 1, zz: -1}}}]\n",
     "positive semi-definite"),
    ("kinedyn: 1\njoints: [{name: j, link: {inertia: [1, 2, 3, 4, 5, 6]}}]\n", "link.inertia"),
    ("kinedyn: 1\njoints: [{name: j, qlim: [1, -1]}]\n", "joint 1 (j): qlim"),
    ("kinedyn: 1\njoints: [{name: j, origin: {xyz: [0, 0, 0]}}]\n", "belong to convention 'general'"),
    ("kinedyn: 1\nconvention: general\njoints: [{name: j, axis: [0, 0, 0]}]\n", "joint 1 (j): axis"),
    ("kinedyn: 1\njoints: [{name: j}]\nconfigs: {home: [1, 2]}\n", "configs.home"),
    ("kinedyn: 1\njoints: [{name: j}]\ntool: [[1, 0], [0, 1]]\n", "tool"),
    ("kinedyn: 1\njoints: [{name: j, motor: {gear: 0}}]\n", "gear"),
    ("kinedyn: 1\njoints: [{name: j}, {name: j}]\n", "names must be unique"),
])
def test_malformed_robot_files_name_file_joint_and_field(tmp_path, text, message):
    """Each mistake in a robot file is a ModelError naming the file (and the joint and field)."""
    path = write(tmp_path, text, "broken.yaml")
    with pytest.raises(ModelError, match="broken.yaml") as err:
        kd.load(path)
    assert message in str(err.value)


def test_unknown_names_and_missing_files():
    """Unknown robot names list the built-ins and the closest match; missing files say so."""
    with pytest.raises(ModelNotFoundError, match="did you mean 'puma560'") as err:
        kd.load("puma650")
    assert "panda" in str(err.value)
    with pytest.raises(ModelNotFoundError, match="does not exist"):
        kd.load("no/such/robot.yaml")
    with pytest.raises(ModelNotFoundError):
        kd.load(42)


def test_models_lists_the_builtin_robots():
    """kd.models() names the seven built-in robots of the foundation."""
    assert set(kd.models()) >= {"planar2r", "planar3r", "scara", "stanford", "puma560", "ur5", "panda"}


def test_builtin_robots_have_their_types_configs_and_sources():
    """Joint types, named configurations and a cited source for every built-in robot."""
    expected = {"planar2r": "RR", "planar3r": "RRR", "scara": "RRPR", "stanford": "RRPRRR",
                "puma560": "RRRRRR", "ur5": "RRRRRR", "panda": "RRRRRRR"}
    for name, types in expected.items():
        robot = kd.load(name)
        assert robot.joint_types == types
        assert {"zero", "ready"} <= set(robot.configs)
        assert len(robot.source) > 40
        assert robot.qlim.shape == (2, robot.n)
    assert {"stretched", "wrist_singular"} <= set(kd.load("puma560").configs)
    assert kd.load("panda").convention == "modified"


def test_puma560_carries_the_full_published_dynamics():
    """Puma 560 (Armstrong, Khatib & Burdick 1986 via Corke): link 2 mass, gear ratios, friction."""
    puma = kd.load("puma560")
    assert puma.links[1].mass == 17.4
    np.testing.assert_allclose([j.gear for j in puma.joints],
                               [-62.6111, 107.815, -53.7063, 76.0364, 71.923, 76.686])
    assert puma.joints[0].motor_inertia == 2.0e-4
    np.testing.assert_allclose(puma.joints[0].coulomb, [0.395, -0.435])
    assert puma.joints[0].viscous == 1.48e-3


def test_singular_configs_are_singular():
    """The 'stretched' poses lose rank: the planar arm's tip Jacobian, the Puma's wrist centre."""
    arm = kd.load("planar2r")
    assert np.linalg.matrix_rank(arm.jacobian(arm.configs["stretched"])[:2]) == 1
    puma = kd.load("puma560")
    wrist_centre = puma.jacobian(puma.configs["stretched"], 4)[:3, :3]
    s = np.linalg.svd(wrist_centre, compute_uv=False)
    assert s[-1] < 1e-12 * s[0]
    s = np.linalg.svd(puma.jacobian(puma.configs["wrist_singular"]), compute_uv=False)
    assert s[-1] < 1e-12 * s[0] and s[-2] > 1e-3 * s[0]


def test_models_are_immutable():
    """Attributes cannot be set, arrays are read-only, configs are copies; replace() gives a changed copy."""
    puma = kd.load("puma560")
    with pytest.raises(AttributeError, match="immutable"):
        puma.name = "other"
    with pytest.raises(ValueError):
        puma.base[0, 0] = 2.0
    with pytest.raises(ValueError):
        puma.joints[0].axis[0] = 1.0
    q = puma.configs["ready"]
    q[0] = 1.0                                  # a copy: the robot's configuration stays as it was
    assert puma.configs["ready"][0] == 0.0
    with pytest.raises(TypeError):
        puma.configs["new"] = np.zeros(6)
    moved = puma.replace(base=spatial.transform(translation=[0, 0, 1.0]))
    assert moved.fk(np.zeros(6))[2, 3] == pytest.approx(puma.fk(np.zeros(6))[2, 3] + 1.0)
    assert puma.base[2, 3] == 0.0


def test_from_dh_accepts_flat_keys_and_checks_its_arguments():
    """from_dh reads flat dynamics keys; bad conventions and rows are ModelErrors."""
    arm = kd.Robot.from_dh([{"a": 1.0, "mass": 2.0, "com": [-0.5, 0, 0], "gear": 10.0, "Jm": 1e-3},
                            {"a": 0.5, "type": "P"}])
    assert arm.links[0].mass == 2.0 and arm.joints[0].gear == 10.0 and arm.joint_types == "RP"
    with pytest.raises(ModelError, match="convention"):
        kd.Robot.from_dh([{"a": 1.0}], convention="craig")
    with pytest.raises(ModelError, match="at least one"):
        kd.Robot.from_dh([])
    with pytest.raises(ModelError, match="joint 1"):
        kd.Robot.from_dh(["not a row"])


@pytest.mark.parametrize("call, error, message", [
    (lambda r: r.fk([0.0] * 5), ShapeError, r"q: expected shape \(6,\) or \(N, 6\), got \(5,\)"),
    (lambda r: r.fk(np.zeros((2, 3, 6))), ShapeError, r"got \(2, 3, 6\)"),
    (lambda r: r.jacobian([0, 0, np.nan, 0, 0, 0]), NonFiniteError, "q: expected finite values, got nan at index 2"),
    (lambda r: r.fk_all([0, 0, 0, np.inf, 0, 0]), NonFiniteError, "index 3"),
    (lambda r: r.fk(np.full((3, 6), np.nan)), NonFiniteError, r"index \(0, 0\)"),
    (lambda r: r.fk(["a", "b", "c", "d", "e", "f"]), ArgumentError, "array of numbers"),
    (lambda r: r.fk(None), ArgumentError, "q: expected an array of numbers"),
    (lambda r: r.fk("readdy"), ArgumentError, "did you mean 'ready'"),
    (lambda r: r.ik(r.fk("ready"), q0="readdy"), ArgumentError, "q0: puma560 has no configuration 'readdy'"),
    (lambda r: r.fk(np.zeros(6), link=9), ArgumentError, "link: expected an integer 0..6"),
    (lambda r: r.fk(np.zeros(6), link="elbo"), ArgumentError, "link name"),
    (lambda r: r.jacobian(np.zeros(6), frame="world"), ArgumentError, "frame: expected 'base' or 'end'"),
    (lambda r: r.jacobian(np.zeros(6), point=[1, 2]), ShapeError, r"point: expected shape \(3,\)"),
    (lambda r: r.jacobian(np.zeros(6), kind="numeric"), ArgumentError, "kind: expected one of"),
    (lambda r: r.velocity(np.zeros(6), np.zeros(5)), ShapeError, "qd: expected shape"),
    (lambda r: r.velocity(np.zeros(6), np.zeros((2, 6))), ShapeError, "qd: expected shape"),
])
def test_bad_input_gets_a_clear_error_naming_the_argument(call, error, message):
    """Wrong shapes, NaN, inf, strings, unknown names: a kinedyn error that names the argument."""
    with pytest.raises(error, match=message):
        call(kd.load("puma560"))
