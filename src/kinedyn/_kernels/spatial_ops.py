"""Inline helpers of the dynamics kernels: spatial vectors (Featherstone 2008, ch. 2), scratch rows, drives, flags.

Every spatial quantity here is a 6-tuple in **world (base) coordinates at
the world origin**, ordered **angular first** as in Featherstone's book:
a motion vector (twist) is ``(wx, wy, wz, vx, vy, vz)``, with ``v`` the
velocity of the body point that is at the world origin; a force vector
(wrench) is ``(nx, ny, nz, fx, fy, fz)``, moment about the world origin
first. (The public API orders both linear first; the Python wrappers and
the entry points swap where needed.)

A rigid-body inertia is the 10-tuple ``(m, hx, hy, hz, Ixx, Iyy, Izz, Ixy,
Ixz, Iyz)``: mass, first moment ``h = m c`` and the rotational inertia
about the world origin, i.e. the spatial inertia
``[[I_O, [h]x], [[h]x^T, m 1]]``. Sums of such tuples are composite
inertias (CRBA).
"""

import numpy as np
from numba import njit

from .abi import ARMATURE, COM, COULOMB_NEG, COULOMB_POS, GRAVITY, INERTIA, KD_DYN, MASS, VISCOUS
from .pose_ops import FASTMATH, read_pose  # noqa: F401 - FASTMATH: the dynamics kernels' flags, defined once


# ``flags`` bits of the dynamics entry points (see :mod:`.dynamics`).
from .abi import FEXT, FEXT_SHARED, FRICTION, MODEL_GRAVITY  # noqa: E402,F401 - the flag bits, defined once


@njit(cache=True, inline="always")
def model_gravity(kd):
    """The model's gravity, stored in row n of the dyn block of ``kd``."""
    n = kd.shape[0] - 2
    return kd[n, KD_DYN + GRAVITY], kd[n, KD_DYN + GRAVITY + 1], kd[n, KD_DYN + GRAVITY + 2]


@njit(cache=True, inline="always")
def cross(ax, ay, az, bx, by, bz):
    """``a x b`` of two 3-vectors given as scalars."""
    return ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx


@njit(cache=True, inline="always")
def body_com(kd, i, T):
    """Mass, world centre of mass and world rotational inertia about it of link ``i + 1`` (pose ``T``).

    ``c = t + R c_link``, ``I_c = R I_link R^T`` (shorter for a diagonal ``I_link``).
    Returns ``(m, cx, cy, cz, Ixx, Iyy, Izz, Ixy, Ixz, Iyz)``.
    """
    r00, r01, r02, r10, r11, r12, r20, r21, r22, tx, ty, tz = T
    d = KD_DYN
    m = kd[i, d + MASS]
    lx, ly, lz = kd[i, d + COM], kd[i, d + COM + 1], kd[i, d + COM + 2]
    jxx, jyy, jzz = kd[i, d + INERTIA], kd[i, d + INERTIA + 1], kd[i, d + INERTIA + 2]
    jxy, jxz, jyz = kd[i, d + INERTIA + 3], kd[i, d + INERTIA + 4], kd[i, d + INERTIA + 5]
    cx = tx + r00 * lx + r01 * ly + r02 * lz
    cy = ty + r10 * lx + r11 * ly + r12 * lz
    cz = tz + r20 * lx + r21 * ly + r22 * lz
    if jxy == 0.0 and jxz == 0.0 and jyz == 0.0:
        a00, a01, a02 = r00 * jxx, r01 * jyy, r02 * jzz
        a10, a11, a12 = r10 * jxx, r11 * jyy, r12 * jzz
        a20, a21, a22 = r20 * jxx, r21 * jyy, r22 * jzz
    else:
        a00 = r00 * jxx + r01 * jxy + r02 * jxz
        a01 = r00 * jxy + r01 * jyy + r02 * jyz
        a02 = r00 * jxz + r01 * jyz + r02 * jzz
        a10 = r10 * jxx + r11 * jxy + r12 * jxz
        a11 = r10 * jxy + r11 * jyy + r12 * jyz
        a12 = r10 * jxz + r11 * jyz + r12 * jzz
        a20 = r20 * jxx + r21 * jxy + r22 * jxz
        a21 = r20 * jxy + r21 * jyy + r22 * jyz
        a22 = r20 * jxz + r21 * jyz + r22 * jzz
    return (m, cx, cy, cz,
            a00 * r00 + a01 * r01 + a02 * r02, a10 * r10 + a11 * r11 + a12 * r12,
            a20 * r20 + a21 * r21 + a22 * r22,
            a00 * r10 + a01 * r11 + a02 * r12, a00 * r20 + a01 * r21 + a02 * r22,
            a10 * r20 + a11 * r21 + a12 * r22)


