"""Whether a call's joint values outside the limits are warned about: the user's calls are, kinedyn's own are not.

The kernels compare ``q`` with the limits compiled into the model (columns ``QMIN``, ``QMAX`` of ``kin``,
padded by :data:`kinedyn.model.limits.MARGIN`) after computing the result, and report ``OUTSIDE_LIMITS``
(a batched kernel: how many configurations); the dispatch then returns the result after :func:`warn_user`,
which asks the model for the :class:`~kinedyn.errors.JointLimitWarning` naming the joint, its value and
its limits (:func:`kinedyn.model.limits.limit_message`; this module sits below ``model/``). Calls from
inside kinedyn are not warned about (its algorithms step outside the limits on purpose: a simulation, a
search), nor is a configuration name (it is the robot's own).
"""

from __future__ import annotations

import sys


def from_kinedyn(depth: int) -> bool:
    """Whether the function ``depth`` frames up the stack (1: the caller of the function asking) is kinedyn's own."""
    return sys._getframe(depth + 1).f_globals.get("__name__", "").startswith("kinedyn.")


def warn_user(robot, q, depth: int = 1) -> None:
    """Warn if ``q`` is outside the limits (a kernel said ``OUTSIDE_LIMITS``), unless it names a configuration
    or the public function was called from inside kinedyn.

    ``depth``: how many frames above this function's caller the public function is (1: the caller is it,
    so the frame above is the user's). The warning points at the user's line.
    """
    if q.__class__ is str or from_kinedyn(depth + 1):
        return
    robot._warn_outside_limits(q, stacklevel=depth + 3)
