"""Forward kinematics: the pose of any link, and all frames 0..n.

Each function here is the dispatch's own (:func:`kinedyn._dispatch.public`): the stub states its
signature and documentation, the call goes straight to the kernel.
"""

from __future__ import annotations

import numpy as np

from .. import _dispatch


@_dispatch.public(_dispatch.fk)
def fk(robot, q, link=None) -> np.ndarray:
    """Pose of frame ``link`` in the world (base) frame.

    Parameters
    ----------
    robot : Robot
    q : array_like, shape (n,) or (N, n), or str
        Joint values (rad, m), or the name of a configuration in ``robot.configs``.
    link : int, str or None
        0..n (0 is the base frame 0), a link name, or ``None``/``"tool"`` for the tool.

    Returns
    -------
    ndarray, shape (4, 4) or (N, 4, 4)

    Warns
    -----
    JointLimitWarning
        If a value of ``q`` is outside its joint's limits (the pose is computed all the same).

    >>> import kinedyn as kd
    >>> arm = kd.load("planar2r")
    >>> arm.fk([0.0, np.pi / 2])[:3, 3].round(12) + 0.0
    array([1., 1., 0.])
    """


@_dispatch.public(_dispatch.fk_all)
def fk_all(robot, q) -> np.ndarray:
    """Frames 0..n in the world: frame 0 is the base, frame ``k`` that of link ``k``.

    The tool is not included; ``fk(robot, q)`` gives it.

    Returns
    -------
    ndarray, shape (n + 1, 4, 4) or (N, n + 1, 4, 4)

    >>> import kinedyn as kd
    >>> kd.load("planar2r").fk_all([0.0, 0.0])[:, 0, 3]
    array([0., 1., 2.])
    """
