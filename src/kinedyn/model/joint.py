"""Joint and Link: the frozen description of one joint and the link it moves.

The general form every builder compiles to: joint ``i`` (1-based) sits at the
fixed placement ``origin`` (4, 4) relative to the frame of link ``i-1``; it
rotates about, or slides along, the unit ``axis`` given in that joint frame by
``q_i + offset`` (a helical joint, a screw, does both: it rotates by
``th = q_i + offset`` and slides ``pitch * th`` along the axis); the frame of
link ``i`` is then ``frame`` (4, 4) relative to the moved joint frame::

    T_{i-1,i}(q_i) = origin @ motion(axis, q_i + offset) @ frame

Standard DH puts the constant part ``Tz(d) Tx(a) Rx(alpha)`` into ``frame``;
modified (Craig) DH and URDF put everything into ``origin`` and keep
``frame`` the identity.

Parameters are bounded on construction (:data:`BOUNDS`), so that a robot
file cannot make the kernels overflow with finite but absurd numbers
(``a: 1e308``, ``mass: 1e300``): lengths within 1e6 m, masses within 1e9 kg,
inertias within 1e12 kg m², and so on. Joint limits may be infinite
(unlimited), but ``qlim: [.inf, .inf]`` (a lower limit of +inf) is refused.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from types import MappingProxyType

import numpy as np

from ..errors import ModelError

__all__ = ["Joint", "Link", "BOUNDS", "JOINT_TYPES", "ANGULAR"]

#: Largest magnitude of each kind of parameter (SI units); see docs/robot-file.md "Bounds".
BOUNDS = {
    "length": 1e6,          # m: translations of origin, frame, base, tool; centres of mass; prismatic offsets
    "position": 1e6,        # rad or m: finite joint limits and offsets
    "mass": 1e9,            # kg
    "inertia": 1e12,        # kg m²: every entry of a link inertia tensor
    "motor_inertia": 1e6,   # kg m²
    "gear": 1e6,            # |G| within [1e-6, 1e6]
    "viscous": 1e9,         # N m s / rad
    "coulomb": 1e9,         # N m
    "rate": 1e12,           # qd_max, tau_max when finite
    "gravity": 1e4,         # m/s², each component
    "pitch": 1e6,           # m/rad: the lead per radian of a helical joint
}

#: Joint types: revolute, prismatic and helical (a screw: rotation and translation along one axis).
JOINT_TYPES = {"R": "revolute", "P": "prismatic", "H": "helical"}
#: The types whose ``q`` is an angle (rad): a helical joint's ``q`` is its rotation.
ANGULAR = frozenset("RH")


def _check_bound(values, kind: str, what: str, unit: str = "") -> None:
    """Raise a ModelError naming ``what`` if any finite entry of ``values`` exceeds ``BOUNDS[kind]``."""
    arr = np.abs(np.asarray(values, dtype=float))
    bound = BOUNDS[kind]
    big = np.isfinite(arr) & (arr > bound)
    if big.any():
        worst = float(np.asarray(values, dtype=float).ravel()[int(np.argmax(np.where(big, arr, -1).ravel()))])
        raise ModelError(f"{what}: {worst:.6g}{unit} is beyond the bound of {bound:g}{unit} kinedyn accepts")


def _frozen_array(x, shape, what: str) -> np.ndarray:
    from .reader import shown

    try:
        kind = np.asarray(x).dtype.kind
        arr = np.array(x, dtype=np.float64) if kind in "fiu" else None
    except (TypeError, ValueError, OverflowError):
        arr = None
    if arr is None:
        raise ModelError(f"{what}: expected real numbers, got {shown(x)}") from None
    if arr.shape != shape:
        raise ModelError(f"{what}: expected shape {shape}, got {arr.shape}")
    arr.setflags(write=False)
    return arr


def _check_transform(T: np.ndarray, what: str) -> None:
    if not np.isfinite(T).all():
        raise ModelError(f"{what}: expected finite values")
    _check_bound(T[:3, 3], "length", f"{what}: translation", " m")
    R = T[:3, :3]
    if np.abs(R.T @ R - np.eye(3)).max() > 1e-9 or np.linalg.det(R) < 0 or \
            np.abs(T[3] - [0, 0, 0, 1]).max() > 0:
        raise ModelError(f"{what}: expected a rigid transform (orthonormal rotation, last row 0 0 0 1)")


class _Frozen:
    """Array-aware equality and a compact repr for the frozen dataclasses."""

    def __eq__(self, other):
        if type(other) is not type(self):
            return NotImplemented
        for f in fields(self):
            a, b = getattr(self, f.name), getattr(other, f.name)
            if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
                if not np.array_equal(a, b):
                    return False
            elif a != b:
                return False
        return True

    __hash__ = None

    def __reduce__(self):
        """Pickle (protocol 5), deep-copy and cloudpickle by value: the validated fields as they are.

        Restoring sets the fields directly, without validating and normalising
        again, so the copy is bit-identical (a unit axis renormalised could
        change in its last bit).
        """
        state = {}
        for f in fields(self):
            value = getattr(self, f.name)
            state[f.name] = dict(value) if isinstance(value, MappingProxyType) else value
        return _restore_frozen, (type(self), state)


def _restore_frozen(cls, state: dict):
    """Rebuild a frozen dataclass from :meth:`_Frozen.__reduce__`'s state (arrays read-only again)."""
    obj = object.__new__(cls)
    for key, value in state.items():
        if isinstance(value, np.ndarray):
            value = value.copy()
            value.setflags(write=False)
        elif isinstance(value, dict):
            value = MappingProxyType(value)
        object.__setattr__(obj, key, value)
    return obj


