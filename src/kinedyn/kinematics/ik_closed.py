"""Closed-form inverse kinematics: every solution, labelled, for the arms that have one.

``ik_all(robot, T)`` recognises the arm from the structure of its standard
DH table — its own, or for modified-DH, URDF and general models the one read
off its joint axes (:mod:`.ik_closed_geometry`); never from its name — and
returns every joint configuration that puts the tool at ``T``:

* planar 2R (``a``, ``alpha = 0``): elbow up / down — 2 solutions, 1 when
  the arm is stretched or folded;
* planar 3R (position and the angle of the last link): 2;
* SCARA RRPR (parallel vertical axes, quill, wrist roll): elbow left / right — 2;
* Puma-type 6R (shoulder ``alpha = 90°, 0, -90°``, spherical wrist): shoulder
  left / right × elbow up / down × wrist flip — 8;
* UR-type 6R (three parallel axes 2, 3, 4; Hawkins 2013): 8.

A wrist at its 0° / 180° singularity (joints 4 and 6 aligned) determines
only ``q4 ± q6``: the solution says which joint is free and gives a
representative value, as the lecture's wrist algorithm does. The families
live in :mod:`.ik_closed_planar`, :mod:`.ik_closed_wrist` and
:mod:`.ik_closed_ur`; each candidate is checked by forward kinematics
before it is returned.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import spatial
from .._validate import as_transform
from ..errors import ArgumentError
from . import ik_closed_planar, ik_closed_ur, ik_closed_wrist
from .fk import fk
from .ik_closed_geometry import geometric_tables

__all__ = ["ik_all", "ClosedFormIK", "ClosedFormSolution", "NoClosedFormError"]

#: The families tried in order; each has ``NAME``, ``TYPES``, ``MASK``, ``match(dh)`` and ``solve(params, T, up)``.
FAMILIES = (ik_closed_planar.Planar2R, ik_closed_planar.Planar3R, ik_closed_planar.Scara,
            ik_closed_wrist.PumaWrist, ik_closed_ur.URArm)
#: A candidate whose pose misses the target by more than this (m, rad) is dropped.
ACCEPT = 1e-6


class NoClosedFormError(ArgumentError):
    """The robot's kinematics are not one of the closed-form families; use the numerical ``ik``."""


@dataclass(frozen=True, eq=False, repr=False)
class ClosedFormSolution:
    """One labelled closed-form solution.

    Attributes
    ----------
    q : ndarray, shape (n,)
        Joint values; each revolute angle is taken in (-pi, pi], or shifted
        by a full turn into the joint's range where that is needed.
    label : str
        The branch, e.g. ``"shoulder right, elbow up, wrist no-flip"``.
    within_limits : bool
        Whether ``q`` lies inside ``robot.qlim``.
    residual : ndarray, shape (2,)
        Position (m) and orientation (rad) error of ``fk(q)`` over the task components.
    free_joint : int or None
        At a singularity, the (1-based) joint whose value is free; ``q``
        then holds a representative value of it.
    note : str
        What is free and how it was chosen, at a singularity.
    """

    q: np.ndarray
    label: str
    within_limits: bool
    residual: np.ndarray
    free_joint: int | None = None
    note: str = ""

    def __repr__(self) -> str:
        q = np.array2string(self.q, precision=6, separator=", ", suppress_small=True)
        extra = f", free joint {self.free_joint}" if self.free_joint else ""
        limits = "" if self.within_limits else ", OUTSIDE the joint limits"
        return f"ClosedFormSolution({self.label!r}, q={q}{limits}{extra})"

    def to_dict(self) -> dict:
        return {"q": self.q, "label": self.label, "within_limits": self.within_limits,
                "position_error": self.residual[0], "orientation_error": self.residual[1],
                "free_joint": self.free_joint, "note": self.note}


