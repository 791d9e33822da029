"""What a sweep computes at each configuration, and how its samples are drawn.

A sweep visits configurations by *sample index* ``0 .. N-1``. Random samples
come in fixed units of :data:`UNIT` consecutive indices: unit ``u`` is drawn
from its own generator, ``numpy.random.default_rng(SeedSequence(seed,
spawn_key=(u,)))``, uniformly inside the joint limits. A block of work is a
whole number of units, so the configuration at index ``i`` is the same for
any block size and any number of workers. Grid samples are a function of
their index alone (lexicographic order, the last joint fastest).

Metrics (each one value per configuration):

=========================  ==========================================================  =========
``reach``                  distance of the tool origin from the reach centre             m
                           (a point on joint 1's axis; the tool position itself is
                           always kept, as ``position``)
``sigma_min``              smallest singular value of the task Jacobian ``J[rows]``       mixed
``manipulability``         Yoshikawa's ``w = s_1 s_2 ... s_m`` (``sqrt(det(J J^T))``)    mixed
``condition``              ``s_max / s_min`` (``inf`` where ``s_min = 0``)               1
``rank``                   singular values above ``RANK_TOL * s_max``                    1
``singular``               1 where ``rank`` is below the arm's generic rank, else 0      1
``gravity_torque_margin``  ``max_i |G_i(q)| / tau_max_i`` over the joints with an         1
                           effort limit: 1 means gravity alone uses a joint's whole
                           effort; above 1 the arm cannot hold itself there
``dexterity``              per voxel, not per sample: the fraction of a fixed set of     1
                           tool orientations at the voxel centre that verified IK
                           reaches (Zacharias, Borst and Hirzinger, IROS 2007)
=========================  ==========================================================  =========

The singular values come from ``numpy.linalg.svd`` over the batch of
Jacobians from :func:`kinedyn.kinematics.jacobian`; positions from
:func:`kinedyn.kinematics.fk`; gravity from
:func:`kinedyn.dynamics.gravity_torques` (public batched functions only).
"""

from __future__ import annotations

import numpy as np

from ..dynamics import gravity_torques
from ..errors import ArgumentError
from ..kinematics import fk, jacobian
from ..kinematics.ik_task import reach_bound, setup
from .rank import RANK_TOL

#: Consecutive sample indices drawn from one generator; every block is a whole number of units.
UNIT = 1024
#: Metrics computed per configuration.
SAMPLE_METRICS = ("reach", "sigma_min", "manipulability", "condition", "rank", "singular",
                  "gravity_torque_margin")
#: Every metric a sweep knows (``dexterity`` is computed per voxel, after the sampling).
METRICS = SAMPLE_METRICS + ("dexterity",)
#: Units of each metric (``mixed``: m/s per rad/s and rad/s per rad/s together, as ``J[rows]`` mixes them).
UNITS = {"reach": "m", "sigma_min": "mixed (m/s or rad/s per joint rate)", "manipulability": "mixed",
         "condition": "1", "rank": "1", "singular": "1", "gravity_torque_margin": "1", "dexterity": "1"}
#: Which way is worse, for the worst configurations kept (``None``: none kept).
WORSE = {"reach": None, "sigma_min": "low", "manipulability": "low", "condition": "high", "rank": "low",
         "singular": None, "gravity_torque_margin": "high", "dexterity": None}
_SVD = {"sigma_min", "manipulability", "condition", "rank", "singular"}


def parse_metrics(metrics) -> tuple:
    """Metric names from ``"sigma_min,manipulability"`` or a sequence; order kept, duplicates dropped.

    >>> parse_metrics("sigma_min, manipulability")
    ('sigma_min', 'manipulability')
    """
    if isinstance(metrics, str):
        names = [m.strip() for m in metrics.replace(" ", ",").split(",") if m.strip()]
    else:
        try:
            names = [str(m) for m in metrics]
        except TypeError:
            raise ArgumentError(f"metrics: expected metric names, got {metrics!r}") from None
    out = []
    for m in names:
        if m not in METRICS:
            raise ArgumentError(f"metrics: unknown metric {m!r}; expected some of {', '.join(METRICS)}")
        if m not in out:
            out.append(m)
    if not out:
        raise ArgumentError(f"metrics: expected at least one of {', '.join(METRICS)}")
    return tuple(out)


def default_rows(robot) -> tuple:
    """The task rows of the arm: those its IK solves for by default (all six for a 6R, ``xy`` for a planar 2R)."""
    w = setup(robot).task
    if w is None:
        return (0, 1, 2, 3, 4, 5)
    return tuple(int(i) for i in np.flatnonzero(np.asarray(w[:6]) > 0))


