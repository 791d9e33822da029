"""Joint specifications (the dicts of robot files and of ``Robot.from_dh``) to Joint and Link.

A specification names its fields as a robot file does (see ``docs/robot-file.md``);
every error names where it happened (``where``), the joint and the field.
"""

from __future__ import annotations

import math
import re

import numpy as np

from .. import spatial
from ..errors import ModelError
from .joint import ANGULAR, Joint, Link, _check_bound, _check_transform
from .reader import key_names, shown, text_field

_NUMBER = r"(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"
_ANGLE = re.compile(rf"^\s*([+-])?\s*({_NUMBER})?\s*\*?\s*(pi)?\s*(?:/\s*({_NUMBER}))?\s*(deg)?\s*$")

DH_KEYS = ("a", "alpha", "d", "theta")
FLAT_ALIASES = {"mass": ("link", "mass"), "com": ("link", "com"), "inertia": ("link", "inertia"),
                "motor_inertia": ("motor", "inertia"), "Jm": ("motor", "inertia"),
                "gear": ("motor", "gear"), "G": ("motor", "gear"),
                "viscous": ("friction", "viscous"), "B": ("friction", "viscous"),
                "coulomb": ("friction", "coulomb"), "Tc": ("friction", "coulomb")}
JOINT_KEYS = {"name", "type", "qlim", "qd_max", "tau_max", "link", "motor", "friction", "link_name", "pitch",
              *DH_KEYS, "origin", "axis", "offset", "frame", *FLAT_ALIASES}
#: ``type:`` of a robot-file joint: the letter (R, P, H) or the word.
TYPE_NAMES = {"R": "R", "P": "P", "H": "H", "revolute": "R", "prismatic": "P", "helical": "H"}


def number(value, where: str, angle: bool = False, allow_inf: bool = False) -> float:
    """A finite float (``±inf`` with ``allow_inf``; never NaN) from a number, or an angle such as ``"pi/2"``.

    >>> number("-pi/2", "alpha", angle=True) == -math.pi / 2
    True
    >>> number("90 deg", "alpha", angle=True)
    1.5707963267948966
    """
    x = _number(value, where, angle)
    if math.isnan(x) or (math.isinf(x) and not allow_inf):
        raise ModelError(f"{where}: expected a finite number, got {shown(value)}")
    return x


def _number(value, where: str, angle: bool) -> float:
    if isinstance(value, bool):
        raise ModelError(f"{where}: expected a number, got {shown(value)}")
    if isinstance(value, (int, float, np.floating, np.integer)):
        try:
            return float(value)
        except OverflowError:
            raise ModelError(f"{where}: {shown(value)} is too large a number") from None
    if isinstance(value, str):
        text = value.strip().lower()
        if len(text) > 100:
            raise ModelError(f"{where}: expected a number, got {shown(value)}")
        try:
            return float(text)
        except ValueError:
            pass
        m = _ANGLE.match(text) if angle else None
        if m and (m.group(2) or m.group(3)):
            sign, mag, pi, div, deg = m.groups()
            x = float(mag) if mag else 1.0
            if pi:
                x *= math.pi
            if div:
                if float(div) == 0.0:
                    raise ModelError(f"{where}: expected a number, got {shown(value)} (division by zero)")
                x /= float(div)
            if deg:
                x = math.radians(x)
            return -x if sign == "-" else x
        hint = " (a number, or an angle such as 'pi/2', '-90deg')" if angle else ""
        raise ModelError(f"{where}: expected a number{hint}, got {shown(value)}")
    raise ModelError(f"{where}: expected a number, got {shown(value)}")


def vector(value, size: int, where: str, angle: bool = False, allow_inf: bool = False) -> np.ndarray:
    """A float vector of ``size`` entries (angle strings allowed when ``angle``; ``±inf`` with ``allow_inf``)."""
    if not isinstance(value, (list, tuple, np.ndarray)) or len(value) != size:
        raise ModelError(f"{where}: expected a list of {size} numbers, got {shown(value)}")
    return np.array([number(v, f"{where}[{i}]", angle, allow_inf) for i, v in enumerate(value)])