@njit(cache=True, inline="always")
def body_inertia(kd, i, T):
    """Spatial inertia 10-tuple of link ``i + 1`` about the world origin, from its world pose ``T``.

    ``I_O = I_c + m (|c|^2 1 - c c^T)``, ``h = m c`` (see :func:`body_com`).
    """
    m, cx, cy, cz, ixx, iyy, izz, ixy, ixz, iyz = body_com(kd, i, T)
    hx, hy, hz = m * cx, m * cy, m * cz
    return (m, hx, hy, hz, ixx + hy * cy + hz * cz, iyy + hx * cx + hz * cz, izz + hx * cx + hy * cy,
            ixy - hx * cy, ixz - hx * cz, iyz - hy * cz)


@njit(cache=True, inline="always")
def body_force(B, v, a):
    """``I a + v x* I v`` of a body from its com form ``B`` (see :func:`body_com`): the Newton–Euler equations.

    With ``w, alpha`` the angular velocity and acceleration and ``a_c`` the
    classical acceleration of the centre of mass (``v_c = u + w x c``,
    ``a_c = a_u + alpha x c + w x v_c``): ``f = m a_c``,
    ``n = I_c alpha + w x I_c w + c x f`` (moment about the world origin).
    """
    m, cx, cy, cz, ixx, iyy, izz, ixy, ixz, iyz = B
    wx, wy, wz, ux, uy, uz = v
    ex, ey, ez, bx, by, bz = a
    p0, p1, p2 = cross(wx, wy, wz, cx, cy, cz)
    vx, vy, vz = ux + p0, uy + p1, uz + p2
    q0, q1, q2 = cross(ex, ey, ez, cx, cy, cz)
    r0, r1, r2 = cross(wx, wy, wz, vx, vy, vz)
    fx, fy, fz = m * (bx + q0 + r0), m * (by + q1 + r1), m * (bz + q2 + r2)
    lx = ixx * wx + ixy * wy + ixz * wz
    ly = ixy * wx + iyy * wy + iyz * wz
    lz = ixz * wx + iyz * wy + izz * wz
    g0, g1, g2 = cross(wx, wy, wz, lx, ly, lz)
    h0, h1, h2 = cross(cx, cy, cz, fx, fy, fz)
    return (ixx * ex + ixy * ey + ixz * ez + g0 + h0, ixy * ex + iyy * ey + iyz * ez + g1 + h1,
            ixz * ex + iyz * ey + izz * ez + g2 + h2, fx, fy, fz)


@njit(cache=True, inline="always")
def inertia_times(I, v):
    """Spatial force ``I v`` (momentum) of inertia 10-tuple ``I`` and motion 6-tuple ``v``.

    ``n = I_O w + h x u``, ``f = m u - h x w``.
    """
    m, hx, hy, hz, ixx, iyy, izz, ixy, ixz, iyz = I
    wx, wy, wz, ux, uy, uz = v
    cx, cy, cz = cross(hx, hy, hz, ux, uy, uz)
    dx, dy, dz = cross(hx, hy, hz, wx, wy, wz)
    return (ixx * wx + ixy * wy + ixz * wz + cx,
            ixy * wx + iyy * wy + iyz * wz + cy,
            ixz * wx + iyz * wy + izz * wz + cz,
            m * ux - dx, m * uy - dy, m * uz - dz)


