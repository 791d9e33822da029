"""Numerical inverse kinematics: round trips, honesty about failure, singularities, limits, batches, CLI."""

import io
import json

import numpy as np
import pytest
from conftest import random_q

import kinedyn as kd
from kinedyn import errors
from kinedyn.kinematics.ik import parse_mask

COMPONENTS = ("x", "y", "z", "wx", "wy", "wz")


def pose_error(robot, q, T, mask):
    """Position and orientation error of fk(q) against T over the mask, via scipy's rotation log (independent)."""
    from scipy.spatial.transform import Rotation

    w, _ = parse_mask(mask)
    F = robot.fk(q)
    F, T = np.atleast_3d(F).reshape(-1, 4, 4), np.asarray(T).reshape(-1, 4, 4)
    dp = (T[:, :3, 3] - F[:, :3, 3]) * (w[:3] > 0)
    rv = Rotation.from_matrix(T[:, :3, :3] @ np.transpose(F[:, :3, :3], (0, 2, 1))).as_rotvec() * (w[3:] > 0)
    return np.linalg.norm(dp, axis=1), np.linalg.norm(rv, axis=1)


def inside_limits(robot, Q):
    lo, hi = robot.qlim
    return bool(np.all((Q >= lo) & (Q <= hi)))


def naive_reach(robot):
    """Sum of every fixed translation along the chain (and prismatic strokes): nothing reaches farther."""
    total = np.linalg.norm(robot.base[:3, 3]) + np.linalg.norm(robot.tool[:3, 3])
    for j, (lo, hi) in zip(robot.joints, robot.qlim.T):
        total += np.linalg.norm(j.origin[:3, 3]) + np.linalg.norm(j.frame[:3, 3])
        if j.type == "P":
            total += max(abs(lo + j.offset), abs(hi + j.offset))
    return total


def test_round_trip_success_rate(robot, rng, record_property):
    """fk -> ik -> fk over random reachable poses succeeds for at least 99 % and reproduces each pose."""
    Q = random_q(robot, rng, size=500)
    T = robot.fk(Q)
    sol = robot.ik(T)
    rate = float(np.mean(sol.success))
    record_property("ik_success_rate", rate)
    print(f"{robot.name}: numerical IK success rate {rate:.4f} over {len(Q)} random reachable poses")
    assert rate >= 0.99, f"{robot.name}: success rate {rate:.4f} < 0.99"
    p, r = pose_error(robot, sol.q[sol.success], T[sol.success], sol.mask)
    assert p.max() <= 1e-9 * (1 + 1e-6) and r.max() <= 1e-9 * (1 + 1e-6)
    assert inside_limits(robot, sol.q)


def test_success_is_never_false(robot, rng):
    """Arbitrary targets (many unreachable): whenever success is claimed, fk(q) really reaches T."""
    reach = naive_reach(robot)
    from scipy.spatial.transform import Rotation

    T = np.tile(np.eye(4), (60, 1, 1))
    T[:, :3, :3] = Rotation.random(60, random_state=1).as_matrix()
    T[:, :3, 3] = rng.uniform(-0.8 * reach, 0.8 * reach, size=(60, 3))
    T[:30] = robot.fk(random_q(robot, rng, size=30))          # and some reachable ones
    sol = robot.ik(T, restarts=10)
    p, r = pose_error(robot, sol.q, T, sol.mask)
    ok = (p <= 1e-9 * (1 + 1e-6)) & (r <= 1e-9 * (1 + 1e-6))
    assert np.array_equal(sol.success, ok)
    assert np.allclose(sol.residual[:, 0], p, atol=1e-12) and np.allclose(sol.residual[:, 1], r, atol=1e-9)
    assert inside_limits(robot, sol.q)
    assert sol.success[:30].mean() >= 0.9


def test_beyond_reach_fails_with_reason(robot, rng):
    """Targets beyond the arm's total length return success=False, the closest q and 'out of reach'."""
    reach = naive_reach(robot)
    u = rng.normal(size=(5, 3))
    if robot.name.startswith("planar"):
        u[:, 2] = 0.0
    T = np.tile(np.eye(4), (5, 1, 1))
    T[:, :3, 3] = robot.base[:3, 3] + 1.5 * reach * u / np.linalg.norm(u, axis=1, keepdims=True)
    for Tj in T:
        sol = robot.ik(Tj)
        assert not sol.success
        assert sol.status == 4 and sol.reason.startswith("target out of reach")
        p, _ = pose_error(robot, sol.q, Tj, sol.mask)
        assert abs(sol.residual[0] - p[0]) < 1e-12 and p[0] > 0.4 * reach
        assert inside_limits(robot, sol.q)