def transform(value, where: str) -> np.ndarray:
    """A 4x4 transform from ``{xyz: [...], rpy: [...]}``, ``{matrix: [[...]]}`` or a 4x4 list."""
    if isinstance(value, dict):
        unknown = set(value) - {"xyz", "rpy", "matrix"}
        if unknown:
            raise ModelError(f"{where}: unknown keys {key_names(unknown)}; expected xyz and rpy, or matrix")
        if "matrix" in value:
            return transform(value["matrix"], f"{where}.matrix")
        xyz = vector(value.get("xyz", [0, 0, 0]), 3, f"{where}.xyz")
        rpy = vector(value.get("rpy", [0, 0, 0]), 3, f"{where}.rpy", angle=True)
        return spatial.xyz_rpy_to_transform(xyz, rpy)
    if isinstance(value, (list, tuple, np.ndarray)) and len(value) == 4:
        T = np.array([vector(row, 4, f"{where}[{i}]") for i, row in enumerate(value)])
        _check_transform(T, where)
        return T
    raise ModelError(f"{where}: expected {{xyz: [x, y, z], rpy: [r, p, y]}} or a 4x4 matrix, got {shown(value)}")


def transform_to_spec(T: np.ndarray) -> dict:
    """``{xyz, rpy}`` when that reproduces ``T`` exactly, else ``{matrix}``."""
    xyz, rpy = spatial.transform_to_xyz_rpy(T)
    if np.array_equal(spatial.xyz_rpy_to_transform(xyz, rpy), T):
        return {"xyz": [float(v) for v in xyz], "rpy": [float(v) for v in rpy]}
    return {"matrix": [[float(v) for v in row] for row in T]}


def inertia(value, where: str) -> np.ndarray:
    """Inertia tensor from ``{xx, yy, zz, xy, xz, yz}`` (missing entries 0) or a 3x3 list."""
    if isinstance(value, dict):
        keys = ("xx", "yy", "zz", "xy", "xz", "yz")
        unknown = set(value) - set(keys)
        if unknown:
            raise ModelError(f"{where}: unknown keys {key_names(unknown)}; expected some of {', '.join(keys)}")
        xx, yy, zz, xy, xz, yz = (number(value.get(k, 0.0), f"{where}.{k}") for k in keys)
        return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
    if isinstance(value, (list, tuple, np.ndarray)) and len(value) == 3:
        return np.array([vector(row, 3, f"{where}[{i}]") for i, row in enumerate(value)])
    raise ModelError(f"{where}: expected {{xx: .., yy: .., zz: .., xy: .., xz: .., yz: ..}} or a 3x3 matrix,"
                     f" got {shown(value)}")


def _section(spec: dict, key: str, allowed: tuple, where: str) -> dict:
    value = spec.get(key, {}) or {}
    if not isinstance(value, dict):
        raise ModelError(f"{where}.{key}: expected a mapping with keys {', '.join(allowed)}, got {shown(value)}")
    unknown = set(value) - set(allowed)
    if unknown:
        raise ModelError(f"{where}.{key}: unknown keys {key_names(unknown)}; expected some of {', '.join(allowed)}")
    return value


def _nest_flat_keys(spec: dict) -> dict:
    spec = dict(spec)
    for flat, (section, key) in FLAT_ALIASES.items():
        if flat in spec:
            sub = dict(spec.get(section) or {})
            sub[key] = spec.pop(flat)
            spec[section] = sub
    return spec


