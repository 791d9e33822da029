"""Simulation: energy conservation, controllers, torque inputs, external wrenches, output files."""

import numpy as np
import pytest
from conftest import past_the_limits

import kinedyn as kd
from kinedyn import errors


def test_unforced_frictionless_motion_conserves_energy():
    """Released without torque or friction, the 2R arm and the Puma keep their total energy (drift reported)."""
    arm = kd.load("planar2r")
    sim = kd.simulate(arm, [0.3, 0.2], [0.5, -1.0], 2.0, friction=False)
    assert sim.success
    assert np.ptp(sim.q[:, 0]) > 1.0                        # it really swings
    assert sim.energy_drift < 1e-6, f"2R energy drift {sim.energy_drift:.3g} J"
    puma = kd.load("puma560")
    sim = kd.simulate(puma, puma.configs["nominal"], np.full(6, 0.3), 0.5, friction=False, rtol=1e-10, atol=1e-12)
    assert np.abs(sim.qd[-1] - sim.qd[0]).max() > 0.1
    assert sim.relative_energy_drift < 1e-6, f"puma energy drift {sim.energy_drift:.3g} J"


def test_friction_dissipates_energy():
    """With joint friction and no torque, the energy never increases."""
    puma = kd.load("puma560")
    sim = kd.simulate(puma, puma.configs["nominal"], np.full(6, 0.5), 0.3, gravity=0)
    assert sim.success
    assert np.all(np.diff(sim.energy) <= 1e-9)
    assert sim.energy[-1] < 0.5 * sim.energy[0]


def test_energy_balance_with_torque():
    """The change of energy equals the work of the joint torques (no friction): int tau . qd dt."""
    arm = kd.load("planar2r")
    sim = kd.simulate(arm, [0.0, 0.0], [0.0, 0.0], 1.0, torque=[5.0, -1.0], friction=False,
                      t_eval=np.linspace(0, 1, 2001))
    power = np.einsum("ti,ti->t", sim.tau, sim.qd)
    work = np.sum(0.5 * (power[1:] + power[:-1]) * np.diff(sim.t))
    assert sim.energy[-1] - sim.energy[0] == pytest.approx(work, rel=1e-5)


def test_motion_obeys_the_equation_of_motion():
    """The sampled q, qd, qdd, tau satisfy tau = rnea(q, qd, qdd), and qdd is the derivative of qd."""
    scara = kd.load("scara")
    sim = kd.simulate(scara, "ready", [0.2, -0.1, 0.0, 0.5], 0.5, torque=lambda t, q, qd: [0.5 * np.sin(t), 0, 9.81, 0])
    with past_the_limits():                                  # nothing stops the quill at its stroke
        tau = kd.dynamics.rnea(scara, sim.q, sim.qd, sim.qdd)
    np.testing.assert_allclose(tau, sim.tau, atol=1e-9)
    np.testing.assert_allclose(np.gradient(sim.qd, sim.t, axis=0)[5:-5], sim.qdd[5:-5], atol=2e-3)


def test_computed_torque_tracks_a_reference():
    """Computed torque (inverse dynamics) makes the Puma track a moving reference with linear error decay."""
    puma = kd.load("puma560")
    q0 = puma.configs["nominal"]

    def reference(t):
        return q0 + 0.2 * np.sin(t), np.full(6, 0.2 * np.cos(t)), np.full(6, -0.2 * np.sin(t))

    law = kd.computed_torque(puma, reference, kp=400.0, kd=40.0, coulomb_smoothing=0)
    # the controller cancels the exact friction law, so simulate with it (no Coulomb smoothing)
    sim = kd.simulate(puma, q0 + 0.05, np.zeros(6), 1.0, torque=law, coulomb_smoothing=0)
    smooth = kd.simulate(puma, q0 + 0.05, np.zeros(6), 1.0, torque=kd.computed_torque(puma, reference, 400.0, 40.0))
    np.testing.assert_allclose(smooth.q, sim.q, atol=1e-5)          # same law, both with smoothed friction
    error = np.array([reference(t)[0] for t in sim.t]) - sim.q
    # e'' + 40 e' + 400 e = 0 for every joint (critically damped), e(0) = -0.05, e'(0) = 0.2:
    # e(t) = (e0 + (e0' + 20 e0) t) exp(-20 t)
    expected = (-0.05 + (0.2 - 20 * 0.05) * sim.t) * np.exp(-20 * sim.t)
    np.testing.assert_allclose(error, np.repeat(expected[:, None], 6, axis=1), atol=1e-5)


def test_pd_with_gravity_compensation_reaches_the_set_point():
    """PD plus gravity compensation brings the arm to rest at its set point; plain PD sags."""
    arm = kd.load("planar2r")
    target = np.array([0.4, 0.6])
    sim = kd.simulate(arm, [0.0, 0.0], [0.0, 0.0], 3.0, torque=kd.pd(60.0, 15.0, target, gravity_compensation=arm))
    np.testing.assert_allclose(sim.q[-1], target, atol=1e-3)
    sag = kd.simulate(arm, [0.0, 0.0], [0.0, 0.0], 3.0, torque=kd.pd(60.0, 15.0, target))
    expected_sag = np.linalg.solve(60.0 * np.eye(2), arm.gravity_torques(sag.q[-1]))   # Kp (q_ref - q) = G(q)
    np.testing.assert_allclose(target - sag.q[-1], expected_sag, atol=1e-3)


