"""The joint-torque regressor: inverse dynamics as a matrix linear in the dynamic parameters.

The equation of motion is linear in the inertial and drive parameters
(Atkeson, An & Hollerbach 1986; Khalil & Dombre, *Modeling, Identification
and Control of Robots*, 2002, §9.3)::

    tau = rnea(q, qd, qdd) = Y(q, qd, qdd) @ pi

``pi`` (:func:`dynamic_parameters`) holds ``PARAMS_PER_JOINT = 14`` numbers
per joint ``i``, in this order:

=====  ===========  ==============================================================
0      ``m``        link mass, kg
1-3    ``mc_x..z``  first moment ``m c`` (``c`` the centre of mass in the link frame), kg m
4-9    ``I_xx, I_xy, I_xz, I_yy, I_yz, I_zz``  inertia about the **origin** of the link
                    frame, link-frame axes: ``I_o = I_c + m (c^T c 1 - c c^T)``, kg m²
10     ``Ia``       reflected rotor inertia ``G² Jm`` (rnea adds ``Ia qdd_i``)
11     ``Fv``       viscous friction ``G² B`` (rnea adds ``Fv qd_i``)
12     ``Fc_pos``   Coulomb friction ``|G| Tc+``, applied when ``qd_i > 0``
13     ``Fc_neg``   Coulomb friction ``|G| Tc-``, applied when ``qd_i < 0`` (negative for a real drive)
=====  ===========  ==============================================================

— exactly the terms :func:`~kinedyn.dynamics.rnea` uses (at ``qd_i = 0``
neither Coulomb term acts, as in rnea). With ``friction=False`` the friction
columns are zero, so ``Y @ pi`` equals ``rnea(..., friction=False)`` with the
same ``pi``; the rotor inertia is always included, as in rnea.

This module is the numpy reference (vectorised over a batch; a Python loop
over the joints only). Each link's wrench about its frame origin in its own
axes is linear in its ten parameters (Newton–Euler)::

    f = m a_o + (alpha x + w x w x) (m c)
    n = I_o alpha + w x (I_o w) + (m c) x a_o

with ``w, alpha`` the angular velocity and acceleration and ``a_o`` the
acceleration of the frame origin minus gravity (all in link axes). The
joint torque is the sum over the links outboard of the joint of that wrench
projected on the joint's motion axis.
"""

from __future__ import annotations

import numpy as np

from .._validate import as_array, as_q, as_like
from ..errors import ArgumentError
from ..kinematics import fk_all
from ._args import friction_flag, shaped

__all__ = ["regressor", "dynamic_parameters", "parameter_names", "PARAMS_PER_JOINT", "LINK_PARAMS",
           "PARAMETER_KINDS"]

#: Parameters per joint: ten of the link, four of the drive.
PARAMS_PER_JOINT = 14
#: Of which the link's inertial parameters.
LINK_PARAMS = 10
#: The kinds of parameter of one joint, in order (see the module docstring).
PARAMETER_KINDS = ("m", "mc_x", "mc_y", "mc_z", "I_xx", "I_xy", "I_xz", "I_yy", "I_yz", "I_zz",
                   "Ia", "Fv", "Fc_pos", "Fc_neg")


def parameter_names(robot) -> tuple:
    """Names of the entries of :func:`dynamic_parameters`: ``"m1", "mc_x1", ..., "Fc_neg6"``.

    >>> import kinedyn as kd
    >>> parameter_names(kd.load("planar2r"))[:4]
    ('m1', 'mc_x1', 'mc_y1', 'mc_z1')
    """
    return tuple(f"{kind}{i + 1}" for i in range(robot.n) for kind in PARAMETER_KINDS)


def link_parameters(mass, com, inertia) -> np.ndarray:
    """``[m, m c, I_o]`` (10,) from a mass, a centre of mass and the inertia about it (parallel axes)."""
    c = np.asarray(com, dtype=float)
    Io = np.asarray(inertia, dtype=float) + mass * (c @ c * np.eye(3) - np.outer(c, c))
    return np.array([mass, *(mass * c), Io[0, 0], Io[0, 1], Io[0, 2], Io[1, 1], Io[1, 2], Io[2, 2]])


