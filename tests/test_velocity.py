"""Inverse velocity: status, minimum-norm / least-squares rates, self-motion, rows, weights, honesty near singularities."""

import json

import numpy as np
import pytest
from conftest import past_the_limits, random_q

import kinedyn as kd
from kinedyn.analysis import parse_rows, solve_velocity
from kinedyn.analysis.rank import RANK_TOL
from kinedyn.cli import main
from kinedyn.errors import ArgumentError


def planar2r_J(q):
    """Closed-form tip Jacobian of the two-link arm with unit links (Spong et al., sec. 4.6)."""
    q1, q2 = q
    return np.array([[-np.sin(q1) - np.sin(q1 + q2), -np.sin(q1 + q2)],
                     [np.cos(q1) + np.cos(q1 + q2), np.cos(q1 + q2)]])


def fd_jacobian(robot, q, h=1e-6):
    """Jacobian [v; w] of the tool by central differences of fk (an independent route)."""
    cols = []
    for j in range(robot.n):
        e = np.zeros(robot.n)
        e[j] = h
        with past_the_limits():                                    # a step may go past a limit
            Tp, Tm = kd.kinematics.fk(robot, q + e), kd.kinematics.fk(robot, q - e)
        v = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
        dR = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h)
        W = dR @ robot.fk(q)[:3, :3].T
        cols.append(np.r_[v, 0.5 * np.array([W[2, 1] - W[1, 2], W[0, 2] - W[2, 0], W[1, 0] - W[0, 1]])])
    return np.array(cols).T


@pytest.mark.parametrize("q1", [0.0, 0.7, -2.0])
def test_planar2r_stretched_along_the_arm_is_unreachable(q1):
    """Stretched out at 180 deg: a tip velocity along the arm is inconsistent; the least-squares rates are zero."""
    arm = kd.load("planar2r")
    along = np.array([np.cos(q1), np.sin(q1)])
    sol = arm.solve_velocity([q1, 0.0], along, rows="xy")
    assert sol.status == "inconsistent" and sol.rank == 1
    assert np.allclose(sol.qd, 0.0, atol=1e-12)
    assert np.allclose(sol.residual, -along, atol=1e-12)
    assert np.allclose(abs(sol.unreachable[:, 0] @ along), 1.0, atol=1e-12)


@pytest.mark.parametrize("q1", [0.0, 0.7, -2.0])
def test_planar2r_stretched_perpendicular_has_infinitely_many_rates(q1):
    """A tip velocity perpendicular to the stretched arm is consistent with a one-dimensional family of rates."""
    arm = kd.load("planar2r")
    perp = np.array([-np.sin(q1), np.cos(q1)])
    sol = arm.solve_velocity([q1, 0.0], perp, rows="xy")
    J = planar2r_J([q1, 0.0])
    assert sol.status == "infinite" and sol.nullspace.shape == (2, 1)
    assert np.allclose(J @ sol.qd, perp, atol=1e-12)
    assert np.allclose(sol.qd, np.linalg.lstsq(J, perp, rcond=None)[0], atol=1e-12)  # minimum norm
    assert np.allclose(J @ sol.nullspace, 0.0, atol=1e-12)
    assert np.allclose(abs(sol.nullspace[:, 0] @ [1.0, -2.0]) / np.sqrt(5), 1.0)     # rotate joint 1 against 2
    for z in (-3.0, 0.5):
        assert np.allclose(J @ sol.general([z]), perp, atol=1e-12)


def test_planar2r_regular_is_unique(rng):
    """Away from q2 = 0, pi the closed-form 2x2 Jacobian is invertible: one exact answer."""
    arm = kd.load("planar2r")
    for _ in range(5):
        q = np.array([rng.uniform(-3, 3), rng.uniform(0.2, 2.9) * rng.choice([-1, 1])])
        t = rng.normal(size=2)
        sol = arm.solve_velocity(q, t, rows="xy")
        assert sol.status == "unique" and sol.nullspace.shape == (2, 0)
        assert np.allclose(sol.qd, np.linalg.solve(planar2r_J(q), t), atol=1e-10)