@njit(cache=True, inline="always")
def cross_motion(v, m):
    """``v x m`` of two motion vectors: ``(w x mw, w x mu + u x mw)``."""
    wx, wy, wz, ux, uy, uz = v
    ax, ay, az, bx, by, bz = m
    c0, c1, c2 = cross(wx, wy, wz, ax, ay, az)
    d0, d1, d2 = cross(wx, wy, wz, bx, by, bz)
    e0, e1, e2 = cross(ux, uy, uz, ax, ay, az)
    return c0, c1, c2, d0 + e0, d1 + e1, d2 + e2


@njit(cache=True, inline="always")
def cross_force(v, f):
    """``v x* f`` of a motion and a force vector: ``(w x n + u x f, w x f)``."""
    wx, wy, wz, ux, uy, uz = v
    nx, ny, nz, fx, fy, fz = f
    c0, c1, c2 = cross(wx, wy, wz, nx, ny, nz)
    d0, d1, d2 = cross(ux, uy, uz, fx, fy, fz)
    e0, e1, e2 = cross(wx, wy, wz, fx, fy, fz)
    return c0 + d0, c1 + d1, c2 + d2, e0, e1, e2


@njit(cache=True, inline="always")
def dot6(a, b):
    """``a . b`` of two 6-tuples (a force on a motion: power)."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] + a[4] * b[4] + a[5] * b[5]


# Tuple arithmetic and the scratch rows. The algorithms keep per-joint quantities in a scratch array ``w``
# (one row per joint, named column offsets in each algorithm's module); these move tuples in and out.

@njit(cache=True, inline="always")
def add6(a, b):
    return a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3], a[4] + b[4], a[5] + b[5]


@njit(cache=True, inline="always")
def sub6(a, b):
    return a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3], a[4] - b[4], a[5] - b[5]


@njit(cache=True, inline="always")
def scale6(a, s):
    return a[0] * s, a[1] * s, a[2] * s, a[3] * s, a[4] * s, a[5] * s


@njit(cache=True, inline="always")
def add10(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3], a[4] + b[4], a[5] + b[5], a[6] + b[6],
            a[7] + b[7], a[8] + b[8], a[9] + b[9])


@njit(cache=True, inline="always")
def add12(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3], a[4] + b[4], a[5] + b[5], a[6] + b[6],
            a[7] + b[7], a[8] + b[8], a[9] + b[9], a[10] + b[10], a[11] + b[11])


@njit(cache=True, inline="always")
def load6(w, i, c):
    """The 6-tuple at ``w[i, c:c + 6]``."""
    return w[i, c], w[i, c + 1], w[i, c + 2], w[i, c + 3], w[i, c + 4], w[i, c + 5]


@njit(cache=True, inline="always")
def load10(w, i, c):
    """The 10-tuple (an inertia) at ``w[i, c:c + 10]``."""
    return (w[i, c], w[i, c + 1], w[i, c + 2], w[i, c + 3], w[i, c + 4], w[i, c + 5], w[i, c + 6],
            w[i, c + 7], w[i, c + 8], w[i, c + 9])


@njit(cache=True, inline="always")
def load12(w, i, c):
    """The 12-tuple at ``w[i, c:c + 12]``."""
    return (w[i, c], w[i, c + 1], w[i, c + 2], w[i, c + 3], w[i, c + 4], w[i, c + 5], w[i, c + 6],
            w[i, c + 7], w[i, c + 8], w[i, c + 9], w[i, c + 10], w[i, c + 11])


@njit(cache=True, inline="always")
def store(w, i, c, x):
    """``w[i, c:c + len(x)] = x`` for a tuple ``x``."""
    for r in range(len(x)):
        w[i, c + r] = x[r]


@njit(cache=True, inline="always")
def store_inertia_matrix(w, i, c, I):
    """The spatial inertia ``[[I_O, [h]x], [[h]x^T, m 1]]`` of the 10-tuple ``I``, row-major 6x6 at ``w[i, c:]``."""
    m, hx, hy, hz, ixx, iyy, izz, ixy, ixz, iyz = I
    store(w, i, c, (ixx, ixy, ixz, 0.0, -hz, hy))
    store(w, i, c + 6, (ixy, iyy, iyz, hz, 0.0, -hx))
    store(w, i, c + 12, (ixz, iyz, izz, -hy, hx, 0.0))
    store(w, i, c + 18, (0.0, hz, -hy, m, 0.0, 0.0))
    store(w, i, c + 24, (-hz, 0.0, hx, 0.0, m, 0.0))
    store(w, i, c + 30, (hy, -hx, 0.0, 0.0, 0.0, m))


@njit(cache=True, inline="always")
def matrix_times(w, i, c, x):
    """``A x`` for the row-major 6x6 matrix ``A`` at ``w[i, c:c + 36]`` and the 6-tuple ``x``."""
    return (dot6(load6(w, i, c), x), dot6(load6(w, i, c + 6), x), dot6(load6(w, i, c + 12), x),
            dot6(load6(w, i, c + 18), x), dot6(load6(w, i, c + 24), x), dot6(load6(w, i, c + 30), x))


@njit(cache=True, inline="always")
def wrench_at_origin(fext, r, px, py, pz):
    """Public wrench ``[f; m]`` at point ``p`` (row ``r`` of ``fext``) as a force 6-tuple at the world origin."""
    fx, fy, fz = fext[r, 0], fext[r, 1], fext[r, 2]
    cx, cy, cz = cross(px, py, pz, fx, fy, fz)
    return fext[r, 3] + cx, fext[r, 4] + cy, fext[r, 5] + cz, fx, fy, fz


@njit(cache=True, inline="always")
def friction(kd, i, qdi):
    """Joint-side friction torque of joint ``i``: ``G^2 B qd + |G| Tc(sign qd)`` (0 at ``qd = 0``)."""
    d = KD_DYN
    tau = kd[i, d + VISCOUS] * qdi
    if qdi > 0.0:
        tau += kd[i, d + COULOMB_POS]
    elif qdi < 0.0:
        tau += kd[i, d + COULOMB_NEG]
    return tau


@njit(cache=True, inline="always")
def armature(kd, i):
    return kd[i, KD_DYN + ARMATURE]


@njit(cache=True, inline="always")
def base_pose(kd):
    return read_pose(kd, kd.shape[0] - 2, 0)


@njit(cache=True, inline="always")
def check_vector(kd, x):
    """Status of a joint-space vector: length n and finite."""
    if x.shape[0] != kd.shape[0] - 2:
        return 1
    for i in range(x.shape[0]):
        if not np.isfinite(x[i]):
            return 2
    return 0


@njit(cache=True, inline="always")
def check_vectors(kd, a, b, c):
    """Status of three joint-space vectors: length n and finite.

    ``x - x`` is 0 for a finite ``x`` and NaN for NaN or infinity (the
    fast-math flags in use keep NaN semantics), so one branch-free sum
    checks all three.
    """
    n = kd.shape[0] - 2
    if a.shape[0] != n or b.shape[0] != n or c.shape[0] != n:
        return 1
    t = 0.0
    for i in range(n):
        t += (a[i] - a[i]) + (b[i] - b[i]) + (c[i] - c[i])
    return 0 if t == 0.0 else 2


@njit(cache=True, inline="always")
def check_vector_fast(kd, a):
    """:func:`check_vectors` for one vector."""
    n = kd.shape[0] - 2
    if a.shape[0] != n:
        return 1
    t = 0.0
    for i in range(n):
        t += a[i] - a[i]
    return 0 if t == 0.0 else 2
