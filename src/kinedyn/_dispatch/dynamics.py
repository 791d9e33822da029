"""The dispatch of the dynamics functions: rnea, fdyn (ABA), gravity torques, inertia, Coriolis matrix.

Each function here *is* the public one (:func:`.args.public`): ``kinedyn.dynamics.rnea`` and
``Robot.rnea`` are this very ``rnea``, documented in its public module.
"""

from __future__ import annotations

import numpy as np
from numpy import ndarray

from .._kernels.abi import FEXT, FEXT_SHARED, FRICTION, MODEL_GRAVITY, OK, OUTSIDE_LIMITS, SINGULAR
from .._validate import as_choice, as_q
from ..errors import SingularityError
from .args import (DYN, DYN_BATCH, batch_result, fext_arg, friction_flag, gravity_arg, joint_vectors, outside,
                   result, shaped)
from .limits import warn_user

_empty = np.empty
_NO_GRAVITY = np.zeros(3)    # gravity=0 on the fast path; never handed out, the kernels only read it
FDYN_METHODS = ("aba", "cholesky")


# -- rnea and aba --------------------------------------------------------------------------------------------------

#: The option entry points of rnea and aba (attribute names of the dynamics kernels), by what is passed:
#: friction only (model gravity), gravity, external wrenches (model gravity), gravity and external wrenches.
RNEA_OPTIONS = ("rnea_flags", "rnea_g", "rnea_fext", "rnea_ext")
ABA_OPTIONS = ("aba_flags", "aba_g", "aba_fext", "aba_ext")


def _fast3(robot, kernels, a, b, c, gravity, f_ext, friction, out) -> int:
    """The kernel status of rnea / aba with options on the fast path, or -1 when the validating path must run.

    Each option is passed on as it is when it is already in kernel form (the kernels check shapes and
    finiteness): ``friction`` True/False, ``gravity`` None, an ndarray or 0, ``f_ext`` None or an ndarray;
    each combination goes to the entry point of ``kernels`` (:data:`RNEA_OPTIONS`) with the fewest arrays.
    """
    if friction is True:
        flags = FRICTION
    elif friction is False:
        flags = 0
    else:
        return -1
    if a.__class__ is not ndarray or b.__class__ is not ndarray or c.__class__ is not ndarray:
        return -1
    try:
        if gravity is None:
            if f_ext is None:
                return getattr(DYN, kernels[0])(robot._kd, a, b, c, flags, out)
            if f_ext.__class__ is ndarray:
                return getattr(DYN, kernels[2])(robot._kd, a, b, c, f_ext, flags, out)
            return -1
        if gravity.__class__ is ndarray:
            g = gravity
        elif gravity.__class__ in (int, float) and gravity == 0:
            g = _NO_GRAVITY
        else:
            return -1
        if f_ext is None:
            return getattr(DYN, kernels[1])(robot._kd, a, b, c, g, flags, out)
        if f_ext.__class__ is ndarray:
            return getattr(DYN, kernels[3])(robot._kd, a, b, c, g, f_ext, flags | FEXT, out)
    except TypeError:  # another dtype or layout: the validating path converts it
        pass
    return -1


def _checked3(robot, what, with_fext, batch, names, a, b, c, gravity, f_ext, friction, singular=None):
    """rnea / aba on the validating path: every argument checked once, then the single or batched kernel.

    Called by the public function (the joint-limit warning is 3 frames up from the helpers it calls).
    """
    flags = friction_flag(friction)
    Q, batched, (B, C) = joint_vectors(robot, a, [(b, names[1]), (c, names[2])])
    g, gflag = gravity_arg(robot, gravity)
    F, fflags = fext_arg(robot, f_ext, len(Q), batched)
    flags |= gflag | fflags
    inputs = ((names[0], Q), (names[1], B), (names[2], C), ("gravity", g), ("f_ext", F))
    if not batched:
        out = _empty(robot.n)
        status = getattr(DYN, with_fext)(robot._kd, Q[0], B[0], C[0], g, F, flags & ~FEXT_SHARED, out)
        return result(what, status, robot, a, out, inputs, singular, depth=3)
    out = _empty(Q.shape)
    kernel = getattr(DYN_BATCH, batch)   # loaded (compiled) on the first batch only
    if singular is None:
        count = kernel(robot._kd, Q, B, C, g, F, flags, out)
    else:
        status = np.zeros(len(Q), dtype=np.int64)
        count = kernel(robot._kd, Q, B, C, g, F, flags, out, status)
        bad = np.flatnonzero(status == SINGULAR)
        if len(bad):
            raise singular(robot, f" at configuration {int(bad[0])} of the batch ({len(bad)} in all)")
    return batch_result(what, count, robot, a, out, inputs, depth=3)


def rnea(robot, q, qd, qdd, gravity=None, f_ext=None, friction=True):
    """Inverse dynamics (the public :func:`kinedyn.dynamics.rnea`)."""
    out = _empty(robot._tool_index - 1)
    if gravity is None and f_ext is None and friction is True and q.__class__ is ndarray \
            and qd.__class__ is ndarray and qdd.__class__ is ndarray:
        try:
            status = DYN.rnea(robot._kd, q, qd, qdd, out)
        except TypeError:
            status = -1
    else:
        status = _fast3(robot, RNEA_OPTIONS, q, qd, qdd, gravity, f_ext, friction, out)
    if status == OK:
        return out
    if status == OUTSIDE_LIMITS:
        return outside(robot, q, out)
    return _checked3(robot, "rnea", "rnea_ext", "rnea", ("q", "qd", "qdd"), q, qd, qdd, gravity, f_ext, friction)