def test_panda_self_motion_is_one_dimensional_and_orthogonal(rng):
    """Panda (7 joints): every consistent twist has a 1-D self-motion; the minimum-norm rates are orthogonal to it."""
    panda = kd.load("panda")
    for _ in range(4):
        q = random_q(panda, rng, margin=0.1)
        Jfd = fd_jacobian(panda, q)
        for t in (rng.normal(size=6), Jfd @ rng.normal(size=7)):
            sol = panda.solve_velocity(q, t)
            assert sol.status == "infinite" and sol.nullspace.shape == (7, 1)
            N = sol.nullspace[:, 0]
            assert abs(sol.qd @ N) < 1e-10
            assert np.allclose(Jfd @ sol.qd, t, atol=1e-6 * np.linalg.norm(t))
            assert np.linalg.norm(Jfd @ N) < 1e-6
            # pose unchanged to first order along the self-motion: a displacement h gives O(h^2)
            h = 1e-4
            assert np.abs(panda.fk(q + h * N) - panda.fk(q)).max() < 10 * h * h


def test_panda_minimum_norm_beats_other_solutions(rng):
    """The minimum-norm rates are shorter than the rates that made the twist."""
    panda = kd.load("panda")
    q = random_q(panda, rng, margin=0.1)
    qd0 = rng.normal(size=7)
    sol = panda.solve_velocity(q, panda.velocity(q, qd0))
    assert np.linalg.norm(sol.qd) <= np.linalg.norm(qd0) + 1e-12
    z = (qd0 - sol.qd) @ sol.nullspace[:, 0]
    assert np.allclose(sol.general([z]), qd0, atol=1e-9)


def test_scara_consistent_twists_are_those_without_roll_and_pitch(rng):
    """SCARA (4 joints): twists with wx = wy = 0 are produced exactly; others get least squares missing wx, wy."""
    scara = kd.load("scara")
    q = scara.configs["ready"]
    t = np.array([0.1, -0.2, 0.05, 0.0, 0.0, 0.3])
    sol = scara.solve_velocity(q, t)
    assert sol.status == "unique"
    assert np.allclose(fd_jacobian(scara, q) @ sol.qd, t, atol=1e-7)
    bad = t + [0, 0, 0, 0.4, -0.1, 0]
    sol = scara.solve_velocity(q, bad)
    assert sol.status == "inconsistent"
    assert np.allclose(sol.residual, [0, 0, 0, -0.4, 0.1, 0], atol=1e-12)
    J = scara.jacobian(q)
    assert np.allclose(sol.qd, np.linalg.solve(J.T @ J, J.T @ bad), atol=1e-10)    # normal equations
    un = sol.unreachable
    assert un.shape == (6, 2) and np.allclose(un[[0, 1, 2, 5]], 0.0, atol=1e-12)


def test_planar3r_in_space_only_planar_twists_are_consistent(rng):
    """Planar 3R with all six rows: (vx, vy, wz) twists are unique; a vz component is left as the residual."""
    arm = kd.load("planar3r")
    q = random_q(arm, rng)
    t = np.array([0.3, -0.1, 0.0, 0.0, 0.0, 0.5])
    sol = arm.solve_velocity(q, t, rows="all")
    assert sol.status == "unique"
    assert np.allclose(arm.solve_velocity(q, t[[0, 1, 5]], rows="xy wz").qd, sol.qd, atol=1e-12)
    sol = arm.solve_velocity(q, t + [0, 0, 0.2, 0, 0, 0], rows="all")
    assert sol.status == "inconsistent" and np.allclose(sol.residual, [0, 0, -0.2, 0, 0, 0], atol=1e-12)
    assert arm.solve_velocity(q, t).rows == ("vx", "vy", "wz")       # the declared task: a six-vector is cut to it
    with pytest.raises(ArgumentError, match="vz components, outside planar3r's task rows"):
        arm.solve_velocity(q, t + [0, 0, 0.2, 0, 0, 0])              # ... but never silently dropped


def test_weighted_minimum_norm_matches_closed_form(rng):
    """Weights W: qd = W^-1 J^T (J W^-1 J^T)^-1 t, the minimiser of qd^T W qd (Whitney's weighted pseudo-inverse)."""
    panda = kd.load("panda")
    q = random_q(panda, rng, margin=0.1)
    J = panda.jacobian(q)
    t = rng.normal(size=6)
    w = rng.uniform(0.5, 4.0, 7)
    Winv = np.diag(1 / w)
    expect = Winv @ J.T @ np.linalg.solve(J @ Winv @ J.T, t)
    assert np.allclose(panda.solve_velocity(q, t, weights=w).qd, expect, atol=1e-10)
    A = rng.normal(size=(7, 7))
    W = A @ A.T + 7 * np.eye(7)
    Winv = np.linalg.inv(W)
    sol = panda.solve_velocity(q, t, weights=W)
    assert np.allclose(sol.qd, Winv @ J.T @ np.linalg.solve(J @ Winv @ J.T, t), atol=1e-10)
    assert np.allclose(J @ sol.nullspace, 0.0, atol=1e-10) and np.allclose(sol.nullspace.T @ sol.nullspace, 1.0)


