"""The centre of mass of the whole arm and its Jacobian.

With link ``k`` of mass ``m_k`` whose centre of mass is ``c_k`` in its own
frame, at ``p_k(q) = T_k(q) c_k`` in the base frame::

    com(q) = sum_k m_k p_k(q) / M,                 M = sum_k m_k
    J_com(q) = d com / dq = sum_k m_k J_v(p_k) / M

where ``J_v(p_k)`` is the linear part (the top three rows) of the base-frame
Jacobian of the point ``c_k`` fixed on link ``k`` (padded with zeros for the
joints after ``k``). It is computed from one Jacobian and the link frames:
column ``i`` of ``J_v(p)`` is ``v_i + w_i x (p - o)`` for the Jacobian
``[v_i; w_i]`` of the last frame's origin ``o``, so with ``S_i = sum_{k >= i} m_k``
the column of ``J_com`` is ``(S_i v_i + w_i x (sum_{k >= i} m_k p_k - S_i o)) / M``. So ``J_com qd`` is the velocity of the centre of mass,
``M J_com qd`` the linear momentum, and ``-M J_com^T g`` the gravity torques
``G(q)`` (``g`` the gravity vector; rotor inertia has no weight). Pinocchio's
``centerOfMass`` and ``jacobianCenterOfMass`` compute the same for a fixed
base. Only the moving links count: the base (link 0) carries no mass in a
kinedyn model.
"""

from __future__ import annotations

import numpy as np

from .._validate import as_q
from ..errors import ModelError
from ..kinematics import fk_all, jacobian


def _masses(robot):
    m = np.array([link.mass for link in robot.links])
    total = float(m.sum())
    if total <= 0.0:
        raise ModelError(f"{robot.name}: no link has mass, so the arm has no centre of mass"
                         " (give the links masses, e.g. in the robot file or the URDF <inertial>)")
    return m, total


def com(robot, q) -> np.ndarray:
    """Centre of mass of the moving links, in the base frame (the frame of :func:`~kinedyn.kinematics.fk`).

    Parameters
    ----------
    robot : Robot
    q : array_like, shape (n,) or (N, n), or str

    Returns
    -------
    ndarray, shape (3,) or (N, 3)

    Raises
    ------
    ModelError
        When no link has mass.

    Examples
    --------
    The two-link arm's uniform 1 kg, 1 m rods stretched along x: the centres
    of mass are at 0.5 m and 1.5 m, so the arm's is at 1 m:

    >>> import kinedyn as kd
    >>> kd.load("planar2r").com([0.0, 0.0]).round(12) + 0.0
    array([1., 0., 0.])
    """
    m, total = _masses(robot)
    Q, batched = as_q(robot, q)
    T = fk_all(robot, Q if batched else Q[0]).reshape(len(Q), robot.n + 1, 4, 4)[:, 1:]
    c = np.array([link.com for link in robot.links])                       # (n, 3), link frames
    p = np.einsum("nkij,kj->nki", T[..., :3, :3], c) + T[..., :3, 3]       # (N, n, 3), base frame
    out = np.einsum("k,nki->ni", m, p) / total
    return out if batched else out[0]


def com_jacobian(robot, q) -> np.ndarray:
    """Jacobian of the centre of mass: ``com_dot = J_com(q) qd``, base frame.

    Parameters
    ----------
    robot : Robot
    q : array_like, shape (n,) or (N, n), or str

    Returns
    -------
    ndarray, shape (3, n) or (N, 3, n)

    Raises
    ------
    ModelError
        When no link has mass.

    Examples
    --------
    Stretched along x, turning joint 1 moves the centre of mass (1 m out) at
    1 m/s along y, joint 2 moves only the outer rod's (1.5 m, half the mass):

    >>> import kinedyn as kd
    >>> kd.load("planar2r").com_jacobian([0.0, 0.0])[:2].round(12) + 0.0
    array([[0.  , 0.  ],
           [1.  , 0.25]])
    """
    m, total = _masses(robot)
    Q, batched = as_q(robot, q)
    arg = Q if batched else Q[0]
    N, n = len(Q), robot.n
    # One Jacobian of frame n's origin o: column i is [v_i; w_i] with v_i = w_i x (o - a_i) (revolute, a_i on
    # the axis; helical adds h_i w_i) or the axis (prismatic, w_i = 0), so a point p moved by joint i has
    # velocity v_i + w_i x (p - o) (a rigid motion, whatever the joint type).
    J = jacobian(robot, arg, n).reshape(N, 6, n)
    T = fk_all(robot, arg).reshape(N, n + 1, 4, 4)
    c = np.array([link.com for link in robot.links])                             # (n, 3), link frames
    p = (T[:, 1:, :3, :3] @ c[:, :, None])[..., 0] + T[:, 1:, :3, 3]              # (N, n, 3) com of each link
    o = T[:, n, :3, 3]
    S = np.cumsum(m[::-1])[::-1]                                                 # mass moved by joint i
    mp = np.cumsum((m[:, None] * p)[:, ::-1], axis=1)[:, ::-1]                   # sum over k >= i of m_k p_k
    v, w = np.swapaxes(J[:, :3], 1, 2), np.swapaxes(J[:, 3:], 1, 2)             # (N, n, 3)
    cols = S[None, :, None] * v + np.cross(w, mp - S[None, :, None] * o[:, None, :])
    out = np.swapaxes(cols, 1, 2) / total
    return out if batched else out[0]
