"""Writing URDF files: any robot (DH or general form) as a URDF whose link frames are its own.

See :func:`to_string` for the layout of the file; :func:`kinedyn.model.urdf.read`
reads it back.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .. import spatial
from ..errors import ModelError
from .model import RobotModel

__all__ = ["to_string", "write"]

#: Version of kinedyn's ``<kinedyn>`` URDF element.
EXTENSION_VERSION = "1"
INERTIA_KEYS = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")


def _num(x) -> str:
    x = float(x) + 0.0  # no "-0.0"
    return repr(x) if np.isfinite(x) else ("inf" if x > 0 else "-inf")


def _vec(v) -> str:
    return " ".join(_num(x) for x in v)


def _origin(parent, T) -> None:
    import xml.etree.ElementTree as ET

    xyz, rpy = spatial.transform_to_xyz_rpy(T)
    ET.SubElement(parent, "origin", xyz=_vec(xyz), rpy=_vec(rpy))


def _unique(name: str, taken: set) -> str:
    out, k = name, 2
    while out in taken:
        out, k = f"{name}_{k}", k + 1
    taken.add(out)
    return out


def to_string(model: RobotModel) -> str:
    """The URDF text of ``model``: kinematics, limits, inertials and joint-side friction.

    The URDF links are the robot's frames 0..n under their link names (a root
    link ``world`` is added when ``model.base`` is not the identity) and a
    ``tool`` link. A URDF joint always moves its child link about an axis
    through that link's origin; where a link frame is elsewhere (standard DH:
    the link frame sits at the end of the link, not on the joint axis) the
    joint moves a link ``<joint>_frame`` and the link frame is attached to it
    by a fixed joint; a kinedyn ``<link_frame>`` element (ignored by other
    tools) tells :func:`read` to use it as the link frame. Joint offsets are
    folded into the joint origins. Gravity, the named configurations and
    those link frames go into the ``<kinedyn>`` element. A helical joint has no
    URDF form: a model with one is refused (``ModelError``). Motor rotor inertia
    and gear ratios have no URDF form and are not written (an XML comment in
    the file says so); asymmetric Coulomb friction is written as its mean.

    >>> import kinedyn as kd
    >>> text = to_string(kd.load("planar2r"))
    >>> from kinedyn.model.urdf import read_string
    >>> back = read_string(text, kd.Robot)
    >>> bool(np.allclose(back.fk([0.3, -0.2]), kd.load("planar2r").fk([0.3, -0.2]), atol=1e-12))
    True
    """
    import xml.etree.ElementTree as ET

    helical = [j.name for j in model.joints if j.type == "H"]
    if helical:  # URDF's joint types are revolute, continuous, prismatic, fixed, floating and planar
        raise ModelError(f"{model.name}: joint {helical[0]!r} is helical (a screw joint), which URDF cannot"
                         " express (no helical joint type); write a robot file (robot.to_yaml) instead")
    link_names, joint_names = set(), {j.name for j in model.joints}
    root_name = _unique("world", {model.base_name, *(k.name for k in model.links)}) \
        if not np.array_equal(model.base, np.eye(4)) else None
    if root_name:
        link_names.add(root_name)
    frames = [_unique(model.base_name, link_names)] + [_unique(k.name, link_names) for k in model.links]
    tool_name = _unique("tool", link_names)
    robot = ET.Element("robot", name=model.name)
    notes = [f"Written by kinedyn from robot {model.name!r} ({model.convention} description)."
             " Links are the robot's link frames; <dynamics damping friction> are joint-side viscous and"
             " Coulomb friction. Not representable in URDF and not written: motor rotor inertia and gear"
             " ratio (armature G^2 Jm), and asymmetric Coulomb friction (written as its mean)."]
    if any(not np.array_equal(j.frame, np.eye(4)) for j in model.joints):
        notes.append("A link '<joint>_frame' is the frame a joint moves where the robot's link frame is off"
                     " the joint axis (standard DH); the link frame follows by a fixed joint, and"
                     " <kinedyn><link_frame> names it so that kinedyn reads it back as the link frame.")
    for j in model.joints:
        lost = []
        if j.motor_inertia:
            lost.append(f"armature G^2 Jm = {_num(j.gear ** 2 * j.motor_inertia)} kg m^2")
        if j.coulomb[0] != -j.coulomb[1]:
            lost.append(f"Coulomb friction [{_num(abs(j.gear) * j.coulomb[0])}, {_num(abs(j.gear) * j.coulomb[1])}]")
        if lost:
            notes.append(f"Joint {j.name!r}: not written: {'; '.join(lost)}.")
    robot.append(ET.Comment("\n    " + "\n    ".join(notes).replace("--", "- -") + "\n  "))
    ext = ET.SubElement(robot, "kinedyn", version=EXTENSION_VERSION, gravity=_vec(model.gravity),
                        base=root_name or frames[0], tip=tool_name)
    if root_name:
        ET.SubElement(robot, "link", name=root_name)
        mount = ET.SubElement(robot, "joint", name=_unique(f"{frames[0]}_mount", joint_names), type="fixed")
        ET.SubElement(mount, "parent", link=root_name)
        ET.SubElement(mount, "child", link=frames[0])
        _origin(mount, model.base)
    ET.SubElement(robot, "link", name=frames[0])
    for i, (j, link) in enumerate(zip(model.joints, model.links)):
        identity = np.array_equal(j.frame, np.eye(4))
        child = frames[i + 1] if identity else _unique(f"{j.name}_frame", link_names)
        if np.isinf(j.qlim).all() and j.type == "R":
            kind = "continuous"
        else:
            kind = "revolute" if j.type == "R" else "prismatic"
        el = ET.SubElement(robot, "joint", name=j.name, type=kind)
        ET.SubElement(el, "parent", link=frames[i])
        ET.SubElement(el, "child", link=child)
        _origin(el, j.origin @ j.motion(j.offset))
        ET.SubElement(el, "axis", xyz=_vec(j.axis))
        limits = {"effort": _num(j.tau_max if np.isfinite(j.tau_max) else 0.0),
                  "velocity": _num(j.qd_max if np.isfinite(j.qd_max) else 0.0)}
        if kind != "continuous":
            limits = {"lower": _num(j.qlim[0]), "upper": _num(j.qlim[1]), **limits}
        if kind != "continuous" or np.isfinite([j.tau_max, j.qd_max]).any():
            ET.SubElement(el, "limit", **limits)
        damping = j.gear ** 2 * j.viscous
        friction = abs(j.gear) * 0.5 * (j.coulomb[0] - j.coulomb[1])
        if damping or friction:
            ET.SubElement(el, "dynamics", damping=_num(damping), friction=_num(friction))
        rule = dict(model.extras.get("mimic") or {}).get(j.name)
        if rule is not None:            # q = multiplier * q_leader + offset (kinedyn.model.coupling)
            ET.SubElement(el, "mimic", joint=str(rule[0]), multiplier=_num(rule[1]), offset=_num(rule[2]))
        if not identity:
            ET.SubElement(robot, "link", name=child)
            fixed = ET.SubElement(robot, "joint", name=_unique(f"{j.name}_to_{frames[i + 1]}", joint_names),
                                  type="fixed")
            ET.SubElement(fixed, "parent", link=child)
            ET.SubElement(fixed, "child", link=frames[i + 1])
            _origin(fixed, j.frame)
            ET.SubElement(ext, "link_frame", joint=j.name, link=frames[i + 1])
        el = ET.SubElement(robot, "link", name=frames[i + 1])
        if link.mass or link.com.any() or link.inertia.any():
            inertial = ET.SubElement(el, "inertial")
            ET.SubElement(inertial, "origin", xyz=_vec(link.com), rpy="0 0 0")
            ET.SubElement(inertial, "mass", value=_num(link.mass))
            I = link.inertia
            ET.SubElement(inertial, "inertia", **{k: _num(I["xyz".index(k[1]), "xyz".index(k[2])])
                                                  for k in INERTIA_KEYS})
    tool = ET.SubElement(robot, "joint", name=_unique("tool_joint", joint_names), type="fixed")
    ET.SubElement(tool, "parent", link=frames[-1])
    ET.SubElement(tool, "child", link=tool_name)
    _origin(tool, model.tool)
    ET.SubElement(robot, "link", name=tool_name)
    for key, q in model.configs.items():
        if key != "zero":
            ET.SubElement(ext, "config", name=key, q=_vec(q))
    ET.indent(robot)
    return '<?xml version="1.0" encoding="utf-8"?>\n' + ET.tostring(robot, encoding="unicode") + "\n"


def write(model: RobotModel, path) -> Path:
    """Write ``model`` as a URDF file (whole or not at all); see :func:`to_string`.

    >>> import tempfile, kinedyn as kd
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     text = write(kd.load("scara"), f"{tmp}/scara.urdf").read_text()
    >>> text.count('type="prismatic"'), text.count('type="revolute"')
    (1, 3)
    """
    from .._io import write_text_atomic

    text = to_string(model)
    try:
        return write_text_atomic(path, text)
    except OSError as err:
        raise ModelError(f"{path}: cannot write URDF file: {err.strerror or err}") from None

