"""``random_q``: configurations drawn uniformly inside the joint limits."""

from __future__ import annotations

import numbers

import numpy as np

from .. import _budget
from ..errors import ArgumentError
from .joint import ANGULAR

#: The range of an unlimited revolute joint: ``[-UNLIMITED_REVOLUTE, UNLIMITED_REVOLUTE]`` rad (one full turn).
UNLIMITED_REVOLUTE = np.pi


def random_q(robot, N=None, seed=None, prismatic_range=None) -> np.ndarray:
    """Joint configurations drawn uniformly inside the joint limits.

    Parameters
    ----------
    robot : RobotModel
    N : int, optional
        How many; ``None`` gives one configuration of shape ``(n,)``.
    seed : int or numpy.random.Generator, optional
        Seed (or generator) of the draw; the same seed gives the same configurations.
    prismatic_range : float, optional
        For prismatic joints without limits: draw from ``[-r, r]`` metres.
        Without it such a joint is an error (there is no natural length scale).

    Returns
    -------
    ndarray, shape (n,) or (N, n)
        A revolute or helical joint without limits is drawn from ``[-pi, pi]``
        (:data:`UNLIMITED_REVOLUTE`): every angle once (for a helical joint,
        one turn of its screw).

    Raises
    ------
    ArgumentError
        An unlimited prismatic joint without ``prismatic_range``; a bad ``N`` or range.

    >>> import kinedyn as kd
    >>> Q = kd.load("puma560").random_q(1000, seed=0)
    >>> Q.shape, bool((Q >= kd.load("puma560").qlim[0]).all() and (Q <= kd.load("puma560").qlim[1]).all())
    ((1000, 6), True)
    """
    lo, hi = (np.array(v, dtype=float) for v in robot.qlim)
    revolute = np.array([t in ANGULAR for t in robot.joint_types])   # helical joints too: q is an angle
    free_r = revolute & ~(np.isfinite(lo) & np.isfinite(hi))
    lo[free_r & ~np.isfinite(lo)] = -UNLIMITED_REVOLUTE
    hi[free_r & ~np.isfinite(hi)] = UNLIMITED_REVOLUTE
    free_p = ~revolute & ~(np.isfinite(lo) & np.isfinite(hi))
    if free_p.any():
        names = ", ".join(robot.joint_names[i] for i in np.flatnonzero(free_p))
        if prismatic_range is None:
            raise ArgumentError(f"prismatic_range: prismatic joint(s) {names} of {robot.name} have no limits;"
                                " give prismatic_range=r (metres) to draw them from [-r, r]")
        if (isinstance(prismatic_range, bool) or not isinstance(prismatic_range, numbers.Real)
                or not 0.0 < float(prismatic_range) < np.inf):
            raise ArgumentError(f"prismatic_range: expected a finite number > 0 (metres), got {prismatic_range!r}")
        r = float(prismatic_range)
        lo[free_p & ~np.isfinite(lo)] = -r
        hi[free_p & ~np.isfinite(hi)] = r
        lo, hi = np.minimum(lo, hi), np.maximum(lo, hi)
    if N is None:
        count, shape = 1, (robot.n,)
    else:
        count = _budget.count(N, "N", "samples", low=0)
        _budget.memory(8.0 * count * robot.n, "N", "the configurations")
        shape = (count, robot.n)
    if seed is not None and not isinstance(seed, np.random.Generator) and (
            isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0):
        raise ArgumentError(f"seed: expected a non-negative integer or a numpy Generator, got {seed!r}")
    rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
    return rng.uniform(lo, hi, size=(count, robot.n)).reshape(shape)
