"""Rigid-body dynamics of one configuration: entry points for RNEA, CRBA, ABA, Coriolis matrix, gravity, friction.

The algorithms are written as on their pages of R. Featherstone, *Rigid Body
Dynamics Algorithms*, Springer 2008 — a forward pass down the chain and a
backward pass up it — with every spatial quantity in **world (base)
coordinates**: :mod:`.newton_euler` (RNEA, Table 5.1; gravity; friction),
:mod:`.composite_body` (CRBA, Table 6.2; the Coriolis matrix of Echeandia &
Wensing 2021) and :mod:`.articulated_body` (ABA, Table 7.1), all on the
forward sweep of :mod:`.sweep` over the joint model of :mod:`.joint_model`.
The spatial helpers and the angular-first tuple conventions are in
:mod:`.spatial_ops`.

Entry points take the packed model array ``kd`` (see :mod:`.abi`; read-only,
``KIN_RO``), the joint vectors, write into a caller-allocated ``out`` and
return a status (:mod:`.abi`): 0 ok, 1 wrong length, 2 non-finite input,
3 singular joint-space inertia (ABA), 4 a result that overflowed from finite
inputs, 7 computed but ``q`` outside its joint limits. Their signatures are explicit, so an argument of another dtype,
layout or rank raises ``TypeError`` at once and the Python wrapper takes
its validating path.

``flags`` bits of the general entry points: ``FRICTION`` adds joint
friction, ``FEXT`` subtracts the external wrenches ``fext`` (rows
``[f; m]`` on link ``k`` at the origin of frame ``k``, world coordinates:
the public convention), ``MODEL_GRAVITY`` uses the model's gravity (row
``n`` of ``kd``) instead of ``g``.
"""

import numpy as np
from numba import njit

from ._compile import kernel
from .abi import (ABA_WIDTH, BAD_SHAPE, CORIOLIS_WIDTH, CRBA_WIDTH, FEXT, FEXT_SHARED, FRICTION, GRAVITY_WIDTH,
                  MODEL_GRAVITY, NOT_FINITE, OK, OVERFLOW, RNEA_WIDTH, SINGULAR)
from .articulated_body import aba_into
from .composite_body import coriolis_into, crba_into
from .kinematics import check_limits, check_out, outside_count
from .newton_euler import friction_into, gravity_into, rnea_into
from .pose_ops import KIN_RO
from .spatial_ops import FASTMATH, check_vector_fast, check_vectors, model_gravity

DEFAULT = FRICTION | MODEL_GRAVITY
__all__ = ["SINGULAR", "OVERFLOW", "FRICTION", "FEXT", "MODEL_GRAVITY", "FEXT_SHARED", "DEFAULT", "ABA_WIDTH"]


# --------------------------------------------------------------------------------------------------------------
# Compiled cores: one machine-code copy of each algorithm, shared by the entry points and the batched twins
# (compiling an inlined algorithm takes seconds, so it is inlined only where a call must be as short as
# possible: the default rnea, crba and gravity entry points). A core runs the configurations j0 <= j < j1
# of the flat arrays, so a batched twin calls it once per chunk: a call costs ~50-80 ns (its array arguments
# are reference-counted), too much per configuration. Explicit signatures, so that a literal argument of a
# caller (0, a constant flag) converts to int64 instead of compiling another copy.

M2, V1 = "float64[:, ::1]", "float64[::1]"
FEXT_RO = KIN_RO    # the wrenches: read-only too, so a default entry can pass the model array in their place
CORE_RNEA = (f"void({KIN_RO}, {V1}, {V1}, {V1}, int64, int64, float64, float64, float64, {FEXT_RO}, int64, {M2},"
             f" {V1})")
CORE_ABA = (f"int64({KIN_RO}, {V1}, {V1}, {V1}, int64, int64, float64, float64, float64, {FEXT_RO}, int64, {M2},"
            f" {V1}, int64[::1])")
CORE_CRBA = f"void({KIN_RO}, {V1}, int64, int64, {M2}, {V1})"
CORE_CORIOLIS = f"void({KIN_RO}, {V1}, {V1}, int64, int64, {M2}, {V1})"
CORE_GRAVITY = f"void({KIN_RO}, {V1}, int64, int64, float64, float64, float64, {M2}, {V1})"


