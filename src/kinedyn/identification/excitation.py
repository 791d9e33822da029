"""Excitation trajectories: finite Fourier series optimised for the condition of the base regressor.

J. Swevers, C. Ganseman, D. B. Tükel, J. De Schutter and H. Van Brussel,
"Optimal robot excitation and identification", IEEE Trans. Robotics and
Automation 13(5), 1997, pp. 730-740: each joint follows

    q_i(t) = q0_i + c_i + sum_{l=1..L} a_il / (w l) sin(w l t) - b_il / (w l) cos(w l t)

with the fundamental ``w = 2 pi / duration``: periodic (so the motion can
be repeated and averaged), band-limited (harmonics up to ``L / duration``
Hz), and with exact derivatives. Here ``c_i = sum_l b_il / (w l)`` makes
``q(0) = q0``, and ``sum_l a_il = 0``, ``sum_l l b_il = 0`` make the motion
start — and, being periodic, end — at rest (``qd = qdd = 0``); those two
conditions fix ``a_iL`` and ``b_iL``. The other coefficients minimise
``log cond(W_b)``, the condition number of the base regressor stacked at
``samples`` instants, subject to the position, velocity and acceleration
limits at 32 instants per period of the highest harmonic (constraints
linear in the coefficients), solved by ``scipy.optimize.minimize(method=
"SLSQP")`` with the gradient by forward differences in one batched regressor
call. The result is then checked at 512 instants per period of the
highest harmonic and, should it overshoot a limit between the constraint
instants, scaled down about ``q0`` until it does not (with a margin for the
peaks between those instants).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .._validate import as_array, as_int
from ..errors import ArgumentError
from ..trajectory import JointTrajectory
from ..trajectory.joint import quintic_coefficients
from .base import base_parameters

__all__ = ["excite", "Excitation", "FourierTrajectory", "default_limits"]

#: Default velocity and acceleration limits where the robot gives none (revolute, prismatic, helical: its
#: q is an angle, as a revolute joint's).
DEFAULT_QD_MAX = {"R": 1.0, "P": 0.25, "H": 1.0}
DEFAULT_QDD_MAX = {"R": 3.0, "P": 1.0, "H": 3.0}
#: Instants per period of the highest harmonic at which the final motion is checked against the limits.
CHECK_DENSITY = 512
#: Half-range used for an unlimited joint (rad, m) around its start.
UNLIMITED_RANGE = {"R": np.pi, "P": 0.5, "H": np.pi}


def _series(a, b, w, q0, t):
    """``q, qd, qdd`` (T, n) of the Fourier series with coefficients ``a, b`` (n, L)."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    L = a.shape[1]
    wl = w * np.arange(1, L + 1)
    s, c = np.sin(t[:, None] * wl), np.cos(t[:, None] * wl)   # (T, L)
    q = q0 + (b / wl).sum(1) + s @ (a / wl).T - c @ (b / wl).T
    qd = c @ a.T + s @ b.T
    qdd = -s @ (a * wl).T + c @ (b * wl).T
    return q, qd, qdd