def joint_from_spec(spec, index: int, convention: str, where: str) -> tuple[Joint, Link]:
    """Build the Joint and Link of joint ``index`` (0-based) from its specification."""
    if not isinstance(spec, dict):
        raise ModelError(f"{where}: joint {index + 1}: expected a mapping of fields, got {shown(spec)}")
    name = text_field(spec.get("name", f"q{index + 1}"), f"{where}: joint {index + 1}: name")
    at = f"{where}: joint {index + 1} ({name if len(name) <= 60 else name[:57] + '...'})"
    unknown = set(spec) - JOINT_KEYS
    if unknown:
        raise ModelError(f"{at}: unknown fields {key_names(unknown)}")
    spec = _nest_flat_keys(spec)
    raw_type = spec.get("type", "R")
    jtype = TYPE_NAMES.get(raw_type) if isinstance(raw_type, str) else None
    if jtype is None:
        raise ModelError(f"{at}: type: expected R (revolute), P (prismatic) or H (helical; also spelled"
                         f" revolute, prismatic, helical), got {shown(raw_type)}")
    unit = None if jtype in ANGULAR else 1.0
    kw = {}
    if jtype == "H" and "pitch" not in spec:
        raise ModelError(f"{at}: pitch: a helical joint needs its pitch (m/rad: translation per radian)")
    if "pitch" in spec:
        if jtype != "H":
            raise ModelError(f"{at}: pitch: only a helical joint (type: helical) has a pitch, this one is"
                             f" type {jtype}")
        kw["pitch"] = number(spec["pitch"], f"{at}: pitch")
    if convention in ("standard", "modified"):
        misplaced = {"origin", "axis", "offset", "frame"} & set(spec)
        if misplaced:
            raise ModelError(f"{at}: fields {sorted(misplaced)} belong to convention 'general',"
                             f" not {shown(convention)}")
        a, alpha, d, theta = (number(spec.get(k, 0.0), f"{at}: {k}", angle=k in ("alpha", "theta"))
                              for k in DH_KEYS)
        for key, value in (("a", a), ("d", d)):
            _check_bound(value, "length", f"{at}: {key}", " m")
        for key, value in (("alpha", alpha), ("theta", theta)):
            _check_bound(value, "position", f"{at}: {key}")
        kw.update(_dh_placement(convention, jtype, a, alpha, d, theta))
        kw["dh"] = {"a": a, "alpha": alpha, "d": d, "theta": theta}
    elif convention == "general":
        misplaced = set(DH_KEYS) & set(spec)
        if misplaced:
            raise ModelError(f"{at}: DH fields {sorted(misplaced)} need convention 'standard' or 'modified'")
        kw["origin"] = transform(spec.get("origin", {}), f"{at}: origin")
        kw["axis"] = vector(spec.get("axis", [0, 0, 1]), 3, f"{at}: axis")
        kw["offset"] = number(spec.get("offset", 0.0), f"{at}: offset", angle=unit is None)
        kw["frame"] = transform(spec.get("frame", {}), f"{at}: frame")
    else:
        raise ModelError(f"{where}: convention: expected standard, modified or general, got {shown(convention)}")
    if "qlim" in spec:
        kw["qlim"] = vector(spec["qlim"], 2, f"{at}: qlim", angle=unit is None, allow_inf=True)
    for key in ("qd_max", "tau_max"):
        if key in spec:
            kw[key] = number(spec[key], f"{at}: {key}", allow_inf=True)
    motor = _section(spec, "motor", ("inertia", "gear"), at)
    friction = _section(spec, "friction", ("viscous", "coulomb"), at)
    link = _section(spec, "link", ("mass", "com", "inertia", "name"), at)
    if "inertia" in motor:
        kw["motor_inertia"] = number(motor["inertia"], f"{at}: motor.inertia")
    if "gear" in motor:
        kw["gear"] = number(motor["gear"], f"{at}: motor.gear")
    if "viscous" in friction:
        kw["viscous"] = number(friction["viscous"], f"{at}: friction.viscous")
    if "coulomb" in friction:
        c = friction["coulomb"]
        if isinstance(c, (list, tuple)):
            kw["coulomb"] = vector(c, 2, f"{at}: friction.coulomb")
        else:
            c = number(c, f"{at}: friction.coulomb")
            kw["coulomb"] = np.array([c, -c])
    try:
        joint = Joint(name, jtype, **kw)
    except ModelError as err:
        raise ModelError(f"{at}: {str(err).split(': ', 1)[-1]}") from None
    link_name = text_field(link.get("name", spec.get("link_name", f"link{index + 1}")), f"{at}: link.name")
    lkw = {}
    if "mass" in link:
        lkw["mass"] = number(link["mass"], f"{at}: link.mass")
    if "com" in link:
        lkw["com"] = vector(link["com"], 3, f"{at}: link.com")
    if "inertia" in link:
        lkw["inertia"] = inertia(link["inertia"], f"{at}: link.inertia")
    try:
        return joint, Link(link_name, **lkw)
    except ModelError as err:
        raise ModelError(f"{at}: link.{str(err).split(': ', 1)[-1]}") from None


