"""The dispatch of the kinematics functions: fk, fk_all, jacobian, jacobian_dot, acceleration.

Each function here *is* the public one (:func:`.args.public`: ``kinedyn.kinematics.fk`` and
``Robot.fk`` are this very ``fk``, documented in its public module), so a call is one Python frame and
one kernel call.
"""

from __future__ import annotations

import warnings

import numpy as np
from numpy import ndarray

from .._kernels.abi import LOCAL, OK, OUTSIDE_LIMITS
from .._validate import as_choice, as_q
from ..errors import ArgumentError, SingularityError, SingularityWarning
from .args import (ACC, ACC_BATCH, KIN, KIN_BATCH, _point, batch_result, joint_vectors, link_code, link_of, outside,
                   result)
from .limits import warn_user

_empty = np.empty

#: Above this amplification ``1 / |cos(pitch)|`` the analytic Jacobian warns.
RPY_WARN_CONDITION = 1e6


# -- kinematics ---------------------------------------------------------------------------------------------------

_SHAPE44 = (4, 4)


def fk(robot, q, link=None):
    """Pose of a link (the public :func:`kinedyn.kinematics.fk`)."""
    k = robot._tool_index if link is None else link_of(robot, link)
    out = _empty(_SHAPE44)
    if q.__class__ is ndarray:
        try:
            status = KIN.fk(robot._kin, q, k, out)
            if status == OK:
                return out
            if status == OUTSIDE_LIMITS:
                return outside(robot, q, out)
        except TypeError:  # another dtype or layout: the validating path converts it
            pass
    Q, batched = as_q(robot, q)
    if not batched:
        return result("fk", KIN.fk(robot._kin, Q[0], k, out), robot, q, out, (("q", Q),))
    out = _empty((len(Q), 4, 4))
    return batch_result("fk", KIN_BATCH.fk(robot._kin, Q, k, out), robot, q, out, (("q", Q),))


def fk_all(robot, q):
    """Frames 0..n (the public :func:`kinedyn.kinematics.fk_all`)."""
    n1 = robot._tool_index
    out = _empty((n1, 4, 4))
    if q.__class__ is ndarray:
        try:
            status = KIN.fk_all(robot._kin, q, out)
            if status == OK:
                return out
            if status == OUTSIDE_LIMITS:
                return outside(robot, q, out)
        except TypeError:
            pass
    Q, batched = as_q(robot, q)
    if not batched:
        return result("fk_all", KIN.fk_all(robot._kin, Q[0], out), robot, q, out, (("q", Q),))
    out = _empty((len(Q), n1, 4, 4))
    return batch_result("fk_all", KIN_BATCH.fk_all(robot._kin, Q, out), robot, q, out, (("q", Q),))


def jacobian(robot, q, link=None, point=None, frame="base", kind="geometric"):
    """The geometric (or analytic) Jacobian (the public :func:`kinedyn.kinematics.jacobian`)."""
    k = robot._tool_index if link is None else link_of(robot, link)
    if frame == "base":
        code = k
    elif frame == "end":
        code = k + LOCAL
    else:
        k, code = link_code(robot, link, frame)   # an ArgumentError naming frame
    if kind != "geometric":
        return _analytic(robot, q, link, point, frame, kind)
    out = _empty(robot._jac_shapes[k])
    if q.__class__ is ndarray:
        try:
            if point is None:
                status = KIN.jacobian(robot._kin, q, code, out)
            elif point.__class__ is ndarray:
                status = KIN.jacobian_at(robot._kin, q, code, point, out)   # the kernel checks shape (3,)
            else:
                status = -1
            if status == OK:
                return out
            if status == OUTSIDE_LIMITS:
                return outside(robot, q, out)
        except TypeError:
            pass
    Q, batched = as_q(robot, q)
    pt = _point(robot, point)
    inputs = (("q", Q), ("point", pt))
    if not batched:
        return result("jacobian", KIN.jacobian_at(robot._kin, Q[0], code, pt, out), robot, q, out, inputs)
    out = _empty((len(Q),) + robot._jac_shapes[k])
    return batch_result("jacobian", KIN_BATCH.jacobian(robot._kin, Q, code, pt, out), robot, q, out, inputs)


