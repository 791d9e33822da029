"""The joint-torque regressor ``Y(q, qd, qdd)`` of one configuration, on the RNEA forward sweep.

``tau = Y pi`` (:mod:`kinedyn.dynamics.regressor` for ``pi``: per joint the
link's ``[m, mc_x, mc_y, mc_z, I_xx, I_xy, I_xz, I_yy, I_yz, I_zz]`` in the
link frame about its origin, then the drive's ``[Ia, Fv, Fc+, Fc-]``).

Forward pass: :func:`.sweep.forward_step`, the sweep of RNEA
(Featherstone 2008, Table 5.1, world coordinates, ``a_0 = -g``). Per link
``k`` it keeps, in link ``k``'s axes, the angular velocity ``w``, the angular
acceleration ``alpha`` and the classical acceleration ``a`` of the link
origin (gravity included). Link ``k``'s wrench about its origin is then
``f = A(w, alpha, a) pi_k`` with (Newton–Euler, parameters about the origin)::

    f = m a + (alpha x + w x w x) h,     n = I alpha + w x (I w) + h x a

Backward pass (Atkeson, An & Hollerbach 1986): joint ``i`` feels the
wrenches of the links ``k >= i``, ``Y[i, 14 k : 14 k + 10] = S_i^T X_{i<-k}^T
A_k``. The motion axis ``S_i`` is moved to link ``k``'s origin and axes
(``s = R_k^T z``, ``u = R_k^T (v_S + z x o_k)``) and projected in closed
form, with no 6 x 10 matrix built::

    Y_m = u . a
    Y_h = u x alpha + w x (w x u) + a x s
    Y_I = (s, alpha) + (s x w, w)          with (x, y) = [x0 y0, x0 y1 + x1 y0, x0 y2 + x2 y0,
                                                           x1 y1, x1 y2 + x2 y1, x2 y2]

The drive columns of joint ``i`` are ``[qdd_i, qd_i, qd_i > 0, qd_i < 0]``
(the friction ones zero without ``FRICTION``). Every entry of the output is
written, so it can be allocated uninitialised.

Entry points follow :mod:`.dynamics`: explicit signatures, a status
(0 ok, 1 wrong length, 2 non-finite input), ``flags`` bits ``FRICTION`` and
``MODEL_GRAVITY``. ``regressor_default`` (model gravity, friction) has the
algorithm inlined and five arguments, as rnea's default entry: a call from
Python is then about 2x rnea's instead of 3x (measured: each extra argument
and the call of the compiled core cost ~0.3-0.5 us).
"""

import numpy as np
from numba import njit

from ._compile import kernel
from .dynamics import check3, check_gravity, pick_gravity
from .abi import BAD_SHAPE, OK, REGRESSOR_LINK, REGRESSOR_WIDTH
from .pose_ops import KIN_RO
from .spatial_ops import FASTMATH, FRICTION, base_pose, cross, model_gravity, store
from .sweep import ZERO6, base_acceleration, forward_step

# Scratch columns per link: S_k, link k's world pose (rotation R_k row-major, then its origin o_k), and in
# link k's axes its angular velocity w, angular acceleration alpha and the acceleration a of its origin.
S_COL = 0
R_COL = 6
O_COL = 15
W_COL = 18
ALPHA_COL = 21
A_COL = 24
WIDTH = 27
P = REGRESSOR_WIDTH
L = REGRESSOR_LINK

M2, V1 = "float64[:, ::1]", "float64[::1]"
CORE = f"void({KIN_RO}, {V1}, {V1}, {V1}, int64, int64, float64, float64, float64, int64, {M2}, {V1})"


@njit(cache=True, inline="always")
def to_link(w, k, x0, x1, x2):
    """``R_k^T x``: a world vector in link ``k``'s axes (``R_k`` row-major in the scratch row)."""
    r = R_COL
    return (w[k, r] * x0 + w[k, r + 3] * x1 + w[k, r + 6] * x2,
            w[k, r + 1] * x0 + w[k, r + 4] * x1 + w[k, r + 7] * x2,
            w[k, r + 2] * x0 + w[k, r + 5] * x1 + w[k, r + 8] * x2)