def _dh_placement(convention: str, jtype: str, a: float, alpha: float, d: float, theta: float) -> dict:
    """The general form of one DH row (see :mod:`kinedyn.model.joint`).

    A helical joint is placed as a revolute one (``theta`` its offset); it also
    slides ``pitch * (q + theta)`` along the DH axis ``z``.
    """
    if jtype == "H":
        jtype = "R"
    if convention == "standard":
        frame = spatial.transform(spatial.rotx(alpha), [a, 0.0, d if jtype == "R" else 0.0])
        origin = np.eye(4) if jtype == "R" else spatial.transform(spatial.rotz(theta))
    else:
        ca, sa = math.cos(alpha), math.sin(alpha)
        rot = spatial.rotx(alpha) if jtype == "R" else spatial.rotx(alpha) @ spatial.rotz(theta)
        dz = d if jtype == "R" else 0.0
        origin = spatial.transform(rot, [a, -sa * dz, ca * dz])
        frame = np.eye(4)
    offset = theta if jtype == "R" else d
    return {"origin": origin, "axis": np.array([0.0, 0.0, 1.0]), "offset": offset, "frame": frame}


def joint_to_spec(joint: Joint, link: Link, convention: str) -> dict:
    """The robot-file mapping of one joint (inverse of :func:`joint_from_spec`)."""
    spec = {"name": joint.name, "type": joint.type}
    if joint.type == "H":
        spec["pitch"] = float(joint.pitch)
    if convention in ("standard", "modified"):
        spec.update({k: float(joint.dh[k]) for k in DH_KEYS})
    else:
        spec["origin"] = transform_to_spec(joint.origin)
        spec["axis"] = [float(v) for v in joint.axis]
        if joint.offset:
            spec["offset"] = float(joint.offset)
        if not np.array_equal(joint.frame, np.eye(4)):
            spec["frame"] = transform_to_spec(joint.frame)
    if not np.isinf(joint.qlim).all():  # a missing side (URDF) is written as YAML's .inf
        spec["qlim"] = [float(v) for v in joint.qlim]
    for key in ("qd_max", "tau_max"):
        if np.isfinite(getattr(joint, key)):
            spec[key] = float(getattr(joint, key))
    I = link.inertia
    linkspec = {"name": link.name}
    if link.mass:
        linkspec["mass"] = link.mass
    if link.com.any():
        linkspec["com"] = [float(v) for v in link.com]
    if I.any():
        linkspec["inertia"] = {"xx": float(I[0, 0]), "yy": float(I[1, 1]), "zz": float(I[2, 2]),
                               "xy": float(I[0, 1]), "xz": float(I[0, 2]), "yz": float(I[1, 2])}
    spec["link"] = linkspec
    if joint.motor_inertia or joint.gear != 1.0:
        spec["motor"] = {"inertia": joint.motor_inertia, "gear": joint.gear}
    if joint.viscous or joint.coulomb.any():
        spec["friction"] = {"viscous": joint.viscous, "coulomb": [float(v) for v in joint.coulomb]}
    return spec
