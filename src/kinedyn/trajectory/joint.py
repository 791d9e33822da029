"""Joint-space interpolation through via points: cubic, quintic and trapezoidal (LSPB).

All three start and end at rest and pass exactly through every waypoint
``q_0 .. q_{m-1}`` at the knot times ``t_0 < ... < t_{m-1}``; segment ``k``
lasts ``h_k = t_{k+1} - t_k`` and has the slope ``s_k = (q_{k+1} - q_k) / h_k``.

``"cubic"`` (Craig, *Introduction to Robotics*, 3rd ed., §7.3, eqs. 7.3-7.11)
    One cubic Hermite polynomial per segment and joint with the values and
    velocities at both ends. Via velocities by the average-slope heuristic
    (Craig §7.3): ``v_k = (s_{k-1} + s_k) / 2`` where both slopes have the
    same sign, else 0; zero at the ends. Velocity is continuous at the vias,
    acceleration in general is not.
``"quintic"`` (Lynch & Park, *Modern Robotics*, §9.2.2; Craig eq. 7.19)
    One quintic per segment with value, velocity and acceleration at both
    ends: velocity and acceleration are continuous at the vias. Via
    velocities as for the cubic; via accelerations ``a_k = 2 (s_k - s_{k-1}) /
    (h_{k-1} + h_k)`` (the second divided difference: the acceleration of the
    parabola through the three neighbouring waypoints), 0 where ``v_k = 0``;
    velocity and acceleration are 0 at the ends. Two waypoints give the
    classic rest-to-rest ``q_0 + (q_1 - q_0)(10 u^3 - 15 u^4 + 6 u^5)``.
``"trapezoidal"`` (LSPB: Craig §7.3, Lynch & Park §9.2.2.2)
    Each segment is a rest-to-rest trapezoidal velocity profile (parabolic
    blend, constant velocity, parabolic blend), stopping at every via point,
    so that it passes exactly through it; velocity is continuous (zero) at the
    vias, acceleration jumps at the blend boundaries. All joints are
    synchronised: they share the blend time ``t_b = beta h_k`` and start and
    stop together.

Timing. With ``times`` given, it is used as is. Otherwise the segment
durations respect the velocity limits ``qd_max`` (default ``robot.qd_max``)
and the acceleration limits ``qdd_max`` (not part of the robot model: pass
them) as tightly as the method allows: closed forms for trapezoidal (the
time-optimal synchronised LSPB: ``T = A + B / A`` with ``A = max_j |Δq_j| /
v_j`` and ``B = max_j |Δq_j| / a_j``, blend fraction ``beta = B / (A² + B)``,
or triangular ``T = 2 sqrt(B)`` when ``B >= A²``), and for cubic and quintic a
fixed-point iteration on the segment durations followed by one uniform time
scaling, which is exact because scaling every duration by ``k`` scales every
velocity by ``1/k`` and every acceleration by ``1/k²`` (peaks kept within
0.01 % below the limits). With no limit known, each segment lasts 1 s; a
``duration`` stretches or shrinks the result to that total.
"""

from __future__ import annotations

import numpy as np

from .._validate import as_array, as_choice, as_float_array, check_finite
from ..errors import ArgumentError, ShapeError
from .piecewise import DEGREE, JointTrajectory

__all__ = ["joint", "METHODS"]

METHODS = ("quintic", "cubic", "trapezoidal")
#: Peak velocity / (|Δq| / h) and peak acceleration / (|Δq| / h²) of one rest-to-rest segment.
REST_TO_REST = {"cubic": (1.5, 6.0), "quintic": (1.875, 10.0 / np.sqrt(3.0))}
DEFAULT_BLEND = 1.0 / 3.0
#: Limits are met to within this relative margin (peaks of cubic/quintic found on a dense grid).
LIMIT_MARGIN = 1e-4
_GRID = np.linspace(0.0, 1.0, 257)