def test_external_wrench_held_by_static_torque(rng):
    """tau = G(q) - J^T F holds the arm still against a wrench F on the tool (statics)."""
    ur5 = kd.load("ur5")
    q = ur5.configs["ready"]
    F = np.array([10.0, -5.0, 20.0, 1.0, 0.5, -2.0])
    f_ext = np.zeros((6, 6))
    f_ext[5] = F
    tau = ur5.gravity_torques(q) - ur5.jacobian(q, link=6).T @ F
    sim = kd.simulate(ur5, q, np.zeros(6), 0.2, torque=tau, f_ext=f_ext)
    np.testing.assert_allclose(sim.q, np.repeat(q[None], len(sim.t), axis=0), atol=1e-9)
    moved = kd.simulate(ur5, q, np.zeros(6), 0.2, torque=tau)
    assert np.abs(moved.q[-1] - q).max() > 1e-3


def test_sampled_torque_is_interpolated():
    """A (T, n) torque table is interpolated linearly at torque_t."""
    arm = kd.load("planar2r")
    table = np.array([[0.0, 0.0], [10.0, 2.0], [0.0, 0.0]])
    sim = kd.simulate(arm, [0.0, 0.0], [0.0, 0.0], 1.0, torque=table, torque_t=[0.0, 0.5, 1.0], friction=False)
    np.testing.assert_allclose(sim.tau[sim.t.searchsorted(0.25)], [5.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(sim.tau[-1], [0.0, 0.0], atol=1e-12)


def test_files_are_written_and_read_back(tmp_path):
    """to_csv and to_npz write every sampled quantity."""
    arm = kd.load("planar2r")
    sim = kd.simulate(arm, [0.0, 0.0], [0.0, 0.0], 0.2, t_eval=np.linspace(0, 0.2, 11))
    csv = sim.to_csv(tmp_path / "sim.csv")
    header = csv.read_text().splitlines()[0].split(",")
    assert header == ["t", "q1", "q2", "qd1", "qd2", "qdd1", "qdd2", "tau1", "tau2", "energy"]
    data = np.loadtxt(csv, delimiter=",", skiprows=1)
    np.testing.assert_array_equal(data[:, 1:3], sim.q)
    archive = np.load(sim.to_npz(tmp_path / "sim.npz"))
    np.testing.assert_array_equal(archive["qdd"], sim.qdd)
    assert str(archive["robot"]) == "planar2r"
    assert "11 samples" in repr(sim) and sim.to_dict()["samples"] == 11
    with pytest.raises(errors.KinedynError, match="cannot write"):
        sim.to_csv(tmp_path / "missing" / "sim.csv")


def test_bad_input_is_named():
    """Bad arguments raise kinedyn errors naming them."""
    arm = kd.load("planar2r")
    z = [0.0, 0.0]
    with pytest.raises(errors.ArgumentError, match="t_span"):
        kd.simulate(arm, z, z, -1.0)
    with pytest.raises(errors.ShapeError, match="torque"):
        kd.simulate(arm, z, z, 0.1, torque=[1.0, 2.0, 3.0])
    with pytest.raises(errors.ShapeError, match="the torque law returned shape"):
        kd.simulate(arm, z, z, 0.1, torque=lambda t, q, qd: np.zeros(3))
    with pytest.raises(errors.ArgumentError, match="method"):
        kd.simulate(arm, z, z, 0.1, method="Euler")
    with pytest.raises(errors.ShapeError, match="q0, qd0"):
        kd.simulate(arm, np.zeros((2, 2)), z, 0.1)
    with pytest.raises(errors.ArgumentError, match="kp"):
        kd.pd("stiff", 1.0, z)
    with pytest.raises(errors.ArgumentError, match="torque: expected an array of numbers"):
        kd.simulate(arm, z, z, 0.1, torque=[[1.0, 2.0], [3.0]])
    for kwargs in ({"rtol": 0.0}, {"atol": -1e-9}, {"max_step": 0.0}, {"coulomb_smoothing": "smooth"}):
        with pytest.raises(errors.ArgumentError, match=next(iter(kwargs))):
            kd.simulate(arm, z, z, 0.1, **kwargs)
    with pytest.raises(errors.ArgumentError, match="friction: expected True or False"):
        kd.computed_torque(arm, z, 1.0, 1.0, friction="yes")
    with pytest.raises(errors.ArgumentError, match="coulomb_smoothing"):
        kd.computed_torque(arm, z, 1.0, 1.0, coulomb_smoothing=-1.0)
    with pytest.raises(errors.ArgumentError, match="gravity_compensation: expected a robot"):
        kd.pd(1.0, 1.0, z, gravity_compensation="planar2r")


def test_no_sample_reached_gives_an_empty_result():
    """With no sample time (or an integration that fails before the first), the result is empty but whole."""
    sim = kd.simulate(kd.load("planar2r"), [0.0, 0.0], [0.0, 0.0], 0.1, t_eval=[])
    assert sim.q.shape == sim.qdd.shape == (0, 2) and sim.energy.shape == (0,) and sim.energy_drift == 0.0
    assert sim.to_dict()["samples"] == 0 and "no samples" in repr(sim)
