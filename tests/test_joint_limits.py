"""Out-of-limit joint values: a JointLimitWarning naming the joint and the limit, from every call and --q.

The kernels compare q with the limits after computing (status OUTSIDE_LIMITS, batched: a count), so a
single array, a list and a batch are all checked; the result is the one the same robot without limits
gives (the independent route: a model whose kernels see no limit).
"""

import ast
import dataclasses
import warnings
from pathlib import Path

import numpy as np
import pytest
import yaml

import kinedyn as kd
from kinedyn._kernels import abi
from kinedyn.cli import main
from kinedyn.errors import JointLimitWarning
from kinedyn.model import limits

DATA = Path(__file__).resolve().parent.parent / "src" / "kinedyn" / "model" / "data"


def _puma_limits():
    """The Puma's limits as its robot file states them (degrees there), read without kinedyn."""
    spec = yaml.safe_load((DATA / "puma560.yaml").read_text(encoding="utf-8"))
    return [j["qlim"] for j in spec["joints"]]


def test_degrees_passed_as_radians_are_named(rng):
    """puma.fk with q2 = 90 (degrees meant): the warning names joint 2, its limits from the file, and radians."""
    puma = kd.load("puma560")
    lo, hi = _puma_limits()[1]
    assert "deg" in str(lo) + str(hi)                          # the file writes them in degrees
    with pytest.warns(JointLimitWarning, match=r"q: joint 2 \(shoulder\) = 90 rad is outside its limits") as rec:
        T = puma.fk([0, 90, 0, 0, 0, 0])
    text = str(rec[0].message)
    low, high = np.radians(float(str(lo).replace("deg", ""))), np.radians(float(str(hi).replace("deg", "")))
    assert f"[{low:.4g}, {high:.4g}] rad" in text and "np.radians" in text
    assert np.array_equal(T, _unlimited(puma).fk([0, 90, 0, 0, 0, 0]))     # computed anyway, with the values given


def test_inside_the_limits_and_names_are_quiet(rng):
    """Random q inside the limits, a named configuration, and values at a limit give no warning."""
    puma = kd.load("puma560")
    lo, hi = puma.qlim
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        puma.fk(rng.uniform(lo, hi, size=(50, 6)))
        puma.jacobian("ready")
        puma.rnea(hi, np.zeros(6), np.zeros(6))


def test_one_check_per_batch_counts_the_configurations(rng):
    """A batch warns once, for its first bad row, and says how many rows are outside."""
    ur5 = kd.load("ur5")
    Q = rng.uniform(-1, 1, size=(20, 6))
    Q[[3, 7, 11], 2] = 7.0                                     # elbow limit: +-360deg (ur5.yaml)
    with pytest.warns(JointLimitWarning) as rec:
        ur5.jacobian(Q)
    assert len(rec) == 1
    assert str(rec[0].message).startswith("q[3]: joint 3 (elbow) = 7 rad") and "(3 of 20 configurations" in str(
        rec[0].message)


def test_prismatic_limits_in_metres():
    """The SCARA's quill past its stroke is named in metres."""
    scara = kd.load("scara")
    q = scara.configs["zero"].copy()
    q[2] = 0.5
    with pytest.warns(JointLimitWarning, match=r"joint 3 \(quill\) = 0.5 m is outside its limits \[0, 0.21\] m"):
        scara.gravity_torques(q.tolist())


def _unlimited(robot):
    """The same robot without joint limits: what a computation outside the limits must give."""
    return robot.replace(joints=tuple(dataclasses.replace(j, qlim=[-np.inf, np.inf]) for j in robot.joints))


def _like(q, value):
    return np.full(np.shape(q), value)