@dataclass(frozen=True, eq=False, repr=False)
class ClosedFormIK:
    """Every closed-form solution of one target: iterate over it, index it, ``len()`` it.

    Attributes
    ----------
    robot : str
    family : str
        The closed form used, e.g. ``"Puma-type 6R with spherical wrist"``.
    solutions : tuple of ClosedFormSolution
    mask : str
        Task components solved for (``"xy"`` for a planar 2R, all six for a 6R).
    reason : str
        How many solutions, or why there are none (``"out of reach: ..."``).
    """

    robot: str
    family: str
    solutions: tuple
    mask: str
    reason: str

    @property
    def q(self) -> np.ndarray:
        """The solutions stacked, shape (k, n)."""
        if not self.solutions:
            return np.zeros((0, 0))
        return np.array([s.q for s in self.solutions])

    @property
    def reachable(self) -> bool:
        return bool(self.solutions)

    def __len__(self) -> int:
        return len(self.solutions)

    def __iter__(self):
        return iter(self.solutions)

    def __getitem__(self, i) -> ClosedFormSolution:
        return self.solutions[i]

    def __repr__(self) -> str:
        lines = [f"ClosedFormIK({self.robot}, {self.family}: {self.reason})"]
        lines += [f"  {s!r}" for s in self.solutions]
        return "\n".join(lines)

    def to_dict(self) -> dict:
        return {"robot": self.robot, "family": self.family, "mask": self.mask, "reason": self.reason,
                "solutions": [s.to_dict() for s in self.solutions]}


def dh_table(robot):
    """The standard DH rows ``(type, a, alpha, d, theta)`` of ``robot``, or None if it has none."""
    if robot.convention != "standard" or any(j.dh is None for j in robot.joints):
        return None
    return tuple((j.type, j.dh["a"], j.dh["alpha"], j.dh["d"], j.dh["theta"]) for j in robot.joints)



def family_of(robot):
    """The closed-form family of ``robot`` and how its joints map onto the family's DH table, or None.

    Returns ``(family, params, B, E, signs, values)``: the DH variable of
    joint ``i`` is ``signs[i] * q[i] + values[i]`` and
    ``fk(q) = B @ (DH chain) @ E``. The robot's own standard DH table is
    tried first; otherwise (modified DH, URDF, general models) the table
    read off its joint axes (:mod:`.ik_closed_geometry`).

    >>> import kinedyn as kd
    >>> family_of(kd.load("ur5"))[0].NAME
    'UR-type 6R (Hawkins)'
    >>> family_of(kd.load("panda")) is None
    True
    """
    return robot._cached("closed_form", _match)


def _match(robot):
    """The family, parameters and frames of ``robot``'s closed form, or None (computed once per model)."""
    found = None
    if "H" in robot.joint_types:   # every family is of revolute and prismatic joints: a screw matches none
        return None
    dh = dh_table(robot)
    if dh is not None:
        for fam in FAMILIES:
            params = fam.match(dh)
            if params is not None:
                found = (fam, params, robot.base, robot.tool, np.ones(robot.n),
                         np.array([j.offset for j in robot.joints]))
                break
    candidates = [fam for fam in FAMILIES if fam.TYPES == robot.joint_types]
    if found is None and candidates:
        for rows, B, E, values, signs in geometric_tables(robot):
            for fam in candidates:
                params = fam.match(rows)
                if params is not None:
                    found = (fam, params, B, E, signs, values)
                    break
            if found is not None:
                break
    return found


def _no_closed_form(robot) -> NoClosedFormError:
    names = ", ".join(f.NAME for f in FAMILIES)
    if "H" in robot.joint_types:
        screw = robot.joint_names[robot.joint_types.index("H")]
        return NoClosedFormError(f"robot: {robot.name} ({robot.n} joints {robot.joint_types}) has no closed-form"
                                 f" inverse kinematics here: joint {screw!r} is helical, and the closed forms"
                                 f" ({names}) are of revolute and prismatic joints. Use robot.ik(T), the"
                                 " numerical solver, which works for every arm")
    return NoClosedFormError(f"robot: {robot.name} ({robot.n} joints {robot.joint_types}) has no closed-form inverse"
                             f" kinematics here: its joint axes have none of the structures of {names}. Use"
                             " robot.ik(T), the numerical solver, which works for every arm")


