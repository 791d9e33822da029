"""The operational-space (task-space) inertia ``Lambda(q) = (J M^-1 J^T)^-1``.

O. Khatib, "A unified approach for motion and force control of robot
manipulators: the operational space formulation", *IEEE J. Robotics and
Automation* 3(1), 1987: the inertia the end effector shows along the task
directions, ``F = Lambda(q) a`` for a task acceleration ``a`` (ignoring the
velocity terms), the kinetic energy ``twist^T Lambda twist / 2`` of the motion
of least kinetic energy that produces ``twist``. For a square invertible ``J``
it is ``J^-T M J^-1``.

**How.** With the Cholesky factor ``M = L L^T`` (``M`` from
:func:`kinedyn.dynamics.inertia`, rotor inertia included) and the task
Jacobian ``J`` (selected rows), ``A = J L^-T`` has ``A A^T = J M^-1 J^T``, so
with the SVD ``A = U S V^T``, ``Lambda = U S^-2 U^T``: the rank decision is the
one every analysis makes (:mod:`kinedyn.analysis.rank`, ``s_i > tol s_1`` on the
inertia-weighted Jacobian ``A``).

**At a singularity** ``J M^-1 J^T`` is singular: the end effector has no
inertia along a direction it cannot move in (an infinite one, in the limit).
kinedyn raises :class:`~kinedyn.errors.SingularityError` naming the
configuration and the lost task directions instead of returning a huge matrix,
and warns (:class:`~kinedyn.errors.SingularityWarning`) when the task is
regular but ill-conditioned (``s_1 / s_m`` of ``A`` above
:data:`TASK_INERTIA_WARN_CONDITION`, i.e. ``Lambda``'s condition number above its
square). Choose task ``rows`` the arm can produce (``"xy"`` for a planar arm).
A robot whose ``M(q)`` is not positive definite (massless links without rotor
inertia) raises the same error.
"""

from __future__ import annotations

import warnings

import numpy as np

from ..dynamics import inertia
from ..errors import SingularityError, SingularityWarning
from .rank import check_tol
from .rows import describe_direction
from .task import task_jacobian

#: Above this ratio ``s_1 / s_m`` of the inertia-weighted Jacobian the task inertia warns.
TASK_INERTIA_WARN_CONDITION = 1e6


def _cholesky(robot, M: np.ndarray, batched: bool) -> np.ndarray:
    try:
        return np.linalg.cholesky(M)
    except np.linalg.LinAlgError:
        bad = [i for i in range(len(M)) if np.linalg.eigvalsh(M[i]).min() <= 0.0]
        at = f" at configuration {bad[0]} of the batch" if batched and bad else ""
        raise SingularityError(f"task_inertia: M(q) of {robot.name} is not positive definite{at}: a joint moves"
                               " no mass and has no rotor inertia, so there is no task inertia") from None


def task_inertia(robot, q, rows=None, link=None, point=None, tol=None) -> np.ndarray:
    """The operational-space inertia ``Lambda(q) = (J M^-1 J^T)^-1`` of a task (Khatib 1987).

    The inertia the tool (or ``link``, or a ``point`` on it) presents along the
    task directions: the force ``Lambda a`` accelerates it by ``a`` when the
    velocity terms vanish. For a redundant arm it is the inertia of the motion
    of least kinetic energy; with fewer joints than rows choose ``rows`` the arm
    can move in. For a ``link`` before the tool, the joints after it do not move
    it but stay free (their links' inertia couples in through ``M^-1``); lock them
    first (:func:`kinedyn.model.lock`) for the inertia with them held.

    Parameters
    ----------
    robot : Robot
    q : array_like, shape (n,) or (N, n), or str
    rows : str or sequence of int, optional
        Task rows (e.g. ``"xy"``, ``"v"``), default all six ``[v; w]``, base frame.
    link, point : optional
        As for :func:`kinedyn.kinematics.jacobian`; default the tool.
    tol : float, optional
        Relative rank tolerance (default :data:`~kinedyn.analysis.rank.RANK_TOL`).

    Returns
    -------
    ndarray, shape (m, m) or (N, m, m)
        Symmetric positive definite; units kg (linear rows), kg m² (angular rows), kg m (mixed).

    Raises
    ------
    SingularityError
        When ``J M^-1 J^T`` is singular at a configuration (the message names it and the lost
        directions), or ``M(q)`` is not positive definite.

    Warns
    -----
    SingularityWarning
        When the task is regular but within a factor :data:`TASK_INERTIA_WARN_CONDITION` of singular.

    Examples
    --------
    The two-link arm (1 kg, 1 m rods) at a right angle: its tip is lighter
    across the outer link (x) than along it (y), where it drags the whole arm:

    >>> import kinedyn as kd
    >>> arm = kd.load("planar2r")
    >>> arm.task_inertia([0.0, 1.5707963267948966], rows="xy").round(4) + 0.0
    array([[0.3333, 0.    ],
           [0.    , 1.3333]])
    """
    tol = check_tol(tol)
    task = task_jacobian(robot, q, link, point, "base", rows)
    M = inertia(robot, task.Q if task.batched else task.Q[0]).reshape(len(task.Q), robot.n, robot.n)
    L = _cholesky(robot, M, task.batched)
    J = np.zeros(task.J.shape[:2] + (robot.n,))       # joints after the link do not move it, but they are free:
    J[:, :, :task.kc] = task.J                        # their inertia couples in through M^-1
    A = np.swapaxes(np.linalg.solve(L, np.swapaxes(J, 1, 2)), 1, 2)   # J L^-T
    U, s, _ = np.linalg.svd(A, full_matrices=True)
    m = task.J.shape[1]
    for i in range(len(A)):
        si = s[i]
        rank = int(np.count_nonzero(si > tol * si[0])) if si.size and si[0] > 0 else 0
        if rank < m:
            at = f" at configuration {i} of the batch" if task.batched else ""
            lost = "; ".join(describe_direction(u, task.rows) for u in U[i][:, rank:].T)
            raise SingularityError(f"task_inertia: J M^-1 J^T is singular{at} (rank {rank} of {m} task rows):"
                                   f" the {task.link_name(robot)} cannot have {lost} here, so it has no"
                                   " (finite) inertia along it; choose rows it can move in")
        if si[0] > TASK_INERTIA_WARN_CONDITION * si[-1]:
            at = f" at configuration {i} of the batch" if task.batched else ""
            warnings.warn(f"task_inertia: near a singularity{at}: the inertia along"
                          f" {describe_direction(U[i][:, -1], task.rows)} is {(si[0] / si[-1]) ** 2:.3g} times"
                          " the smallest", SingularityWarning, stacklevel=2)
    Ur = U[:, :, :m]
    out = np.einsum("nij,nj,nkj->nik", Ur, 1.0 / s[:, :m] ** 2, Ur)
    out = 0.5 * (out + np.swapaxes(out, 1, 2))
    return out if task.batched else out[0]