def joint(waypoints, times=None, method="quintic", robot=None, qd_max=None, qdd_max=None, duration=None,
          velocities=None, accelerations=None, blend=None, labels=None) -> JointTrajectory:
    """A joint trajectory through ``waypoints``, starting and ending at rest.

    Parameters
    ----------
    waypoints : array_like, shape (m, n), m >= 2
        Joint values to pass through; with ``robot``, names of its configurations are allowed too.
    times : array_like, shape (m,), optional
        Strictly increasing times at which to pass through them (s). Default: timed from the limits.
    method : {"quintic", "cubic", "trapezoidal"}
    robot : Robot, optional
        Checks the number of joints and the position limits of the waypoints, resolves
        configuration names, and supplies the default ``qd_max``.
    qd_max, qdd_max : float or array_like, shape (n,), optional
        Velocity and acceleration limits for the timing (``inf`` = none).
    duration : float, optional
        Total duration when ``times`` is not given (proportions kept from the timing).
    velocities, accelerations : array_like, shape (m, n), optional
        Override the heuristic velocities (cubic, quintic) and accelerations (quintic) at the waypoints.
    blend : float, optional
        Trapezoidal: fraction of each segment spent in each blend, in (0, 0.5]; default 1/3 or time-optimal.
    labels : sequence of str, optional
        Names of the m - 1 segments.

    Returns
    -------
    JointTrajectory

    >>> import numpy as np
    >>> traj = joint([[0.0], [1.0]], times=[0.0, 2.0], method="quintic")
    >>> traj(1.0), traj.sample(2.0)[1]        # half-way at mid-time, at rest at the end
    (array([0.5]), array([0.]))
    >>> fast = joint([[0.0, 0.0], [1.0, 0.5]], method="trapezoidal", qd_max=1.0, qdd_max=2.0)
    >>> round(fast.duration, 6)              # 1/1 + 1/2: cruise at 1 rad/s after a 0.5 s blend
    1.5
    """
    method = as_choice(method, "method", METHODS)
    Q = _waypoints(waypoints, robot)
    m, n = Q.shape
    vmax = _limit(qd_max if qd_max is not None else (robot.qd_max if robot is not None else None), n, "qd_max")
    amax = _limit(qdd_max, n, "qdd_max")
    if method == "trapezoidal" and (velocities is not None or accelerations is not None):
        raise ArgumentError("velocities, accelerations: not used by the trapezoidal method (it stops at every via)")
    if method == "cubic" and accelerations is not None:
        raise ArgumentError("accelerations: cubic segments cannot take accelerations; use method='quintic'")
    V = None if velocities is None else as_array(velocities, "velocities", (m, n))
    A = None if accelerations is None else as_array(accelerations, "accelerations", (m, n))
    if blend is not None and not (isinstance(blend, (int, float)) and 0.0 < blend <= 0.5):
        raise ArgumentError(f"blend: expected a fraction in (0, 0.5], got {blend!r}")
    if times is not None:
        t = check_finite(as_float_array(times, "times"), "times")
        if t.shape != (m,):
            raise ShapeError(f"times: expected shape ({m},), one per waypoint, got {t.shape}")
        if np.any(np.diff(t) <= 0):
            raise ArgumentError(f"times: expected strictly increasing times, got {t.tolist()}")
        if duration is not None:
            raise ArgumentError("duration: give either times or duration, not both")
        _check_segments(t, "times")
        return _build(method, Q, t, V, A, vmax, amax, blend, labels)
    if method == "trapezoidal":
        h = np.array([_lspb_time(np.abs(Q[k + 1] - Q[k]), vmax, amax, blend) for k in range(m - 1)])
    else:
        h = _timed(method, Q, V, A, vmax, amax)
    if duration is not None:
        if not (isinstance(duration, (int, float, np.floating)) and np.isfinite(duration) and duration > 0):
            raise ArgumentError(f"duration: expected a positive number of seconds, got {duration!r}")
        h = h * (duration / h.sum())
    t = np.concatenate([[0.0], np.cumsum(h)])
    _check_segments(t, "duration" if duration is not None else "waypoints")
    return _build(method, Q, t, V, A, vmax, amax, blend, labels)


