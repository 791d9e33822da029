"""Secondary objectives for redundancy resolution: what the self-motion should improve.

A redundant arm (or any arm at a task with a null space) has joint rates
``qd = J^+ twist + N z`` for every ``z``: the self-motions ``N`` (the null
space of ``J``) leave the twist unchanged. The classic gradient projection
(A. Liégeois, "Automatic supervisory control of the configuration and behavior
of multibody mechanisms", *IEEE Trans. SMC* 7(12), 1977; B. Siciliano et al.,
*Robotics: Modelling, Planning and Control*, 2009, sec. 3.5.1) takes ``z``
along the gradient of an objective ``phi(q)`` to increase, projected on the
null space: ``qd = J^+ twist + k (I - J^+ J) grad phi``. Then
``dphi/dt = grad phi . qd_null = k |N^T grad phi|^2 >= 0`` on top of what the
task motion does. The objectives here:

* ``"manipulability"``: Yoshikawa's ``w = sqrt(det(J J^T))`` of the task rows
  (Siciliano eq. 3.56), gradient from the kinematic Hessian;
* ``"limits"``: the distance from the joint limits, Siciliano eq. 3.55 (after
  Liégeois), ``phi(q) = -1/(2 n) sum_i ((q_i - qbar_i) / (qmax_i - qmin_i))^2``
  over the ``n`` joints with finite limits, ``qbar`` the middle of the range:
  0 at mid-range, ``-1/8`` with every joint at a limit;
* a function ``f(q) -> grad phi`` (n,) of the user's own objective, e.g. a
  posture ``lambda q: q_ref - q`` (``phi = -|q - q_ref|^2 / 2``).
"""

from __future__ import annotations

import numpy as np

from .._validate import as_q
from ..errors import ArgumentError
from .manipulability import manipulability_gradient

#: The named secondary objectives.
OBJECTIVES = ("manipulability", "limits")


def _limited(robot):
    lo, hi = robot.qlim
    finite = np.isfinite(lo) & np.isfinite(hi) & (hi > lo)
    return lo, hi, finite


def joint_limit_measure(robot, q) -> np.ndarray:
    """Distance from the joint limits, ``phi(q) = -1/(2 n) sum ((q_i - qbar_i) / (qmax_i - qmin_i))^2``.

    Siciliano et al., *Robotics: Modelling, Planning and Control*, 2009, eq. 3.55
    (Liégeois' criterion): 0 with every joint at mid-range, ``-1/8`` with every
    joint at a limit; larger is farther from the limits. Joints without finite
    limits are left out (``n`` counts the others).

    Parameters
    ----------
    robot : Robot
    q : array_like, shape (n,) or (N, n), or str

    Returns
    -------
    float or ndarray (N,)

    Raises
    ------
    ArgumentError
        When no joint has finite limits.

    >>> import kinedyn as kd
    >>> panda = kd.load("panda")
    >>> lo, hi = panda.qlim
    >>> float(joint_limit_measure(panda, (lo + hi) / 2)), float(joint_limit_measure(panda, hi))
    (0.0, -0.125)
    """
    Q, batched = as_q(robot, q)
    lo, hi, finite = _limited(robot)
    if not finite.any():
        raise ArgumentError(f"{robot.name} has no joint with finite limits: no distance from the limits")
    mid, span = (lo[finite] + hi[finite]) / 2, hi[finite] - lo[finite]
    phi = -np.sum(((Q[:, finite] - mid) / span) ** 2, axis=1) / (2 * finite.sum())
    return phi if batched else float(phi[0])


def joint_limit_gradient(robot, Q: np.ndarray) -> np.ndarray:
    """``d phi / dq`` of :func:`joint_limit_measure` for a batch (N, n): ``-(q_i - qbar_i) / (n span_i^2)``."""
    lo, hi, finite = _limited(robot)
    if not finite.any():
        raise ArgumentError(f"secondary: 'limits': {robot.name} has no joint with finite limits")
    out = np.zeros(Q.shape)
    mid, span = (lo[finite] + hi[finite]) / 2, hi[finite] - lo[finite]
    out[:, finite] = -(Q[:, finite] - mid) / (finite.sum() * span ** 2)
    return out


def secondary_name(secondary) -> str | None:
    """The objective's name in results: ``"manipulability"``, ``"limits"``, ``"function"``, or ``None``."""
    if secondary is None:
        return None
    if callable(secondary):
        return "function"
    if isinstance(secondary, str) and secondary in OBJECTIVES:
        return secondary
    raise ArgumentError(f"secondary: expected 'manipulability', 'limits' or a function of q returning the"
                        f" gradient of an objective (n,), got {secondary!r}")


def check_gain(gain) -> float:
    try:
        k = float(gain)
    except (TypeError, ValueError):
        raise ArgumentError(f"secondary_gain: expected a finite number, got {gain!r}") from None
    if not np.isfinite(k):
        raise ArgumentError(f"secondary_gain: expected a finite number, got {gain!r}")
    return k


def secondary_gradient(robot, Q: np.ndarray, secondary, rows, link, point) -> np.ndarray:
    """``grad phi`` (N, n) of the secondary objective at each configuration of ``Q`` (N, n)."""
    name = secondary_name(secondary)
    if name == "manipulability":
        import warnings

        from ..errors import SingularityWarning

        with warnings.catch_warnings():  # at w = 0 the one-sided slope is what leaves the singularity
            warnings.simplefilter("ignore", SingularityWarning)
            return manipulability_gradient(robot, Q if len(Q) > 1 else Q[0], rows, link, point).reshape(Q.shape)
    if name == "limits":
        return joint_limit_gradient(robot, Q)
    out = np.empty(Q.shape)
    for i, q in enumerate(Q):
        try:
            g = np.asarray(secondary(q.copy()), dtype=float)
        except (TypeError, ValueError) as err:
            raise ArgumentError(f"secondary: the function failed on q = {q.tolist()}: {err}") from None
        if g.shape != (robot.n,):
            raise ArgumentError(f"secondary: the function must return the gradient, shape ({robot.n},),"
                                f" got shape {g.shape}")
        if not np.isfinite(g).all():
            raise ArgumentError(f"secondary: the function returned non-finite values {g.tolist()}"
                                f" at q = {q.tolist()}")
        out[i] = g
    return out


def null_space_step(N: np.ndarray, z: np.ndarray, W: np.ndarray | None) -> np.ndarray:
    """The self-motion nearest ``W^-1 z``: ``N (N^T W N)^-1 N^T z`` (``W = I``: ``N N^T z``).

    ``N`` (k, d) orthonormal null-space columns; ``W`` (k, k) the joint weighting or ``None``.
    """
    if N.shape[1] == 0:
        return np.zeros(N.shape[0])
    y = N.T @ z
    if W is not None:
        y = np.linalg.solve(N.T @ W @ N, y)
    return N @ y