def sampling_box(robot) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper bounds of the sampled joint values (unlimited joints: [-pi, pi] rad or [-1, 1] m)."""
    lo, hi = robot.qlim
    wide = np.array([1.0 if t == "P" else np.pi for t in robot.joint_types])   # revolute, helical: rad
    return np.where(np.isfinite(lo), lo, -wide), np.where(np.isfinite(hi), hi, wide)


def random_unit(seed: int, unit: int, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """The ``UNIT`` configurations of unit ``unit``: uniform in ``[lo, hi]``, from ``(seed, unit)`` alone."""
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(unit,)))
    return lo + rng.random((UNIT, len(lo))) * (hi - lo)


def draw(plan, start: int, stop: int) -> np.ndarray:
    """Configurations of sample indices ``start .. stop-1`` (random units, or grid points)."""
    lo, hi = plan.lo, plan.hi
    if plan.grid is not None:
        idx = np.unravel_index(np.arange(start, stop), plan.grid)
        g = np.asarray(plan.grid, dtype=float)
        frac = np.stack([(k / max(gi - 1, 1)) if gi > 1 else np.full(len(k), 0.5) for k, gi in zip(idx, g)], -1)
        return lo + frac * (hi - lo)
    u0, u1 = start // UNIT, (stop - 1) // UNIT
    Q = np.concatenate([random_unit(plan.seed, u, lo, hi) for u in range(u0, u1 + 1)])
    return Q[start - u0 * UNIT: stop - u0 * UNIT]


def generic_rank(robot, rows) -> int:
    """The rank of ``J[rows]`` at almost every configuration (from 32 seeded samples)."""
    lo, hi = sampling_box(robot)
    J = jacobian(robot, random_unit(20240601, 0, lo, hi)[:32])[:, list(rows), :]
    s = np.linalg.svd(J, compute_uv=False)
    return int(np.max(np.sum(s > RANK_TOL * s[:, :1], axis=1)))


def evaluate(robot, plan, Q: np.ndarray) -> tuple[np.ndarray, dict]:
    """Tool positions ``(N, 3)`` and the per-configuration metrics of ``plan`` at ``Q``."""
    P = fk(robot, Q)[:, :3, 3]
    values = {}
    wanted = set(plan.metrics)
    if wanted & _SVD:
        J = jacobian(robot, Q)[:, list(plan.rows), :]
        s = np.linalg.svd(J, compute_uv=False)
        smax, smin = s[:, 0], s[:, -1]
        if "sigma_min" in wanted:
            values["sigma_min"] = smin
        if "manipulability" in wanted:
            values["manipulability"] = np.prod(s, axis=1)
        if "condition" in wanted:
            with np.errstate(divide="ignore", invalid="ignore"):
                values["condition"] = np.where(smin > 0, smax / np.where(smin > 0, smin, 1.0), np.inf)
        if wanted & {"rank", "singular"}:
            rank = np.sum(s > RANK_TOL * smax[:, None], axis=1).astype(float)
            if "rank" in wanted:
                values["rank"] = rank
            if "singular" in wanted:
                values["singular"] = (rank < plan.generic_rank).astype(float)
    if "reach" in wanted:
        values["reach"] = np.linalg.norm(P - plan.centre, axis=1)
    if "gravity_torque_margin" in wanted:
        G = gravity_torques(robot, Q)
        limited = plan.effort_joints
        values["gravity_torque_margin"] = np.max(np.abs(G[:, limited]) / plan.tau_max[limited], axis=1)
    return P, {m: values[m] for m in plan.metrics if m in values}


def effort_joints(robot) -> np.ndarray:
    """Indices of the joints with a finite, positive effort limit; an error names the metric if there are none."""
    tau = robot.tau_max
    idx = np.flatnonzero(np.isfinite(tau) & (tau > 0))
    if not len(idx):
        raise ArgumentError(f"metrics: gravity_torque_margin needs effort limits (tau_max), and {robot.name} has"
                            " none; give its joints tau_max (robot file) or effort (URDF)")
    if not robot.has_dynamics:
        raise ArgumentError(f"metrics: gravity_torque_margin needs link masses, and {robot.name} has none")
    return idx


def reach_box(robot):
    """Centre and radius of a ball that holds every tool position (:func:`kinedyn.kinematics.ik_task.reach_bound`)."""
    c, r = reach_bound(robot)
    if not np.isfinite(r):
        raise ArgumentError(f"voxel: {robot.name} has a prismatic or helical joint without limits, so its reach is"
                            " unbounded;"
                            " give the joint limits")
    return np.asarray(c, dtype=float), float(r)