@dataclass(frozen=True, eq=False)
class Link(_Frozen):
    """Inertial data of one link, in that link's frame.

    Parameters
    ----------
    name : str
    mass : float
        kg; 0 for a link without inertial data.
    com : array_like, shape (3,)
        Centre of mass in the link frame, m.
    inertia : array_like, shape (3, 3)
        Inertia tensor about the centre of mass, link-frame axes, kg m².

    >>> Link("arm", mass=2.0, com=[0.5, 0, 0]).inertia.shape
    (3, 3)
    """

    name: str
    mass: float = 0.0
    com: np.ndarray = field(default_factory=lambda: np.zeros(3))
    inertia: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))

    def __post_init__(self):
        from .reader import shown

        what = f"link {self.name!r}"
        try:
            mass = float(self.mass) if not isinstance(self.mass, (bool, str, bytes)) else None
        except (TypeError, ValueError, OverflowError):
            mass = None
        if mass is None or not np.isfinite(mass) or mass < 0:
            raise ModelError(f"{what}: mass: expected a finite number >= 0, got {shown(self.mass)}")
        _check_bound(mass, "mass", f"{what}: mass", " kg")
        object.__setattr__(self, "mass", mass)
        object.__setattr__(self, "com", _frozen_array(self.com, (3,), f"{what}: com"))
        inertia = _frozen_array(self.inertia, (3, 3), f"{what}: inertia")
        if not np.isfinite(inertia).all() or np.abs(inertia - inertia.T).max() > 1e-12 * max(1.0, np.abs(inertia).max()):
            raise ModelError(f"{what}: inertia: expected a finite symmetric 3x3 tensor")
        if np.linalg.eigvalsh(inertia).min() < -1e-12 * max(1.0, np.abs(inertia).max()):
            raise ModelError(f"{what}: inertia: expected a positive semi-definite tensor,"
                             f" eigenvalues {np.linalg.eigvalsh(inertia).round(9).tolist()}")
        if not np.isfinite(self.com).all():
            raise ModelError(f"{what}: com: expected finite values")
        _check_bound(self.com, "length", f"{what}: com", " m")
        _check_bound(inertia, "inertia", f"{what}: inertia", " kg m²")
        object.__setattr__(self, "inertia", inertia)

    def __repr__(self) -> str:
        """``Link('arm', mass=2 kg, com=[0.5, 0, 0] m, inertia diag=[0, 0, 0] kg m²)``.

        >>> Link("arm", mass=2.0, com=[0.5, 0, 0])
        Link('arm', mass=2 kg, com=[0.5, 0, 0] m, inertia diag=[0, 0, 0] kg m²)
        """
        from .describe import number

        return (f"Link({self.name!r}, mass={number(self.mass)} kg, com={number(self.com)} m,"
                f" inertia diag={number(np.diag(self.inertia))} kg m²)")


