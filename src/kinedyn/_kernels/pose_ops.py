"""Inline pose algebra of the kernels: 12-tuples, products with stored transforms, the fused sine/cosine.

A pose is a tuple of 12 floats: the rotation row-major, then the
translation. Tuples stay in registers; small arrays would be allocated on
every call. A transform stored in the model array ``kin`` occupies 12 slots
in the same order (see :mod:`.abi`). The joint model (:mod:`.joint_model`)
builds the joint step from these.
"""

import numpy as np
from numba import njit

from ._cache import install as _install_cache
from ._compile import kernel

_install_cache()  # before any @njit(cache=True): see _cache

#: LLVM fast-math flags of the dynamics kernels: fused multiply-adds ("contract"), no distinction of -0.0
#: ("nsz"), reciprocals ("arcp"). NaN and infinity keep their meaning (no "nnan"/"ninf"), so the
#: finiteness checks still work, and nothing is reassociated ("reassoc"), so sums keep their order.
FASTMATH = {"contract", "nsz", "arcp"}

#: numba type of the model array in every kernel signature: read-only (the model's array is not writeable);
#: a writable array converts to it safely (no copy), so one compiled copy serves both.
KIN_RO = "Array(float64, 2, 'C', readonly=True)"


@njit(cache=True, inline="always")
def read_pose(kin, i, s):
    """The 12-slot transform stored at ``kin[i, s:]`` as a pose tuple.

    (Indexing ``kin[i, ...]`` directly: a row view would cost a reference
    count update on every call.)
    """
    return (kin[i, s], kin[i, s + 1], kin[i, s + 2], kin[i, s + 3], kin[i, s + 4], kin[i, s + 5],
            kin[i, s + 6], kin[i, s + 7], kin[i, s + 8], kin[i, s + 9], kin[i, s + 10], kin[i, s + 11])


@njit(cache=True, inline="always")
def compose(T, kin, i, s):
    """``T @ B`` where ``B`` is the 12-slot transform at ``kin[i, s:]``."""
    a00, a01, a02, a10, a11, a12, a20, a21, a22, ax, ay, az = T
    b00, b01, b02, b10, b11, b12, b20, b21, b22, bx, by, bz = read_pose(kin, i, s)
    return (a00 * b00 + a01 * b10 + a02 * b20, a00 * b01 + a01 * b11 + a02 * b21,
            a00 * b02 + a01 * b12 + a02 * b22,
            a10 * b00 + a11 * b10 + a12 * b20, a10 * b01 + a11 * b11 + a12 * b21,
            a10 * b02 + a11 * b12 + a12 * b22,
            a20 * b00 + a21 * b10 + a22 * b20, a20 * b01 + a21 * b11 + a22 * b21,
            a20 * b02 + a21 * b12 + a22 * b22,
            ax + a00 * bx + a01 * by + a02 * bz, ay + a10 * bx + a11 * by + a12 * bz,
            az + a20 * bx + a21 * by + a22 * bz)


@njit(cache=True, inline="always")
def rotates_about_x(kd, i, s):
    """Whether the 12-slot transform at ``kd[i, s:]`` is ``Rx(alpha)`` plus a translation (exact test).

    DH placements are (standard DH: the link frame; modified DH: the joint
    origin): ``B``'s first row and column are ``[1, 0, 0]``.
    """
    return (kd[i, s] == 1.0 and kd[i, s + 1] == 0.0 and kd[i, s + 2] == 0.0 and kd[i, s + 3] == 0.0
            and kd[i, s + 6] == 0.0)