def test_unreachable_inside_the_bound_is_reported():
    """planar3r: tip 2.3 m out but pointing back, so joint 3 would need 2.8 m > a1 + a2: no success."""
    arm = kd.load("planar3r")
    T = np.eye(4)
    T[:3, :3] = kd.spatial.rotz(np.pi)
    T[0, 3] = 2.3
    sol = arm.ik(T)
    assert not sol.success and sol.status in (1, 2, 3)
    assert "closest pose found" in sol.reason


@pytest.mark.parametrize("name, config", [("planar2r", "stretched"), ("planar2r", "folded"),
                                          ("planar3r", "stretched"), ("scara", "stretched"),
                                          ("puma560", "stretched"), ("puma560", "wrist_singular"),
                                          ("puma560", "ready"), ("ur5", "zero"), ("ur5", "stretched"),
                                          ("stanford", "stretched")])
def test_targets_at_and_near_singular_configurations(name, config):
    """Targets at a singular configuration and 1e-6 rad from it are solved to the tolerance."""
    robot = kd.load(name)
    q = robot.configs[config]
    T = robot.fk(q)
    sol = robot.ik(T)
    rows = parse_mask(sol.mask)[0] > 0
    s = np.linalg.svd(robot.jacobian(q)[rows], compute_uv=False)
    assert s[-1] < 1e-9 * s[0]                       # the task Jacobian really is singular there
    for dq in (0.0, 1e-6):
        T = robot.fk(q + dq)
        sol = robot.ik(T)
        assert sol.success, sol
        p, r = pose_error(robot, sol.q, T, sol.mask)
        assert p[0] <= 1e-9 and r[0] <= 1e-9


def test_joint_limit_stall_is_named():
    """A target that needs the elbow past its limit fails 'at a joint limit'; without limits it is reached."""
    arm = kd.Robot.from_dh([{"a": 1.0, "qlim": [-1.0, 1.0]}, {"a": 1.0, "qlim": [0.2, 1.0]}])
    with pytest.warns(kd.errors.JointLimitWarning, match=r"joint 2 \(q2\) = 2 rad is outside its limits \[0.2, 1\]"):
        T = arm.fk([0.3, 2.0])      # needs |q2| = 2
    sol = arm.ik(T, q0=[0.0, 0.5])
    assert not sol.success and sol.status == 3
    assert "joint limit" in sol.reason and "joint 2" in sol.reason
    assert sol.q[1] == 1.0
    free = arm.ik(T, q0=[0.0, 0.5], joint_limits=False)
    assert free.success and abs(abs(free.q[1]) - 2.0) < 1e-9


def test_batched_equals_looped(robot, rng):
    """A batch of targets gives exactly the per-target results, also with per-target initial guesses."""
    Q = random_q(robot, rng, size=12)
    T = robot.fk(Q)
    Q0 = random_q(robot, rng, size=12)
    batch = robot.ik(T, q0=Q0)
    for j in range(12):
        one = robot.ik(T[j], q0=Q0[j])
        assert np.array_equal(one.q, batch.q[j]) and one.success == batch.success[j]
        assert one.iterations == batch.iterations[j] and one.reason == batch.reason[j]
    assert batch[3].q.shape == (robot.n,) and len(batch) == 12


def test_warm_start_follows_a_path():
    """Warm-started along a smooth joint path, the solutions stay on its branch (small steps)."""
    puma = kd.load("puma560")
    s = np.linspace(0.0, 1.0, 80)[:, None]
    Q = puma.configs["nominal"] + s * np.array([0.8, -0.3, 0.4, 0.5, 0.3, -0.6])
    T = puma.fk(Q)
    sol = puma.ik(T, q0=Q[0], warm_start=True)
    assert sol.success.all()
    assert np.abs(np.diff(sol.q, axis=0)).max() < 0.05
    assert np.allclose(sol.q, Q, atol=1e-6)          # the same branch as the path that made the poses


