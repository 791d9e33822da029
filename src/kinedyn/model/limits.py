"""Joint values against the joint limits: a warning that names the joint and the limit.

Every kernel compares ``q`` with the model's padded limits after computing its result, so the functions
and methods that are one kernel call (fk, jacobian, rnea, fdyn, ...) warn for every ``q`` (single, list
or batch) at no cost (:mod:`kinedyn._dispatch.limits`, re-exported here). The ``Robot`` methods that are
not one kernel call (the analyses: singularity, solve_velocity, statics; velocity) check every ``q`` once
per call over the whole batch (:func:`checked`), and so does the command line, once per ``--q``.
"""

from __future__ import annotations

import sys

import numpy as np

from .._dispatch.limits import (MARGIN, limit_message, outside_limits, padded_limits,  # noqa: F401 - re-exported
                                warn_outside_limits)

def _limit_lists(robot):
    """The padded limits as lists and arrays, kept in the model's own cache (``robot._cached``)."""
    lo, hi = padded_limits(*robot.qlim)
    return lo.tolist(), hi.tolist(), lo, hi


def inside_limits(robot, q) -> bool:
    """A fast yes: ``q`` (n,) or (N, n) is inside the limits. False means "look closer" (outside, or odd input).

    About a microsecond for one configuration (plain Python on the values), one vectorised
    comparison for a batch.
    """
    lo, hi, lo_arr, hi_arr = robot._cached("padded_limits", _limit_lists)
    if isinstance(q, np.ndarray):
        if q.ndim != 1:
            if q.ndim != 2 or q.shape[1] != len(lo):
                return False
            with np.errstate(invalid="ignore"):
                return bool(((q >= lo_arr) & (q <= hi_arr)).all())
        q = q.tolist()
    elif not isinstance(q, (list, tuple)):
        return False
    if len(q) != len(lo):
        return False
    try:
        for x, a, b in zip(q, lo, hi):
            if not a <= x <= b:
                return False
    except TypeError:
        return False
    return True


def checked(function):
    """``function(robot, q, ...)`` as a ``Robot`` method that first checks every ``q`` against the limits.

    For the methods that are not one kernel call (the analyses, velocity): the kernels report ``q``
    outside the limits themselves, but these call them from inside kinedyn, which is not warned about.
    Calls from inside kinedyn are not checked here either (its algorithms step outside limits on
    purpose, e.g. a simulation or a search); a configuration name is not checked (it is the robot's own).
    """
    import functools

    @functools.wraps(function)
    def method(self, q, *args, **kwargs):
        if not isinstance(q, str) and not inside_limits(self, q) \
                and not sys._getframe(1).f_globals.get("__name__", "").startswith("kinedyn."):
            warn_outside_limits(self, q, stacklevel=3)
        return function(self, q, *args, **kwargs)

    return method
