"""Batched twins of :mod:`.kinematics`: ``prange`` over chunks of configurations.

The Python side validates the whole batch first; each returns how many configurations are outside
their joint limits (computed all the same; see :func:`.kinematics.outside_count`).
They compile on first call (no explicit signature) and are cached on disk.
Each chunk works in a scratch array of its own and copies out; see
:func:`.kinematics.pose` for why configurations are addressed by offset.
"""

import numpy as np
from numba import prange

from ._cache import install as _install_cache
from ._compile import kernel
from .kinematics import frames_into, jacobian_into, outside_count, pose, split_code

_install_cache()  # before any @njit(cache=True): see _cache

CHUNK = 64


@kernel(cache=True, parallel=True)
def fk(kin, Q, k, out):
    """Poses of link ``k`` for every row of ``Q`` into ``out`` (N, 4, 4)."""
    N, n = Q.shape
    q = Q.reshape(N * n)
    outside = 0
    for c in prange((N + CHUNK - 1) // CHUNK):
        for j in range(c * CHUNK, min(N, (c + 1) * CHUNK)):
            T = pose(kin, q, j * n, k)
            for r in range(3):
                out[j, r, 0], out[j, r, 1], out[j, r, 2] = T[3 * r], T[3 * r + 1], T[3 * r + 2]
                out[j, r, 3] = T[9 + r]
                out[j, 3, r] = 0.0
            out[j, 3, 3] = 1.0
        outside += outside_count(kin, q, c * CHUNK, min(N, (c + 1) * CHUNK))
    return outside


@kernel(cache=True, parallel=True)
def fk_all(kin, Q, out):
    """Frames 0..n for every row of ``Q`` into ``out`` (N, n + 1, 4, 4)."""
    N, n = Q.shape
    q = Q.reshape(N * n)
    outside = 0
    for c in prange((N + CHUNK - 1) // CHUNK):
        scratch = np.empty((n + 1, 4, 4))
        for j in range(c * CHUNK, min(N, (c + 1) * CHUNK)):
            frames_into(kin, q, j * n, scratch)
            for f in range(n + 1):
                for r in range(4):
                    for s in range(4):
                        out[j, f, r, s] = scratch[f, r, s]
        outside += outside_count(kin, q, c * CHUNK, min(N, (c + 1) * CHUNK))
    return outside


@kernel(cache=True, parallel=True)
def jacobian(kin, Q, code, point, out):
    """Geometric Jacobians of a point of link ``k`` for every row of ``Q`` into ``out`` (N, 6, m)."""
    N, n = Q.shape
    m = out.shape[2]
    q = Q.reshape(N * n)
    k, local = split_code(code)
    outside = 0
    for c in prange((N + CHUNK - 1) // CHUNK):
        scratch = np.empty((6, m))
        for j in range(c * CHUNK, min(N, (c + 1) * CHUNK)):
            jacobian_into(kin, q, j * n, k, local, point[0], point[1], point[2], scratch)
            for r in range(6):
                for i in range(m):
                    out[j, r, i] = scratch[r, i]
        outside += outside_count(kin, q, c * CHUNK, min(N, (c + 1) * CHUNK))
    return outside