def dynamic_parameters(robot) -> np.ndarray:
    """The parameter vector ``pi`` (14 n,) of ``robot`` such that ``regressor(...) @ pi == rnea(...)``.

    Per joint: ``[m, m c_x, m c_y, m c_z, I_xx, I_xy, I_xz, I_yy, I_yz, I_zz]`` of
    its link (link frame, inertia about the frame origin), then the drive's
    ``[G² Jm, G² B, |G| Tc+, |G| Tc-]``; see the module docstring.

    >>> import kinedyn as kd
    >>> arm = kd.load("planar2r")              # 1 kg rods of 1 m, frame at the far end
    >>> dynamic_parameters(arm)[:10]           # I_zz about the far end: m l² / 3
    array([ 1.        , -0.5       ,  0.        ,  0.        ,  0.        ,
            0.        ,  0.        ,  0.33333333,  0.        ,  0.33333333])
    """
    out = np.zeros((robot.n, PARAMS_PER_JOINT))
    for i, (j, link) in enumerate(zip(robot.joints, robot.links)):
        out[i, :LINK_PARAMS] = link_parameters(link.mass, link.com, link.inertia)
        g2 = j.gear * j.gear
        out[i, LINK_PARAMS:] = [g2 * j.motor_inertia, g2 * j.viscous, abs(j.gear) * j.coulomb[0],
                                abs(j.gear) * j.coulomb[1]]
    return out.reshape(-1)


def _cross(a, b):
    return np.cross(a, b)


def _skew(v):
    """(N, 3) -> (N, 3, 3) with ``skew(v) @ x = v x x``."""
    S = np.zeros(v.shape[:-1] + (3, 3))
    S[..., 0, 1], S[..., 0, 2], S[..., 1, 2] = -v[..., 2], v[..., 1], -v[..., 0]
    S[..., 1, 0], S[..., 2, 0], S[..., 2, 1] = v[..., 2], -v[..., 1], v[..., 0]
    return S


def _inertia_map(w):
    """(N, 3) -> (N, 3, 6): ``I w`` as a matrix times ``[I_xx, I_xy, I_xz, I_yy, I_yz, I_zz]``."""
    L = np.zeros(w.shape[:-1] + (3, 6))
    x, y, z = w[..., 0], w[..., 1], w[..., 2]
    L[..., 0, 0], L[..., 0, 1], L[..., 0, 2] = x, y, z
    L[..., 1, 1], L[..., 1, 3], L[..., 1, 4] = x, y, z
    L[..., 2, 2], L[..., 2, 4], L[..., 2, 5] = x, y, z
    return L


def _link_wrench_map(w, alpha, a_o):
    """(N, 6, 10): the wrench ``[f; n]`` about the frame origin (link axes) per unit of each link parameter."""
    N = len(w)
    A = np.zeros((N, 6, LINK_PARAMS))
    Sw = _skew(w)
    A[:, :3, 0] = a_o
    A[:, :3, 1:4] = _skew(alpha) + Sw @ Sw
    A[:, 3:, 1:4] = -_skew(a_o)
    A[:, 3:, 4:] = _inertia_map(alpha) + Sw @ _inertia_map(w)
    return A