_F = np.random.default_rng(3).normal(size=(6, 6))
#: Every method that is one kernel call (each option path too), the analytic Jacobian and fdyn's Cholesky route.
CALLS = {
    "fk": lambda r, q: r.fk(q),
    "fk link": lambda r, q: r.fk(q, link=3),
    "fk_all": lambda r, q: r.fk_all(q),
    "jacobian": lambda r, q: r.jacobian(q),
    "jacobian link point frame": lambda r, q: r.jacobian(q, link=4, point=np.array([0.1, 0.0, 0.2]), frame="end"),
    "jacobian analytic": lambda r, q: r.jacobian(q, kind="analytic"),
    "jacobian_dot": lambda r, q: r.jacobian_dot(q, _like(q, 0.3)),
    "acceleration": lambda r, q: r.acceleration(q, _like(q, 0.3), _like(q, -0.2), point=np.array([0.0, 0.1, 0.0])),
    "rnea": lambda r, q: r.rnea(q, _like(q, 0.3), _like(q, -0.2)),
    "rnea friction=False": lambda r, q: r.rnea(q, _like(q, 0.3), _like(q, -0.2), friction=False),
    "rnea gravity f_ext": lambda r, q: r.rnea(q, _like(q, 0.3), _like(q, -0.2), gravity=np.array([0.0, 1.0, -9.0]),
                                              f_ext=_F),
    "fdyn": lambda r, q: r.fdyn(q, _like(q, 0.3), _like(q, 1.0)),
    "fdyn gravity=0": lambda r, q: r.fdyn(q, _like(q, 0.3), _like(q, 1.0), gravity=0),
    "fdyn f_ext": lambda r, q: r.fdyn(q, _like(q, 0.3), _like(q, 1.0), f_ext=_F),
    "fdyn cholesky": lambda r, q: r.fdyn(q, _like(q, 0.3), _like(q, 1.0), method="cholesky"),
    "inertia": lambda r, q: r.inertia(q),
    "coriolis": lambda r, q: r.coriolis(q, _like(q, 0.3)),
    "gravity_torques": lambda r, q: r.gravity_torques(q),
    "gravity_torques gravity=g": lambda r, q: r.gravity_torques(q, gravity=np.array([0.0, 1.0, -9.0])),
    "velocity": lambda r, q: r.velocity(q, _like(q, 0.3)),
}


@pytest.fixture(scope="module")
def puma_pair():
    puma = kd.load("puma560")
    return puma, _unlimited(puma)


@pytest.mark.parametrize("form", ["array", "list", "batch"])
@pytest.mark.parametrize("name", list(CALLS))
def test_every_call_warns_once_and_computes_with_the_values_given(puma_pair, name, form):
    """A 1-D array, a list and a batch: one warning naming joint 2, pointing at the caller; the unlimited result."""
    puma, free = puma_pair
    q = puma.config("ready")
    q[1] = 90.0                                                  # degrees meant
    value = {"array": q, "list": q.tolist(), "batch": np.stack([puma.config("ready"), q, q])}[form]
    with pytest.warns(JointLimitWarning) as rec:
        got = CALLS[name](puma, value)
    assert len(rec) == 1 and rec[0].filename == __file__
    where = "q[1]" if form == "batch" else "q"
    assert str(rec[0].message).startswith(f"{where}: joint 2 (shoulder) = 90 rad is outside its limits")
    assert ("(2 of 3 configurations are outside)" in str(rec[0].message)) == (form == "batch")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        want = CALLS[name](free, value)
    assert np.array_equal(got, want)


def test_the_free_functions_are_the_methods_and_warn_alike():
    """robot.fk is kinedyn.kinematics.fk (one function object), so the free functions warn too."""
    assert kd.Robot.fk is kd.kinematics.fk and kd.Robot.rnea is kd.dynamics.rnea and kd.Robot.fdyn is kd.dynamics.fdyn
    puma = kd.load("puma560")
    q = np.array([0.0, 90.0, 0.0, 0.0, 0.0, 0.0])
    with pytest.warns(JointLimitWarning, match=r"joint 2 \(shoulder\) = 90 rad"):
        kd.kinematics.jacobian(puma, q)
    with pytest.warns(JointLimitWarning, match=r"joint 2 \(shoulder\) = 90 rad"):
        kd.dynamics.inertia(puma, q)
    with pytest.warns(JointLimitWarning, match=r"joint 2 \(shoulder\) = 90 rad"):   # the analyses check first
        puma.singularity(q)


def test_calls_from_inside_kinedyn_and_configuration_names_are_quiet():
    """kinedyn's own calls (a simulation leaving the limits, any kinedyn module) and a named configuration do not warn."""
    puma = kd.load("puma560")
    lo, hi = puma.qlim
    q = hi + 0.5                                                 # every joint past its upper limit
    scope = {"__name__": "kinedyn.some_module", "robot": puma, "q": q}
    far = kd.Robot(puma.joints, puma.links, name="far", configs={"far": q})
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        exec("robot.fk(q); robot.rnea(q, q, q); robot.jacobian(q[None, :])", scope)
        kd.dynamics.simulate(puma, q, np.zeros(6), (0.0, 0.01))
        far.fk("far")
        far.rnea("far", np.zeros(6), np.zeros(6))
    with pytest.warns(JointLimitWarning):                        # the same values by value do warn
        far.fk(far.config("far"))


