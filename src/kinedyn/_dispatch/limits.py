"""Joint values against the joint limits: the padded limits the kernels compare with, and the warning's sentence.

The kernels compare ``q`` with the limits compiled into the model (columns ``QMIN``, ``QMAX`` of ``kin``:
:func:`padded_limits`) after computing the result, and report ``OUTSIDE_LIMITS``; the dispatch then
returns the result and warns (:func:`warn_user`), so the check costs nothing when ``q`` is inside.
The sentence names the joint, its value and its limits (:func:`limit_message`). Calls from inside kinedyn
are not warned about (its algorithms step outside the limits on purpose: a simulation, a search), nor is a
configuration name (it is the robot's own). This module sits below ``model/`` (the dispatch uses it);
:mod:`kinedyn.model.limits` re-exports it.
"""

from __future__ import annotations

import sys
import warnings

import numpy as np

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
    revolute = joint.type == "R"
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
    warn_outside_limits(robot, q, stacklevel=depth + 3)
