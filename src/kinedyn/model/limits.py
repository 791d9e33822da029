"""Joint values against the joint limits: a warning that names the joint and the limit.

Every kernel compares ``q`` with the model's padded limits after computing its result, so the functions
and methods that are one kernel call (fk, jacobian, rnea, fdyn, ...) warn for every ``q`` (single, list
or batch) at no cost (the dispatch asks the model to warn: :mod:`kinedyn._dispatch.limits`). The ``Robot`` methods that are
not one kernel call (the analyses: singularity, solve_velocity, statics; velocity) check every ``q`` once
per call over the whole batch (:func:`checked`), and so does the command line, once per ``--q``.
"""

from __future__ import annotations

import sys
import warnings

import numpy as np

from .joint import ANGULAR

#: Values within this fraction of the joint's range (at least 1e-9 rad or m) of a limit count as inside:
#: a limit written back and read again, a solver's last bit.
MARGIN = 1e-9


def padded_limits(lo, hi):
    """``(lo - pad, hi + pad)`` with ``pad = MARGIN * max(1, hi - lo)`` (``MARGIN`` for an unlimited joint).

    What the kernels compare ``q`` with; an infinite limit stays infinite.

    >>> lo, hi = padded_limits(np.array([-1.0, -np.inf]), np.array([1.0, np.inf]))
    >>> print(f"{hi[0] - 1.0:.1e}", hi[1])        # 1e-9 of the range [-1, 1]; no limit stays none
    2.0e-09 inf
    """
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    with np.errstate(invalid="ignore"):  # inf - inf for an unlimited joint
        span = hi - lo
    pad = MARGIN * np.maximum(1.0, np.where(np.isfinite(span), span, 0.0))
    return lo - pad, hi + pad


def outside_limits(robot, q) -> tuple[int, int, int] | None:
    """``(configurations outside, first such row, its first joint outside)`` for ``q`` (n,) or (N, n), or None.

    Anything that is not an array of ``robot.n`` finite numbers is not checked (None): the
    function called next reports bad input in its own words.

    >>> import kinedyn as kd
    >>> outside_limits(kd.load("puma560"), [0, 90, 0, 0, 0, 0])
    (1, 0, 1)
    """
    try:
        Q = np.asarray(q)
        if Q.dtype.kind not in "fiu":  # booleans, complex, strings, dates: the function refuses them by name
            return None
        Q = np.asarray(Q, dtype=float)
    except (TypeError, ValueError, OverflowError):
        return None
    if Q.ndim not in (1, 2) or Q.shape[-1] != robot.n or Q.size == 0 or not np.isfinite(Q).all():
        return None
    lo, hi = padded_limits(*robot.qlim)
    bad = (Q < lo) | (Q > hi)
    if not bad.any():
        return None
    bad = bad.reshape(-1, robot.n)
    rows = np.flatnonzero(bad.any(axis=1))
    return int(len(rows)), int(rows[0]), int(np.flatnonzero(bad[rows[0]])[0])


def limit_message(robot, q, name: str = "q", deg: bool = False) -> str | None:
    """The sentence of :class:`~kinedyn.errors.JointLimitWarning` for ``q``, or None when every value is inside.

    ``deg``: the values were given in degrees (``--deg``); the message shows them so.

    >>> import kinedyn as kd
    >>> print(limit_message(kd.load("puma560"), [0, 90, 0, 0, 0, 0]))     # doctest: +NORMALIZE_WHITESPACE
    q: joint 2 (shoulder) = 90 rad is outside its limits [-0.7854, 3.927] rad; kinedyn takes radians
    (degrees? np.radians(q), or --deg on the command line)
    """
    found = outside_limits(robot, q)
    if found is None:
        return None
    count, row, j = found
    Q = np.asarray(q, dtype=float).reshape(-1, robot.n)
    joint = robot.joints[j]
    lo, hi = joint.qlim
    revolute = joint.type in ANGULAR   # a helical joint's q is its angle
    value = Q[row, j]
    if deg and revolute:
        shown, limits, unit = np.degrees(value), np.degrees([lo, hi]), "deg"
    else:
        shown, limits, unit = value, np.array([lo, hi]), "rad" if revolute else "m"
    where = f"{name}[{row}]" if Q.shape[0] > 1 else name
    text = (f"{where}: joint {j + 1} ({joint.name}) = {shown:.4g} {unit} is outside its limits"
            f" [{limits[0]:.4g}, {limits[1]:.4g}] {unit}")
    if count > 1:
        text += f" ({count} of {Q.shape[0]} configurations are outside)"
    if revolute and not deg and abs(value) > 2 * np.pi:
        text += "; kinedyn takes radians (degrees? np.radians(q), or --deg on the command line)"
    return text


def warn_outside_limits(robot, q, name: str = "q", deg: bool = False, stacklevel: int = 3) -> bool:
    """Warn (:class:`~kinedyn.errors.JointLimitWarning`) if ``q`` has a value outside its joint's limits.

    Returns whether it warned. The computation goes on with the values given.
    """
    text = limit_message(robot, q, name, deg)
    if text is None:
        return False
    from ..errors import JointLimitWarning

    warnings.warn(text, JointLimitWarning, stacklevel=stacklevel)
    return True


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
