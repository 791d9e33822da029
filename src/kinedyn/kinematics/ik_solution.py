"""The result of the numerical inverse kinematics: :class:`IKSolution`."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._kernels.abi import AT_LIMIT, CONVERGED, MAX_ITER, OUT_OF_REACH, STALLED  # the kernel's outcomes

__all__ = ["IKSolution", "CONVERGED", "MAX_ITER", "STALLED", "AT_LIMIT", "OUT_OF_REACH"]



@dataclass(frozen=True, eq=False, repr=False)
class IKSolution:
    """Result of :func:`ik`: the joint values and how well they reach the target.

    For a batch of N targets every field is stacked: ``q`` (N, n),
    ``success`` (N,), ``residual`` (N, 2), ... and ``reason`` a tuple of N
    texts; ``sol[j]`` is the solution of target ``j``.

    Attributes
    ----------
    q : ndarray, shape (n,) or (N, n)
        The solution, or the closest configuration found (inside the joint
        limits when ``joint_limits=True``).
    success : bool or ndarray of bool
        True only if ``fk(q)`` reaches the target within both tolerances.
    residual : ndarray, shape (2,) or (N, 2)
        Position error (m) and orientation error (rad) of ``fk(q)``, over
        the components in ``mask``.
    iterations, restarts : int or ndarray of int
        Iterations over all runs, and the restarts used.
    reason : str or tuple of str
        ``"converged"``, or why not: ``"target out of reach: ..."``,
        ``"stalled at a joint limit ..."``, ``"max iterations ..."``, ...
    status : int or ndarray of int
        The reason as a code: 0 converged, 1 max iterations, 2 stalled,
        3 stalled at a joint limit, 4 out of reach.
    mask : str
        The task components solved for, e.g. ``"xyz wxyz"`` or ``"xy wz"``.
    secondary : SecondaryResult or None
        With ``posture=`` or ``objective=``: the secondary objective before
        and after the null-space phase, its iterations and why it stopped
        (see :mod:`kinedyn.kinematics.ik_secondary`); otherwise ``None``.
    """

    q: np.ndarray
    success: object
    residual: np.ndarray
    iterations: object
    restarts: object
    reason: object
    status: object
    mask: str
    secondary: object = None

    @classmethod
    def converged(cls, q, residual, iterations: int, restarts: int, mask: str) -> "IKSolution":
        """A single converged solution, built without the frozen dataclass's field-by-field ``__init__``.

        The same object as ``IKSolution(q, True, residual, iterations, restarts, "converged", 0, mask)``,
        at a third of the cost (a solve from Python takes a few microseconds in all).
        """
        sol = object.__new__(cls)
        d = sol.__dict__
        d["q"], d["success"], d["residual"], d["iterations"], d["restarts"] = q, True, residual, iterations, restarts
        d["reason"], d["status"], d["mask"], d["secondary"] = "converged", CONVERGED, mask, None
        return sol

    @property
    def position_error(self):
        """Position error of ``fk(q)``, m."""
        return self.residual[..., 0]

    @property
    def orientation_error(self):
        """Orientation error (rotation angle) of ``fk(q)``, rad."""
        return self.residual[..., 1]

    @property
    def batched(self) -> bool:
        return self.q.ndim == 2

    def __len__(self) -> int:
        if not self.batched:
            raise TypeError("a single IKSolution has no len(); batched solutions do")
        return len(self.q)

    def __getitem__(self, j) -> "IKSolution":
        """The solution of target ``j`` of a batch."""
        if not self.batched:
            raise TypeError("a single IKSolution cannot be indexed; batched solutions can")
        sec = self.secondary
        if sec is not None:
            sec = type(sec)(sec.objective, float(sec.before[j]), float(sec.after[j]), int(sec.iterations[j]),
                            sec.reason[j])
        return IKSolution(self.q[j], bool(self.success[j]), self.residual[j], int(self.iterations[j]),
                          int(self.restarts[j]), self.reason[j], int(self.status[j]), self.mask, sec)

    def __repr__(self) -> str:
        if self.batched:
            ok = int(np.sum(self.success))
            return (f"IKSolution(batch of {len(self.q)}: {ok} succeeded, {len(self.q) - ok} failed;"
                    f" mean iterations {np.mean(self.iterations):.1f}, mask {self.mask!r})")
        q = np.array2string(self.q, precision=6, separator=", ", suppress_small=True)
        sec = "" if self.secondary is None else (
            f"; {self.secondary.objective} {self.secondary.before:.6g} -> {self.secondary.after:.6g}"
            f" in {self.secondary.iterations} null-space steps ({self.secondary.reason})")
        return (f"IKSolution(success={self.success}, q={q}, position error {self.residual[0]:.3g} m,"
                f" orientation error {self.residual[1]:.3g} rad, {self.iterations} iterations,"
                f" {self.restarts} restarts: {self.reason}{sec})")

    def to_dict(self) -> dict:
        success = self.success.tolist() if self.batched else self.success
        status = self.status.tolist() if self.batched else self.status
        return {"q": self.q, "success": success, "position_error": self.position_error,
                "orientation_error": self.orientation_error, "iterations": self.iterations,
                "restarts": self.restarts, "reason": list(self.reason) if self.batched else self.reason,
                "status": status, "mask": self.mask,
                "secondary": None if self.secondary is None else self.secondary.to_dict()}
