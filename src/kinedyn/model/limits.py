"""Joint values against the joint limits: one vectorised check, a warning that names the joint and the limit.

The check runs once per call of a ``Robot`` method (and once per ``--q`` on the
command line), over the whole batch at once; the free functions and the
kernels never pay for it, nor does a single configuration passed as a 1-D
numpy array to a method that is one kernel call (fk, jacobian, rnea, ...: see
:func:`checked`). The analyses (singularity, solve_velocity, statics) check every ``q``.
"""

from __future__ import annotations

import sys
import warnings

import numpy as np

from .joint import ANGULAR

#: Values within this fraction of the joint's range (at least 1e-9 rad or m) of a limit count as inside:
#: a limit written back and read again, a solver's last bit.
MARGIN = 1e-9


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
    lo, hi = robot.qlim
    pad = MARGIN * np.maximum(1.0, np.where(np.isfinite(hi - lo), hi - lo, 0.0))
    bad = (Q < lo - pad) | (Q > hi + pad)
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


#: Per robot (by identity, the last few robots used): its padded limits as lists and arrays.
_LIMITS: dict = {}


def _padded_limits(robot):
    entry = _LIMITS.get(id(robot))
    if entry is None or entry[0] is not robot:
        lo, hi = robot.qlim
        pad = MARGIN * np.maximum(1.0, np.where(np.isfinite(hi - lo), hi - lo, 0.0))
        lo, hi = lo - pad, hi + pad
        if len(_LIMITS) >= 64:
            _LIMITS.clear()
        entry = _LIMITS[id(robot)] = (robot, lo.tolist(), hi.tolist(), lo, hi)
    return entry


def inside_limits(robot, q) -> bool:
    """A fast yes: ``q`` (n,) or (N, n) is inside the limits. False means "look closer" (outside, or odd input).

    About a microsecond for one configuration (plain Python on the values), one vectorised
    comparison for a batch.
    """
    _, lo, hi, lo_arr, hi_arr = _padded_limits(robot)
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


def checked(function, every: bool = False):
    """``function(robot, q, ...)`` as a ``Robot`` method that first checks ``q`` against the limits.

    Calls from inside kinedyn are not checked (its algorithms step outside limits on purpose,
    e.g. a simulation or a search); a configuration name is not checked (it is the robot's own).
    ``every=False`` (the methods over one kernel call: fk, jacobian, rnea, ...): a single
    configuration given as a 1-D numpy array is not checked either, so that a call in a loop
    costs what its kernel costs (the plain-Python check is about 1 µs, as much as the kernel);
    lists, tuples and batches are checked. ``every=True`` (the analyses): every ``q`` is.
    """
    import functools

    ndarray = np.ndarray

    @functools.wraps(function)
    def method(self, q, *args, **kwargs):
        if (every or q.__class__ is not ndarray or q.ndim != 1) and not isinstance(q, str) \
                and not inside_limits(self, q) \
                and not sys._getframe(1).f_globals.get("__name__", "").startswith("kinedyn."):
            warn_outside_limits(self, q, stacklevel=3)
        return function(self, q, *args, **kwargs)

    return method
