"""Monte-Carlo tolerance study: what manufacturing and sensing errors do to the tool pose, sigma_min and torques.

Each sample is one *as-built* arm: every joint's placement, its DH
parameters, its zero offset and its encoder reading are off by errors
drawn from the given distributions; the arm is rebuilt with them
(:meth:`RobotModel.replace`) and evaluated at the commanded ``q`` with the
public functions (``fk``, ``jacobian``, ``gravity_torques``). The samples
run as blocks on the sweep engine (:mod:`kinedyn.analysis.sweep_engine`),
drawn from ``(seed, unit)`` like a sweep's, so the result does not depend
on the workers or the block size.

Error model (each a normal standard deviation, or ``("uniform", half_width)``
or ``("normal", sigma)``):

==================  ===================================================================
``position``        each joint origin moved by ``N(0, s^2)`` along x, y and z (m)
``angle``           each joint origin turned by a rotation vector with ``N(0, s^2)`` parts (rad)
``a``, ``d``,       DH parameter errors: the link frame becomes
``alpha``,          ``Tz(dd) frame Tx(da) Rx(dalpha)`` and the offset ``theta + dtheta``
``theta``           (exactly the DH parameters' errors for a standard-DH arm)
``joint_offset``    a zero-offset (calibration) error of each joint (rad or m)
``encoder``         a reading error of each joint (rad or m), e.g. ``("uniform", resolution / 2)``
``tool_position``,  the tool's placement errors, as ``position`` and ``angle``
``tool_angle``
==================  ===================================================================

The pose error is ``[p - p0; log(R R0^T)]`` (m, rad; base frame) of the
as-built tool against the nominal one.
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass

import numpy as np

from .. import spatial
from .._validate import as_q
from ..dynamics import gravity_torques
from ..errors import ArgumentError
from ..kinematics import fk, jacobian
from ._result import Result
from .sweep_metrics import default_rows

#: As-built arms drawn from one generator (each arm is rebuilt, so a unit is small); blocks are whole units.
UNIT = 64

__all__ = ["tolerance_study", "ToleranceStudy", "KEYS"]

KEYS = ("position", "angle", "a", "d", "alpha", "theta", "joint_offset", "encoder", "tool_position", "tool_angle")


def _dist(key, value):
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        kind, width = "normal", float(value)
    else:
        try:
            kind, width = value
            width = float(width)
        except (TypeError, ValueError):
            raise ArgumentError(f"tolerances: {key}: expected a standard deviation, or ('normal', sigma) or"
                                f" ('uniform', half_width), got {value!r}") from None
    if kind not in ("normal", "uniform") or not 0 <= width < np.inf:
        raise ArgumentError(f"tolerances: {key}: expected 'normal' or 'uniform' and a width >= 0, got {value!r}")
    return kind, width


def _draw(rng, dist, shape):
    kind, width = dist
    if kind == "normal":
        return rng.normal(0.0, 1.0, shape) * width
    return (rng.random(shape) * 2.0 - 1.0) * width


@dataclass(frozen=True, eq=False)
class TolerancePlan:
    q: np.ndarray
    dists: dict
    samples: int
    seed: int
    chunk: int
    rows: tuple
    effort: np.ndarray
    robot_name: str = ""
    robot_digest: str = ""
    metrics: tuple = ()
    n: int = 0

    @property
    def blocks(self):
        return -(-self.samples // self.chunk)


def _errors(plan, n, unit):
    """Every error of the ``UNIT`` arms of one unit, drawn in a fixed order from ``(seed, unit)``."""
    rng = np.random.default_rng(np.random.SeedSequence(plan.seed, spawn_key=(unit,)))
    zero = ("normal", 0.0)
    shapes = {"position": (UNIT, n, 3), "angle": (UNIT, n, 3), "a": (UNIT, n), "d": (UNIT, n),
              "alpha": (UNIT, n), "theta": (UNIT, n), "joint_offset": (UNIT, n), "encoder": (UNIT, n),
              "tool_position": (UNIT, 3), "tool_angle": (UNIT, 3)}
    return {k: _draw(rng, plan.dists.get(k, zero), shapes[k]) for k in KEYS}


def _rigid(phi, p) -> np.ndarray:
    """``[R(phi) p; 0 1]`` with ``R`` the rotation by the rotation vector ``phi`` (Rodrigues)."""
    T = np.eye(4)
    angle = float(np.sqrt(phi @ phi))
    if angle > 0:
        k = phi / angle
        K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
        T[:3, :3] += np.sin(angle) * K + (1.0 - np.cos(angle)) * (K @ K)
    T[:3, 3] = p
    return T


def _as_built(robot, e, j):
    """The arm of sample ``j`` of a unit: every joint and the tool with their errors."""
    from dataclasses import replace

    joints = []
    for i, jt in enumerate(robot.joints):
        tz = np.eye(4)
        tz[2, 3] = e["d"][j, i]
        frame = tz @ jt.frame @ _rigid(np.array([e["alpha"][j, i], 0.0, 0.0]), [e["a"][j, i], 0.0, 0.0])
        joints.append(replace(jt, origin=jt.origin @ _rigid(e["angle"][j, i], e["position"][j, i]), frame=frame,
                              offset=jt.offset + e["theta"][j, i]))
    tool = robot.tool @ _rigid(e["tool_angle"][j], e["tool_position"][j])
    return robot.replace(joints=joints, tool=tool)


def tolerance_block(robot, plan, b):
    """Pose errors ``(k, 6)``, ``sigma_min`` ``(k,)`` and torque ratios ``(k,)`` of the arms of block ``b``."""
    start, stop = b * plan.chunk, min((b + 1) * plan.chunk, plan.samples)
    T0 = fk(robot, plan.q)
    out = np.empty((stop - start, 8))
    row = 0
    for u in range(start // UNIT, (stop - 1) // UNIT + 1):
        e = _errors(plan, robot.n, u)
        for j in range(max(start, u * UNIT) - u * UNIT, min(stop, (u + 1) * UNIT) - u * UNIT):
            arm = _as_built(robot, e, j)
            q = plan.q + e["joint_offset"][j] + e["encoder"][j]
            T = fk(arm, q)
            s = np.linalg.svd(jacobian(arm, q)[list(plan.rows)], compute_uv=False)
            G = gravity_torques(arm, q)
            out[row, :3] = T[:3, 3] - T0[:3, 3]
            out[row, 3:6] = spatial.rotation_vector(T[:3, :3] @ T0[:3, :3].T)
            out[row, 6] = s[-1]
            out[row, 7] = np.max(np.abs(G[plan.effort]) / robot.tau_max[plan.effort]) if len(plan.effort) else np.nan
            row += 1
    return b, out


@dataclass(frozen=True, eq=False)
class ToleranceStudy(Result):
    """Distribution of the tool pose error, sigma_min and the gravity torque ratio over as-built arms.

    Attributes
    ----------
    samples : int
    pose_error : ndarray (N, 6)
        ``[dp; dphi]`` of each sample (m, rad; base frame).
    mean : ndarray (6,)
    covariance : ndarray (6, 6)
        Of the pose error (m², m·rad, rad²).
    position_error : dict
        Percentiles (50, 95, 99) and the maximum of ``|dp|``, m.
    sigma_min : dict
        Nominal value, mean, std, min and 1st / 50th percentiles over the samples.
    torque_ratio : dict or None
        ``max_i |G_i| / tau_max_i``: nominal, mean, std, max, 99th percentile (``None`` without effort limits).
    """

    samples: int
    pose_error: np.ndarray
    mean: np.ndarray
    covariance: np.ndarray
    position_error: dict
    sigma_min: dict
    torque_ratio: dict | None

    def to_dict(self) -> dict:
        d = super().to_dict()
        d.pop("pose_error")
        d["std"] = np.sqrt(np.diag(self.covariance)).tolist()
        return d

    def __repr__(self) -> str:
        p = self.position_error
        return (f"ToleranceStudy({self.samples} as-built arms: tool position error median {p['p50']:.3g} m,"
                f" 99% {p['p99']:.3g} m; sigma_min {self.sigma_min['mean']:.4g} ± {self.sigma_min['std']:.2g}"
                f" (nominal {self.sigma_min['nominal']:.4g}))")


def tolerance_study(robot, q, tolerances, samples=1000, *, seed=0, chunk=None, client="inline", workers=None,
                    rows=None) -> ToleranceStudy:
    """Monte-Carlo study of as-built arms at configuration ``q``: pose covariance, sigma_min and torque margins.

    Parameters
    ----------
    robot : Robot
    q : array_like (n,) or str
    tolerances : dict
        Some of :data:`KEYS` (see the module's table), each a standard deviation or a distribution.
    samples : int
        As-built arms (at most 10**7).
    seed : int
    chunk : int, optional
        Arms per block (a whole number of 64-arm units; default about a 16th of them, at most 1024).
    client : "inline", None, str or distributed.Client
        As for :func:`kinedyn.sweep`; default ``"inline"`` (this process: a study of thousands of
        arms takes seconds); ``None`` for the local cluster.
    workers : int, optional
    rows : str, optional
        Jacobian rows for sigma_min (default the arm's task).

    Returns
    -------
    ToleranceStudy

    >>> import kinedyn as kd
    >>> ur5 = kd.load("ur5")
    >>> t = kd.tolerance_study(ur5, "ready", {"encoder": 1e-4}, samples=100)
    >>> bool(t.position_error["p99"] < 1e-3), t.covariance.shape
    (True, (6, 6))
    """
    from . import sweep_engine as E
    from .rows import parse_rows
    from .sweep_plan import _count, robot_digest

    Q, batched = as_q(robot, q)
    if batched:
        raise ArgumentError(f"q: expected one configuration, shape ({robot.n},), got {Q.shape}")
    if not isinstance(tolerances, dict) or not tolerances:
        raise ArgumentError(f"tolerances: expected a dict with some of {', '.join(KEYS)}, got {tolerances!r}")
    unknown = set(tolerances) - set(KEYS)
    if unknown:
        raise ArgumentError(f"tolerances: unknown keys {sorted(unknown)}; expected some of {', '.join(KEYS)}")
    dists = {k: _dist(k, v) for k, v in tolerances.items()}
    samples = _count(samples, "samples", 2, 10 ** 7, "1e7")
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0:
        raise ArgumentError(f"seed: expected a non-negative integer, got {seed!r}")
    chunk = min(16, max(1, samples // (16 * UNIT))) * UNIT if chunk is None else _count(chunk, "chunk", 1, 10 ** 6)
    chunk = -(-chunk // UNIT) * UNIT
    rows = default_rows(robot) if rows is None else parse_rows(rows)
    tau = robot.tau_max
    effort = np.flatnonzero(np.isfinite(tau) & (tau > 0)) if robot.has_dynamics else np.zeros(0, np.int64)
    plan = TolerancePlan(Q[0].copy(), dists, samples, int(seed), chunk, rows, effort, robot.name,
                         robot_digest(robot), ("sigma_min",), robot.n)
    dask_client, close = E.connect(client, workers)
    out = np.empty((samples, 8))

    def store(result):
        b, block = result
        out[b * chunk: b * chunk + len(block)] = block

    try:
        E.run_tasks(dask_client, robot, plan, [(tolerance_block, b) for b in range(plan.blocks)], store,
                    robot_digest(robot)[:8] + str(np.random.SeedSequence().entropy)[:8])
    finally:
        if close:
            dask_client.close()
    return _summarise(robot, plan, out)


def _summarise(robot, plan, out) -> ToleranceStudy:
    E6 = out[:, :6]
    mean = E6.mean(axis=0)
    cov = np.cov(E6, rowvar=False)
    dp = np.linalg.norm(E6[:, :3], axis=1)
    pct = np.percentile(dp, [50, 95, 99])
    s0 = np.linalg.svd(jacobian(robot, plan.q)[list(plan.rows)], compute_uv=False)[-1]
    s = out[:, 6]
    sig = {"nominal": float(s0), "mean": float(s.mean()), "std": float(s.std(ddof=1)), "min": float(s.min()),
           "p01": float(np.percentile(s, 1)), "p50": float(np.percentile(s, 50))}
    tr = None
    if len(plan.effort):
        G0 = gravity_torques(robot, plan.q)
        t = out[:, 7]
        tr = {"nominal": float(np.max(np.abs(G0[plan.effort]) / robot.tau_max[plan.effort])), "mean": float(t.mean()),
              "std": float(t.std(ddof=1)), "max": float(t.max()), "p99": float(np.percentile(t, 99))}
    return ToleranceStudy(plan.samples, E6, mean, cov, {"p50": float(pct[0]), "p95": float(pct[1]),
                                                        "p99": float(pct[2]), "max": float(dp.max())}, sig, tr)