class FourierTrajectory(JointTrajectory):
    """A :class:`~kinedyn.trajectory.JointTrajectory` that samples a finite Fourier series exactly.

    The piecewise-polynomial form every trajectory has (used by
    ``concatenate``, ``shifted`` and the plots' breakpoints) is the quintic
    Hermite interpolant of the series at 64 knots per highest harmonic;
    :meth:`sample` and calling it evaluate the series itself.

    >>> import numpy as np
    >>> traj = FourierTrajectory(np.array([[0.5, -0.5]]), np.array([[0.2, -0.1]]), 2 * np.pi / 10, [0.3], 10.0)
    >>> q, qd, qdd = traj.sample(0.0)
    >>> q, qd, qdd                       # starts at q0, at rest
    (array([0.3]), array([0.]), array([0.]))
    """

    __slots__ = ("a", "b", "omega", "q0")

    def __init__(self, a, b, omega, q0, duration):
        a, b = np.array(a, dtype=float), np.array(b, dtype=float)
        q0 = np.array(q0, dtype=float).reshape(-1)
        n, L = a.shape
        knots = np.linspace(0.0, duration, 64 * L + 1)
        Q, QD, QDD = _series(a, b, omega, q0, knots)
        h = np.diff(knots)
        coeffs = np.empty((len(h), n, 6))
        for k in range(len(h)):
            coeffs[k] = quintic_coefficients(Q[k], QD[k], QDD[k], Q[k + 1], QD[k + 1], QDD[k + 1], h[k])
        super().__init__(knots, coeffs, Q[[0, -1]], [0.0, duration], "fourier", ["excitation"])
        for arr in (a, b, q0):
            arr.setflags(write=False)
        for key, value in (("a", a), ("b", b), ("omega", float(omega)), ("q0", q0)):
            object.__setattr__(self, key, value)

    def sample(self, t):
        """``q, q̇, q̈`` of the series at time(s) ``t`` (held at rest outside ``[0, duration]``)."""
        scalar = np.ndim(t) == 0
        t = np.clip(np.atleast_1d(np.asarray(t, dtype=float)), self.start, self.end)
        q, qd, qdd = _series(self.a, self.b, self.omega, self.q0, t)
        return (q[0], qd[0], qdd[0]) if scalar else (q, qd, qdd)

    def __call__(self, t):
        return self.sample(t)[0]

    def __repr__(self) -> str:
        return f"FourierTrajectory({self.n} joints, {self.a.shape[1]} harmonics, {self.duration:.4g} s)"


def default_limits(robot, q0, qd_max=None, qdd_max=None, margin=0.05):
    """``(lo, hi, vmax, amax)`` (n,) each: the limits an excitation keeps to (defaults in the module)."""
    n = robot.n
    types = robot.joint_types
    lo, hi = robot.qlim
    span = np.array([UNLIMITED_RANGE[c] for c in types])
    lo = np.where(np.isfinite(lo), lo, q0 - span)
    hi = np.where(np.isfinite(hi), hi, q0 + span)
    shrink = margin * (hi - lo)
    lo, hi = lo + shrink, hi - shrink
    if qd_max is None:
        vmax = np.where(np.isfinite(robot.qd_max), robot.qd_max, [DEFAULT_QD_MAX[c] for c in types])
    else:
        vmax = np.broadcast_to(as_array(qd_max, "qd_max", (None,) if np.ndim(qd_max) else ()), (n,)).astype(float)
    if qdd_max is None:
        amax = np.array([DEFAULT_QDD_MAX[c] for c in types])
    else:
        amax = np.broadcast_to(as_array(qdd_max, "qdd_max", (None,) if np.ndim(qdd_max) else ()), (n,)).astype(float)
    for name, v in (("qd_max", vmax), ("qdd_max", amax)):
        if np.any(v <= 0):
            raise ArgumentError(f"{name}: expected positive limits, got {v.tolist()}")
    if np.any(q0 <= lo) or np.any(q0 >= hi):
        raise ArgumentError(f"q0: expected a start inside the joint limits (less a margin of {margin:g} of the range),"
                            f" got {np.round(q0, 4).tolist()}")
    return lo, hi, vmax, amax


@dataclass(frozen=True, eq=False)
class Excitation:
    """An optimised excitation trajectory.

    Attributes
    ----------
    robot : str
    trajectory : FourierTrajectory
        Run it (``kd.simulate`` with ``kd.computed_torque(robot, trajectory.sample, ...)``) or check it
        (``kd.check_interference(robot, trajectory, scene)``).
    condition : float
        ``cond(W_b)`` of the base regressor stacked at ``samples`` instants.
    initial_condition : float
        The same for the starting guess.
    harmonics : int
    samples : int
    limits : dict
        ``lo, hi, qd_max, qdd_max`` the motion keeps to.
    success : bool
    message : str
        The optimiser's report.
    iterations : int
    """

    robot: str
    trajectory: FourierTrajectory = field(repr=False)
    condition: float
    initial_condition: float
    harmonics: int
    samples: int
    limits: dict = field(repr=False)
    success: bool
    message: str
    iterations: int

    @property
    def duration(self) -> float:
        return self.trajectory.duration

    def to_dict(self) -> dict:
        tr = self.trajectory
        return {"robot": self.robot, "duration": tr.duration, "harmonics": self.harmonics, "omega": tr.omega,
                "q0": tr.q0.tolist(), "a": tr.a.tolist(), "b": tr.b.tolist(), "condition": self.condition,
                "initial_condition": self.initial_condition, "samples": self.samples,
                "limits": {k: np.asarray(v).tolist() for k, v in self.limits.items()}, "success": self.success,
                "message": self.message, "iterations": self.iterations}


