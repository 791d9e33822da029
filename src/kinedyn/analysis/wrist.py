"""Arm geometry read off the Jacobian: joint axes, a concurrent (spherical) wrist, the shoulder, the reach.

A revolute column ``[v; z]`` of the Jacobian of a point ``p`` has
``v = z x (p - o)`` for any point ``o`` on the joint axis, so ``p + z x v``
lies on the axis: the axes come out of one Jacobian and one ``fk``. (A
helical column has ``v = z x (p - o) + h z``; ``z x (h z) = 0``, so the
same point lies on its axis.)

**Spherical wrist.** The last three joints are revolute and their axes meet
in one point, the wrist centre, at every configuration (checked at the zero
configuration and four seeded random ones, to 1e-9 of the arm's size). The
wrist centre is fixed on link ``n - 3``. The lecture splits the singularities
of such an arm in two: the **arm** (position) singularities, where the
wrist-centre velocity Jacobian of joints ``1..n-3`` loses rank, and the
**wrist** (orientation) singularities, where the three wrist axes stop
spanning space (two of them aligned), so the wrist alone cannot produce
every angular velocity.

**Workspace boundary.** The *reach* is the distance of the reference point
(the wrist centre of a spherical-wrist arm, otherwise the task point) from
the *shoulder*: the point of the first joint axis nearest the second (where
they meet, for most arms); when the first two axes are parallel (planar
arms, SCARA) or the second joint is prismatic, the distance from the first
axis. The configuration is on the boundary of the workspace when the reach
is at a local maximum or minimum over the joints that move the point: its
gradient vanishes (the radial direction is among the directions the point
cannot move in, to 1e-6) and its Hessian is negative (maximum reach,
stretched out) or positive (minimum reach, folded in) semidefinite, to 1e-7
of its scale; a reach of zero is a minimum. A saddle is a singularity inside
the workspace. Joint limits are not considered. Not assessed (``None``) when
the first joint is prismatic or helical (a helical second joint counts as
prismatic: the distance from the first axis). A concurrent wrist is
three revolute joints (a helical one moves the centre along its axis).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..kinematics import fk, jacobian
from .hessian import cross, jacobian_derivatives
from .rank import Decomposition, RANK_TOL
from .task import sample_configurations

#: The radial direction counts as lost when its component in the range is below this.
RADIAL_TOL = 1e-6
#: Hessian eigenvalues within this (relative) of zero count as zero in the extremum test.
HESSIAN_TOL = 1e-7
#: Axes count as concurrent when they pass within this (relative to the arm's size) of one point.
CONCURRENT_TOL = 1e-9

_cache: dict = {}


def axis_points(J: np.ndarray, p: np.ndarray) -> np.ndarray:
    """A point on each revolute joint axis (k, 3), from the Jacobian (6, k) of point ``p``."""
    v, z = J[:3].T, J[3:].T
    return p + cross(z, v)


def shift_point(J: np.ndarray, p, c) -> np.ndarray:
    """The Jacobian of point ``c`` from that of point ``p`` on the same link: ``v(c) = v(p) + w x (c - p)``."""
    out = J.copy()
    out[:3] += cross(J[3:].T, np.asarray(c, dtype=float) - np.asarray(p, dtype=float)).T
    return out


def common_point(points, dirs):
    """Least-squares point nearest to the lines ``(points[i], dirs[i])`` and its largest distance from them."""
    A = np.zeros((3, 3))
    b = np.zeros(3)
    for o, z in zip(points, dirs):
        P = np.eye(3) - np.outer(z, z)
        A += P
        b += P @ o
    if np.linalg.eigvalsh(A)[0] < 1e-3:
        return None, np.inf
    c = np.linalg.solve(A, b)
    dist = max(np.linalg.norm((np.eye(3) - np.outer(z, z)) @ (c - o)) for o, z in zip(points, dirs))
    return c, dist


@dataclass(frozen=True, eq=False)
class Wrist:
    """Whether the arm has a concurrent wrist, and the wrist centre in the frame of link ``n - 3``."""

    spherical: bool
    centre_local: np.ndarray | None
    arm_rank: int


def wrist_of(robot) -> Wrist:
    """The concurrent-wrist structure of ``robot`` (cached per kinematic model)."""
    key = robot._kin.tobytes()
    hit = _cache.get(key)
    if hit is not None:
        return hit
    wrist = Wrist(False, None, 0)
    n = robot.n
    if n >= 4 and robot.joint_types[-3:] == "RRR":
        Q = np.vstack([np.zeros(n), sample_configurations(robot, 4, seed=7)])
        J = jacobian(robot, Q, n)
        P = fk(robot, Q, n)[:, :3, 3]
        scale = 1.0 + float(np.abs(fk(robot, Q, None)[:, :3, 3] - P).max()) + float(np.abs(P).max())
        ok, local, arm_rank = True, None, 0
        for Ji, p, q in zip(J, P, Q):
            pts = axis_points(Ji, p)[n - 3:]
            c, dist = common_point(pts, Ji[3:, n - 3:].T)
            if c is None or dist > CONCURRENT_TOL * scale:
                ok = False
                break
            T = fk(robot, q, n - 3)
            local = T[:3, :3].T @ (c - T[:3, 3])
            Jc = shift_point(Ji, p, c)[:3, :n - 3]
            arm_rank = max(arm_rank, Decomposition(Jc).rank)
        if ok:
            wrist = Wrist(True, local, arm_rank)
    if len(_cache) > 256:
        _cache.clear()
    _cache[key] = wrist
    return wrist


@dataclass(frozen=True, eq=False)
class Reach:
    """Reach of the reference point from the shoulder and whether it is at an extremum."""

    on_boundary: bool | None
    kind: str | None          # "maximum reach" / "minimum reach" / None
    reach: float | None
    spherical: bool           # reach measured from a point (True) or from the first axis (False)


def reach_test(types: str, J: np.ndarray, p: np.ndarray) -> Reach:
    """Whether point ``p`` is at an extremum of its reach; ``J`` (6, k): its base-frame Jacobian, joints that move it."""
    k = J.shape[1]
    if k == 0 or types[0] != "R":
        return Reach(None, None, None, False)
    z0 = J[3:, 0] / np.linalg.norm(J[3:, 0])
    a0 = axis_points(J[:, :1], p)[0]
    spherical = k >= 2 and types[1] == "R" and np.linalg.norm(cross(z0, J[3:, 1])) > 1e-9
    if spherical:
        z1 = J[3:, 1] / np.linalg.norm(J[3:, 1])
        a1 = axis_points(J[:, 1:2], p)[0]
        # point on axis 0 nearest to axis 1
        w = a0 - a1
        b = z0 @ z1
        s = a0 + z0 * ((b * (z1 @ w) - (z0 @ w)) / (1.0 - b * b))
        P = np.eye(3)
    else:
        s, P = a0, np.eye(3) - np.outer(z0, z0)
    r = P @ (p - s)
    rho = float(np.linalg.norm(r))
    Jp = J[:3]
    dec = Decomposition(Jp, RANK_TOL)
    scale = max(float(dec.s[0]), 1e-300)
    if rho <= CONCURRENT_TOL * max(scale, 1.0):
        return Reach(True, "minimum reach", rho, bool(spherical))
    if dec.rank == 3 or np.linalg.norm(dec.range().T @ (r / rho)) > RADIAL_TOL:
        return Reach(False, None, rho, bool(spherical))
    H = jacobian_derivatives(J)[:, :3, :]                  # H[j, :, i] = d^2 p / dq_i dq_j
    hess = Jp.T @ P @ Jp + np.einsum("a,jai->ij", r, H)     # Hessian of |P (p - s)|^2 / 2
    eig = np.linalg.eigvalsh(0.5 * (hess + hess.T))
    tol = HESSIAN_TOL * max(scale * scale, float(np.abs(eig).max()))
    if eig.max() <= tol:
        return Reach(True, "maximum reach", rho, bool(spherical))
    if eig.min() >= -tol:
        return Reach(True, "minimum reach", rho, bool(spherical))
    return Reach(False, None, rho, bool(spherical))
