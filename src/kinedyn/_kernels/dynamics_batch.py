"""Batched twins of :mod:`.dynamics`: ``prange`` over chunks of configurations.

The Python side validates the whole batch first. Configurations are
addressed in the flat arrays by offset (``j * n``), never as row views; each
chunk works in a scratch array of its own and runs the compiled core of
:mod:`.dynamics` once for its configurations (see :mod:`.kinematics_batch`).
``fext`` is ``(N * n, 6)``, or ``(n, 6)`` shared by every configuration when
``flags & FEXT_SHARED``. The ABA twin writes a status per configuration
into ``status`` (0 ok, 3 singular). Each returns how many configurations are
outside their joint limits (computed all the same; :func:`.kinematics.outside_count`).
"""

import numpy as np
from numba import prange

from ._compile import kernel
from .abi import ABA_WIDTH, CORIOLIS_WIDTH, CRBA_WIDTH, GRAVITY_WIDTH, RNEA_WIDTH
from .dynamics import aba_core, coriolis_core, crba_core, friction_into, gravity_core, pick_gravity, rnea_core
from .kinematics import outside_count
from .spatial_ops import FASTMATH

CHUNK = 32


@kernel(cache=True, parallel=True, fastmath=FASTMATH)
def rnea(kd, Q, QD, QDD, g, fext, flags, out):
    """tau for every row of ``Q``, ``QD``, ``QDD`` into ``out`` (N, n)."""
    N, n = Q.shape
    q, qd, qdd, o = Q.reshape(N * n), QD.reshape(N * n), QDD.reshape(N * n), out.reshape(N * n)
    gx, gy, gz = pick_gravity(kd, g, flags)
    outside = 0
    for c in prange((N + CHUNK - 1) // CHUNK):
        w = np.empty((n, RNEA_WIDTH))
        rnea_core(kd, q, qd, qdd, c * CHUNK, min(N, (c + 1) * CHUNK), gx, gy, gz, fext, flags, w, o)
        outside += outside_count(kd, q, c * CHUNK, min(N, (c + 1) * CHUNK))
    return outside


@kernel(cache=True, parallel=True, fastmath=FASTMATH)
def crba(kd, Q, out):
    """M(q) for every row of ``Q`` into ``out`` (N, n, n)."""
    N, n = Q.shape
    q, o = Q.reshape(N * n), out.reshape(N * n * n)
    outside = 0
    for c in prange((N + CHUNK - 1) // CHUNK):
        w = np.empty((n, CRBA_WIDTH))
        crba_core(kd, q, c * CHUNK, min(N, (c + 1) * CHUNK), w, o)
        outside += outside_count(kd, q, c * CHUNK, min(N, (c + 1) * CHUNK))
    return outside


@kernel(cache=True, parallel=True, fastmath=FASTMATH)
def coriolis(kd, Q, QD, out):
    """C(q, qd) for every row of ``Q``, ``QD`` into ``out`` (N, n, n)."""
    N, n = Q.shape
    q, qd, o = Q.reshape(N * n), QD.reshape(N * n), out.reshape(N * n * n)
    outside = 0
    for c in prange((N + CHUNK - 1) // CHUNK):
        w = np.empty((n, CORIOLIS_WIDTH))
        coriolis_core(kd, q, qd, c * CHUNK, min(N, (c + 1) * CHUNK), w, o)
        outside += outside_count(kd, q, c * CHUNK, min(N, (c + 1) * CHUNK))
    return outside


@kernel(cache=True, parallel=True, fastmath=FASTMATH)
def gravity(kd, Q, g, flags, out):
    """G(q) for every row of ``Q`` into ``out`` (N, n)."""
    N, n = Q.shape
    q, o = Q.reshape(N * n), out.reshape(N * n)
    gx, gy, gz = pick_gravity(kd, g, flags)
    outside = 0
    for c in prange((N + CHUNK - 1) // CHUNK):
        w = np.empty((n, GRAVITY_WIDTH))
        gravity_core(kd, q, c * CHUNK, min(N, (c + 1) * CHUNK), gx, gy, gz, w, o)
        outside += outside_count(kd, q, c * CHUNK, min(N, (c + 1) * CHUNK))
    return outside


@kernel(cache=True, parallel=True, fastmath=FASTMATH)
def aba(kd, Q, QD, TAU, g, fext, flags, out, status):
    """qdd for every row of ``Q``, ``QD``, ``TAU`` into ``out`` (N, n); per-row status into ``status`` (N,)."""
    N, n = Q.shape
    q, qd, tau, o = Q.reshape(N * n), QD.reshape(N * n), TAU.reshape(N * n), out.reshape(N * n)
    gx, gy, gz = pick_gravity(kd, g, flags)
    outside = 0
    for c in prange((N + CHUNK - 1) // CHUNK):
        w = np.empty((n, ABA_WIDTH))
        aba_core(kd, q, qd, tau, c * CHUNK, min(N, (c + 1) * CHUNK), gx, gy, gz, fext, flags, w, o, status)
        outside += outside_count(kd, q, c * CHUNK, min(N, (c + 1) * CHUNK))
    return outside


@kernel(cache=True, parallel=True, fastmath=FASTMATH)
def joint_friction(kd, QD, out):
    """Friction torques for every row of ``QD`` into ``out`` (N, n)."""
    N, n = QD.shape
    qd, o = QD.reshape(N * n), out.reshape(N * n)
    for c in prange((N + CHUNK - 1) // CHUNK):
        for j in range(c * CHUNK, min(N, (c + 1) * CHUNK)):
            friction_into(kd, qd, j * n, o)
