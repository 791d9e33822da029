"""What the numerical inverse kinematics needs of a robot and a task: masks, limits, reach.

Computed once per robot (:func:`setup`) and kept in a small cache keyed by
the robot's compiled ``kin`` array, so a call of :func:`~.ik.ik` costs one
dictionary lookup on top of the kernel.
"""

from __future__ import annotations

import numpy as np

from .._kernels.abi import INFO
from .._validate import as_array, as_float_array, as_q
from ..errors import ArgumentError
from ..model.joint import ANGULAR
from .fk import fk_all
from .jacobian import jacobian

__all__ = ["parse_mask", "reach_bound", "setup", "tolerance"]

COMPONENTS = ("x", "y", "z", "wx", "wy", "wz")
_NAMED_MASKS = {"all": "xyz wxyz", "pose": "xyz wxyz", "full": "xyz wxyz", "position": "xyz",
                "orientation": "wxyz", "rotation": "wxyz"}


class _Setup:
    """What the solver needs of a robot, computed once: limit arrays, default q0 and mask, reach."""

    __slots__ = ("n", "width", "lim", "lim_free", "q0", "task", "mask", "mask_problem", "centre", "reach", "tasks",
                 "named")

    def named_q0(self, robot, name: str) -> np.ndarray:
        """The configuration ``name`` as the kernel's ``q0`` (a private copy, kept), or the ArgumentError."""
        q = self.named.get(name)
        if q is None:
            q = as_q(robot, name, "q0")[0][0]      # the error names q0 and lists the configurations
            if len(self.named) < 64:
                self.named[name] = q
        return q

    def task_of(self, weights: np.ndarray, key) -> np.ndarray:
        """The kernel's ``task`` array: the weights, then the reach centre and radius."""
        task = self.tasks.get(key)
        if task is None:
            task = np.concatenate([weights, self.centre, [self.reach]])
            if len(self.tasks) < 64:
                self.tasks[key] = task
        return task


_MASKS: dict = {}


def setup(robot) -> _Setup:
    """The :class:`_Setup` of ``robot``, built once and kept with the model."""
    return robot._cached("ik_setup", _build_setup)


def _build_setup(robot) -> _Setup:
    s = _Setup()
    s.n = robot.n
    s.width = robot.n + INFO       # the kernel's output row
    s.lim = _limit_rows(robot, True)
    s.lim_free = _limit_rows(robot, False)
    s.q0 = _default_q0(robot)
    s.centre, s.reach = reach_bound(robot)
    s.tasks = {}
    s.named = {}
    weights, s.mask, s.mask_problem = _default_mask(robot)
    s.task = None if weights is None else s.task_of(weights, None)
    return s


def _limit_rows(robot, joint_limits: bool) -> np.ndarray:
    """The kernel's ``lim`` array (see :mod:`kinedyn._kernels.ik`)."""
    lo, hi = robot.qlim
    revolute = np.array([t in ANGULAR for t in robot.joint_types])   # q is an angle (helical too)
    if not joint_limits:
        lo, hi = np.full(robot.n, -np.inf), np.full(robot.n, np.inf)
    # only a revolute joint may wrap by whole turns: a helical joint's turn also moves it along its axis
    full_turn = np.array([t == "R" for t in robot.joint_types]) & (hi - lo >= 2 * np.pi)
    lim = np.zeros((7, robot.n))
    lim[0] = np.where(full_turn, -np.inf, lo)
    lim[1] = np.where(full_turn, np.inf, hi)
    a, b = robot.qlim
    lim[2] = np.where(full_turn, -np.pi, np.where(np.isfinite(a), a, np.where(revolute, -np.pi, -1.0)))
    lim[3] = np.where(full_turn, np.pi, np.where(np.isfinite(b), b, np.where(revolute, np.pi, 1.0)))
    lim[4] = full_turn
    lim[5], lim[6] = lo, hi
    return lim


def _default_q0(robot) -> np.ndarray:
    if "ready" in robot.configs:
        return np.array(robot.configs["ready"], dtype=float)
    lo, hi = robot.qlim
    finite = np.isfinite(lo) & np.isfinite(hi)
    mid = np.zeros(robot.n)
    mid[finite] = 0.5 * (lo[finite] + hi[finite])
    return np.clip(mid, lo, hi)


def _mask_text(w: np.ndarray) -> str:
    if not np.all((w == 0) | (w == 1)):
        return "weights [" + ", ".join(f"{v:g}" for v in w) + "]"
    pos = "".join(c for c, v in zip("xyz", w[:3]) if v)
    rot = "".join(c for c, v in zip("xyz", w[3:]) if v)
    return " ".join(p for p in (pos, "w" + rot if rot else "") if p)