def test_position_only_mask(rng):
    """mask='xyz' solves the position and leaves the orientation free."""
    puma = kd.load("puma560")
    T = puma.fk(random_q(puma, rng, size=20))
    T[:, :3, :3] = np.eye(3)          # orientations the arm may not reach there
    sol = puma.ik(T, mask="xyz")
    assert sol.mask == "xyz" and sol.success.mean() >= 0.95
    p, _ = pose_error(puma, sol.q[sol.success], T[sol.success], "xyz")
    assert p.max() <= 1e-9


def test_default_masks():
    """Arms with fewer than six joints solve for the directions they move in."""
    masks = {name: kd.load(name).ik(kd.load(name).fk(kd.load(name).configs["ready"])).mask
             for name in ("planar2r", "planar3r", "scara", "puma560")}
    assert masks == {"planar2r": "xy", "planar3r": "xy wz", "scara": "xyz wz", "puma560": "xyz wxyz"}
    arm = kd.Robot.from_dh([{"alpha": np.pi / 2, "d": 0.3}, {"a": 0.5}])       # pan-tilt: moves in x y z
    with pytest.raises(errors.ArgumentError, match="mask"):
        arm.ik(arm.fk([0.1, 0.2]))
    assert arm.ik(arm.fk([0.1, 0.2]), mask="xz").success


def test_parse_mask():
    """Masks as text or weights; bad ones are named."""
    assert parse_mask("position")[1] == "xyz" and parse_mask("all")[1] == "xyz wxyz"
    assert parse_mask("x, wz")[0].tolist() == [1, 0, 0, 0, 0, 1]
    assert parse_mask([1, 1, 1, 0.5, 0.5, 0.5])[1].startswith("weights")
    for bad in ("xq", "", "w", [1, 1, 1, 0, 0, -1], [0] * 6, [1, 1]):
        with pytest.raises(errors.ArgumentError, match="mask"):
            parse_mask(bad)


def test_full_turn_joints_are_returned_near_q0():
    """Unlimited and ±360° revolute joints come back at the angle nearest to q0."""
    arm = kd.Robot.from_dh([{"a": 1.0}, {"a": 1.0}])            # no limits at all
    T = arm.fk([2.5, 1.0])
    for q0 in ([0.0, 0.0], [6.0, -5.0], [-9.0, 7.0]):
        sol = arm.ik(T, q0=q0)
        assert sol.success and np.all(np.abs(sol.q - q0) <= np.pi + 1e-12)
    ur5 = kd.load("ur5")
    q0 = ur5.configs["ready"] + 2 * np.pi * np.array([1, 0, 0, 1, 1, -1])
    q = ur5.configs["ready"] + 0.2
    sol = ur5.ik(ur5.fk(q), q0=q0, restarts=0)
    lo, hi = ur5.qlim
    turns = q[:, None] + 2 * np.pi * np.arange(-3, 4)
    turns = np.where((turns >= lo[:, None]) & (turns <= hi[:, None]), turns, np.inf)
    nearest = turns[np.arange(6), np.argmin(np.abs(turns - q0[:, None]), axis=1)]
    assert sol.success and np.allclose(sol.q, nearest, atol=1e-8)


def test_seed_makes_restarts_reproducible(rng):
    """The same seed gives the same result when restarts are needed."""
    panda = kd.load("panda")
    for q in random_q(panda, rng, size=20):
        T = panda.fk(q)
        a = panda.ik(T, seed=7)
        if a.restarts > 0:
            break
    assert a.restarts > 0
    b = panda.ik(T, seed=7)
    assert np.array_equal(a.q, b.q) and a.iterations == b.iterations and a.restarts == b.restarts


def test_tolerances_are_separate():
    """A loose position tolerance with a tight orientation one is honoured component by component."""
    puma = kd.load("puma560")
    T = puma.fk(puma.configs["nominal"] + 0.3)
    sol = puma.ik(T, tol=(1e-3, 1e-12), q0="nominal")
    assert sol.success and sol.residual[0] <= 1e-3 and sol.residual[1] <= 1e-12
    p, r = pose_error(puma, sol.q, T, sol.mask)       # and by an independent route
    assert p[0] <= 1e-3 and r[0] <= 1e-12 * (1 + 1e-3)


