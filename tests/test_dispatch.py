"""The dispatch between the public functions and the kernels: options on the fast path, dtypes, finite results.

The fast path (ndarrays straight to a kernel entry point with the option as an
argument or flag) is checked against the validating path (lists: validated,
then the general kernel) and, for the physics, against Pinocchio in
test_pinocchio.py.
"""

import ast
from pathlib import Path

import numpy as np
import pytest

import kinedyn as kd
from kinedyn import _dispatch
from kinedyn.errors import ArgumentError, NonFiniteError, ShapeError


@pytest.fixture(scope="module")
def ur5():
    return kd.load("ur5")


def _state(robot, seed=0):
    rng = np.random.default_rng(seed)
    return rng.uniform(-1, 1, robot.n), rng.normal(size=robot.n), rng.normal(size=robot.n), rng


def test_options_on_the_fast_path_equal_the_validating_path(ur5):
    """Every option of rnea, fdyn, gravity_torques, jacobian, jacobian_dot and fk gives what the list path gives."""
    q, qd, qdd, rng = _state(ur5)
    g, F, p = rng.normal(size=3) * 9, rng.normal(size=(ur5.n, 6)), rng.normal(size=3) * 0.1
    L = [list(x) for x in (q, qd, qdd)]
    for opts in ({"friction": False}, {"gravity": g}, {"gravity": 0}, {"f_ext": F}, {"f_ext": F, "friction": False},
                 {"gravity": g, "friction": False}, {"gravity": g, "f_ext": F, "friction": False}):
        slow = {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in opts.items()}
        assert np.allclose(ur5.rnea(q, qd, qdd, **opts), ur5.rnea(*L, **slow), rtol=0, atol=1e-12), opts
        assert np.allclose(ur5.fdyn(q, qd, qdd, **opts), ur5.fdyn(*L, **slow), rtol=0, atol=1e-10), opts
    assert np.allclose(ur5.gravity_torques(q, gravity=g), ur5.gravity_torques(L[0], gravity=list(g)), atol=1e-12)
    for kw in ({"link": 3}, {"point": p}, {"frame": "end"}, {"link": "tool", "point": p, "frame": "end"}):
        slow = {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in kw.items()}
        assert np.allclose(ur5.jacobian(q, **kw), ur5.jacobian(L[0], **slow), atol=1e-14), kw
        assert np.allclose(ur5.jacobian_dot(q, qd, **kw), ur5.jacobian_dot(L[0], L[1], **slow), atol=1e-13), kw
        assert np.allclose(ur5.acceleration(q, qd, qdd, **kw), ur5.acceleration(*L, **slow), atol=1e-13), kw
    assert np.array_equal(ur5.fk(q, link=2), ur5.fk(L[0], link=np.int64(2)))


def test_options_match_their_definitions(ur5):
    """friction=False removes friction_torques; gravity=0 removes G; f_ext subtracts J^T F (independent routes)."""
    q, qd, qdd, rng = _state(ur5, 1)
    full = ur5.rnea(q, qd, qdd)
    assert np.allclose(full - ur5.rnea(q, qd, qdd, friction=False), ur5.friction_torques(qd), atol=1e-12)
    assert np.allclose(full - ur5.rnea(q, qd, qdd, gravity=0), ur5.gravity_torques(q), atol=1e-12)
    F = np.zeros((ur5.n, 6))
    F[-1] = rng.normal(size=6)
    J = ur5.jacobian(q, link=ur5.n)  # the wrench acts at the origin of the last link frame, base coordinates
    assert np.allclose(ur5.rnea(q, qd, qdd, f_ext=F), full - J.T @ F[-1], atol=1e-10)


def test_batches_take_every_option(ur5):
    """A batch with options equals the single calls row by row (shared and per-row f_ext)."""
    rng = np.random.default_rng(2)
    Q, QD, QDD = (rng.normal(size=(4, ur5.n)) for _ in range(3))
    F = rng.normal(size=(4, ur5.n, 6))
    g = np.array([0.0, 1.0, -9.0])
    tau = ur5.rnea(Q, QD, QDD, gravity=g, f_ext=F, friction=False)
    shared = ur5.fdyn(Q, QD, QDD, f_ext=F[0])
    for i in range(4):
        assert np.allclose(tau[i], ur5.rnea(Q[i], QD[i], QDD[i], gravity=g, f_ext=F[i], friction=False), atol=1e-12)
        assert np.allclose(shared[i], ur5.fdyn(Q[i], QD[i], QDD[i], f_ext=F[0]), atol=1e-10)


@pytest.mark.parametrize("bad, word", [(np.ones(6, complex), "complex"), (np.ones(6, bool), "booleans"),
                                       (np.array(["1"] * 6), "strings"), ([True] * 6, "booleans"),
                                       (np.array(["2020-01-01"] * 6, "datetime64[D]"), "dates"),
                                       (np.array([1.0] * 6, object), "objects"), ([1j] * 6, "complex")])
def test_dtypes_are_refused_naming_the_argument(ur5, bad, word):
    """complex, bool, str, datetime and object arrays are refused (never converted), naming the argument."""
    q = np.zeros(6)
    for call, name in ((lambda: ur5.rnea(bad, q, q), "q"), (lambda: ur5.rnea(q, bad, q), "qd"),
                       (lambda: ur5.fdyn(q, q, bad), "tau"), (lambda: ur5.jacobian(bad), "q"),
                       (lambda: ur5.fk(bad), "q"), (lambda: ur5.inertia(bad), "q")):
        with pytest.raises(ArgumentError, match=f"^{name}: .*{word}"):
            call()
    with pytest.raises(ArgumentError, match="^gravity: .*"):
        ur5.rnea(q, q, q, gravity=bad[:3])
    with pytest.raises(ArgumentError, match="^point: .*"):
        ur5.jacobian(q, point=bad[:3])


