"""Batched twins of :mod:`.acceleration`: ``prange`` over chunks of configurations (see :mod:`.kinematics_batch`).

Each returns how many configurations are outside their joint limits (computed all the same).
"""

import numpy as np
from numba import prange

from ._compile import kernel
from .abi import ACCELERATION_WIDTH
from .acceleration import acceleration_core, jacobian_dot_core
from .kinematics import outside_count, split_code
from .spatial_ops import FASTMATH

CHUNK = 64


@kernel(cache=True, parallel=True, fastmath=FASTMATH)
def acceleration(kin, Q, QD, QDD, code, point, out):
    """``[a; alpha]`` for every row of ``Q``, ``QD``, ``QDD`` into ``out`` (N, 6)."""
    N, n = Q.shape
    q, qd, qdd, o = Q.reshape(N * n), QD.reshape(N * n), QDD.reshape(N * n), out.reshape(N * 6)
    k, local = split_code(code)
    outside = 0
    for c in prange((N + CHUNK - 1) // CHUNK):
        w = np.empty((n, ACCELERATION_WIDTH))
        acceleration_core(kin, q, qd, qdd, c * CHUNK, min(N, (c + 1) * CHUNK), k, local, point[0], point[1],
                          point[2], w, o)
        outside += outside_count(kin, q, c * CHUNK, min(N, (c + 1) * CHUNK))
    return outside


@kernel(cache=True, parallel=True, fastmath=FASTMATH)
def jacobian_dot(kin, Q, QD, code, point, out):
    """``Jdot`` for every row of ``Q``, ``QD`` into ``out`` (N, 6, m)."""
    N, n = Q.shape
    m = out.shape[2]
    q, qd, o = Q.reshape(N * n), QD.reshape(N * n), out.reshape(N * 6 * m)
    k, local = split_code(code)
    outside = 0
    for c in prange((N + CHUNK - 1) // CHUNK):
        w = np.empty((n, ACCELERATION_WIDTH))
        jacobian_dot_core(kin, q, qd, c * CHUNK, min(N, (c + 1) * CHUNK), k, local, point[0], point[1], point[2],
                          w, o)
        outside += outside_count(kin, q, c * CHUNK, min(N, (c + 1) * CHUNK))
    return outside
