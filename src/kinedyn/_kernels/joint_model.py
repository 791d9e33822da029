"""The joint model: every per-type case of the kernels, in one place (spatial_v2's ``jcalc``).

For joint ``i`` (0-based) of the model array ``kin`` (see :mod:`.abi`) and
the world pose ``T`` of the link before it, the kernels need, per joint type:

* the **placement** (:func:`joint_pose`): the world pose ``J`` of the joint
  frame, ``T @ origin_i`` (no type case);
* the **joint motion** (:func:`joint_motion`, inside :func:`next_pose`):
  ``J @ motion(q_i + offset_i)``, then ``@ frame_i`` gives link ``i + 1``;
* the **motion subspace** (:func:`subspace`): ``S_i``, the twist of unit
  joint rate in world coordinates at the world origin, angular first
  (Featherstone 2008, §4.4 and Table 4.1);
* the **Jacobian column** of a point ``p`` (:func:`point_column`), linear
  first: the geometric Jacobian and the IK step use it.

The step comes in two compositions of the same functions: :func:`next_pose`
(rare cases behind calls: the dynamics kernels, which inline it many times)
and :func:`next_pose_inline` (all inline: the kinematics kernels and the IK
step, one compile unit each).

==========  ==========================  ==================  ====================
type        motion(th)                  S (angular; linear)  column at p (v; w)
==========  ==========================  ==================  ====================
REVOLUTE    rotation th about z         z; o x z            z x (p - o); z
PRISMATIC   translation th along z      0; z                z; 0
HELICAL     rotation th about z and     z; o x z + h z      z x (p - o) + h z; z
            translation h th along it
==========  ==========================  ==================  ====================

with ``z`` the world axis, ``o`` the origin of the joint frame and ``h`` a
helical joint's pitch (m/rad, ``kin[i, PITCH]``; the rotation and the
translation commute, the axis being fixed by both). The
kernels branch on ``kin[i, TYPE]`` here and nowhere else, each type
explicitly: an unknown code (Python compiles none, see
:func:`kinedyn.model.model.compile_kinematics`) gives NaN, which every entry
point reports as a non-finite result, never the case of another type.
(Departure from DESIGN.md, "an unknown type code is an error": it is one in
Python, where a model is compiled; a kernel has no exception to raise cheaply,
and the model array is read-only, so no code can appear there afterwards.)
"""

import numpy as np
from numba import njit

from ._cache import install as _install_cache
from ._compile import kernel
from .abi import (AXIS, AXIS_Z, FLAGS, FRAME, FRAME_IDENTITY, HELICAL, OFFSET, ORIGIN, ORIGIN_IDENTITY, PITCH, PRISMATIC,
                  REVOLUTE, TYPE)
from .pose_ops import FASTMATH, KIN_RO, compose_fast, compose_inline, sincos

_install_cache()  # before any @njit(cache=True): see _cache

NAN = np.nan

@njit(cache=True, inline="always")
def joint_axis(kin, i, J):
    """World axis ``z`` (3-tuple) of joint ``i`` from its frame's world pose ``J``."""
    if int(kin[i, FLAGS]) & AXIS_Z:
        return J[2], J[5], J[8]
    ax, ay, az = kin[i, AXIS], kin[i, AXIS + 1], kin[i, AXIS + 2]
    return (J[0] * ax + J[1] * ay + J[2] * az, J[3] * ax + J[4] * ay + J[5] * az,
            J[6] * ax + J[7] * ay + J[8] * az)


@njit(cache=True, inline="always")
def joint_pose(kin, i, T):
    """Placement: world pose of joint ``i``'s frame from the world pose ``T`` of the link before it."""
    if int(kin[i, FLAGS]) & ORIGIN_IDENTITY:
        return T
    return compose_fast(T, kin, i, ORIGIN)


@njit(cache=True, inline="always")
def joint_pose_inline(kin, i, T):
    """:func:`joint_pose` in one compile unit (no call: see :func:`next_pose_inline`)."""
    if int(kin[i, FLAGS]) & ORIGIN_IDENTITY:
        return T
    return compose_inline(T, kin, i, ORIGIN)


@njit(cache=True, inline="always")
def rotate_about(J, ax, ay, az, s, c):
    """``J @ Rot(a, th)`` for the unit axis ``a`` (joint frame) and ``(s, c) = (sin th, cos th)`` (Rodrigues)."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22, px, py, pz = J
    v = 1.0 - c
    m00, m01, m02 = c + v * ax * ax, v * ax * ay - s * az, v * ax * az + s * ay
    m10, m11, m12 = v * ax * ay + s * az, c + v * ay * ay, v * ay * az - s * ax
    m20, m21, m22 = v * ax * az - s * ay, v * ay * az + s * ax, c + v * az * az
    return (r00 * m00 + r01 * m10 + r02 * m20, r00 * m01 + r01 * m11 + r02 * m21,
            r00 * m02 + r01 * m12 + r02 * m22,
            r10 * m00 + r11 * m10 + r12 * m20, r10 * m01 + r11 * m11 + r12 * m21,
            r10 * m02 + r11 * m12 + r12 * m22,
            r20 * m00 + r21 * m10 + r22 * m20, r20 * m01 + r21 * m11 + r22 * m21,
            r20 * m02 + r21 * m12 + r22 * m22, px, py, pz)


@njit(cache=True, inline="always")
def rotate_about_z(J, s, c):
    """``J @ Rot(z, th)``: the two first columns of ``J``'s rotation turn."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22, px, py, pz = J
    return (c * r00 + s * r01, c * r01 - s * r00, r02,
            c * r10 + s * r11, c * r11 - s * r10, r12,
            c * r20 + s * r21, c * r21 - s * r20, r22, px, py, pz)


