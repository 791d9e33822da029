"""Synthetic logs: run a trajectory in kinedyn's simulator, as a real arm would log it.

:func:`simulated_log` integrates the forward dynamics of the "true" robot
(:func:`kinedyn.dynamics.simulate`) under a computed-torque tracking
controller, samples ``q`` and the applied torques at ``rate`` Hz, adds
Gaussian torque noise and rounds ``q`` to the encoder resolution — the data
:func:`~kinedyn.identification.identify` expects from a real arm.

The controller compensates the same exact Coulomb law the plant has
(``coulomb_smoothing=0`` in both), so the closed loop is smooth even
though the logged torque jumps where a joint reverses.
"""

from __future__ import annotations

import numpy as np

from .._validate import as_array
from ..dynamics import computed_torque, simulate
from ..errors import ArgumentError, KinedynError
from .data import MotionLog

__all__ = ["simulated_log"]


def simulated_log(robot, trajectory, rate: float = 200.0, noise=0.0, resolution: float = 0.0, seed: int = 0,
                  kp: float = 400.0, controller_robot=None, rtol: float = 1e-7, progress=None) -> MotionLog:
    """A motion log of ``robot`` following ``trajectory``, with measurement noise.

    Parameters
    ----------
    robot : Robot
        The simulated ("true") arm.
    trajectory : JointTrajectory
        The reference (e.g. ``excite(...).trajectory``); the arm starts on it at rest.
    rate : float
        Sample rate of the log, Hz.
    noise : float or array_like (n,)
        Standard deviation of the Gaussian noise added to the logged torques (N m or N).
    resolution : float
        Encoder resolution: ``q`` is rounded to multiples of it (0: no rounding),
        e.g. ``2 pi / 2**18`` for an 18-bit encoder.
    seed : int
        Seed of the noise.
    kp : float
        Position gain of the computed-torque controller (``kd = 2 sqrt(kp)``).
    controller_robot : Robot, optional
        The model the controller uses; default ``robot``.
    rtol : float
        Integrator tolerance.
    progress : callable, optional
        ``progress(fraction)`` as the simulation advances.

    Returns
    -------
    MotionLog
        ``t, q, tau`` (no ``qd``, ``qdd``: differentiate as for a real arm).

    >>> import kinedyn as kd
    >>> from kinedyn.trajectory import joint
    >>> arm = kd.load("planar2r")
    >>> log = simulated_log(arm, joint([[0.0, 0.0], [0.5, -0.5]], times=[0, 1]), rate=50, noise=0.01)
    >>> log.q.shape, log.tau.shape
    ((51, 2), (51, 2))
    """
    if not (isinstance(rate, (int, float)) and np.isfinite(rate) and rate > 0):
        raise ArgumentError(f"rate: expected a positive sample rate in Hz, got {rate!r}")
    sd = np.broadcast_to(as_array(noise, "noise", (None,) if np.ndim(noise) else ()), (robot.n,)).astype(float)
    if np.any(sd < 0):
        raise ArgumentError(f"noise: expected standard deviations >= 0, got {sd.tolist()}")
    if not (isinstance(resolution, (int, float)) and np.isfinite(resolution) and resolution >= 0):
        raise ArgumentError(f"resolution: expected an encoder step >= 0, got {resolution!r}")
    if getattr(trajectory, "n", None) != robot.n or not hasattr(trajectory, "sample"):
        raise ArgumentError(f"trajectory: expected a JointTrajectory of {robot.n} joints, got {trajectory!r}")
    t0, t1 = trajectory.start, trajectory.end
    t = np.arange(0.0, (t1 - t0) * rate + 0.5) / rate + t0
    t = t[t <= t1 + 1e-12]
    law = computed_torque(controller_robot or robot, trajectory.sample, kp=kp, kd=2 * np.sqrt(kp),
                          coulomb_smoothing=0.0)
    q0, qd0, _ = trajectory.sample(t0)
    sim = simulate(robot, q0, qd0, (t0, t1), torque=law, t_eval=np.minimum(t, t1), rtol=rtol, atol=1e-9,
                   coulomb_smoothing=0.0, max_step=0.05, progress=progress)
    if not sim.success:
        raise KinedynError(f"simulation of {robot.name} failed: {sim.message}")
    rng = np.random.default_rng(seed)
    tau = sim.tau + rng.normal(size=sim.tau.shape) * sd
    q = sim.q if resolution == 0 else np.round(sim.q / resolution) * resolution
    return MotionLog(t=sim.t, q=q, tau=tau, source=f"simulation of {robot.name}")