def test_bad_input_is_named():
    """Wrong shapes, non-rigid or non-finite targets and bad options raise errors naming the argument."""
    puma = kd.load("puma560")
    T = puma.fk(puma.configs["nominal"])
    cases = [((np.eye(3),), {}, errors.ShapeError, "T"), ((T * 2,), {}, errors.ArgumentError, "T"),
             ((np.vstack([T, [[0.0, 0.0, 0.0, 1.0]]]),), {}, errors.ShapeError, "T"),
             ((T,), {"max_iter": 2.5}, errors.ArgumentError, "max_iter"),
             ((T,), {"restarts": 1.5}, errors.ArgumentError, "restarts"),
             ((T,), {"seed": 1.5}, errors.ArgumentError, "seed"),
             ((T,), {"seed": 2 ** 70}, errors.ArgumentError, "seed"),
             ((T,), {"warm_start": "yes"}, errors.ArgumentError, "warm_start"),
             ((np.full((4, 4), np.nan),), {}, errors.NonFiniteError, "T"),
             ((T,), {"q0": [0.0, 1.0]}, errors.ShapeError, "q0"),
             ((T,), {"q0": np.zeros((3, 6))}, errors.ShapeError, "q0"),
             ((T,), {"max_iter": 0}, errors.ArgumentError, "max_iter"),
             ((T,), {"restarts": -1}, errors.ArgumentError, "restarts"),
             ((T,), {"tol": -1.0}, errors.ArgumentError, "tol"),
             ((T,), {"tol": [1, 2, 3]}, errors.ArgumentError, "tol"),
             ((T,), {"seed": -3}, errors.ArgumentError, "seed"),
             ((T,), {"joint_limits": "yes"}, errors.ArgumentError, "joint_limits"),
             ((T,), {"mask": "abc"}, errors.ArgumentError, "mask"),
             ((np.stack([T, T]),), {"warm_start": 1}, errors.ArgumentError, "warm_start")]
    for args, kwargs, exc, name in cases:
        with pytest.raises(exc, match=name):
            puma.ik(*args, **kwargs)


def test_near_the_solution_convergence_is_quadratic(rng):
    """From 1e-2 rad of a regular solution, Gauss-Newton's quadratic rate (1e-2, 1e-4, 1e-8, 1e-16) takes <= 5 steps."""
    for name in ("panda", "puma560", "ur5"):
        robot = kd.load(name)
        lo, hi = robot.qlim
        Q = rng.uniform(np.maximum(lo, -3.0) + 0.3, np.minimum(hi, 3.0) - 0.3, size=(20, robot.n))
        for q in Q:
            if robot.condition(q) > 1e3:                     # the quadratic rate needs a regular solution
                continue
            sol = robot.ik(robot.fk(q + rng.uniform(-1e-2, 1e-2, size=robot.n)), q0=q, restarts=0)
            assert sol.success and sol.iterations <= 5, (name, q, sol)


def test_a_converged_run_is_returned_over_a_lower_error_one():
    """With a loose tolerance, the run that converged is returned even if an earlier one had a lower E."""
    panda = kd.load("panda")
    q = np.random.default_rng(1).uniform(*panda.qlim, size=(351, 7))[350]   # the case bench_ik.py found
    sol = panda.ik(panda.fk(q), tol=1.4e-3)
    assert sol.restarts > 0 and sol.success and sol.reason == "converged"
    p, r = pose_error(panda, sol.q, panda.fk(q), sol.mask)
    assert p[0] <= 1.4e-3 and r[0] <= 1.4e-3