def jacobian_dot(robot, q, qd, link=None, point=None, frame="base"):
    """``dJ/dt`` (the public :func:`kinedyn.kinematics.jacobian_dot`)."""
    k, code = link_code(robot, link, frame)
    out = _empty(robot._jac_shapes[k])
    if q.__class__ is ndarray and qd.__class__ is ndarray:
        pt = robot._zero3 if point is None else point
        try:
            status = ACC.jacobian_dot(robot._kin, q, qd, code, pt, out) if pt.__class__ is ndarray else -1
            if status == OK:
                return out
            if status == OUTSIDE_LIMITS:
                return outside(robot, q, out)
        except TypeError:
            pass
    Q, batched, (QD,) = joint_vectors(robot, q, [(qd, "qd")])
    pt = _point(robot, point)
    inputs = (("q", Q), ("qd", QD), ("point", pt))
    if not batched:
        return result("jacobian_dot", ACC.jacobian_dot(robot._kin, Q[0], QD[0], code, pt, out), robot, q, out,
                      inputs)
    out = _empty((len(Q),) + robot._jac_shapes[k])
    return batch_result("jacobian_dot", ACC_BATCH.jacobian_dot(robot._kin, Q, QD, code, pt, out), robot, q, out,
                        inputs)


def acceleration(robot, q, qd, qdd, link=None, point=None, frame="base"):
    """``[a; alpha]`` of a link or point (the public :func:`kinedyn.kinematics.acceleration`)."""
    _, code = link_code(robot, link, frame)
    out = _empty(6)
    if q.__class__ is ndarray and qd.__class__ is ndarray and qdd.__class__ is ndarray:
        pt = robot._zero3 if point is None else point
        try:
            status = ACC.acceleration(robot._kin, q, qd, qdd, code, pt, out) if pt.__class__ is ndarray else -1
            if status == OK:
                return out
            if status == OUTSIDE_LIMITS:
                return outside(robot, q, out)
        except TypeError:
            pass
    Q, batched, (QD, QDD) = joint_vectors(robot, q, [(qd, "qd"), (qdd, "qdd")])
    pt = _point(robot, point)
    inputs = (("q", Q), ("qd", QD), ("qdd", QDD), ("point", pt))
    if not batched:
        return result("acceleration", ACC.acceleration(robot._kin, Q[0], QD[0], QDD[0], code, pt, out), robot, q,
                      out, inputs)
    out = _empty((len(Q), 6))
    return batch_result("acceleration", ACC_BATCH.acceleration(robot._kin, Q, QD, QDD, code, pt, out), robot, q,
                        out, inputs)


# -- the analytic Jacobian ----------------------------------------------------------------------------------------

def _analytic(robot, q, link, point, frame, kind):
    """``kind="analytic"``: the geometric Jacobian with its angular rows mapped to roll-pitch-yaw rates."""
    as_choice(kind, "kind", ("geometric", "analytic"))
    if frame != "base":
        raise ArgumentError("frame: the analytic Jacobian is defined in the base frame only, got frame='end'")
    warn_user(robot, q, 2)   # the calls below are kinedyn's own: they do not warn
    return _to_analytic(jacobian(robot, q, link, point, frame), fk(robot, q, link))


def _to_analytic(J: np.ndarray, T: np.ndarray) -> np.ndarray:
    """``[I 0; 0 E^-1] J`` with ``E`` at the roll-pitch-yaw angles of ``T``."""
    R = T[..., :3, :3]
    cp = np.hypot(R[..., 0, 0], R[..., 1, 0])
    sp = -R[..., 2, 0]
    yaw = np.arctan2(R[..., 1, 0], R[..., 0, 0])
    cy, sy = np.cos(yaw), np.sin(yaw)
    worst = float(np.min(cp))
    if worst < 1e-12:
        where = "" if cp.ndim == 0 else f" (configuration {int(np.argmin(cp))} of the batch)"
        raise SingularityError("kind='analytic': roll-pitch-yaw rates do not exist at pitch = ±90°"
                               f" (gimbal lock){where}; use the geometric Jacobian there")
    if 1.0 / worst > RPY_WARN_CONDITION:
        warnings.warn(f"kind='analytic': pitch is within {worst:.2g} rad of ±90°; roll and yaw rates are"
                      f" amplified {1.0 / worst:.2g}x (representation singularity)", SingularityWarning,
                      stacklevel=4)
    Einv = np.zeros(cp.shape + (3, 3))
    Einv[..., 0, 0], Einv[..., 0, 1] = cy / cp, sy / cp
    Einv[..., 1, 0], Einv[..., 1, 1] = -sy, cy
    Einv[..., 2, 0], Einv[..., 2, 1], Einv[..., 2, 2] = cy * sp / cp, sy * sp / cp, 1.0
    out = J.copy()
    out[..., 3:, :] = Einv @ J[..., 3:, :]
    return out