@njit(cache=True, inline="always")
def translate_along(J, ax, ay, az, d):
    """``J @ Trans(d a)`` for the axis ``a`` in the joint frame."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22, px, py, pz = J
    return (r00, r01, r02, r10, r11, r12, r20, r21, r22,
            px + d * (r00 * ax + r01 * ay + r02 * az),
            py + d * (r10 * ax + r11 * ay + r12 * az),
            pz + d * (r20 * ax + r21 * ay + r22 * az))


@njit(cache=True, inline="always")
def joint_motion(J, kin, i, qi):
    """Joint motion: ``J @ motion_i(qi + offset_i)``, per type (see the module's table)."""
    th = qi + kin[i, OFFSET]
    ax, ay, az = kin[i, AXIS], kin[i, AXIS + 1], kin[i, AXIS + 2]
    t = kin[i, TYPE]
    if t == REVOLUTE:
        s, c = sincos(th)
        if int(kin[i, FLAGS]) & AXIS_Z:
            return rotate_about_z(J, s, c)
        return rotate_about(J, ax, ay, az, s, c)
    if t == PRISMATIC:
        return translate_along(J, ax, ay, az, th)
    if t == HELICAL:
        s, c = sincos(th)
        return translate_along(rotate_about(J, ax, ay, az, s, c), ax, ay, az, kin[i, PITCH] * th)
    return (NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN)


@kernel(f"UniTuple(float64, 12)(UniTuple(float64, 12), {KIN_RO}, int64, float64)", cache=True, fastmath=FASTMATH)
def move_general(J, kin, i, qi):
    """:func:`joint_motion` as a compiled function: the joints off the fast path cost a call, not code size."""
    return joint_motion(J, kin, i, qi)


@njit(cache=True, inline="always")
def next_pose(kin, i, J, qi):
    """World pose of link ``i + 1`` from joint ``i``'s frame ``J`` and its value ``qi``: ``J motion(qi) frame_i``.

    The z-axis revolute joint (every DH joint) and x-rotation link frames are
    inline; the other cases are calls (:func:`move_general`,
    :func:`.pose_ops.compose_general`): the dynamics kernels inline this step
    in many entry points, and the rare cases would multiply their code size.
    """
    if kin[i, TYPE] == REVOLUTE and int(kin[i, FLAGS]) & AXIS_Z:
        s, c = sincos(qi + kin[i, OFFSET])
        M = rotate_about_z(J, s, c)
    else:
        M = move_general(J, kin, i, qi)
    if int(kin[i, FLAGS]) & FRAME_IDENTITY:
        return M
    return compose_fast(M, kin, i, FRAME)


@njit(cache=True, inline="always")
def next_pose_inline(kin, i, J, qi):
    """:func:`next_pose` with every case inline: one compile unit, so ``kinedyn fk`` compiles one kernel.

    The kinematics kernels and the IK step use it (the same joint motion,
    :func:`joint_motion`; the same results to rounding).
    """
    M = joint_motion(J, kin, i, qi)
    if int(kin[i, FLAGS]) & FRAME_IDENTITY:
        return M
    return compose_inline(M, kin, i, FRAME)


@njit(cache=True, inline="always")
def subspace(kin, i, J):
    """Motion subspace ``S_i`` (6-tuple, angular first, world coordinates at the world origin) from ``J``."""
    zx, zy, zz = joint_axis(kin, i, J)
    t = kin[i, TYPE]
    if t == REVOLUTE:
        px, py, pz = J[9], J[10], J[11]
        return zx, zy, zz, py * zz - pz * zy, pz * zx - px * zz, px * zy - py * zx
    if t == PRISMATIC:
        return 0.0, 0.0, 0.0, zx, zy, zz
    if t == HELICAL:
        px, py, pz = J[9], J[10], J[11]
        h = kin[i, PITCH]
        return zx, zy, zz, py * zz - pz * zy + h * zx, pz * zx - px * zz + h * zy, px * zy - py * zx + h * zz
    return NAN, NAN, NAN, NAN, NAN, NAN


@njit(cache=True, inline="always")
def point_column(kin, i, zx, zy, zz, ox, oy, oz, px, py, pz):
    """Jacobian column ``(v, w)`` (linear first) of joint ``i`` (world axis ``z`` through ``o``) at point ``p``."""
    t = kin[i, TYPE]
    if t == REVOLUTE:
        dx, dy, dz = px - ox, py - oy, pz - oz
        return zy * dz - zz * dy, zz * dx - zx * dz, zx * dy - zy * dx, zx, zy, zz
    if t == PRISMATIC:
        return zx, zy, zz, 0.0, 0.0, 0.0
    if t == HELICAL:
        dx, dy, dz = px - ox, py - oy, pz - oz
        h = kin[i, PITCH]
        return (zy * dz - zz * dy + h * zx, zz * dx - zx * dz + h * zy, zx * dy - zy * dx + h * zz, zx, zy, zz)
    return NAN, NAN, NAN, NAN, NAN, NAN