def test_damped_least_squares_matches_closed_form(rng):
    """damping lam: qd = J^T (J J^T + lam^2 I)^-1 t, even exactly at a singularity."""
    puma = kd.load("puma560")
    for q in (puma.configs["stretched"], random_q(puma, rng)):
        J = puma.jacobian(q)
        t = rng.normal(size=6)
        sol = puma.solve_velocity(q, t, damping=0.1)
        assert np.allclose(sol.qd, J.T @ np.linalg.solve(J @ J.T + 0.01 * np.eye(6), t), atol=1e-10)
        assert np.allclose(sol.residual, J @ sol.qd - t)


def test_end_frame_and_link_options(rng):
    """frame='end' rotates the twist into the link frame; link=k solves for joints 1..k only."""
    puma = kd.load("puma560")
    q = random_q(puma, rng)
    t = rng.normal(size=6)
    R = puma.fk(q)[:3, :3]
    base = puma.solve_velocity(q, t)
    end = puma.solve_velocity(q, np.r_[R.T @ t[:3], R.T @ t[3:]], frame="end")
    assert np.allclose(base.qd, end.qd, atol=1e-9)
    sol = puma.solve_velocity(q, [0.1, 0.2, -0.1], link=3, rows="v")
    assert sol.status == "unique" and np.allclose(sol.qd[3:], 0.0)
    assert np.allclose(puma.velocity(q, sol.qd, link=3)[:3], [0.1, 0.2, -0.1], atol=1e-10)


def test_batch_matches_single(rng):
    """A batch of q (and of twists) gives the list of the single answers."""
    puma = kd.load("puma560")
    Q = random_q(puma, rng, size=4)
    T = rng.normal(size=(4, 6))
    sols = puma.solve_velocity(Q, T)
    assert len(sols) == 4
    for q, t, s in zip(Q, T, sols):
        assert np.allclose(s.qd, puma.solve_velocity(q, t).qd)
    shared = puma.solve_velocity(Q, T[0])
    assert np.allclose(shared[2].qd, puma.solve_velocity(Q[2], T[0]).qd)


SINGULAR_JOINTS = {"planar2r": {1: 0.0}, "planar3r": {1: 0.0}, "scara": {1: 0.0}, "puma560": {4: 0.0},
                   "ur5": {2: 0.0}, "stanford": {4: 0.0}, "panda": {1: 0.0, 3: 0.0}}


@pytest.mark.filterwarnings("ignore::kinedyn.errors.JointLimitWarning")  # panda's singular q4 = 0 is past its limit, on purpose
@pytest.mark.parametrize("delta", [0.0, 1e-10, 1e-8, 1e-6])
def test_honest_near_singularities(robot, rng, delta):
    """Random configurations on or within delta of a singularity: finite, bounded, status true to the numbers."""
    rows = {"planar2r": "xy", "planar3r": "xy wz"}.get(robot.name)
    for _ in range(3):
        q = random_q(robot, rng)
        for j, v in SINGULAR_JOINTS[robot.name].items():
            q[j] = v + delta
        J = robot.jacobian(q)[list(parse_rows(rows))]
        s = np.linalg.svd(J, compute_uv=False)
        for t in (rng.normal(size=J.shape[0]), J @ rng.normal(size=J.shape[1])):
            sol = robot.solve_velocity(q, t, rows=rows)
            flat = json.dumps(sol.to_dict())
            assert "NaN" not in flat and "Infinity" not in flat
            assert all(np.isfinite(a).all() for a in (sol.qd, sol.nullspace, sol.unreachable, sol.residual))
            assert np.linalg.norm(sol.qd) <= np.linalg.norm(t) / (RANK_TOL * s[0]) * (1 + 1e-6)
            assert np.allclose(sol.residual, J @ sol.qd[:J.shape[1]] - t, atol=1e-12 * np.linalg.norm(t) + 1e-15)
            assert sol.rank == int(np.sum(s > RANK_TOL * s[0]))
            if delta == 0.0:
                assert sol.rank < min(J.shape)                 # an exact singularity is never hidden
            if sol.consistent:
                assert np.linalg.norm(sol.residual) <= 1e-6 * np.linalg.norm(t)
            else:   # least squares: the residual is orthogonal to every column (normal equations)
                assert np.linalg.norm(J.T @ sol.residual) <= 1e-6 * np.linalg.norm(t) * s[0]
                assert np.linalg.norm(sol.residual) > RANK_TOL * np.linalg.norm(t)
            assert sol.status == ("inconsistent" if not sol.consistent else
                                  "unique" if sol.rank == J.shape[1] else "infinite")