def test_the_margin_is_the_same_in_the_kernels_and_in_python():
    """Half a margin past a limit is inside for the kernels, the analyses and limit_message; two margins are not."""
    puma = kd.load("puma560")
    lo, hi = puma.qlim
    span = hi[1] - lo[1]
    for past, warns in ((0.5, False), (2.0, True)):
        q = puma.config("ready")
        q[1] = hi[1] + past * limits.MARGIN * span
        assert (limits.limit_message(puma, q) is not None) == warns
        for call in (lambda: puma.fk(q), lambda: puma.rnea(q, q, q), lambda: puma.singularity(q),
                     lambda: puma.fk(np.stack([q, q]))):
            with warnings.catch_warnings(record=True) as rec:
                warnings.simplefilter("always")
                call()
            assert [type(w.message) for w in rec] == ([JointLimitWarning] if warns else []), (past, call)


def test_unlimited_joints_never_warn():
    """A joint without limits (qlim [-inf, inf]) takes any finite value quietly."""
    arm = kd.Robot.from_dh([{"a": 1.0}, {"a": 1.0}], name="free-two-link")
    assert np.isinf(arm.qlim).all()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        arm.fk([1e6, -1e6])
        arm.jacobian(np.array([[1e3, 2e3], [0.0, 0.0]]))


def test_the_padded_limits_live_with_the_model():
    """The analyses' padded limits are kept in the model's own cache; no module keeps a dict keyed by id()."""
    puma = kd.Robot(kd.load("puma560").joints, name="fresh-puma")
    assert "padded_limits" not in puma._derived
    puma.singularity(puma.config("zero"))
    lo, hi, *_ = puma._derived["padded_limits"]
    assert np.array_equal(lo, limits.padded_limits(*puma.qlim)[0]) and np.array_equal(hi, puma._kin[:6, abi.QMAX])
    for path in sorted(Path(kd.__file__).parent.rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        module_dicts = {t.id for node in tree.body if isinstance(node, (ast.Assign, ast.AnnAssign))
                        and isinstance(node.value, (ast.Dict, ast.Call))
                        for t in (node.targets if isinstance(node, ast.Assign) else [node.target])
                        if isinstance(t, ast.Name)}
        for node in ast.walk(tree):
            keyed = None
            if isinstance(node, ast.Subscript) and isinstance(node.value, ast.Name):
                keyed = node.value.id, node.slice
            elif isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.args \
                    and isinstance(node.func.value, ast.Name):
                keyed = node.func.value.id, node.args[0]
            if keyed and keyed[0] in module_dicts and isinstance(keyed[1], ast.Call) \
                    and getattr(keyed[1].func, "id", None) == "id":
                raise AssertionError(f"{path.name}:{node.lineno}: module dict {keyed[0]} keyed by id()")


def test_cli_warns_in_the_units_given(capsys):
    """--q out of range: one warning line on stderr, in degrees with --deg; the command still succeeds."""
    assert main(["fk", "puma560", "--q", "0,300,0,0,0,0", "--deg"]) == 0
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if "warning" in line]
    assert lines == ["kinedyn: warning: --q: joint 2 (shoulder) = 300 deg is outside its limits [-45, 225] deg"]
    assert main(["fk", "puma560", "--q", "0,1,0,0,0,0"]) == 0
    assert "warning" not in capsys.readouterr().err


def test_a_helical_joint_is_checked_in_radians():
    """A screw joint's q is its angle: the kernels check it like any joint and the sentence says rad."""
    from kinedyn.model import Joint, Link

    screw = kd.Robot([Joint("screw", "H", pitch=0.01, qlim=[-1.0, 1.0])], [Link("nut", mass=1.0)], name="screw")
    for call in (lambda: screw.fk([2.0]), lambda: screw.rnea(np.array([2.0]), np.zeros(1), np.zeros(1))):
        with pytest.warns(JointLimitWarning, match=r"^q: joint 1 \(screw\) = 2 rad is outside its limits \[-1, 1\] rad$"):
            call()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        screw.fk([1.0])