@njit(cache=True, inline="always")
def regressor_into(kd, q, qd, qdd, off, gx, gy, gz, flags, w, out, yoff):
    """``Y`` (n, 14 n) of the configuration at ``off`` into ``out[yoff:]`` (row-major)."""
    n = kd.shape[0] - 2
    T, v, a = base_pose(kd), ZERO6, base_acceleration(gx, gy, gz)
    for k in range(n):
        S, T, v, a = forward_step(kd, k, T, v, a, q[off + k], qd[off + k], qdd[off + k])
        store(w, k, S_COL, S)
        store(w, k, R_COL, T)
        ox, oy, oz = T[9], T[10], T[11]
        # classical velocity and acceleration of the link origin from the spatial ones (at the world origin)
        c0, c1, c2 = cross(v[0], v[1], v[2], ox, oy, oz)
        vx, vy, vz = v[3] + c0, v[4] + c1, v[5] + c2
        d0, d1, d2 = cross(a[0], a[1], a[2], ox, oy, oz)
        e0, e1, e2 = cross(v[0], v[1], v[2], vx, vy, vz)
        store(w, k, W_COL, to_link(w, k, v[0], v[1], v[2]))
        store(w, k, ALPHA_COL, to_link(w, k, a[0], a[1], a[2]))
        store(w, k, A_COL, to_link(w, k, a[3] + d0 + e0, a[4] + d1 + e1, a[5] + d2 + e2))
    width = n * P
    for i in range(n):
        row = yoff + i * width
        for c in range(i * P):
            out[row + c] = 0.0
        zx, zy, zz = w[i, S_COL], w[i, S_COL + 1], w[i, S_COL + 2]
        for k in range(i, n):
            # joint i's axis at link k's origin, in link k's axes
            ex, ey, ez = cross(zx, zy, zz, w[k, O_COL], w[k, O_COL + 1], w[k, O_COL + 2])
            s0, s1, s2 = to_link(w, k, zx, zy, zz)
            u0, u1, u2 = to_link(w, k, w[i, S_COL + 3] + ex, w[i, S_COL + 4] + ey, w[i, S_COL + 5] + ez)
            w0, w1, w2 = w[k, W_COL], w[k, W_COL + 1], w[k, W_COL + 2]
            b0, b1, b2 = w[k, ALPHA_COL], w[k, ALPHA_COL + 1], w[k, ALPHA_COL + 2]
            g0, g1, g2 = w[k, A_COL], w[k, A_COL + 1], w[k, A_COL + 2]
            h0, h1, h2 = cross(u0, u1, u2, b0, b1, b2)
            m0, m1, m2 = cross(w0, w1, w2, u0, u1, u2)
            n0, n1, n2 = cross(w0, w1, w2, m0, m1, m2)
            p0, p1, p2 = cross(g0, g1, g2, s0, s1, s2)
            t0, t1, t2 = cross(s0, s1, s2, w0, w1, w2)
            c = row + k * P
            out[c] = u0 * g0 + u1 * g1 + u2 * g2
            out[c + 1] = h0 + n0 + p0
            out[c + 2] = h1 + n1 + p1
            out[c + 3] = h2 + n2 + p2
            out[c + 4] = s0 * b0 + t0 * w0
            out[c + 5] = s0 * b1 + s1 * b0 + t0 * w1 + t1 * w0
            out[c + 6] = s0 * b2 + s2 * b0 + t0 * w2 + t2 * w0
            out[c + 7] = s1 * b1 + t1 * w1
            out[c + 8] = s1 * b2 + s2 * b1 + t1 * w2 + t2 * w1
            out[c + 9] = s2 * b2 + t2 * w2
            if k == i:
                qdi = qd[off + i]
                out[c + L] = qdd[off + i]
                if flags & FRICTION:
                    out[c + L + 1] = qdi
                    out[c + L + 2] = 1.0 if qdi > 0.0 else 0.0
                    out[c + L + 3] = 1.0 if qdi < 0.0 else 0.0
                else:
                    out[c + L + 1] = out[c + L + 2] = out[c + L + 3] = 0.0
            else:
                for r in range(L, P):
                    out[c + r] = 0.0


@kernel(CORE, cache=True, fastmath=FASTMATH)
def regressor_core(kd, q, qd, qdd, j0, j1, gx, gy, gz, flags, w, out):
    """``Y`` of the configurations ``j0 <= j < j1`` of the flat arrays into the flat ``out``."""
    n = kd.shape[0] - 2
    size = n * n * P
    for j in range(j0, j1):
        regressor_into(kd, q, qd, qdd, j * n, gx, gy, gz, flags, w, out, j * size)


@kernel(f"int64({KIN_RO}, {V1}, {V1}, {V1}, {M2})", cache=True, fastmath=FASTMATH)
def regressor_default(kd, q, qd, qdd, out):
    """``Y`` (n, 14 n) of one configuration into ``out``: the model's gravity, with friction."""
    status = check3(kd, q, qd, qdd)
    n = kd.shape[0] - 2
    if status == OK and (out.shape[0] != n or out.shape[1] != n * P):
        status = BAD_SHAPE
    if status == OK:
        gx, gy, gz = model_gravity(kd)
        w = np.empty((n, WIDTH))
        regressor_into(kd, q, qd, qdd, 0, gx, gy, gz, FRICTION, w, out.reshape(n * n * P), 0)
    return status


@kernel(f"int64({KIN_RO}, {V1}, {V1}, {V1}, {V1}, int64, {M2})", cache=True, fastmath=FASTMATH)
def regressor(kd, q, qd, qdd, g, flags, out):
    """``Y`` (n, 14 n) of one configuration into ``out``; gravity ``g`` unless ``flags & MODEL_GRAVITY``."""
    status = check3(kd, q, qd, qdd)
    if status == OK:
        status = check_gravity(g)
    n = kd.shape[0] - 2
    if status == OK and (out.shape[0] != n or out.shape[1] != n * P):
        status = BAD_SHAPE
    if status == OK:
        gx, gy, gz = pick_gravity(kd, g, flags)
        w = np.empty((n, WIDTH))
        regressor_core(kd, q, qd, qdd, 0, 1, gx, gy, gz, flags, w, out.reshape(n * n * P))
    return status
