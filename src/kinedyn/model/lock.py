"""Reduced models: a chain with some joints locked at given values (Pinocchio's ``buildReducedModel``).

Locking joint ``i`` at ``q_i`` welds link ``i`` to link ``i-1``: its placement
``T_{i-1,i}(q_i) = origin @ motion(axis, q_i + offset) @ frame`` becomes a
constant. :func:`lock` returns the chain of the other joints:

* kinematics: the constant placements of locked joints are folded into the
  ``origin`` of the next free joint (or into ``robot.tool`` after the last
  one), so every remaining link frame and the tool are where they were;
* inertia: link ``i``'s mass, centre of mass and inertia are merged (composite
  body, parallel-axis theorem, Featherstone 2008 eq. 2.63) into the link it is
  now welded to, the nearest free link before it; links locked before the
  first free joint are welded to the base and leave the dynamics (the base does
  not move);
* drives: a locked joint's rotor inertia and friction go with it (its
  coordinate no longer moves); the free joints keep theirs;
* named configurations keep the free joints' values; ``extras["locked_joints"]``
  says what was locked where.

So for the free joints the reduced robot's ``fk``, ``rnea``, ``inertia`` equal
the full robot's with the locked joints held at their values and at rest
(``q̇ = q̈ = 0`` there): ``reduced.inertia(qf) = full.inertia(q)[free][:, free]``.
"""

from __future__ import annotations

import dataclasses
import numbers

import numpy as np

from .. import spatial
from .._validate import as_float_array
from ..errors import ArgumentError
from .joint import ANGULAR, Link
from .urdf_tree import composite_inertia


def _indices(robot, joints) -> list:
    """0-based indices of the joints to lock (indices into ``q``, or joint names), in the order given."""
    items = [joints] if isinstance(joints, (str, numbers.Integral)) else joints
    try:
        items = list(items)
    except TypeError:
        raise ArgumentError(f"joints: expected joint indices (0..{robot.n - 1}, as in q) or joint names,"
                            f" got {joints!r}") from None
    names = list(robot.joint_names)
    out = []
    for item in items:
        if isinstance(item, str):
            if item not in names:
                raise ArgumentError(f"joints: {robot.name} has no joint {item!r}; joints: {', '.join(names)}")
            out.append(names.index(item))
        elif isinstance(item, numbers.Integral) and not isinstance(item, bool) and 0 <= item < robot.n:
            out.append(int(item))
        else:
            raise ArgumentError(f"joints: expected joint indices 0..{robot.n - 1} (as in q) or joint names,"
                                f" got {item!r}")
    if len(set(out)) != len(out):
        raise ArgumentError(f"joints: each joint may be locked once, got {list(items)!r}")
    if not out:
        raise ArgumentError("joints: expected at least one joint to lock")
    if len(out) == robot.n:
        raise ArgumentError(f"joints: locking all {robot.n} joints leaves no chain; keep at least one free")
    return out


def _values(robot, idx: list, q) -> dict:
    """``{index: value}`` from a full configuration (n,), the locked values in the order of ``idx``, or a name."""
    if isinstance(q, str):
        q = robot.config(q)
    v = as_float_array(q, "q").reshape(-1) if np.ndim(q) <= 1 else as_float_array(q, "q")
    if v.shape == (robot.n,):
        vals = v[idx]
    elif v.shape == (len(idx),):
        vals = v
    else:
        raise ArgumentError(f"q: expected the {len(idx)} values of the locked joints or a whole configuration"
                            f" ({robot.n},), got shape {v.shape}")
    if not np.isfinite(vals).all():
        raise ArgumentError(f"q: expected finite values for the locked joints, got {vals.tolist()}")
    for i, x in zip(idx, vals):
        lo, hi = robot.joints[i].qlim
        if x < lo or x > hi:
            raise ArgumentError(f"q: joint {robot.joints[i].name!r} locked at {x:.6g}, outside its limits"
                                f" [{lo:.6g}, {hi:.6g}]")
    return {i: float(x) for i, x in zip(idx, vals)}


def lock(robot, joints, q):
    """The chain with ``joints`` locked at their values in ``q``, their links merged (a reduced model).

    Parameters
    ----------
    robot : Robot
    joints : int, str or sequence of them
        Joints to lock: indices into ``q`` (0-based, ``q[i]`` is joint ``i``) or joint names.
    q : array_like (n,) or (len(joints),), or str
        A whole configuration (the locked joints' values are taken from it),
        just the locked joints' values in the order of ``joints``, or the name
        of a configuration.

    Returns
    -------
    Robot
        The same type, with ``n - len(joints)`` joints (convention ``"general"``);
        ``extras["locked_joints"]`` lists each locked joint, its value and where its link went.

    Raises
    ------
    ArgumentError
        For unknown or repeated joints, all joints locked, values of the wrong shape,
        non-finite, or outside the joint's limits.

    Examples
    --------
    The Puma 560 with its wrist locked at the nominal configuration is a
    three-joint arm whose M(q) is the full one's arm block:

    >>> import kinedyn as kd, numpy as np
    >>> puma = kd.load("puma560")
    >>> q = puma.configs["nominal"]
    >>> arm = puma.lock([3, 4, 5], q)
    >>> arm.n, np.allclose(arm.inertia(q[:3]), puma.inertia(q)[:3, :3])
    (3, True)
    >>> np.allclose(arm.fk(q[:3]), puma.fk(q))
    True
    """
    idx = _indices(robot, joints)
    values = _values(robot, idx, q)
    joints_out, bodies, names, notes = [], {-1: []}, {-1: robot.base_name}, []
    pending, moved, current = np.eye(4), False, -1
    for i, (j, link) in enumerate(zip(robot.joints, robot.links)):
        if i in values:
            pending = pending @ j.origin @ j.motion(values[i] + j.offset) @ j.frame
            moved = True
            bodies[current].append((link.mass, pending @ spatial.transform(translation=link.com), link.inertia,
                                    link))
            target = "the base (no dynamics)" if current < 0 else names[current]
            unit = "rad" if j.type in ANGULAR else "m"
            notes.append(f"{j.name} = {values[i]:.6g} {unit}: {link.name} merged into {target}")
            continue
        joints_out.append(dataclasses.replace(j, origin=pending @ j.origin, dh=None) if moved else j)
        current += 1
        names[current] = link.name
        bodies[current] = [(link.mass, spatial.transform(translation=link.com), link.inertia, link)]
        pending, moved = np.eye(4), False
    links_out = []
    for k in range(len(joints_out)):
        group = bodies[k]
        if len(group) == 1:
            links_out.append(group[0][3])
            continue
        m, c, I = composite_inertia([b[:3] for b in group])
        links_out.append(Link(names[k], mass=m, com=c, inertia=I))
    free = [i for i in range(robot.n) if i not in values]
    configs = {k: v[free] for k, v in robot.configs.items() if k != "zero"}
    extras = dict(robot.extras)
    extras["locked_joints"] = list(extras.get("locked_joints", [])) + notes
    return robot.replace(joints=joints_out, links=links_out, tool=pending @ robot.tool, convention="general",
                         configs=configs, extras=extras)
