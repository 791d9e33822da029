"""Batched twins of :mod:`.kinematics`: ``prange`` over chunks of configurations.

The Python side validates the whole batch first; each returns how many configurations are outside
their joint limits (computed all the same; see :func:`.kinematics.outside_count`).
They compile on first call (no explicit signature) and are cached on disk.
Each chunk works in a scratch array of its own and runs a compiled core
(explicit signature) once for its configurations, as the dynamics twins
do: inlined into the ``prange`` body, the chain's steps made numba's parfor
passes take 7 to 13 s per kernel on a first run. See
:func:`.kinematics.pose` for why configurations are addressed by offset.
"""

import numpy as np
from numba import prange

from ._cache import install as _install_cache
from ._compile import kernel
from .kinematics import Q_RO, frames_into, jacobian_into, outside_count, pose, split_code, write_pose
from .pose_ops import KIN_RO

_install_cache()  # before any @njit(cache=True): see _cache

CHUNK = 64


@kernel(f"void({KIN_RO}, {Q_RO}, int64, int64, int64, float64[:, :, ::1])", cache=True)
def fk_core(kin, q, j0, j1, k, out):
    """Poses of link ``k`` of the configurations ``j0 <= j < j1`` of the flat ``q`` into ``out[j]``."""
    n = kin.shape[0] - 2
    for j in range(j0, j1):
        write_pose(pose(kin, q, j * n, k), out, j)


@kernel(f"void({KIN_RO}, {Q_RO}, int64, int64, float64[:, :, ::1], float64[:, :, :, ::1])", cache=True)
def fk_all_core(kin, q, j0, j1, scratch, out):
    """Frames 0..n of the configurations ``j0 <= j < j1`` into ``out[j]``, through ``scratch`` (n + 1, 4, 4)."""
    n = kin.shape[0] - 2
    for j in range(j0, j1):
        frames_into(kin, q, j * n, scratch)
        for f in range(n + 1):
            for r in range(4):
                for s in range(4):
                    out[j, f, r, s] = scratch[f, r, s]


@kernel(f"void({KIN_RO}, {Q_RO}, int64, int64, int64, float64[::1], float64[:, ::1], float64[:, :, ::1])",
        cache=True)
def jacobian_core(kin, q, j0, j1, code, point, scratch, out):
    """Jacobians of a point of link ``k`` of the configurations ``j0 <= j < j1`` into ``out[j]``, through
    ``scratch`` (6, m)."""
    n = kin.shape[0] - 2
    m = out.shape[2]
    k, local = split_code(code)
    for j in range(j0, j1):
        jacobian_into(kin, q, j * n, k, local, point[0], point[1], point[2], scratch)
        for r in range(6):
            for i in range(m):
                out[j, r, i] = scratch[r, i]


@kernel(cache=True, parallel=True)
def fk(kin, Q, k, out):
    """Poses of link ``k`` for every row of ``Q`` into ``out`` (N, 4, 4)."""
    N, n = Q.shape
    q = Q.reshape(N * n)
    outside = 0
    for c in prange((N + CHUNK - 1) // CHUNK):
        fk_core(kin, q, c * CHUNK, min(N, (c + 1) * CHUNK), k, out)
        outside += outside_count(kin, q, c * CHUNK, min(N, (c + 1) * CHUNK))
    return outside


@kernel(cache=True, parallel=True)
def fk_all(kin, Q, out):
    """Frames 0..n for every row of ``Q`` into ``out`` (N, n + 1, 4, 4)."""
    N, n = Q.shape
    q = Q.reshape(N * n)
    outside = 0
    for c in prange((N + CHUNK - 1) // CHUNK):
        fk_all_core(kin, q, c * CHUNK, min(N, (c + 1) * CHUNK), np.empty((n + 1, 4, 4)), out)
        outside += outside_count(kin, q, c * CHUNK, min(N, (c + 1) * CHUNK))
    return outside


@kernel(cache=True, parallel=True)
def jacobian(kin, Q, code, point, out):
    """Geometric Jacobians of a point of link ``k`` for every row of ``Q`` into ``out`` (N, 6, m)."""
    N, n = Q.shape
    q = Q.reshape(N * n)
    outside = 0
    for c in prange((N + CHUNK - 1) // CHUNK):
        jacobian_core(kin, q, c * CHUNK, min(N, (c + 1) * CHUNK), code, point, np.empty((6, out.shape[2])), out)
        outside += outside_count(kin, q, c * CHUNK, min(N, (c + 1) * CHUNK))
    return outside
