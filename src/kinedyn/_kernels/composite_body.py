"""Composite-rigid-body algorithms of one configuration: the inertia matrix and the Coriolis matrix.

Both sum the links beyond each joint into a composite body (in base
coordinates, where the sums need no transforms): the CRBA its inertia
(Featherstone 2008, Table 6.2; spatial_v2's ``HandC.m``), the Coriolis
algorithm also its ``B`` matrix (Echeandia & Wensing 2021). The forward
pass is :mod:`.sweep`'s; see :mod:`.spatial_ops` for the tuples.
"""

from numba import njit

from ._cache import install as _install_cache
from .spatial_ops import (add10, add12, armature, base_pose, body_inertia, cross, cross_motion, dot6, inertia_times,
                          load6, load10, load12, store)
from .sweep import ZERO6, joint_step, velocity_step

_install_cache()  # before any @njit(cache=True): see _cache

# CRBA, Featherstone Table 6.2 (base coordinates):
#   forward:   S_i, I_i (link i's spatial inertia at its pose)
#   backward:  IC_i = sum_{k >= i} I_k,   F = IC_i S_i,   H_ji = H_ij = S_j . F  (j <= i),   H_ii += armature_i
# Scratch columns (abi.CRBA_WIDTH per joint): S_i, I_i (10).
S_COL = 0
I_COL = 6


@njit(cache=True, inline="always")
def crba_into(kd, q, off, w, out, oo):
    n = kd.shape[0] - 2
    T = base_pose(kd)
    for i in range(n):
        S, T = joint_step(kd, i, T, q[off + i])
        store(w, i, S_COL, S)
        store(w, i, I_COL, body_inertia(kd, i, T))
    IC = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    for i in range(n - 1, -1, -1):
        IC = add10(IC, load10(w, i, I_COL))
        F = inertia_times(IC, load6(w, i, S_COL))
        for j in range(i + 1):
            Hji = dot6(load6(w, j, S_COL), F)
            out[oo + j * n + i] = Hji
            out[oo + i * n + j] = Hji
        out[oo + i * n + i] += armature(kd, i)


# Coriolis matrix, S. Echeandia and P. M. Wensing, "Numerical methods to compute the Coriolis matrix and
# Christoffel symbols for rigid-body systems", J. Comput. Nonlinear Dynam. 16(9), 2021: with the body
# Jacobians J_k, C = sum_k J_k^T (I_k Jdot_k + B_k J_k) and
#   B(I, v) = 1/2 [ (v x*) I - I (v x) + (I v) xbar* ],       B + B^T = d/dt I,
# which in base coordinates is [[B11, 0], [-[f]x, 0]] with (n, f) = I v and
#   B11 = 1/2 ([w]x I_O - I_O [w]x - [n]x - h u^T - u h^T) + (u . h) 1.
# Composites IC_i = sum_{k>=i} I_k, BC_i = sum_{k>=i} B_k; Sdot_j = v_j x S_j. For j <= i:
#   C_ji = S_j . (IC_i Sdot_i + BC_i S_i),   C_ij = (IC_i S_i) . Sdot_j + (BC_i^T S_i) . S_j  (j < i).
# Scratch columns (abi.CORIOLIS_WIDTH per joint): S_i, Sdot_i, I_i (10), B_i as (B11 row-major, f) (12).
SDOT_COL = 6
CI_COL = 12
B_COL = 22


@njit(cache=True, inline="always")
def body_b(I, v):
    """``B(I, v)`` of a body as the 12-tuple ``(B11 row-major, f)`` (see above; ``[n]x`` the skew of ``n``)."""
    m, hx, hy, hz, ixx, iyy, izz, ixy, ixz, iyz = I
    wx, wy, wz, ux, uy, uz = v
    nx, ny, nz, fx, fy, fz = inertia_times(I, v)
    # P = [w]x I_O (rows of the skew matrix times I_O)
    p00 = wy * ixz - wz * ixy
    p01 = wy * iyz - wz * iyy
    p02 = wy * izz - wz * iyz
    p10 = wz * ixx - wx * ixz
    p11 = wz * ixy - wx * iyz
    p12 = wz * ixz - wx * izz
    p20 = wx * ixy - wy * ixx
    p21 = wx * iyy - wy * ixy
    p22 = wx * iyz - wy * ixz
    uh = ux * hx + uy * hy + uz * hz
    return (p00 - ux * hx + uh, 0.5 * (p01 + p10 + nz - ux * hy - uy * hx), 0.5 * (p02 + p20 - ny - ux * hz - uz * hx),
            0.5 * (p10 + p01 - nz - uy * hx - ux * hy), p11 - uy * hy + uh, 0.5 * (p12 + p21 + nx - uy * hz - uz * hy),
            0.5 * (p20 + p02 + ny - uz * hx - ux * hz), 0.5 * (p21 + p12 - nx - uz * hy - uy * hz), p22 - uz * hz + uh,
            fx, fy, fz)


@njit(cache=True, inline="always")
def coriolis_into(kd, q, qd, off, w, out, oo):
    n = kd.shape[0] - 2
    T, v = base_pose(kd), ZERO6
    for i in range(n):
        S, T, v, _ = velocity_step(kd, i, T, v, q[off + i], qd[off + i])
        I = body_inertia(kd, i, T)
        store(w, i, S_COL, S)
        store(w, i, SDOT_COL, cross_motion(v, S))
        store(w, i, CI_COL, I)
        store(w, i, B_COL, body_b(I, v))
    IC = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    BC = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    for i in range(n - 1, -1, -1):
        IC = add10(IC, load10(w, i, CI_COL))
        BC = add12(BC, load12(w, i, B_COL))
        b00, b01, b02, b10, b11, b12, b20, b21, b22, gx, gy, gz = BC
        S = load6(w, i, S_COL)
        # col = IC Sdot_i + BC S_i, with BC S = (B11 s_w, -fC x s_w)
        a = inertia_times(IC, load6(w, i, SDOT_COL))
        ex, ey, ez = cross(gx, gy, gz, S[0], S[1], S[2])
        col = (a[0] + b00 * S[0] + b01 * S[1] + b02 * S[2],
               a[1] + b10 * S[0] + b11 * S[1] + b12 * S[2],
               a[2] + b20 * S[0] + b21 * S[1] + b22 * S[2],
               a[3] - ex, a[4] - ey, a[5] - ez)
        # row: y = IC S_i, z = BC^T S_i = (B11^T s_w + fC x s_u, 0)
        y = inertia_times(IC, S)
        kx, ky, kz = cross(gx, gy, gz, S[3], S[4], S[5])
        zx = b00 * S[0] + b10 * S[1] + b20 * S[2] + kx
        zy = b01 * S[0] + b11 * S[1] + b21 * S[2] + ky
        zz = b02 * S[0] + b12 * S[1] + b22 * S[2] + kz
        for j in range(i + 1):
            out[oo + j * n + i] = dot6(load6(w, j, S_COL), col)
        for j in range(i):
            out[oo + i * n + j] = (dot6(y, load6(w, j, SDOT_COL))
                                   + zx * w[j, S_COL] + zy * w[j, S_COL + 1] + zz * w[j, S_COL + 2])