#: Shortest segment, s: shorter ones would overflow the polynomial coefficients (d / T^5) long before 1e-300 s.
MIN_SEGMENT = 1e-9
#: Longest motion, s (about 30 years): longer ones overflow the polynomial powers (T^5).
MAX_DURATION = 1e9


def _check_segments(t, name: str) -> None:
    h = np.diff(t)
    if not np.isfinite(t).all() or h.min() < MIN_SEGMENT:
        k = int(np.argmin(h))
        raise ArgumentError(f"{name}: segment {k + 1} would last {h[k]:.3g} s; segments must last at least"
                            f" {MIN_SEGMENT:g} s")
    if t[-1] - t[0] > MAX_DURATION or np.abs(t).max() > 1e3 * MAX_DURATION:
        raise ArgumentError(f"{name}: the motion would last {t[-1] - t[0]:.3g} s (from t = {t[0]:.3g} s); at most"
                            f" {MAX_DURATION:g} s, within |t| <= {1e3 * MAX_DURATION:g} s")


# -- input ----------------------------------------------------------------------------------
def _waypoints(waypoints, robot) -> np.ndarray:
    if robot is not None and isinstance(waypoints, (list, tuple)) and any(isinstance(w, str) for w in waypoints):
        waypoints = [robot.config(w) if isinstance(w, str) else w for w in waypoints]
    Q = check_finite(as_float_array(waypoints, "waypoints"), "waypoints")
    if Q.ndim != 2 or len(Q) < 2:
        raise ShapeError(f"waypoints: expected shape (m, n) with m >= 2 waypoints, got {Q.shape}")
    if robot is not None:
        if Q.shape[1] != robot.n:
            raise ShapeError(f"waypoints: expected shape (m, {robot.n}) for {robot.name}, got {Q.shape}")
        lo, hi = robot.qlim
        bad = np.argwhere((Q < lo - 1e-12) | (Q > hi + 1e-12))
        if len(bad):
            k, j = bad[0]
            raise ArgumentError(f"waypoints[{k}]: joint {j + 1} = {Q[k, j]:.6g} is outside its limits"
                                f" [{lo[j]:.6g}, {hi[j]:.6g}]")
    return np.ascontiguousarray(Q)


def _limit(value, n: int, name: str) -> np.ndarray:
    if value is None:
        return np.full(n, np.inf)
    arr = np.broadcast_to(as_float_array(value, name), (n,)) if np.ndim(value) == 0 else as_float_array(value, name)
    if arr.shape != (n,):
        raise ShapeError(f"{name}: expected a number or shape ({n},), got {arr.shape}")
    if np.isnan(arr).any() or (arr <= 0).any():
        raise ArgumentError(f"{name}: expected positive limits (inf for none), got {arr.tolist()}")
    return np.array(arr, dtype=float)


# -- via velocities and accelerations -------------------------------------------------------
def via_velocities(Q, t) -> np.ndarray:
    """Average-slope heuristic (Craig §7.3): mean of the neighbouring slopes, 0 on a sign change and at the ends."""
    s = np.diff(Q, axis=0) / np.diff(t)[:, None]
    V = np.zeros_like(Q)
    same = s[:-1] * s[1:] > 0
    V[1:-1] = np.where(same, 0.5 * (s[:-1] + s[1:]), 0.0)
    return V


def via_accelerations(Q, t, V) -> np.ndarray:
    """Second divided differences ``2 (s_k - s_{k-1}) / (h_{k-1} + h_k)``; 0 where ``v_k = 0`` and at the ends."""
    h = np.diff(t)
    s = np.diff(Q, axis=0) / h[:, None]
    A = np.zeros_like(Q)
    A[1:-1] = np.where(V[1:-1] != 0.0, 2.0 * (s[1:] - s[:-1]) / (h[:-1] + h[1:])[:, None], 0.0)
    return A


