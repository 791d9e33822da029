"""The centre of mass of the whole arm and its Jacobian.

With link ``k`` of mass ``m_k`` whose centre of mass is ``c_k`` in its own
frame, at ``p_k(q) = T_k(q) c_k`` in the base frame::

    com(q) = sum_k m_k p_k(q) / M,                 M = sum_k m_k
    J_com(q) = d com / dq = sum_k m_k J_v(p_k) / M

where ``J_v(p_k)`` is the linear part (the top three rows) of the base-frame
Jacobian of the point ``c_k`` fixed on link ``k`` (padded with zeros for the
joints after ``k``). So ``J_com qd`` is the velocity of the centre of mass,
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
    out = np.zeros((len(Q), 3, robot.n))
    for k, link in enumerate(robot.links, start=1):
        if link.mass == 0.0:
            continue
        Jk = jacobian(robot, arg, k, np.asarray(link.com)).reshape(len(Q), 6, k)
        out[:, :, :k] += (link.mass / total) * Jk[:, :3, :]
    return out if batched else out[0]
