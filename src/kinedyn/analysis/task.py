"""The task Jacobian every analysis starts from, and what the arm can do at almost every configuration.

:func:`task_jacobian` validates ``q`` once and returns the selected rows of
the geometric Jacobian for the whole batch. :func:`generic_task` samples the
arm to find its *generic rank* for the task (the rank at almost every
configuration) and the span of everything it can ever produce: a planar arm's
Jacobian never has ``vz``, ``wx`` or ``wy`` in it, so those are not "lost" at
a singularity, they were never there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._validate import as_array, as_q
from ..kinematics import jacobian
from .rank import RANK_TOL, orthonormal_columns
from .rows import row_labels, task_rows

#: Random configurations sampled for the generic rank (seeded: reproducible).
GENERIC_SAMPLES = 16
_SEED = 20240601
_cache: dict = {}


@dataclass(frozen=True, eq=False)
class Task:
    """Validated inputs of one analysis: ``Q`` (N, n), the batch flag, link index, rows, and ``J`` (N, m, kc)."""

    Q: np.ndarray
    batched: bool
    k: int
    kc: int
    point: np.ndarray | None
    frame: str
    rows: tuple
    J: np.ndarray

    @property
    def link(self):
        """``k`` as the ``link`` argument of ``fk``/``jacobian`` (``None`` for the tool)."""
        return None if self.k == self.Q.shape[1] + 1 else self.k

    @property
    def labels(self) -> tuple:
        return row_labels(self.rows)

    def link_name(self, robot) -> str:
        return (list(robot.link_names) + ["tool"])[self.k]


def task_jacobian(robot, q, link=None, point=None, frame="base", rows=None) -> Task:
    """Validate ``q``, ``link``, ``point``, ``rows`` and compute the selected Jacobian rows for every configuration.

    ``rows=None`` is the robot's declared task space (:func:`~kinedyn.analysis.rows.task_rows`).

    >>> import kinedyn as kd
    >>> t = task_jacobian(kd.load("planar2r"), [0.0, 0.0], rows="xy")
    >>> t.J[0]
    array([[0., 0.],
           [2., 1.]])
    """
    Q, batched = as_q(robot, q)
    k = robot.link_index(link)
    rows = task_rows(robot, rows)
    pt = None if point is None else as_array(point, "point", (3,))
    J = jacobian(robot, Q if batched else Q[0], None if k == robot.n + 1 else k, pt, frame)
    kc = J.shape[-1]
    J = J.reshape(len(Q), 6, kc)
    if rows != (0, 1, 2, 3, 4, 5):
        J = J[:, list(rows), :]
    return Task(Q, batched, k, kc, pt, frame, rows, np.ascontiguousarray(J))


def sample_configurations(robot, count: int, seed: int = _SEED) -> np.ndarray:
    """``count`` seeded random configurations inside the joint limits (unlimited: [-pi, pi] or [-1, 1] m)."""
    from .. import _budget

    count = _budget.count(count, "starts", "starts", low=0)
    _budget.memory(8.0 * count * robot.n, "starts", "the starting configurations")
    lo, hi = robot.qlim
    wide = np.array([1.0 if t == "P" else np.pi for t in robot.joint_types])   # revolute, helical: rad
    lo = np.where(np.isfinite(lo), lo, -wide)
    hi = np.where(np.isfinite(hi), hi, wide)
    return np.random.default_rng(seed).uniform(lo, hi, size=(count, robot.n))


@dataclass(frozen=True, eq=False)
class Generic:
    """What the task Jacobian is at almost every configuration: its rank and the span of all its columns."""

    rank: int
    span: np.ndarray  # (m, s) orthonormal columns


def generic_task(robot, k: int, point, frame: str, rows: tuple) -> Generic:
    """Generic rank and reachable span of a task, from :data:`GENERIC_SAMPLES` seeded configurations (cached)."""
    key = (robot._kin.tobytes(), k, None if point is None else tuple(point), frame, rows)
    hit = _cache.get(key)
    if hit is not None:
        return hit
    Q = sample_configurations(robot, GENERIC_SAMPLES)
    J = jacobian(robot, Q, None if k == robot.n + 1 else k, point, frame).reshape(GENERIC_SAMPLES, 6, -1)
    J = J[:, list(rows), :]
    if J.shape[-1] == 0:
        info = Generic(0, np.zeros((len(rows), 0)))
    else:
        s = np.linalg.svd(J, compute_uv=False)
        rank = int(max(np.count_nonzero(si > RANK_TOL * si[0]) if si[0] > 0 else 0 for si in s))
        span = orthonormal_columns(np.concatenate(list(J), axis=1))
        info = Generic(rank, span)
    if len(_cache) > 256:
        _cache.clear()
    _cache[key] = info
    return info