@njit(cache=True, inline="always")
def fext_offset(flags, j, n):
    """Row of configuration ``j``'s wrenches in ``fext``: shared (n, 6) or stacked (N * n, 6)."""
    return 0 if flags & FEXT_SHARED else j * n


@kernel(CORE_RNEA, cache=True, fastmath=FASTMATH)
def rnea_core(kd, q, qd, qdd, j0, j1, gx, gy, gz, fext, flags, w, out):
    n = kd.shape[0] - 2
    for j in range(j0, j1):
        rnea_into(kd, q, qd, qdd, j * n, gx, gy, gz, fext, fext_offset(flags, j, n), flags, w, out)


@kernel(CORE_ABA, cache=True, fastmath=FASTMATH)
def aba_core(kd, q, qd, tau, j0, j1, gx, gy, gz, fext, flags, w, out, status):
    """Returns the status of the last configuration; writes each one into ``status`` if it is not empty."""
    n = kd.shape[0] - 2
    s = OK
    for j in range(j0, j1):
        s = aba_into(kd, q, qd, tau, j * n, gx, gy, gz, fext, fext_offset(flags, j, n), flags, w, out)
        if status.shape[0]:
            status[j] = s
    return s


@kernel(CORE_CRBA, cache=True, fastmath=FASTMATH)
def crba_core(kd, q, j0, j1, w, out):
    n = kd.shape[0] - 2
    for j in range(j0, j1):
        crba_into(kd, q, j * n, w, out, j * n * n)


@kernel(CORE_CORIOLIS, cache=True, fastmath=FASTMATH)
def coriolis_core(kd, q, qd, j0, j1, w, out):
    n = kd.shape[0] - 2
    for j in range(j0, j1):
        coriolis_into(kd, q, qd, j * n, w, out, j * n * n)


@kernel(CORE_GRAVITY, cache=True, fastmath=FASTMATH)
def gravity_core(kd, q, j0, j1, gx, gy, gz, w, out):
    n = kd.shape[0] - 2
    for j in range(j0, j1):
        gravity_into(kd, q, j * n, gx, gy, gz, w, out)


# --------------------------------------------------------------------------------------------------------------
# Entry points

@njit(cache=True, inline="always")
def check3(kd, a, b, c):
    return check_vectors(kd, a, b, c)


@njit(cache=True, inline="always")
def check_gravity(g):
    """Status of a gravity vector: shape (3,), finite."""
    if g.shape[0] != 3:
        return BAD_SHAPE
    for r in range(3):
        if not np.isfinite(g[r]):
            return NOT_FINITE
    return OK


@njit(cache=True, inline="always")
def check_fext(kd, fext):
    """Status of the external wrenches: shape (n, 6), finite."""
    if fext.shape[0] != kd.shape[0] - 2 or fext.shape[1] != 6:
        return BAD_SHAPE
    t = 0.0
    for i in range(fext.shape[0]):
        for r in range(6):
            t += fext[i, r] - fext[i, r]
    return OK if t == 0.0 else NOT_FINITE


@njit(cache=True, inline="always")
def pick_gravity(kd, g, flags):
    if flags & MODEL_GRAVITY:
        return model_gravity(kd)
    return g[0], g[1], g[2]


@njit(cache=True, inline="always")
def rnea_entry(kd, q, qd, qdd, g, check_g, fext, flags, out):
    """The body of every RNEA entry point: check the inputs, run RNEA into ``out``, check the result and ``q``.

    ``g`` is checked when ``check_g`` (entries without a gravity argument pass ``q`` and ``MODEL_GRAVITY``),
    ``fext`` when ``flags & FEXT``. Inlined in each entry (not a call of ``rnea_core``), so that every option
    costs what the default does.
    """
    status = check3(kd, q, qd, qdd)
    if status == OK and check_g:
        status = check_gravity(g)
    if status == OK and flags & FEXT:
        status = check_fext(kd, fext)
    if status == OK:
        gx, gy, gz = pick_gravity(kd, g, flags)
        w = np.empty((kd.shape[0] - 2, RNEA_WIDTH))
        rnea_into(kd, q, qd, qdd, 0, gx, gy, gz, fext, 0, flags, w, out)
        status = check_out(out)
    return check_limits(kd, q, status)


@kernel(f"int64({KIN_RO}, float64[::1], float64[::1], float64[::1], float64[::1])",
        cache=True, fastmath=FASTMATH)