def cubic_coefficients(q0, v0, q1, v1, T) -> np.ndarray:
    """Cubic Hermite ``c0..c3`` (ascending powers) with ``q(0), q'(0), q(T), q'(T)`` given (Craig eq. 7.11)."""
    d = q1 - q0
    return np.stack([q0, v0, (3.0 * d - (2.0 * v0 + v1) * T) / T ** 2, (-2.0 * d + (v0 + v1) * T) / T ** 3], -1)


def quintic_coefficients(q0, v0, a0, q1, v1, a1, T) -> np.ndarray:
    """Quintic ``c0..c5`` with value, velocity and acceleration given at both ends (Craig eq. 7.19)."""
    d = q1 - q0
    c3 = (20.0 * d - (8.0 * v1 + 12.0 * v0) * T - (3.0 * a0 - a1) * T ** 2) / (2.0 * T ** 3)
    c4 = (-30.0 * d + (14.0 * v1 + 16.0 * v0) * T + (3.0 * a0 - 2.0 * a1) * T ** 2) / (2.0 * T ** 4)
    c5 = (12.0 * d - 6.0 * (v1 + v0) * T + (a1 - a0) * T ** 2) / (2.0 * T ** 5)
    return np.stack([q0, v0, 0.5 * a0, c3, c4, c5], -1)


# -- trapezoidal ----------------------------------------------------------------------------
def _lspb_time(dist, vmax, amax, blend) -> float:
    """Shortest synchronised LSPB duration for displacements ``dist`` (n,) within the limits."""
    A = float(np.max(dist / vmax))
    B = float(np.max(dist / amax))
    if not (A > 0 or B > 0):  # no limit known (or no motion): 1 s
        return 1.0
    if B == 0:  # velocity limits only: the blend fraction is fixed
        return A / (1.0 - (blend or DEFAULT_BLEND))
    if blend is not None:
        return max(A / (1.0 - blend), np.sqrt(B / (blend * (1.0 - blend))))
    if A == 0 or B >= A * A:
        return 2.0 * np.sqrt(B)  # triangular: accelerate half-way, then brake
    return A + B / A


def _lspb_beta(dist, T, vmax, amax, blend) -> float:
    """Blend fraction for a given segment time: ``blend``, else 1/3 moved into the feasible range if there is one."""
    if blend is not None:
        return blend
    A = float(np.max(dist / vmax))
    B = float(np.max(dist / amax))
    hi = min(0.5, 1.0 - A / T)
    disc = 1.0 - 4.0 * B / T ** 2
    lo = 0.5 * (1.0 - np.sqrt(max(disc, 0.0))) if disc >= -1e-9 else np.inf  # -1e-9: rounding at T = 2 sqrt(B)
    if lo <= hi + 1e-9:  # feasible (to rounding): the default fraction, moved into [lo, hi]
        return float(np.clip(DEFAULT_BLEND, min(lo, hi), hi))
    return DEFAULT_BLEND


def _lspb_pieces(q0, q1, T, beta):
    """Up to three pieces (duration, coefficients (n, 3)) of a synchronised rest-to-rest LSPB segment."""
    tb = beta * T
    a = (q1 - q0) / (tb * (T - tb))
    v = a * tb
    z = np.zeros_like(q0)
    pieces = [(tb, np.stack([q0, z, 0.5 * a], -1))]
    if T - 2.0 * tb > 1e-12 * T:
        pieces.append((T - 2.0 * tb, np.stack([q0 + 0.5 * a * tb ** 2, v, z], -1)))
    pieces.append((tb, np.stack([q1 - 0.5 * a * tb ** 2, v, -0.5 * a], -1)))
    return pieces