def task_residual(T: np.ndarray, F: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """Position and orientation error of pose ``F`` against target ``T`` over the masked components."""
    e = np.concatenate([T[:3, 3] - F[:3, 3], spatial.rotation_vector(T[:3, :3] @ F[:3, :3].T)])
    e = e * (weights > 0)
    return np.array([np.linalg.norm(e[:3]), np.linalg.norm(e[3:])])


def _nearest_in_limits(q: np.ndarray, robot) -> tuple[np.ndarray, bool]:
    """Revolute angles in (-pi, pi], or a full turn away where that brings them into the limits."""
    lo, hi = robot.qlim
    q = q.copy()
    for i, t in enumerate(robot.joint_types):
        if t != "R":
            continue
        v = float(np.pi - (np.pi - q[i]) % (2 * np.pi))
        for cand in (v, v + 2 * np.pi, v - 2 * np.pi):
            if lo[i] - 1e-12 <= cand <= hi[i] + 1e-12:
                v = cand
                break
        q[i] = v
    inside = bool(np.all((q >= lo - 1e-12) & (q <= hi + 1e-12)))
    return q, inside


def _same(a: np.ndarray, b: np.ndarray, types: str) -> bool:
    d = a - b
    for i, t in enumerate(types):
        if t == "R":
            d[i] = (d[i] + np.pi) % (2 * np.pi) - np.pi
    return bool(np.abs(d).max() < 1e-9)


_RANK = {"shoulder right": 0, "shoulder left": 1, "elbow up": 0, "elbow down": 1, "elbow right": 0,
         "elbow left": 1, "wrist no-flip": 0, "wrist flip": 1}


def _label_rank(label: str) -> tuple:
    """Order of the branches: right before left, up before down, no-flip before flip."""
    return tuple(_RANK.get(part.strip(), 0) for part in label.split(","))


def ik_all(robot, T) -> ClosedFormIK:
    """Every closed-form inverse kinematics solution of pose ``T``, labelled by branch.

    The arm's family is recognised from the structure of its standard DH
    table, its own or the one read off its joint axes (see the module
    docstring); the transforms before DH frame 0 and after frame n (base,
    tool) are removed first, ``T_0n = B^-1 T E^-1``. Each family's algorithm (Craig,
    "Introduction to Robotics", 3rd ed., §4.4 for the planar arms and §4.7
    for the Puma-type arm with Pieper's spherical wrist; K. P. Hawkins,
    "Analytic Inverse Kinematics for the Universal Robots UR-5/UR-10
    Arms", Georgia Tech, 2013, for UR-type arms) gives candidates, which
    are mapped to joint values (DH angle minus the joint's offset) and kept
    only if ``fk`` reproduces ``T``.

    Parameters
    ----------
    robot : Robot
    T : array_like, shape (4, 4)
        Target pose of the tool in the world frame. For arms with fewer than
        six joints only the components in the result's ``mask`` are solved
        for (``"xy"`` for a planar 2R, ``"xy wz"`` for a planar 3R,
        ``"xyz wz"`` for a SCARA).

    Returns
    -------
    ClosedFormIK
        The distinct solutions (possibly none, with the reason), each with
        its label, whether it is inside the joint limits, and at a wrist
        singularity the free joint.

    Raises
    ------
    NoClosedFormError
        If the arm has no closed form here (e.g. the 7-joint panda); the
        message points to the numerical :func:`~kinedyn.kinematics.ik`.

    >>> import kinedyn as kd
    >>> puma = kd.load("puma560")
    >>> sols = puma.ik_all(puma.fk(puma.configs["nominal"]))
    >>> len(sols), sols[0].label
    (8, 'shoulder right, elbow up, wrist no-flip')
    >>> all(np.allclose(puma.fk(s.q), puma.fk(puma.configs["nominal"])) for s in sols)
    True
    """
    T = as_transform(T, "T")
    found = family_of(robot)
    if found is None:
        raise _no_closed_form(robot)
    fam, params, B, E, signs, values = found
    weights = np.array([c in fam.MASK_COMPONENTS for c in ("x", "y", "z", "wx", "wy", "wz")], dtype=float)
    T0n = spatial.inv_transform(B) @ T @ spatial.inv_transform(E)
    up = B[:3, :3].T @ (-np.asarray(robot.gravity, dtype=float))
    candidates, why_none = fam.solve(params, T0n, up)
    solutions = []
    for theta, label, free_joint, note in candidates:
        q, inside = _nearest_in_limits(signs * (np.asarray(theta, dtype=float) - values), robot)
        residual = task_residual(T, fk(robot, q), weights)
        if residual.max() > ACCEPT or any(_same(q, s.q, robot.joint_types) for s in solutions):
            continue
        solutions.append(ClosedFormSolution(q, label, inside, residual, free_joint, note))
    solutions.sort(key=lambda s: _label_rank(s.label))
    k = len(solutions)
    if k:
        inside = sum(s.within_limits for s in solutions)
        reason = f"{k} solution{'s' if k > 1 else ''}, {inside} inside the joint limits"
        if any(s.free_joint for s in solutions):
            reason += "; " + next(s.note for s in solutions if s.free_joint)
    else:
        reason = why_none or "no solution: the target is out of reach"
    return ClosedFormIK(robot.name, fam.NAME, tuple(solutions), fam.MASK, reason)