def _default_mask(robot):
    """The task components the arm can move in, if it has joints enough for them.

    Rows of the Jacobian that vanish at several random configurations are
    directions the arm never moves in (z, wx, wy for a planar arm in the xy
    plane). If the remaining directions outnumber the joints, only the
    position is solved for, if that fits; otherwise a mask must be given.
    """
    rng = np.random.default_rng(0)
    lo, hi = robot.qlim
    lo = np.where(np.isfinite(lo), lo, -np.pi)
    hi = np.where(np.isfinite(hi), hi, np.pi)
    J = jacobian(robot, rng.uniform(lo, hi, size=(4, robot.n)))
    size = np.abs(J).max(axis=(0, 2))
    moves = size > 1e-12 * max(size.max(), 1e-300)
    if moves.sum() > robot.n:
        moves[3:] = False
    if moves.sum() > robot.n or not moves.any():
        listed = " ".join(c for c, m in zip(COMPONENTS, moves) if m)
        return None, "", (f"mask: {robot.name} has {robot.n} joints, fewer than the task directions it moves in"
                          f" ({listed}); give the components to solve for, e.g. mask='xyz'")
    w = moves.astype(float)
    return w, _mask_text(w), ""


def parse_mask(mask) -> tuple[np.ndarray, str]:
    """The 6 task weights ``[x, y, z, wx, wy, wz]`` and their text from a mask.

    ``mask`` is a string of components, separated by spaces or commas:
    position letters (``"xyz"``, ``"xy"``, ``"z"``), rotations about base
    axes after a ``w`` (``"wz"``, ``"wxyz"``), or one of ``"all"``/``"pose"``,
    ``"position"``, ``"orientation"``; or 6 non-negative weights as in
    Robotics Toolbox's ``mask`` (0 drops a component).

    >>> parse_mask("xy wz")
    (array([1., 1., 0., 0., 0., 1.]), 'xy wz')
    >>> parse_mask([1, 1, 1, 0, 0, 0])[1]
    'xyz'
    """
    if isinstance(mask, str):
        cached = _MASKS.get(mask)
        if cached is not None:
            return cached
        w = np.zeros(6)
        for token in mask.lower().replace(",", " ").split():
            for part in _NAMED_MASKS.get(token, token).split():
                base, letters = (3, part[1:]) if part.startswith("w") else (0, part)
                if not letters or any(c not in "xyz" for c in letters):
                    raise ArgumentError(f"mask: expected components like 'xyz', 'xy wz' or 'position', got"
                                        f" {mask!r} (unknown part {part!r})")
                for c in letters:
                    w[base + "xyz".index(c)] = 1.0
        if not w.any():
            raise ArgumentError(f"mask: expected at least one component, got {mask!r}")
        result = (w, _mask_text(w))
        if len(_MASKS) < 1024:
            _MASKS[mask] = result
        return result
    w = as_array(mask, "mask", (6,)).astype(float)
    if (w < 0).any() or not w.any():
        raise ArgumentError(f"mask: expected 6 non-negative weights, not all zero, got {w.tolist()}")
    return w, _mask_text(w)


def reach_bound(robot) -> tuple[np.ndarray, float]:
    """A point ``c`` and a radius ``r`` such that the tool origin is always within ``r`` of ``c``.

    ``c`` lies on the axis of joint 1 (the foot of the next joint's
    origin), ``r`` sums the lengths of the chain's segments between joint
    origins: a revolute joint turns its segment without changing its
    length, a prismatic one stretches it at most to its limits, a helical one
    does both (turns it and slides it ``pitch * (q + offset)``). A target
    farther than ``r`` from ``c`` is out of reach for certain.

    >>> import kinedyn as kd
    >>> c, r = reach_bound(kd.load("planar2r"))
    >>> c, r
    (array([0., 0., 0.]), 2.0)
    """
    frames = fk_all(robot, np.zeros(robot.n))
    lo, hi = robot.qlim
    segments = []
    for i, j in enumerate(robot.joints):
        after = robot.joints[i + 1].origin if i + 1 < robot.n else robot.tool
        v = (j.frame @ after)[:3, 3]
        if j.type == "R":
            segments.append(np.linalg.norm(v))
        else:  # |R v + s a| = |v + s a| for a rotation R about a: the helical slide s = pitch (q + offset)
            scale = j.pitch if j.type == "H" else 1.0
            ends = [scale * (lo[i] + j.offset), scale * (hi[i] + j.offset)]
            segments.append(max(np.linalg.norm(v + t * j.axis) for t in ends) if np.isfinite(ends).all()
                            else np.inf)
    first = robot.joints[0]
    F = frames[0] @ first.origin
    v = (first.frame @ (robot.joints[1].origin if robot.n > 1 else robot.tool))[:3, 3]
    if first.type == "R":
        h = float(v @ first.axis)
        centre = F[:3, 3] + F[:3, :3] @ (h * first.axis)
        segments[0] = float(np.linalg.norm(v - h * first.axis))
    else:
        centre = F[:3, 3].copy()
    return centre + 0.0, float(sum(segments))


def tolerance(tol) -> tuple[float, float]:
    """``(position tol, orientation tol)`` from one positive number or a pair.

    >>> tolerance(1e-6), tolerance([1e-3, 1e-4])
    ((1e-06, 1e-06), (0.001, 0.0001))
    """
    if type(tol) is float and 0.0 < tol < np.inf:
        return tol, tol
    values = np.ravel(as_float_array(tol, "tol"))
    if values.size not in (1, 2) or not (np.isfinite(values).all() and (values > 0).all()):
        raise ArgumentError("tol: expected a positive tolerance, or a pair (position in m, orientation in rad),"
                            f" got {tol!r}")
    return float(values[0]), float(values[-1])