def test_planar2r_at_1e8_from_the_singularity_is_unique_but_borderline():
    """At q2 = 1e-8 the 2R is (just) regular: exact rates, reported as a borderline decision, condition from the closed form."""
    arm = kd.load("planar2r")
    q = [0.0, 1e-8]
    J = planar2r_J(q)
    s1sq_plus_s2sq, s1s2 = (J ** 2).sum(), abs(np.sin(1e-8))
    s1 = np.sqrt((s1sq_plus_s2sq + np.sqrt(s1sq_plus_s2sq ** 2 - 4 * s1s2 ** 2)) / 2)
    sol = arm.solve_velocity(q, [1.0, 0.0], rows="xy")
    assert sol.status == "unique" and sol.borderline and 1.0 <= sol.margin < 10
    assert np.isclose(sol.condition, s1 ** 2 / s1s2, rtol=1e-6)
    assert np.allclose(sol.qd, np.array([1.0, -2.0]) / 1e-8, rtol=1e-6)      # J^-1 [1, 0] in closed form
    far = arm.solve_velocity([0.0, 1e-10], [1.0, 0.0], rows="xy")
    assert far.status == "inconsistent" and far.rank == 1 and np.abs(far.qd).max() < 1.0


def test_rows_grammar():
    """The rows grammar: linear by default, v/f and w/m prefixes, all, indices; errors name the argument."""
    assert parse_rows("xy") == (0, 1) and parse_rows("v") == (0, 1, 2) and parse_rows("xyz") == (0, 1, 2)
    assert parse_rows("x,y,wz") == (0, 1, 5) and parse_rows("fx mz") == (0, 5) and parse_rows("all") == tuple(range(6))
    assert parse_rows("w") == (3, 4, 5) and parse_rows([5, 0]) == (5, 0) and parse_rows(None) == tuple(range(6))
    for bad in ("xq", "", "x x", [6], [0, 0], "vv"):
        with pytest.raises(ArgumentError, match="rows"):
            parse_rows(bad)


def test_bad_input_names_the_argument():
    """Wrong twist shape, weights, damping, q: clear errors, never numpy tracebacks."""
    puma = kd.load("puma560")
    q = puma.configs["nominal"]
    cases = [(dict(twist=[1.0, 2.0]), "twist"), (dict(twist=[np.nan] * 6), "twist"),
             (dict(twist=np.zeros(6), weights=[1, 1, 1, 1, 1, -1]), "weights"),
             (dict(twist=np.zeros(6), weights=-np.eye(6)), "weights"),
             (dict(twist=np.zeros(6), damping=-1), "damping"),
             (dict(twist=np.zeros((2, 6))), "twist")]
    for kwargs, name in cases:
        with pytest.raises(ArgumentError, match=name):
            solve_velocity(puma, q, **kwargs)
    with pytest.raises(kd.errors.ShapeError, match="q"):
        puma.solve_velocity([0.0, 1.0], np.zeros(6))


def test_result_is_readable_and_jsonable():
    """repr says the status and the lost direction in words; to_dict is plain JSON."""
    arm = kd.load("planar2r")
    sol = arm.solve_velocity("stretched", [1.0, 0.0], rows="xy")
    assert "inconsistent" in repr(sol) and "linear velocity along x" in repr(sol)
    data = json.loads(json.dumps(sol.to_dict()))
    assert data["status"] == "inconsistent" and data["rows"] == ["vx", "vy"]


def test_cli_velocity_inverse_forward_and_errors(capsys):
    """kinedyn velocity: an explaining sentence by default, JSON with --json, exit 2 on bad input."""
    assert main(["velocity", "planar2r", "--q", "stretched", "--twist", "1,0", "--rows", "xy"]) == 0
    text = capsys.readouterr().out
    assert "cannot be produced" in text and "maximum reach" in text
    assert main(["velocity", "planar2r", "--q", "stretched", "--twist", "0,1", "--rows", "xy", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["solution"]["status"] == "infinite" and np.allclose(data["solution"]["qd"], [0.4, 0.2])
    assert main(["velocity", "planar2r", "--q", "0,1.5707963267948966", "--qd", "1,0", "--rows", "xy", "--json"]) == 0
    assert np.allclose(json.loads(capsys.readouterr().out)["twist"], [-1.0, 1.0])
    assert main(["velocity", "planar2r", "--twist", "1,0,0"]) == 2
    assert "twist" in capsys.readouterr().err
    assert main(["velocity", "planar2r"]) == 2