def rnea(kd, q, qd, qdd, out):
    """tau = M qdd + C qd + G + friction (model gravity, no external wrenches) into ``out`` (n,)."""
    return rnea_entry(kd, q, qd, qdd, q, False, kd, DEFAULT, out)


@kernel(f"int64({KIN_RO}, float64[::1], float64[::1], float64[::1], float64[::1], float64[:, ::1], int64,"
        " float64[::1])", cache=True, fastmath=FASTMATH)
def rnea_ext(kd, q, qd, qdd, g, fext, flags, out):
    """RNEA with explicit gravity ``g``, optional friction and external wrenches (see ``flags``)."""
    return rnea_entry(kd, q, qd, qdd, g, True, fext, flags, out)


@kernel(f"int64({KIN_RO}, float64[::1], float64[::1], float64[::1], float64[::1], int64, float64[::1])",
        cache=True, fastmath=FASTMATH)
def rnea_g(kd, q, qd, qdd, g, flags, out):
    """RNEA with the ``FRICTION`` / ``MODEL_GRAVITY`` flags and gravity ``g``, no external wrenches.

    The options ``friction=`` and ``gravity=`` at one array argument more than :func:`rnea` (each costs
    about 0.1 µs to pass).
    """
    return rnea_entry(kd, q, qd, qdd, g, True, kd, flags & ~FEXT, out)


@kernel(f"int64({KIN_RO}, float64[::1], float64[:, ::1])", cache=True, fastmath=FASTMATH)
def crba(kd, q, out):
    """Joint-space inertia matrix M(q) (with armature) into ``out`` (n, n)."""
    status = check_vector_fast(kd, q)
    if status == OK:
        n = kd.shape[0] - 2
        w = np.empty((n, CRBA_WIDTH))
        crba_into(kd, q, 0, w, out.reshape(n * n), 0)
        status = check_out(out.reshape(n * n))
    return check_limits(kd, q, status)


@kernel(f"int64({KIN_RO}, float64[::1], float64[::1], float64[:, ::1])", cache=True, fastmath=FASTMATH)
def coriolis(kd, q, qd, out):
    """Christoffel-consistent Coriolis matrix C(q, qd) into ``out`` (n, n)."""
    status = check_vector_fast(kd, q)
    if status == OK:
        status = check_vector_fast(kd, qd)
    if status == OK:
        n = kd.shape[0] - 2
        w = np.empty((n, CORIOLIS_WIDTH))
        coriolis_core(kd, q, qd, 0, 1, w, out.reshape(n * n))
        status = check_out(out.reshape(n * n))
    return check_limits(kd, q, status)


@kernel(f"int64({KIN_RO}, float64[::1], float64[::1])", cache=True, fastmath=FASTMATH)
def gravity(kd, q, out):
    """Gravity torques G(q) for the model's gravity into ``out`` (n,)."""
    status = check_vector_fast(kd, q)
    if status == OK:
        gx, gy, gz = model_gravity(kd)
        w = np.empty((kd.shape[0] - 2, GRAVITY_WIDTH))
        gravity_into(kd, q, 0, gx, gy, gz, w, out)
        status = check_out(out)
    return check_limits(kd, q, status)


@kernel(f"int64({KIN_RO}, float64[::1], float64[::1], float64[::1])", cache=True, fastmath=FASTMATH)
def gravity_with(kd, q, g, out):
    """Gravity torques G(q) for the gravity vector ``g`` into ``out`` (n,)."""
    status = check_vector_fast(kd, q)
    if status == OK:
        status = check_gravity(g)
    if status == OK:
        w = np.empty((kd.shape[0] - 2, GRAVITY_WIDTH))
        gravity_into(kd, q, 0, g[0], g[1], g[2], w, out)  # inlined: the option costs what the default does
        status = check_out(out)
    return check_limits(kd, q, status)


@njit(cache=True, inline="always")
def aba_entry(kd, q, qd, tau, g, check_g, fext, flags, out):
    """The body of every ABA entry point (see :func:`rnea_entry`); ``SINGULAR`` if the inertia is not positive."""
    status = check3(kd, q, qd, tau)
    if status == OK and check_g:
        status = check_gravity(g)
    if status == OK and flags & FEXT:
        status = check_fext(kd, fext)
    if status == OK:
        gx, gy, gz = pick_gravity(kd, g, flags)
        w = np.empty((kd.shape[0] - 2, ABA_WIDTH))
        status = aba_core(kd, q, qd, tau, 0, 1, gx, gy, gz, fext, flags, w, out, np.empty(0, np.int64))
    if status == OK:
        status = check_out(out)
    return check_limits(kd, q, status)