def test_ints_are_converted(ur5):
    """Integer arrays are fine: the same result as their float values."""
    qi = np.array([1, 0, -1, 2, 0, 1])
    assert np.array_equal(ur5.rnea(qi, qi, qi), ur5.rnea(qi.astype(float), qi * 1.0, qi * 1.0))
    assert np.array_equal(ur5.jacobian(qi, point=np.array([0, 0, 1])), ur5.jacobian(qi * 1.0, point=[0.0, 0, 1]))


@pytest.mark.filterwarnings("ignore::kinedyn.errors.JointLimitWarning")  # far outside the limits on purpose
def test_overflow_is_a_named_error(ur5):
    """Finite inputs whose result overflows raise NonFiniteError naming the input (single and batched)."""
    q = np.zeros(6)
    with pytest.raises(NonFiniteError, match="^rnea: .*overflowed.*qd"):
        ur5.rnea(q, np.full(6, 1e200), q)
    with pytest.raises(NonFiniteError, match="^rnea: .*qd"):
        ur5.rnea(np.zeros((3, 6)), np.full((3, 6), 1e200), np.zeros((3, 6)), friction=False)
    with pytest.raises(NonFiniteError, match="^gravity_torques: .*gravity"):
        ur5.gravity_torques(q, gravity=[0.0, 0.0, 1e308])
    with pytest.raises(NonFiniteError, match="^fdyn: .*qd"):
        ur5.fdyn(q, np.full(6, 1e200), q)
    with pytest.raises(NonFiniteError, match="^acceleration: .*qd"):  # quadratic in qd: (1e200)^2 overflows
        ur5.acceleration(q, np.full(6, 1e200), q)
    with pytest.raises(NonFiniteError, match="^inertia: .*q"):
        kd.load("stanford").inertia(np.full(6, 1e160))                  # a prismatic joint: m d^2


def test_wrong_shapes_on_the_fast_path_are_named(ur5):
    """ndarrays of the wrong shape reach the kernel first, then a ShapeError names them."""
    q = np.zeros(6)
    with pytest.raises(ShapeError, match="^point: expected shape \\(3,\\)"):
        ur5.jacobian(q, point=np.zeros(2))
    with pytest.raises(ShapeError, match="^point:"):
        ur5.jacobian_dot(q, q, point=np.zeros(4))
    with pytest.raises(ShapeError, match="^f_ext:"):
        ur5.rnea(q, q, q, f_ext=np.zeros((6, 5)))
    with pytest.raises(ShapeError, match="^gravity:"):
        ur5.rnea(q, q, q, gravity=np.zeros(2))
    with pytest.raises(ShapeError, match="^qdd:"):
        ur5.rnea(q, q, np.zeros(5), friction=False)
    with pytest.raises(ArgumentError, match="^friction:"):
        ur5.rnea(q, q, q, friction="no")
    with pytest.raises(ArgumentError, match="^link:"):
        ur5.fk(q, link=7)


def test_read_only_and_strided_arrays_work(ur5):
    """A configuration of robot.configs (read-only) and a strided view give the values of a plain copy."""
    q = ur5.config("home") if "home" in ur5.configs else ur5.config(next(iter(ur5.configs)))
    big = np.zeros((6, 2))
    big[:, 0] = q
    for arr in (q, big[:, 0]):
        assert np.array_equal(ur5.rnea(arr, arr, arr, friction=False), ur5.rnea(*(np.array(arr),) * 3, friction=False))
        assert np.array_equal(ur5.jacobian(arr, point=arr[:3]), ur5.jacobian(np.array(arr), point=np.array(arr[:3])))


def test_flags_and_codes_agree_with_the_kernels():
    """The dispatch's flag bits and frame code are the kernels' own values."""
    from kinedyn._kernels import kinematics, spatial_ops

    assert (_dispatch.FRICTION, _dispatch.FEXT, _dispatch.MODEL_GRAVITY, _dispatch.FEXT_SHARED) == \
        (spatial_ops.FRICTION, spatial_ops.FEXT, spatial_ops.MODEL_GRAVITY, spatial_ops.FEXT_SHARED)
    assert _dispatch.LOCAL == kinematics.LOCAL
    assert len(set(_dispatch.STATUS.values())) == len(_dispatch.STATUS)


def test_wrappers_reach_the_kernels_only_through_the_dispatch():
    """The kinematics and dynamics wrappers and simulate import no kernel module: they call kinedyn._dispatch."""
    root = Path(kd.__file__).parent
    for rel in ("dynamics/rnea.py", "dynamics/fdyn.py", "dynamics/gravity.py", "dynamics/coriolis.py",
                "dynamics/inertia.py", "dynamics/simulate.py", "kinematics/fk.py", "kinematics/jacobian.py",
                "kinematics/acceleration.py"):
        tree = ast.parse((root / rel).read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.module and "_kernels" in node.module:
                names = {a.name for a in node.names}   # the numba-free interface constants only
                assert node.module.endswith(("abi", "layout")) or names <= {"abi", "layout"}, (rel, node.module)
            if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name):
                assert node.value.id not in ("K", "KB"), (rel, node.attr)