# -- assembly -------------------------------------------------------------------------------
def _build(method, Q, t, V, A, vmax, amax, blend, labels) -> JointTrajectory:
    m, n = Q.shape
    h = np.diff(t)
    breaks, coeffs = [t[0]], []
    if method == "trapezoidal":
        for k in range(m - 1):
            beta = _lspb_beta(np.abs(Q[k + 1] - Q[k]), h[k], vmax, amax, blend)
            pieces = _lspb_pieces(Q[k], Q[k + 1], h[k], beta)
            inner = [t[k] + pieces[0][0]] + ([t[k + 1] - pieces[-1][0]] if len(pieces) == 3 else [])
            breaks += inner + [t[k + 1]]  # the knots themselves stay exact
            coeffs += [np.pad(c, ((0, 0), (0, DEGREE + 1 - c.shape[1]))) for _, c in pieces]
        return JointTrajectory(np.array(breaks), np.array(coeffs), Q, t, method, labels)
    C = _poly_coefficients(method, Q, t, V, A)
    return JointTrajectory(t, C, Q, t, method, labels)


def _poly_coefficients(method, Q, t, V, A) -> np.ndarray:
    h = np.diff(t)[:, None]
    V = via_velocities(Q, t) if V is None else V
    if method == "cubic":
        C = cubic_coefficients(Q[:-1], V[:-1], Q[1:], V[1:], h)
    else:
        A = via_accelerations(Q, t, V) if A is None else A
        C = quintic_coefficients(Q[:-1], V[:-1], A[:-1], Q[1:], V[1:], A[1:], h)
    return np.pad(C, ((0, 0), (0, 0), (0, DEGREE + 1 - C.shape[2])))


def _peak_ratios(method, Q, t, V, A, vmax, amax) -> np.ndarray:
    """Per segment: max over joints of ``max(|q̇| / v, sqrt(|q̈| / a))`` on a dense grid."""
    C = _poly_coefficients(method, Q, t, V, A)
    h = np.diff(t)
    k = np.arange(DEGREE + 1)
    tau = _GRID[None, :] * h[:, None]                       # (m-1, G)
    powers = tau[..., None] ** np.maximum(k - 1, 0)         # (m-1, G, 6)
    powers2 = tau[..., None] ** np.maximum(k - 2, 0)
    qd = np.einsum("sjk,sgk->sgj", C * k, powers)
    qdd = np.einsum("sjk,sgk->sgj", C * k * np.maximum(k - 1, 0), powers2)
    rv = np.max(np.abs(qd) / vmax, axis=1)
    ra = np.sqrt(np.max(np.abs(qdd) / amax, axis=1))
    return np.max(np.maximum(rv, ra), axis=1)


def _timed(method, Q, V, A, vmax, amax) -> np.ndarray:
    """Segment durations for cubic/quintic within the limits (see the module docstring)."""
    dist = np.abs(np.diff(Q, axis=0))
    kv, ka = REST_TO_REST[method]
    with np.errstate(divide="ignore", invalid="ignore"):
        h = np.maximum(np.max(kv * dist / vmax, axis=1), np.sqrt(np.max(ka * dist / amax, axis=1)))
    if not np.any(h > 0):
        return np.ones(len(dist))
    floor = 1e-3 * h.max()
    h = np.maximum(h, floor)
    if V is not None or A is not None:  # user velocities do not scale with time: keep the rest-to-rest timing
        return h
    for _ in range(8):
        r = _peak_ratios(method, Q, np.concatenate([[0.0], np.cumsum(h)]), None, None, vmax, amax)
        if np.all(np.abs(r - 1.0) < 0.01):
            break
        h = np.maximum(h * np.where(r > 0, r, 1.0), floor)
    r = _peak_ratios(method, Q, np.concatenate([[0.0], np.cumsum(h)]), None, None, vmax, amax)
    return h * (r.max() * (1.0 + LIMIT_MARGIN))
