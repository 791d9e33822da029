"""End to end: simulate the Puma 560 along an excitation trajectory, log it with noise, identify it.

The "real arm" is kinedyn's Puma 560 integrated by ``kd.simulate`` under a
computed-torque controller; the log has Gaussian torque noise and 18-bit
encoder rounding and no rates (they are differentiated). The user's model is
the Puma with every mass, first moment, inertia and drive term perturbed by
up to 30 %. The identified base parameters must match the true ones within
their stated uncertainty, the consistent fit must give a model whose M(q) is
positive definite, and the identified models must predict the torques of a
held-out motion better than the perturbed model.
"""

import numpy as np
import pytest

import kinedyn as kd
from kinedyn.dynamics import dynamic_parameters
from kinedyn.errors import ArgumentError, ModelError, ShapeError
from kinedyn.identification import (MotionLog, base_parameters, excite, identify, is_consistent,
                                    robot_with_parameters, simulated_log)

NOISE = 0.3                       # N m, torque noise of every joint
RESOLUTION = 2 * np.pi / 2 ** 18  # 18-bit encoders


def perturbed(robot, rng, spread=0.3):
    """``robot`` with its parameters scaled by random factors in [1 - spread, 1 + spread] (still a valid model)."""
    pi = dynamic_parameters(robot).reshape(robot.n, -1).copy()
    for row in pi:
        f = 1 + spread * rng.uniform(-1, 1)
        row[:10] *= f                             # a body scaled in density stays a body
        row[1:4] *= 1 + spread * rng.uniform(-1, 1, 3) * 0.3
        row[10:] *= 1 + spread * rng.uniform(-1, 1, 4)
    return robot_with_parameters(robot, pi.reshape(-1), name=f"{robot.name}-perturbed")


@pytest.fixture(scope="module")
def puma_case():
    """The true Puma, the perturbed nominal model, its base parameters, an identification log and a held-out log."""
    rng = np.random.default_rng(7)
    true = kd.load("puma560")
    base = base_parameters(true)
    ex = excite(true, duration=8.0, harmonics=3, samples=30, maxiter=8, base=base, seed=3)
    log = simulated_log(true, ex.trajectory, rate=100.0, noise=NOISE, resolution=RESOLUTION, seed=1)
    held = excite(true, duration=4.0, harmonics=3, samples=20, maxiter=0, base=base, seed=11)
    held_log = simulated_log(true, held.trajectory, rate=100.0, noise=NOISE, resolution=RESOLUTION, seed=2)
    nominal = perturbed(true, rng)
    return true, nominal, base, ex, log, held_log


_RESULTS = {}


def identified(case, method):
    """``identify(nominal, log, method)`` of the module's case, computed once per method."""
    if method not in _RESULTS:
        _, nominal, base, _, log, _ = case
        _RESULTS[method] = identify(nominal, log, method=method, base=base)
    return _RESULTS[method]


@pytest.mark.parametrize("method", ["ols", "wls"])
def test_least_squares_recovers_the_true_base_parameters(puma_case, method):
    """Every base parameter within 4 sigma of the truth, most (80 %) within 2 sigma."""
    true, nominal, base, _, log, _ = puma_case
    res = identified(puma_case, method)
    z = (res.estimate - base.of(dynamic_parameters(true))) / res.std
    assert np.all(np.abs(z) < 4), [(base.names[i], round(z[i], 2)) for i in np.flatnonzero(np.abs(z) >= 4)]
    assert np.mean(np.abs(z) < 2) >= 0.8
    assert res.cutoff == 10.0 and res.samples == len(log.t)
    assert np.all(np.abs(res.sigma / NOISE - 1) < 0.2)             # the noise level is estimated


def test_physical_fit_is_a_real_body_with_positive_definite_inertia(puma_case, rng):
    """The consistent fit: every pseudo-inertia positive definite, M(q) positive definite at 200 samples."""
    true, nominal, base, _, log, _ = puma_case
    res = identified(puma_case, "physical")
    assert res.consistent and is_consistent(res.parameters)
    Q = rng.uniform(*true.qlim, size=(200, 6))
    assert min(np.linalg.eigvalsh(res.robot.inertia(q)).min() for q in Q) > 0
    z = (res.estimate - base.of(dynamic_parameters(true))) / res.std
    assert np.all(np.abs(z) < 4)