@njit(cache=True, inline="always")
def compose_rx(T, kd, i, s):
    """``T @ B`` for an ``Rx(alpha)`` placement ``B`` at ``kd[i, s:]``: ``x`` is kept, only ``y``, ``z`` turn.

    36 instead of 63 operations.
    """
    a00, a01, a02, a10, a11, a12, a20, a21, a22, ax, ay, az = T
    c, sn = kd[i, s + 4], kd[i, s + 7]        # Rx(alpha): r11 = cos, r21 = sin
    bx, by, bz = kd[i, s + 9], kd[i, s + 10], kd[i, s + 11]
    return (a00, a01 * c + a02 * sn, a02 * c - a01 * sn,
            a10, a11 * c + a12 * sn, a12 * c - a11 * sn,
            a20, a21 * c + a22 * sn, a22 * c - a21 * sn,
            ax + a00 * bx + a01 * by + a02 * bz, ay + a10 * bx + a11 * by + a12 * bz,
            az + a20 * bx + a21 * by + a22 * bz)


@njit(cache=True, inline="always")
def compose_fast(T, kd, i, s):
    """``T @ B`` for the 12-slot transform ``B`` at ``kd[i, s:]``: short for an x-rotation, else a call.

    The general product is :func:`compose_general`, a compiled function: the
    rare general placement costs a call, not code size, in the kernels that
    inline the step many times (dynamics).
    """
    if rotates_about_x(kd, i, s):
        return compose_rx(T, kd, i, s)
    return compose_general(T, kd, i, s)


@njit(cache=True, inline="always")
def compose_inline(T, kd, i, s):
    """:func:`compose_fast` with the general product inline: one compile unit (the kinematics kernels)."""
    if rotates_about_x(kd, i, s):
        return compose_rx(T, kd, i, s)
    return compose(T, kd, i, s)


@kernel(f"UniTuple(float64, 12)(UniTuple(float64, 12), {KIN_RO}, int64, int64)", cache=True, fastmath=FASTMATH)
def compose_general(T, kd, i, s):
    """:func:`compose` as a compiled function: the rare general placement costs a call, not code size."""
    return compose(T, kd, i, s)


# sin and cos of a joint angle from one range reduction: x = k pi/2 + r with |r| <= pi/4 (Cody–Waite, pi/2 in
# three parts, exact products for |k| < 2^20), then the Taylor series of sin r and cos r to r^15 and r^16
# (truncation below 1e-16 on |r| <= pi/4). Within 2 ulp of libm (tests/test_spatial_ops.py) and about
# four times faster than libm's sincos call, which matters: every joint of every kernel needs both.
_PIO2_HI = 1.57079632673412561417e+00       # first 33 bits of pi/2
_PIO2_MID = 6.07710050630396597660e-11      # next 33 bits
_PIO2_LO = 2.02226624879595063154e-21       # the rest
_TWO_OVER_PI = 6.36619772367581382433e-01


@njit(cache=True, inline="always")
def sincos(x):
    """``(sin x, cos x)``; arguments beyond ``|x| < 1e5`` (and NaN, inf) go to libm."""
    if not abs(x) < 1.0e5:
        return np.sin(x), np.cos(x)
    k = np.floor(x * _TWO_OVER_PI + 0.5)
    r = ((x - k * _PIO2_HI) - k * _PIO2_MID) - k * _PIO2_LO
    z = r * r
    s = r + r * z * (-1.0 / 6.0 + z * (1.0 / 120.0 + z * (-1.0 / 5040.0 + z * (1.0 / 362880.0 + z * (
        -1.0 / 39916800.0 + z * (1.0 / 6227020800.0 + z * (-1.0 / 1307674368000.0)))))))
    c = 1.0 - 0.5 * z + z * z * (1.0 / 24.0 + z * (-1.0 / 720.0 + z * (1.0 / 40320.0 + z * (-1.0 / 3628800.0 + z * (
        1.0 / 479001600.0 + z * (-1.0 / 87178291200.0 + z * (1.0 / 20922789888000.0)))))))
    quadrant = int(k) & 3
    sin_x = c if quadrant & 1 else s
    cos_x = s if quadrant & 1 else c
    if quadrant == 1 or quadrant == 2:
        cos_x = -cos_x
    if quadrant >= 2:
        sin_x = -sin_x
    return sin_x, cos_x
