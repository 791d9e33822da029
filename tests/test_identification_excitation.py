"""Excitation trajectories: at rest at both ends, within the limits, better conditioned, checkable and runnable."""

import numpy as np
import pytest

import kinedyn as kd
from kinedyn.errors import ArgumentError
from kinedyn.identification import FourierTrajectory, base_parameters, excite
from kinedyn.trajectory import AttachedPoint, Plane, Scene


@pytest.fixture(scope="module")
def arm_excitation():
    arm = kd.load("planar2r")
    return arm, excite(arm, duration=6.0, harmonics=3, samples=30, maxiter=15, qd_max=1.5, qdd_max=4.0)


def test_starts_and_ends_at_rest_within_limits(arm_excitation):
    """q(0) = q(T) = q0 with zero rate and acceleration; position, rate and acceleration limits hold densely."""
    arm, ex = arm_excitation
    tr = ex.trajectory
    for t in (0.0, tr.duration):
        q, qd, qdd = tr.sample(t)
        assert np.allclose(q, tr.q0, atol=1e-12) and np.abs(qd).max() < 1e-12 and np.abs(qdd).max() < 1e-10
    Q, QD, QDD = tr.sample(np.linspace(0, tr.duration, 5001))
    lim = ex.limits
    assert np.all(Q >= lim["lo"] - 1e-9) and np.all(Q <= lim["hi"] + 1e-9)
    assert np.all(np.abs(QD) <= 1.5 + 1e-9) and np.all(np.abs(QDD) <= 4.0 + 1e-9)


def test_optimised_condition_is_the_stated_one_and_better(arm_excitation):
    """cond(W_b) is lower than at the start and equals the condition of the stacked base regressor."""
    arm, ex = arm_excitation
    assert ex.condition < 0.5 * ex.initial_condition
    t = np.linspace(0, ex.duration, ex.samples, endpoint=False)
    Wb = base_parameters(arm).regressor(*ex.trajectory.sample(t)).reshape(-1, 13)
    assert np.isclose(np.linalg.cond(Wb), ex.condition, rtol=1e-6)


def test_series_derivatives_by_finite_differences():
    """qd and qdd of the Fourier series are the derivatives of q (central differences)."""
    rng = np.random.default_rng(4)
    tr = FourierTrajectory(rng.normal(size=(2, 4)), rng.normal(size=(2, 4)), 2 * np.pi / 5, [0.1, -0.2], 5.0)
    t, h = np.linspace(0.3, 4.7, 23), 1e-5
    q, qd, qdd = tr.sample(t)
    assert np.allclose((tr(t + h) - tr(t - h)) / (2 * h), qd, atol=1e-6)
    assert np.allclose((tr.sample(t + h)[1] - tr.sample(t - h)[1]) / (2 * h), qdd, atol=1e-5)
    # the piecewise-quintic form of the same trajectory agrees with the series
    pw = kd.trajectory.JointTrajectory.sample(tr, t)
    assert np.abs(pw[0] - q).max() < 1e-8 and np.abs(pw[2] - qdd).max() < 1e-4


def test_checked_for_interference_and_run_in_simulation(arm_excitation):
    """The trajectory goes through check_interference and, tracked in kd.simulate, is followed."""
    arm, ex = arm_excitation
    floor = Plane([0.0, -3.0, 0.0], [0.0, 1.0, 0.0], "floor")          # 3 m below: out of reach
    report = kd.check_interference(arm, ex.trajectory, Scene([floor], [AttachedPoint("tip", "tool")]), dt=0.05)
    assert report.verdict == "safe"
    law = kd.computed_torque(arm, ex.trajectory.sample, kp=400.0, kd=40.0)
    sim = kd.simulate(arm, ex.trajectory.q0, np.zeros(2), 2.0, torque=law, t_eval=np.linspace(0, 2, 21), rtol=1e-7)
    assert np.abs(sim.q - ex.trajectory(sim.t)).max() < 1e-4


def test_to_dict_and_arguments():
    """to_dict carries the coefficients; bad arguments raise errors naming them."""
    arm = kd.load("planar2r")
    ex = excite(arm, duration=4.0, harmonics=2, samples=10, maxiter=0)
    d = ex.to_dict()
    assert np.array(d["a"]).shape == (2, 2) and d["duration"] == 4.0
    assert np.allclose(np.array(d["a"]).sum(1), 0)                    # at rest at t = 0
    with pytest.raises(ArgumentError, match="duration"):
        excite(arm, duration=-1.0)
    with pytest.raises(ArgumentError, match="harmonics"):
        excite(arm, harmonics=1)
    with pytest.raises(ArgumentError, match="q0"):
        excite(arm, q0=[3.2, 0.0], maxiter=0)
    with pytest.raises(ArgumentError, match="qd_max"):
        excite(arm, qd_max=-1.0, maxiter=0)