def _basis(L, w, t):
    """Matrices ``(Bq, Bv, Ba)`` (T, 2 (L - 1)) mapping one joint's free coefficients to q - q0, qd, qdd."""
    free = 2 * (L - 1)
    out = [np.zeros((len(t), free)) for _ in range(3)]
    for k in range(free):
        x = np.zeros(free)
        x[k] = 1.0
        a, b = _full(x[None, :], L)
        for arr, value in zip(out, _series(a, b, w, np.zeros(1), t)):
            arr[:, k] = value[:, 0]
    return out


def _full(x, L):
    """Free coefficients (n, 2 (L - 1)) -> ``a, b`` (n, L) with ``sum a = 0`` and ``sum l b = 0``."""
    a_free, b_free = x[:, :L - 1], x[:, L - 1:]
    l = np.arange(1, L)
    a = np.column_stack([a_free, -a_free.sum(1)])
    b = np.column_stack([b_free, -(b_free * l).sum(1) / L])
    return a, b


def _within(x, L, w, n, free, duration, low, high, vmax, amax) -> float:
    """The factor (<= 1) that brings the motion of coefficients ``x`` within the limits on a fine grid."""
    a, b = _full(x.reshape(n, free), L)
    Q, QD, QDD = _series(a, b, w, np.zeros(n), np.linspace(0.0, duration, CHECK_DENSITY * L + 1))
    ratios = [np.max(np.maximum(Q / high, Q / low)), np.max(np.abs(QD) / vmax), np.max(np.abs(QDD) / amax)]
    # between grid points a harmonic's peak exceeds the largest sample by at most (pi / density)² / 2
    return min(1.0, (1.0 - (np.pi / CHECK_DENSITY) ** 2) / max(max(ratios), 1e-300))


