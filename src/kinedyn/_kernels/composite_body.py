"""Composite-rigid-body algorithms of one configuration: the inertia matrix and the Coriolis matrix.

Both sum the links beyond each joint into a composite body (in base
coordinates, where the sums need no transforms): the CRBA its inertia
(Featherstone 2008, Table 6.2), the Coriolis algorithm also its ``B``
matrix (Echeandia & Wensing 2021). See :mod:`.spatial_ops` for the tuples.
"""

from numba import njit

from .joint_model import joint_pose, next_pose, subspace
from .spatial_ops import armature, base_pose, body_inertia, cross, cross_motion, inertia_times

# CRBA, Featherstone Table 6.2 (base coordinates): IC_i = sum_{k >= i} I_k,  F = IC_i S_i,  H_ji = S_j . F (j <= i)

@njit(cache=True, inline="always")
def crba_into(kd, q, off, w, out, oo):
    n = kd.shape[0] - 2
    T = base_pose(kd)
    for i in range(n):
        J = joint_pose(kd, i, T)
        S = subspace(kd, i, J)
        T = next_pose(kd, i, J, q[off + i])
        I = body_inertia(kd, i, T)
        for r in range(6):
            w[i, r] = S[r]
        for r in range(10):
            w[i, 6 + r] = I[r]
    m = hx = hy = hz = ixx = iyy = izz = ixy = ixz = iyz = 0.0
    for i in range(n - 1, -1, -1):
        m += w[i, 6]
        hx += w[i, 7]
        hy += w[i, 8]
        hz += w[i, 9]
        ixx += w[i, 10]
        iyy += w[i, 11]
        izz += w[i, 12]
        ixy += w[i, 13]
        ixz += w[i, 14]
        iyz += w[i, 15]
        F = inertia_times((m, hx, hy, hz, ixx, iyy, izz, ixy, ixz, iyz),
                          (w[i, 0], w[i, 1], w[i, 2], w[i, 3], w[i, 4], w[i, 5]))
        for j in range(i + 1):
            Hji = (w[j, 0] * F[0] + w[j, 1] * F[1] + w[j, 2] * F[2] + w[j, 3] * F[3] + w[j, 4] * F[4]
                   + w[j, 5] * F[5])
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

@njit(cache=True, inline="always")
def coriolis_into(kd, q, qd, off, w, out, oo):
    n = kd.shape[0] - 2
    T = base_pose(kd)
    v = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    for i in range(n):
        J = joint_pose(kd, i, T)
        S = subspace(kd, i, J)
        T = next_pose(kd, i, J, q[off + i])
        I = body_inertia(kd, i, T)
        qdi = qd[off + i]
        v = (v[0] + S[0] * qdi, v[1] + S[1] * qdi, v[2] + S[2] * qdi,
             v[3] + S[3] * qdi, v[4] + S[4] * qdi, v[5] + S[5] * qdi)
        Sd = cross_motion(v, S)
        nx, ny, nz, fx, fy, fz = inertia_times(I, v)
        m, hx, hy, hz, ixx, iyy, izz, ixy, ixz, iyz = I
        wx, wy, wz, ux, uy, uz = v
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
        for r in range(6):
            w[i, r] = S[r]
            w[i, 6 + r] = Sd[r]
        for r in range(10):
            w[i, 12 + r] = I[r]
        # B11 row-major; [n]x = [[0, -nz, ny], [nz, 0, -nx], [-ny, nx, 0]]
        w[i, 22] = p00 - ux * hx + uh
        w[i, 23] = 0.5 * (p01 + p10 + nz - ux * hy - uy * hx)
        w[i, 24] = 0.5 * (p02 + p20 - ny - ux * hz - uz * hx)
        w[i, 25] = 0.5 * (p10 + p01 - nz - uy * hx - ux * hy)
        w[i, 26] = p11 - uy * hy + uh
        w[i, 27] = 0.5 * (p12 + p21 + nx - uy * hz - uz * hy)
        w[i, 28] = 0.5 * (p20 + p02 + ny - uz * hx - ux * hz)
        w[i, 29] = 0.5 * (p21 + p12 - nx - uz * hy - uy * hz)
        w[i, 30] = p22 - uz * hz + uh
        w[i, 31] = fx
        w[i, 32] = fy
        w[i, 33] = fz
    m = hx = hy = hz = ixx = iyy = izz = ixy = ixz = iyz = 0.0
    b00 = b01 = b02 = b10 = b11 = b12 = b20 = b21 = b22 = 0.0
    gx = gy = gz = 0.0
    for i in range(n - 1, -1, -1):
        m += w[i, 12]
        hx += w[i, 13]
        hy += w[i, 14]
        hz += w[i, 15]
        ixx += w[i, 16]
        iyy += w[i, 17]
        izz += w[i, 18]
        ixy += w[i, 19]
        ixz += w[i, 20]
        iyz += w[i, 21]
        b00 += w[i, 22]
        b01 += w[i, 23]
        b02 += w[i, 24]
        b10 += w[i, 25]
        b11 += w[i, 26]
        b12 += w[i, 27]
        b20 += w[i, 28]
        b21 += w[i, 29]
        b22 += w[i, 30]
        gx += w[i, 31]
        gy += w[i, 32]
        gz += w[i, 33]
        IC = (m, hx, hy, hz, ixx, iyy, izz, ixy, ixz, iyz)
        S = (w[i, 0], w[i, 1], w[i, 2], w[i, 3], w[i, 4], w[i, 5])
        Sd = (w[i, 6], w[i, 7], w[i, 8], w[i, 9], w[i, 10], w[i, 11])
        # col = IC Sdot_i + BC S_i, with BC S = (B11 s_w, -fC x s_w)
        a = inertia_times(IC, Sd)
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
            out[oo + j * n + i] = (w[j, 0] * col[0] + w[j, 1] * col[1] + w[j, 2] * col[2] + w[j, 3] * col[3]
                                   + w[j, 4] * col[4] + w[j, 5] * col[5])
        for j in range(i):
            out[oo + i * n + j] = (y[0] * w[j, 6] + y[1] * w[j, 7] + y[2] * w[j, 8] + y[3] * w[j, 9]
                                   + y[4] * w[j, 10] + y[5] * w[j, 11]
                                   + zx * w[j, 0] + zy * w[j, 1] + zz * w[j, 2])