@kernel(f"int64({KIN_RO}, float64[::1], float64[::1], float64[::1], float64[::1])",
        cache=True, fastmath=FASTMATH)
def aba(kd, q, qd, tau, out):
    """qdd from tau (model gravity, friction, no external wrenches) into ``out`` (n,)."""
    return aba_entry(kd, q, qd, tau, q, False, kd, DEFAULT, out)


@kernel(f"int64({KIN_RO}, float64[::1], float64[::1], float64[::1], float64[::1], float64[:, ::1], int64,"
        " float64[::1])", cache=True, fastmath=FASTMATH)
def aba_ext(kd, q, qd, tau, g, fext, flags, out):
    """ABA with explicit gravity ``g``, optional friction and external wrenches (see ``flags``)."""
    return aba_entry(kd, q, qd, tau, g, True, fext, flags, out)


@kernel(f"int64({KIN_RO}, float64[::1], float64[::1], float64[::1], float64[::1], int64, float64[::1])",
        cache=True, fastmath=FASTMATH)
def aba_g(kd, q, qd, tau, g, flags, out):
    """ABA with the ``FRICTION`` / ``MODEL_GRAVITY`` flags and gravity ``g``, no external wrenches."""
    return aba_entry(kd, q, qd, tau, g, True, kd, flags & ~FEXT, out)


# Options at the default's array count or one more: passing an array costs about 0.1 µs, more than an
# option's own work, so ``friction=`` alone takes only an int more than the default and ``f_ext=`` alone
# (model gravity) one array more, like ``gravity=`` (:func:`rnea_g`, :func:`aba_g`).

@kernel(f"int64({KIN_RO}, float64[::1], float64[::1], float64[::1], int64, float64[::1])",
        cache=True, fastmath=FASTMATH)
def rnea_flags(kd, q, qd, qdd, flags, out):
    """RNEA with the model's gravity and the ``FRICTION`` bit of ``flags``, no external wrenches."""
    return rnea_entry(kd, q, qd, qdd, q, False, kd, (flags & FRICTION) | MODEL_GRAVITY, out)


@kernel(f"int64({KIN_RO}, float64[::1], float64[::1], float64[::1], float64[:, ::1], int64, float64[::1])",
        cache=True, fastmath=FASTMATH)
def rnea_fext(kd, q, qd, qdd, fext, flags, out):
    """RNEA with the model's gravity, the external wrenches ``fext`` (n, 6) and the ``FRICTION`` bit of ``flags``."""
    return rnea_entry(kd, q, qd, qdd, q, False, fext, (flags & FRICTION) | FEXT | MODEL_GRAVITY, out)


@kernel(f"int64({KIN_RO}, float64[::1], float64[::1], float64[::1], int64, float64[::1])",
        cache=True, fastmath=FASTMATH)
def aba_flags(kd, q, qd, tau, flags, out):
    """ABA with the model's gravity and the ``FRICTION`` bit of ``flags``, no external wrenches."""
    return aba_entry(kd, q, qd, tau, q, False, kd, (flags & FRICTION) | MODEL_GRAVITY, out)


@kernel(f"int64({KIN_RO}, float64[::1], float64[::1], float64[::1], float64[:, ::1], int64, float64[::1])",
        cache=True, fastmath=FASTMATH)
def aba_fext(kd, q, qd, tau, fext, flags, out):
    """ABA with the model's gravity, the external wrenches ``fext`` (n, 6) and the ``FRICTION`` bit of ``flags``."""
    return aba_entry(kd, q, qd, tau, q, False, fext, (flags & FRICTION) | FEXT | MODEL_GRAVITY, out)


@kernel(f"int64({KIN_RO}, float64[::1], float64[::1])", cache=True, fastmath=FASTMATH)
def joint_friction(kd, qd, out):
    """Joint-side friction torques for the rates ``qd`` into ``out`` (n,)."""
    status = check_vector_fast(kd, qd)
    if status == OK:
        friction_into(kd, qd, 0, out)
    return status