def _pitch(raw, jtype: str, what: str) -> float:
    """The validated pitch of a joint of type ``jtype``: non-zero and bounded for "H", 0 otherwise."""
    from .reader import shown

    try:
        value = float(raw) if not isinstance(raw, (bool, str, bytes)) else None
    except (TypeError, ValueError, OverflowError):
        value = None
    if value is None or not np.isfinite(value):
        raise ModelError(f"{what}: pitch: expected a finite number (m/rad), got {shown(raw)}")
    if jtype != "H":
        if value != 0.0:
            raise ModelError(f"{what}: pitch: only a helical joint (type 'H') has a pitch;"
                             f" got {value:g} m/rad for a {JOINT_TYPES[jtype]} joint")
        return 0.0
    if value == 0.0:
        raise ModelError(f"{what}: pitch: expected a non-zero pitch (m/rad) for a helical joint;"
                         " a helical joint of pitch 0 is revolute: use type 'R'")
    _check_bound(value, "pitch", f"{what}: pitch", " m/rad")
    return value


@dataclass(frozen=True, eq=False)
class Joint(_Frozen):
    """One joint of a serial chain in the general placement + axis form.

    Parameters
    ----------
    name : str
    type : {"R", "P", "H"}
        Revolute, prismatic or helical (a screw joint: it turns by
        ``th = q + offset`` about the axis and slides ``pitch * th`` along it).
    origin : array_like, shape (4, 4)
        Joint frame relative to the previous link frame, at ``q = 0``.
    axis : array_like, shape (3,)
        Unit axis in the joint frame (normalised on construction).
    offset : float
        Added to ``q`` before the motion (DH ``theta`` or ``d``).
    frame : array_like, shape (4, 4)
        Link frame relative to the moved joint frame.
    qlim : array_like, shape (2,)
        Position limits (rad or m); ``±inf`` when unlimited.
    qd_max, tau_max : float
        Velocity and effort limits; ``inf`` when unknown.
    motor_inertia, gear : float
        Rotor inertia ``Jm`` (motor side) and gear ratio ``G``; the joint
        sees ``G² Jm`` of extra inertia.
    viscous : float
        Viscous friction ``B`` at the motor; the joint sees ``G² B q̇``.
    coulomb : array_like, shape (2,)
        Coulomb friction ``[Tc+, Tc-]`` at the motor for ``q̇ > 0`` and
        ``q̇ < 0``; the joint sees ``|G| Tc``.
    dh : dict or None
        The DH row this joint was built from (``a, alpha, d, theta``), kept
        so the robot file can be written back as it was given.
    pitch : float
        Helical joints only: the translation along the axis per radian of
        rotation, m/rad (a lead screw of lead ``L`` per turn has
        ``pitch = L / (2 pi)``); non-zero (a helical joint of pitch 0 is a
        revolute joint: use type ``"R"``). Must be 0 for ``"R"`` and ``"P"``.

    >>> Joint("q1", "R").axis
    array([0., 0., 1.])
    >>> Joint("screw", "H", pitch=0.005).pitch
    0.005
    """

    name: str
    type: str = "R"
    origin: np.ndarray = field(default_factory=lambda: np.eye(4))
    axis: np.ndarray = field(default_factory=lambda: np.array([0.0, 0.0, 1.0]))
    offset: float = 0.0
    frame: np.ndarray = field(default_factory=lambda: np.eye(4))
    qlim: np.ndarray = field(default_factory=lambda: np.array([-np.inf, np.inf]))
    qd_max: float = np.inf
    tau_max: float = np.inf
    motor_inertia: float = 0.0
    gear: float = 1.0
    viscous: float = 0.0
    coulomb: np.ndarray = field(default_factory=lambda: np.zeros(2))
    dh: dict | None = None
    pitch: float = 0.0

    def __post_init__(self):
        from .reader import shown

        what = f"joint {self.name!r}"
        if self.type not in JOINT_TYPES:
            raise ModelError(f"{what}: type: expected 'R' (revolute), 'P' (prismatic) or 'H' (helical),"
                             f" got {self.type!r}")
        object.__setattr__(self, "pitch", _pitch(self.pitch, self.type, what))
        origin = _frozen_array(self.origin, (4, 4), f"{what}: origin")
        frame = _frozen_array(self.frame, (4, 4), f"{what}: frame")
        _check_transform(origin, f"{what}: origin")
        _check_transform(frame, f"{what}: frame")
        axis = np.array(_frozen_array(self.axis, (3,), f"{what}: axis"))
        norm = np.linalg.norm(axis)
        if not np.isfinite(norm) or norm < 1e-9:
            raise ModelError(f"{what}: axis: expected a non-zero finite vector, got {axis.tolist()}")
        axis = axis / norm
        axis.setflags(write=False)
        qlim = _frozen_array(self.qlim, (2,), f"{what}: qlim")
        if np.isnan(qlim).any() or qlim[0] > qlim[1] or qlim[0] == np.inf or qlim[1] == -np.inf:
            raise ModelError(f"{what}: qlim: expected [lower, upper] with lower <= upper (lower < inf,"
                             f" upper > -inf), got {qlim.tolist()}")
        _check_bound(qlim, "position", f"{what}: qlim")
        scalars = {}
        for key, low in (("offset", None), ("qd_max", 0.0), ("tau_max", 0.0), ("motor_inertia", 0.0),
                         ("gear", None), ("viscous", 0.0)):
            raw = getattr(self, key)
            try:
                value = float(raw) if not isinstance(raw, (bool, str, bytes)) else None
            except (TypeError, ValueError, OverflowError):
                value = None
            if value is None:
                raise ModelError(f"{what}: {key}: expected a number, got {shown(raw)}")
            if np.isnan(value) or (low is not None and value < low) or \
                    (key not in ("qd_max", "tau_max") and not np.isfinite(value)):
                raise ModelError(f"{what}: {key}: expected a finite number"
                                 f"{' >= 0' if low is not None else ''}, got {shown(raw)}")
            kind = {"offset": "length" if self.type == "P" else "position", "qd_max": "rate", "tau_max": "rate"}
            _check_bound(value, kind.get(key, key), f"{what}: {key}")
            scalars[key] = value
        if abs(scalars["gear"]) < 1 / BOUNDS["gear"]:
            raise ModelError(f"{what}: gear: expected a non-zero gear ratio, |G| >= {1 / BOUNDS['gear']:g},"
                             f" got {scalars['gear']:g}")
        coulomb = _frozen_array(self.coulomb, (2,), f"{what}: coulomb")
        if not np.isfinite(coulomb).all():
            raise ModelError(f"{what}: coulomb: expected finite values")
        _check_bound(coulomb, "coulomb", f"{what}: coulomb")
        for key, value in (("origin", origin), ("frame", frame), ("axis", axis), ("qlim", qlim),
                           ("coulomb", coulomb), *scalars.items()):
            object.__setattr__(self, key, value)
        if self.dh is not None:
            object.__setattr__(self, "dh", MappingProxyType({k: float(v) for k, v in dict(self.dh).items()}))

    def __repr__(self) -> str:
        """``Joint('shoulder', R, a=1, alpha=0, d=0, theta=0, qlim=[-3.142, 3.142])``: what a reader needs.

        >>> Joint("q1", "R", qlim=[-1, 1], tau_max=50)
        Joint('q1', R, origin xyz=[0, 0, 0], axis=[0, 0, 1], qlim=[-1, 1], tau_max=50)
        """
        from .describe import number

        if self.dh is not None and set(self.dh) >= {"a", "alpha", "d", "theta"}:
            parts = [f"{k}={number(self.dh[k])}" for k in ("a", "alpha", "d", "theta")]
        else:
            parts = [f"origin xyz={number(self.origin[:3, 3])}", f"axis={number(self.axis)}"]
            if self.offset:
                parts.append(f"offset={number(self.offset)}")
        if self.type == "H":
            parts.append(f"pitch={number(self.pitch)} m/rad")
        if np.isfinite(self.qlim).any():
            parts.append(f"qlim={number(self.qlim)}")
        parts += [f"{k}={number(getattr(self, k))}" for k in ("qd_max", "tau_max") if np.isfinite(getattr(self, k))]
        if self.gear != 1 or self.motor_inertia:
            parts.append(f"gear={number(self.gear)}, motor_inertia={number(self.motor_inertia)}")
        return f"Joint({self.name!r}, {self.type}, " + ", ".join(parts) + ")"

    def motion(self, value: float) -> np.ndarray:
        """The joint's motion (4, 4) at ``value = q + offset``: turn, slide, or both (helical).

        Revolute: the rotation by ``value`` about ``axis``; prismatic: the
        translation ``value * axis``; helical: the rotation and the
        translation ``pitch * value * axis`` (they commute).

        >>> Joint("s", "H", pitch=0.01).motion(np.pi / 2).round(4)[:3, 3].tolist()
        [0.0, 0.0, 0.0157]
        """
        from ..spatial import axis_angle

        T = np.eye(4)
        if self.type == "P":
            T[:3, 3] = self.axis * value
            return T
        T[:3, :3] = axis_angle(self.axis, value)
        if self.type == "H":
            T[:3, 3] = self.axis * (self.pitch * value)
        return T
