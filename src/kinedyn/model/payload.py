"""Payloads: a rigid body held by the tool, merged into the last link.

A payload is given in the **tool frame** (``robot.fk(q)``): its mass, the
position of its centre of mass, and its inertia tensor about that centre of
mass in the tool frame's axes. Held rigidly, it is part of the last link:
:func:`with_payload` returns a new robot whose last link has the composite
mass, centre of mass and inertia (parallel-axis theorem, Featherstone,
*Rigid Body Dynamics Algorithms*, 2008, eq. 2.63), and so every dynamics
function (``rnea``, ``inertia``, ``gravity_torques``, ``fdyn``, ``com``...)
includes it. The robot is otherwise unchanged (kinematics, limits, drives);
``robot.extras["payloads"]`` lists what was added.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import spatial
from .._validate import as_float_array
from ..errors import ArgumentError
from .joint import Link
from .urdf_tree import composite_inertia


@dataclass(frozen=True, eq=False)
class Payload:
    """A rigid payload in the tool frame: ``mass`` (kg), ``com`` (3,) m, ``inertia`` (3, 3) kg m² about the com.

    >>> Payload(2.0, [0, 0, 0.1]).inertia.shape
    (3, 3)
    """

    mass: float
    com: np.ndarray = None
    inertia: np.ndarray = None

    def __post_init__(self):
        mass, com, inertia = check_payload(self.mass, self.com, self.inertia)
        object.__setattr__(self, "mass", mass)
        object.__setattr__(self, "com", com)
        object.__setattr__(self, "inertia", inertia)

    def describe(self) -> str:
        """One line, e.g. ``2 kg at [0, 0, 0.1] m (tool frame), inertia diag [0, 0, 0] kg m²``."""
        fmt = lambda v: "[" + ", ".join(f"{x + 0.0:.4g}" for x in v) + "]"  # noqa: E731
        return (f"{self.mass:.4g} kg at {fmt(self.com)} m (tool frame), inertia diag"
                f" {fmt(np.diag(self.inertia))} kg m²")

    def to_dict(self) -> dict:
        return {"mass": self.mass, "com": self.com.tolist(), "inertia": self.inertia.tolist()}

    def __repr__(self) -> str:
        return f"Payload({self.describe()})"


def as_payload(x, name: str = "payload") -> Payload:
    """A :class:`Payload` from a Payload, a mass (kg, a point mass at the tool point), a mapping with
    ``mass``, ``com``, ``inertia``, or a sequence ``(mass, com[, inertia])``."""
    if isinstance(x, Payload):
        return x
    if isinstance(x, dict):
        unknown = set(x) - {"mass", "com", "inertia"}
        if unknown or "mass" not in x:
            raise ArgumentError(f"{name}: expected a mapping with mass (and com, inertia), got keys {sorted(x)}")
        return Payload(x["mass"], x.get("com"), x.get("inertia"))
    if isinstance(x, (int, float, np.floating, np.integer)) and not isinstance(x, bool):
        return Payload(x)
    if isinstance(x, (tuple, list)) and 1 <= len(x) <= 3:
        return Payload(*x)
    raise ArgumentError(f"{name}: expected a Payload, a mass in kg, or (mass, com, inertia), got {x!r}")


def check_payload(mass, com=None, inertia=None):
    """Validated ``(mass, com (3,), inertia (3, 3))``; ``inertia`` may be (3,) principal moments or (6,)
    ``[ixx, iyy, izz, ixy, ixz, iyz]``."""
    try:
        m = float(mass)
    except (TypeError, ValueError):
        raise ArgumentError(f"mass: expected a number of kg >= 0, got {mass!r}") from None
    if not np.isfinite(m) or m < 0:
        raise ArgumentError(f"mass: expected a finite number of kg >= 0, got {mass!r}")
    c = np.zeros(3) if com is None else as_float_array(com, "com")
    if c.shape != (3,) or not np.isfinite(c).all():
        raise ArgumentError(f"com: expected 3 finite numbers (m, tool frame), got {np.shape(c)} {c.tolist()}")
    if inertia is None:
        I = np.zeros((3, 3))
    else:
        I = as_float_array(inertia, "inertia")
        if I.shape == (3,):
            I = np.diag(I)
        elif I.shape == (6,):
            ixx, iyy, izz, ixy, ixz, iyz = I
            I = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
        elif I.shape != (3, 3):
            raise ArgumentError("inertia: expected a (3, 3) tensor about the centre of mass, (3,) principal"
                                f" moments or (6,) [ixx, iyy, izz, ixy, ixz, iyz], got shape {I.shape}")
        scale = max(1.0, float(np.abs(I).max(initial=0.0))) if np.isfinite(I).all() else 1.0
        if not np.isfinite(I).all() or np.abs(I - I.T).max() > 1e-12 * scale:
            raise ArgumentError("inertia: expected a finite symmetric tensor")
        eig = np.linalg.eigvalsh(I)
        if eig.min() < -1e-12 * scale:
            raise ArgumentError("inertia: expected a positive semi-definite tensor, eigenvalues"
                                f" {eig.round(9).tolist()}")
        if eig.max() - 1e-12 * scale > eig.sum() - eig.max():
            raise ArgumentError(f"inertia: principal moments {eig.round(9).tolist()} break the triangle inequality"
                                " (each must be at most the sum of the other two): not a rigid body")
    c = c.copy()
    I = np.array(I, dtype=float)
    c.setflags(write=False)
    I.setflags(write=False)
    return m, c, I


def with_payload(robot, mass, com=None, inertia=None):
    """A copy of ``robot`` holding a rigid payload at the tool: the last link's inertial data updated.

    Parameters
    ----------
    robot : Robot
    mass : float or Payload
        kg (>= 0), or a :class:`Payload` (then ``com`` and ``inertia`` are not given).
    com : array_like (3,), optional
        The payload's centre of mass in the tool frame (m); default the tool point.
    inertia : array_like (3, 3), (3,) or (6,), optional
        Its inertia about its centre of mass, tool-frame axes (kg m²): a tensor, principal
        moments, or ``[ixx, iyy, izz, ixy, ixz, iyz]``; default 0 (a point mass).

    Returns
    -------
    Robot
        The same type as ``robot``; its last link's ``mass``, ``com`` and ``inertia``
        (about the composite com, link-frame axes) include the payload, and
        ``extras["payloads"]`` lists the payloads added.

    Raises
    ------
    ArgumentError
        For a negative or non-finite mass, a bad ``com``, or an inertia that is not a rigid body's.

    Examples
    --------
    A 1 kg point mass at the two-link arm's tip (2 m out) adds ``m g l`` to the holding torques:

    >>> import kinedyn as kd
    >>> arm = kd.load("planar2r")
    >>> loaded = arm.with_payload(1.0)
    >>> (loaded.gravity_torques([0.0, 0.0]) - arm.gravity_torques([0.0, 0.0])).round(6)
    array([19.62,  9.81])
    """
    if isinstance(mass, Payload):
        if com is not None or inertia is not None:
            raise ArgumentError("with_payload: give a Payload alone, or mass, com and inertia")
        load = mass
    else:
        load = Payload(mass, com, inertia)
    last = robot.links[-1]
    tool = np.asarray(robot.tool)
    at = tool @ spatial.transform(translation=load.com)   # payload com frame (tool axes) in link n
    bodies = [(last.mass, spatial.transform(translation=last.com), last.inertia), (load.mass, at, load.inertia)]
    m, c, I = composite_inertia(bodies)
    links = robot.links[:-1] + (Link(last.name, mass=m, com=c, inertia=I),)
    extras = dict(robot.extras)
    extras["payloads"] = list(extras.get("payloads", [])) + [load.describe()]
    return robot.replace(links=links, extras=extras)