def test_every_call_form_gives_the_same_solution():
    """q0 as a name or numbers, T as lists, read-only, Fortran-ordered or integer: the same bits as arrays."""
    panda = kd.load("panda")
    T = panda.fk([0.3, -0.5, 0.2, -2.0, 0.1, 1.8, 0.7])
    ref = panda.ik(T, q0=np.array(panda.configs["ready"]))
    built = kd.kinematics.IKSolution(ref.q, True, ref.residual, ref.iterations, ref.restarts, "converged", 0, ref.mask)
    assert ref.success and repr(ref) == repr(built) and ref.to_dict().keys() == built.to_dict().keys()
    assert all(np.array_equal(v, built.to_dict()[k]) for k, v in ref.to_dict().items())
    frozen = T.copy()
    frozen.flags.writeable = False
    forms = [dict(T=T, q0="ready"), dict(T=T.tolist(), q0=list(panda.configs["ready"])), dict(T=frozen),
             dict(T=np.asfortranarray(T)), dict(T=tuple(map(tuple, T)), q0=tuple(panda.configs["ready"]))]
    for form in forms:
        sol = panda.ik(**form)
        assert np.array_equal(sol.q, ref.q) and sol.iterations == ref.iterations and sol.reason == ref.reason
    arm = kd.load("planar2r")
    whole = np.array([[0, -1, 0, 1], [1, 0, 0, 1], [0, 0, 1, 0], [0, 0, 0, 1]])   # integers: the elbow at 90 deg
    a, b = arm.ik(whole, q0=[0.3, 0.2]), arm.ik(whole.astype(float), q0=np.array([0.3, 0.2]))
    assert a.success and np.array_equal(a.q, b.q) and a.iterations == b.iterations
    with pytest.raises(errors.ArgumentError, match="q0: .*no configuration 'redy'.*did you mean 'ready'"):
        panda.ik(T, q0="redy")
    with pytest.raises(errors.ArgumentError, match="T"):
        panda.ik([[1, 2], ["a", None]])
    for bad in (T > 0.5, T.astype(complex)):                   # refused, never converted
        with pytest.raises(errors.ArgumentError, match="T: expected an array of numbers"):
            panda.ik(bad)
    with pytest.raises(errors.ArgumentError, match="q0: expected an array of numbers"):
        panda.ik(T, q0=np.ones(7, dtype=bool))


def test_empty_batch_and_result_objects():
    """An empty batch gives empty arrays; results print and serialise."""
    from kinedyn.cli.common import jsonable

    puma = kd.load("puma560")
    sol = puma.ik(np.zeros((0, 4, 4)))
    assert sol.q.shape == (0, 6) and sol.success.shape == (0,)
    one = puma.ik(puma.fk(puma.configs["nominal"]))
    assert "converged" in repr(one) and json.loads(json.dumps(jsonable(one)))["success"] is True
    batch = puma.ik(puma.fk(np.stack([puma.configs["nominal"]] * 3)))
    assert "3 succeeded" in repr(batch) and batch.to_dict()["reason"] == ["converged"] * 3


def test_cli_ik(capsys):
    """kinedyn ik: a solution, every closed-form one as JSON, an unreachable pose (exit 1), bad input (exit 2)."""
    from kinedyn.cli import main

    assert main(["ik", "puma560", "--from-q", "nominal"]) == 0
    assert "solved" in capsys.readouterr().out
    assert main(["ik", "puma560", "--from-q", "nominal", "--all", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert len(data["closed_form"]["solutions"]) == 8
    assert main(["ik", "puma560", "--pose", "2,0,0,0,0,0", "--json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert data["solution"]["success"] is False and data["solution"]["reason"].startswith("target out of reach")
    assert main(["ik", "planar2r", "--pose", "1,1,0,0,0,90", "--deg", "--all"]) == 0
    assert "elbow up" in capsys.readouterr().out
    panda = kd.load("panda")
    target = panda.fk(panda.configs["ready"] + 0.2)
    target[:3, :3] = np.eye(3)                        # position only: this orientation need not be reachable
    T = " ".join(repr(float(v)) for v in target.ravel())
    assert main(["ik", "panda", "--T", T, "--mask", "xyz", "--tol", "1e-6,1e-3", "--json"]) == 0
    sol = json.loads(capsys.readouterr().out)["solution"]
    assert sol["success"] is True and sol["mask"] == "xyz"
    assert pose_error(panda, np.array(sol["q"]), target, "xyz")[0][0] <= 1e-6
    assert main(["ik", "panda", "--pose", "0.5,0,0.5,0,0,0", "--all"]) == 2
    assert "robot.ik" in capsys.readouterr().err
    assert main(["ik", "puma560"]) == 2
    assert "exactly one of --pose" in capsys.readouterr().err
    assert main(["ik", "puma560", "--pose", "1,2"]) == 2


def test_demo_section():
    """The demo's IK part shows the eight Puma branches, the free wrist joint and an honest failure."""
    from rich.console import Console

    from kinedyn.cli.ik import demo_section

    buf = io.StringIO()
    demo_section(Console(file=buf, width=160))
    text = buf.getvalue()
    assert "8 joint configurations" in text and "q4 is free" in text and "out of reach" in text