def _singular(robot, where: str = "") -> SingularityError:
    return SingularityError(f"fdyn: the joint-space inertia matrix of {robot.name} is singular{where}: some joint"
                            " moves no mass and has no rotor inertia, so its acceleration is undetermined")


def fdyn(robot, q, qd, tau, gravity=None, f_ext=None, friction=True, method="aba"):
    """Forward dynamics by the ABA or a Cholesky factorisation (the public :func:`kinedyn.dynamics.fdyn`)."""
    out = _empty(robot._tool_index - 1)
    if method != "aba":
        return _cholesky(robot, q, qd, tau, gravity, f_ext, friction, method)
    if gravity is None and f_ext is None and friction is True and q.__class__ is ndarray \
            and qd.__class__ is ndarray and tau.__class__ is ndarray:
        try:
            status = DYN.aba(robot._kd, q, qd, tau, out)
        except TypeError:
            status = -1
    else:
        status = _fast3(robot, ABA_OPTIONS, q, qd, tau, gravity, f_ext, friction, out)
    if status == OK:
        return out
    if status == OUTSIDE_LIMITS:
        return outside(robot, q, out)
    return _checked3(robot, "fdyn", "aba_ext", "aba", ("q", "qd", "tau"), q, qd, tau, gravity, f_ext, friction,
                     _singular)


def _cholesky(robot, q, qd, tau, gravity, f_ext, friction, method):
    """``method="cholesky"``: ``qdd = M^-1 (tau - rnea(q, qd, 0))``, ``M = L L^T`` from the CRBA (a cross-check)."""
    as_choice(method, "method", FDYN_METHODS)
    friction_flag(friction)
    Q, batched, (QD, TAU) = joint_vectors(robot, q, [(qd, "qd"), (tau, "tau")])
    warn_user(robot, q, 2)   # the calls below are kinedyn's own: they do not warn
    M = inertia(robot, Q)
    h = rnea(robot, Q, QD, np.zeros_like(Q), gravity=gravity, f_ext=f_ext, friction=friction)
    try:
        L = np.linalg.cholesky(M)
    except np.linalg.LinAlgError:
        raise _singular(robot, " (its Cholesky factorisation failed)") from None
    y = np.linalg.solve(L, (TAU - h)[..., None])
    return shaped(np.linalg.solve(np.swapaxes(L, -1, -2), y)[..., 0], batched)


# -- gravity, inertia, Coriolis -----------------------------------------------------------------------------------

def gravity_torques(robot, q, gravity=None):
    """Gravity torques (the public :func:`kinedyn.dynamics.gravity_torques`)."""
    out = _empty(robot._tool_index - 1)
    if q.__class__ is ndarray:
        try:
            if gravity is None:
                status = DYN.gravity(robot._kd, q, out)
            elif gravity.__class__ is ndarray:
                status = DYN.gravity_with(robot._kd, q, gravity, out)
            else:
                status = -1
            if status == OK:
                return out
            if status == OUTSIDE_LIMITS:
                return outside(robot, q, out)
        except TypeError:
            pass
    Q, batched = as_q(robot, q)
    g, flag = gravity_arg(robot, gravity)
    inputs = (("q", Q), ("gravity", g))
    if not batched:
        status = (DYN.gravity(robot._kd, Q[0], out) if flag & MODEL_GRAVITY
                  else DYN.gravity_with(robot._kd, Q[0], g, out))
        return result("gravity_torques", status, robot, q, out, inputs)
    out = _empty((len(Q), robot.n))
    return batch_result("gravity_torques", DYN_BATCH.gravity(robot._kd, Q, g, flag, out), robot, q, out, inputs)


def inertia(robot, q):
    """The joint-space inertia matrix (the public :func:`kinedyn.dynamics.inertia`)."""
    n = robot._tool_index - 1
    out = _empty((n, n))
    if q.__class__ is ndarray:
        try:
            status = DYN.crba(robot._kd, q, out)
            if status == OK:
                return out
            if status == OUTSIDE_LIMITS:
                return outside(robot, q, out)
        except TypeError:
            pass
    Q, batched = as_q(robot, q)
    if not batched:
        return result("inertia", DYN.crba(robot._kd, Q[0], out), robot, q, out, (("q", Q),))
    out = _empty((len(Q), n, n))
    return batch_result("inertia", DYN_BATCH.crba(robot._kd, Q, out), robot, q, out, (("q", Q),))


def coriolis(robot, q, qd):
    """The Coriolis matrix (the public :func:`kinedyn.dynamics.coriolis`)."""
    n = robot._tool_index - 1
    out = _empty((n, n))
    if q.__class__ is ndarray and qd.__class__ is ndarray:
        try:
            status = DYN.coriolis(robot._kd, q, qd, out)
            if status == OK:
                return out
            if status == OUTSIDE_LIMITS:
                return outside(robot, q, out)
        except TypeError:
            pass
    Q, batched, (QD,) = joint_vectors(robot, q, [(qd, "qd")])
    inputs = (("q", Q), ("qd", QD))
    if not batched:
        return result("coriolis", DYN.coriolis(robot._kd, Q[0], QD[0], out), robot, q, out, inputs)
    out = _empty((len(Q), n, n))
    return batch_result("coriolis", DYN_BATCH.coriolis(robot._kd, Q, QD, out), robot, q, out, inputs)