def regressor(robot, q, qd, qdd, gravity=None, friction=True) -> np.ndarray:
    """The joint-torque regressor ``Y`` with ``Y @ dynamic_parameters(robot) == rnea(robot, q, qd, qdd)``.

    Parameters
    ----------
    robot : Robot
    q, qd, qdd : array_like, shape (n,) or (N, n)
        Joint values (or a configuration name), rates and accelerations.
    gravity : array_like, shape (3,), or 0, optional
        Gravity in the base frame; default ``robot.gravity``; ``0`` for none.
    friction : bool
        Include the viscous and Coulomb columns (else they are zero; the
        rotor-inertia column stays, as in rnea).

    Returns
    -------
    ndarray, shape (n, 14 n) or (N, n, 14 n)
        Column ``14 i + k`` belongs to parameter ``k`` of joint ``i + 1`` (see
        :func:`parameter_names`). It is zero in the rows of joints after ``i + 1``.

    Examples
    --------
    The two-link arm held out horizontally (compare :func:`~kinedyn.dynamics.rnea`):

    >>> import kinedyn as kd
    >>> arm = kd.load("planar2r")
    >>> Y = arm.regressor([0.0, 0.0], [0.0, 0.0], [0.0, 0.0])
    >>> Y.shape, Y @ arm.dynamic_parameters()
    ((2, 28), array([19.62 ,  4.905]))
    """
    use_friction = bool(friction_flag(friction))
    Q, batched = as_q(robot, q)
    N, n = Q.shape
    QD = as_like(robot, qd, "qd", N, batched)
    QDD = as_like(robot, qdd, "qdd", N, batched)
    if gravity is None:
        g = np.asarray(robot.gravity, dtype=float)
    elif np.isscalar(gravity) and not isinstance(gravity, str) and float(gravity) == 0.0:
        g = np.zeros(3)
    else:
        g = as_array(gravity, "gravity", (3,))
    T = fk_all(robot, Q if batched else Q[0]).reshape(N, n + 1, 4, 4)
    p = PARAMS_PER_JOINT
    Y = np.zeros((N, n, n * p))
    # forward pass in world coordinates: spatial velocity and acceleration of each link, as
    # (w, v_O) -- the velocity of the body point at the world origin -- and (alpha, a_O); a_0 = -g
    w = np.zeros((N, 3))
    vO = np.zeros((N, 3))
    alpha = np.zeros((N, 3))
    aO = np.broadcast_to(-g, (N, 3)).copy()
    axes = []
    wrench = []
    for i, joint in enumerate(robot.joints):
        frame_inv = np.linalg.inv(joint.frame)
        Jpose = T[:, i + 1] @ frame_inv                      # the moved joint frame
        z = Jpose[:, :3, :3] @ joint.axis                    # joint axis, world
        if joint.type == "R":
            s_w, s_v = z, _cross(Jpose[:, :3, 3], z)         # S = [z; o x z]
        else:
            s_w, s_v = np.zeros_like(z), z                   # S = [0; z]
        axes.append((s_w, s_v))
        qdi, qddi = QD[:, i:i + 1], QDD[:, i:i + 1]
        vJw, vJv = s_w * qdi, s_v * qdi
        w = w + vJw
        vO = vO + vJv
        # a_i = a_{i-1} + S qdd + v_i x_m (S qd)
        alpha = alpha + s_w * qddi + _cross(w, vJw)
        aO = aO + s_v * qddi + _cross(w, vJv) + _cross(vO, vJw)
        R, o = T[:, i + 1, :3, :3], T[:, i + 1, :3, 3]
        v_o = vO + _cross(w, o)                              # classical velocity of the link origin
        a_o = aO + _cross(alpha, o) + _cross(w, v_o)         # classical acceleration (gravity included)
        Rt = np.swapaxes(R, 1, 2)
        A = _link_wrench_map(np.einsum("nij,nj->ni", Rt, w), np.einsum("nij,nj->ni", Rt, alpha),
                             np.einsum("nij,nj->ni", Rt, a_o))
        f = R @ A[:, :3]                                     # (N, 3, 10), world axes
        m = R @ A[:, 3:] + _skew(o) @ f                      # moment about the world origin
        wrench.append((m, f))
    # backward pass: tau_j = S_j . (sum of the wrenches of links j..n)
    for j in range(n):
        s_w, s_v = axes[j]
        for i in range(j, n):
            m, f = wrench[i]
            Y[:, j, i * p:i * p + LINK_PARAMS] = (np.einsum("nk,nkc->nc", s_w, m)
                                                   + np.einsum("nk,nkc->nc", s_v, f))
        base = j * p + LINK_PARAMS
        Y[:, j, base] = QDD[:, j]
        if use_friction:
            Y[:, j, base + 1] = QD[:, j]
            Y[:, j, base + 2] = QD[:, j] > 0.0
            Y[:, j, base + 3] = QD[:, j] < 0.0
    return shaped(Y, batched)