def test_identified_models_predict_held_out_torques_better(puma_case):
    """On a held-out motion the identified models predict the torques to the noise level, the perturbed one does not."""
    true, nominal, base, _, log, held = puma_case
    from kinedyn.identification.result import validation
    from kinedyn.identification.data import differentiate

    qf, qd, qdd, _ = differentiate(held.t, held.q)
    before = validation(nominal, qf, qd, qdd, held.tau, min_speed=0.01).rms
    for method in ("wls", "physical"):
        after = identified(puma_case, method).validate(held)
        assert np.sum(after.rms ** 2) < 0.2 * np.sum(before ** 2), (method, after.rms, before)
        assert np.all(after.rms < 1.15 * NOISE), (method, after.rms)     # at the noise level on every joint
        assert np.all((after.rms < before) | (before < 1.05 * NOISE))   # better wherever the model was off


def test_identified_robot_file_round_trip(puma_case, tmp_path):
    """The identified robot is saved as a robot file and loaded back equal, with the same torques."""
    res = identified(puma_case, "physical")
    path = res.robot.to_yaml(tmp_path / "identified.yaml")
    back = kd.load(path)
    q = np.full(6, 0.3)
    assert np.allclose(back.rnea(q, q, q), res.robot.rnea(q, q, q), rtol=1e-12, atol=1e-12)
    assert back.name == "puma560-perturbed-identified"


def test_exact_torques_give_the_exact_base_parameters():
    """Noise-free torques from rnea with logged rates: the estimate equals K pi to round-off (all methods agree)."""
    ur5 = kd.load("ur5")
    ex = excite(ur5, duration=5.0, harmonics=3, samples=20, maxiter=0, seed=5)
    t = np.linspace(0, 5, 301)
    q, qd, qdd = ex.trajectory.sample(t)
    log = MotionLog(t=t, q=q, qd=qd, qdd=qdd, tau=ur5.rnea(q, qd, qdd))
    for method in ("ols", "wls"):
        res = identify(ur5, log, method=method)
        assert np.abs(res.estimate - res.nominal).max() < 1e-7 * np.abs(res.nominal).max()
        assert res.cutoff is None


def test_parameters_round_trip_through_the_robot():
    """robot_with_parameters(robot, dynamic_parameters(robot)) is the same robot."""
    for name in ("puma560", "stanford", "panda"):
        robot = kd.load(name)
        again = robot_with_parameters(robot, dynamic_parameters(robot))
        assert np.allclose(dynamic_parameters(again), dynamic_parameters(robot), rtol=1e-12, atol=1e-15)


def test_result_repr_and_dict(puma_case):
    """The result reads as a sentence and serialises to plain lists."""
    res = identified(puma_case, "ols")
    text = repr(res)
    assert "ols" in text and "58 base parameters" in text and "10 Hz" in text
    d = res.to_dict()
    assert len(d["base"]) == 58 and {"name", "nominal", "estimate", "std"} <= set(d["base"][0])
    assert len(d["rms"]) == 6


def test_bad_input():
    """Wrong methods, wrong joint counts and non-physical parameters raise kinedyn errors."""
    arm = kd.load("planar2r")
    t = np.linspace(0, 1, 50)
    data = {"t": t, "q": np.zeros((50, 2)), "tau": np.zeros((50, 2))}
    with pytest.raises(ArgumentError, match="method"):
        identify(arm, data, method="bayes")
    with pytest.raises(ShapeError, match="2 joints"):
        identify(arm, {"t": t, "q": np.zeros((50, 3)), "tau": np.zeros((50, 3))})
    with pytest.raises(ArgumentError, match="keys"):
        identify(arm, {"t": t, "q": np.zeros((50, 2))})
    with pytest.raises(ArgumentError, match="equations"):
        identify(arm, data)                                      # the arm never moves
    pi = dynamic_parameters(arm)
    pi[0] = -1.0
    with pytest.raises(ModelError, match="mass"):
        robot_with_parameters(arm, pi)