def excite(robot, duration: float = 20.0, harmonics: int = 5, samples: int = 60, q0=None, qd_max=None,
           qdd_max=None, margin: float = 0.05, seed: int = 0, maxiter: int = 50, base=None) -> Excitation:
    """An excitation trajectory for identifying ``robot``: a Fourier series per joint with a small ``cond(W_b)``.

    Parameters
    ----------
    robot : Robot
    duration : float
        Period and length of the motion, s (the lowest harmonic is ``1 / duration`` Hz).
    harmonics : int
        Harmonics per joint ``L`` (at least 2).
    samples : int
        Instants at which the base regressor is stacked for the condition number.
    q0 : array_like (n,) or str, optional
        Where the motion starts and ends, at rest; default the middle of the joint limits.
    qd_max, qdd_max : float or array_like (n,), optional
        Velocity and acceleration limits; default the robot's velocity limits where it has them,
        else 1 rad/s (0.25 m/s), and 3 rad/s² (1 m/s²).
    margin : float
        Fraction of each joint's range kept clear at both ends.
    seed : int
        Seed of the random starting coefficients.
    maxiter : int
        Iterations of SLSQP.
    base : BaseParameters, optional
        Default ``base_parameters(robot)``.

    Returns
    -------
    Excitation

    >>> import kinedyn as kd
    >>> arm = kd.load("planar2r")
    >>> ex = excite(arm, duration=10.0, harmonics=3, samples=40, maxiter=10)
    >>> ex.condition < ex.initial_condition
    True
    >>> q, qd, qdd = ex.trajectory.sample(ex.duration)     # ends where it started, at rest
    >>> bool(abs(qd).max() < 1e-12 and abs(qdd).max() < 1e-9)
    True
    """
    from scipy.optimize import minimize

    if not (isinstance(duration, (int, float)) and np.isfinite(duration) and duration > 0):
        raise ArgumentError(f"duration: expected a positive time in seconds, got {duration!r}")
    L = as_int(harmonics, "harmonics", low=2, high=50)
    S = as_int(samples, "samples", low=2)
    maxiter = as_int(maxiter, "maxiter", low=0)
    if not (isinstance(margin, (int, float)) and 0 <= margin < 0.5):
        raise ArgumentError(f"margin: expected a fraction in [0, 0.5), got {margin!r}")
    n = robot.n
    if q0 is None:
        lo, hi = robot.qlim
        q0 = np.where(np.isfinite(lo) & np.isfinite(hi), 0.5 * (lo + hi), 0.0)
    elif isinstance(q0, str):
        q0 = robot.config(q0)
    else:
        q0 = as_array(q0, "q0", (n,))
    q0 = np.asarray(q0, dtype=float)
    lo, hi, vmax, amax = default_limits(robot, q0, qd_max, qdd_max, margin)
    base = base_parameters(robot) if base is None else base
    w = 2 * np.pi / float(duration)
    t_obj = np.linspace(0.0, duration, S, endpoint=False)
    t_con = np.linspace(0.0, duration, 32 * L + 1)     # 32 instants per period of the highest harmonic
    Bq, Bv, Ba = _basis(L, w, t_con)
    free = 2 * (L - 1)

    def log_conditions(X):
        """``log cond(W_b)`` for each row of ``X`` (K, n * free), in one batched regressor call."""
        K = len(X)
        a, b = _full(X.reshape(K * n, free), L)
        Q, QD, QDD = _series(a, b, w, np.zeros(K * n), t_obj)       # (S, K n): joint values less q0
        def stack(arr, offset=0.0):
            return (arr.reshape(S, K, n) + offset).transpose(1, 0, 2).reshape(K * S, n)
        Wb = base.regressor(stack(Q, q0), stack(QD), stack(QDD)).reshape(K, S * n, base.count)
        ev = np.linalg.eigvalsh(np.swapaxes(Wb, 1, 2) @ Wb)       # squared singular values, ascending
        return 0.5 * np.log(ev[:, -1] / np.maximum(ev[:, 0], 1e-300 * ev[:, -1]))

    def objective(x):
        return float(log_conditions(x[None, :])[0])

    def gradient(x):
        """Forward differences, every perturbed trajectory in one batch."""
        step = 1e-6 * np.maximum(1.0, np.abs(x))
        X = np.vstack([x, x + np.diag(step)])
        f = log_conditions(X)
        return (f[1:] - f[0]) / step

    # linear inequality constraints G x + h >= 0, per joint block
    rows = []
    for i in range(n):
        for B, low, high in ((Bq, lo[i] - q0[i], hi[i] - q0[i]), (Bv, -vmax[i], vmax[i]), (Ba, -amax[i], amax[i])):
            block = np.zeros((2 * len(t_con), n * free))
            block[:len(t_con), i * free:(i + 1) * free] = -B
            block[len(t_con):, i * free:(i + 1) * free] = B
            rows.append((block, np.concatenate([np.full(len(t_con), high), np.full(len(t_con), -low)])))
    G = np.vstack([r[0] for r in rows])
    h = np.concatenate([r[1] for r in rows])
    rng = np.random.default_rng(seed)
    x0 = rng.normal(size=n * free)
    use = G @ x0
    scale = np.min(np.where(use < 0, h / np.maximum(-use, 1e-300), np.inf))
    x0 = 0.8 * min(scale, 1e6) * x0        # well inside every limit
    c0 = float(np.exp(objective(x0)))
    res = minimize(objective, x0, jac=gradient, method="SLSQP",
                   constraints=[{"type": "ineq", "fun": lambda x: G @ x + h, "jac": lambda x: G}],
                   options={"maxiter": max(maxiter, 1), "ftol": 1e-6})
    x = res.x if (maxiter > 0 and np.min(G @ res.x + h) >= -1e-9 and res.fun <= np.log(c0)) else x0
    x = x * _within(x, L, w, n, free, float(duration), lo - q0, hi - q0, vmax, amax)
    a, b = _full(x.reshape(n, free), L)
    traj = FourierTrajectory(a, b, w, q0, float(duration))
    return Excitation(robot=robot.name, trajectory=traj, condition=float(np.exp(objective(x))), initial_condition=c0,
                      harmonics=L, samples=S, limits={"lo": lo, "hi": hi, "qd_max": vmax, "qdd_max": amax},
                      success=bool(res.success), message=str(res.message), iterations=int(res.nit))
