"""Gravity torques ``G(q)``: what the joints must exert to hold the arm still."""

from __future__ import annotations

import numpy as np

from .. import _dispatch


@_dispatch.public(_dispatch.gravity_torques)
def gravity_torques(robot, q, gravity=None) -> np.ndarray:
    """Joint torques ``G(q)`` that balance the weight of the links (``rnea(q, 0, 0)``).

    With ``qd = qdd = 0`` the recursive Newton–Euler algorithm (Featherstone
    2008, Table 5.1) reduces to ``tau_i = S_i^T sum_{k >= i} [c_k x (-m_k g); -m_k g]``:
    joint ``i`` carries the weight of every link beyond it, acting at their
    centres of mass ``c_k``. ``G = dV/dq`` for the potential energy
    ``V = -sum_k m_k g . c_k``.

    Parameters
    ----------
    robot : Robot
    q : array_like, shape (n,) or (N, n), or str
    gravity : array_like, shape (3,), or 0, optional
        Default ``robot.gravity``.

    Returns
    -------
    ndarray, shape (n,) or (N, n)

    Warns
    -----
    JointLimitWarning
        If a value of ``q`` is outside its joint's limits (computed all the same).

    >>> import kinedyn as kd
    >>> kd.load("planar2r").gravity_torques([np.pi / 2, 0.0]).round(12) + 0.0   # pointing straight up
    array([0., 0.])
    """
