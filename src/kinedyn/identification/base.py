"""Base parameters: the combinations of the dynamic parameters that the joint torques determine.

Some columns of the regressor ``Y`` are zero for every motion (a parameter
without effect, e.g. the mass of the first link of an arm whose first axis
is vertical) and others are fixed linear combinations of the rest (the mass
of link ``j + 1`` acts like a point mass on link ``j``), so only
``rank(Y)`` combinations of ``pi`` — the base parameters ``pi_b`` — can be
identified (Gautier & Khalil, "Direct calculation of minimum set of inertial
parameters of serial robots", IEEE Trans. Robotics and Automation 6(3),
1990; the numerical route of M. Gautier, "Numerical calculation of the base
inertial parameters of robots", J. Robotic Systems 8(4), 1991, pp. 485-506).

Numerically: stack ``Y`` at random samples ``(q, qd, qdd)`` into ``W``
(``N n x p``). Its rank is read from a QR factorisation with column
pivoting: ``|R_kk| > tol |R_00|`` (``tol = 1e-8`` by default; exact
dependencies leave ``|R_kk|`` at round-off, ~1e-14). The independent
columns are then chosen greedily in a preferred order — joint 1 to ``n``,
within a joint ``I_zz, I_xx, I_yy, I_xy, I_xz, I_yz, mc_x, mc_y, mc_z, m,
Fv, Fc_pos, Fc_neg, Ia`` — so that, as in Khalil's regrouping rules, a
base parameter reads "``I_zz1 + I_yy2 + 0.1866 m2 + ... + Ia1``". Each
dependent column is ``W_d = W_i beta``, so ``Y pi = Y_i (pi_i + beta pi_d)
= Y_b pi_b`` with ``pi_b = K pi``, ``K = [1 beta]`` (columns reordered).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..dynamics import dynamic_parameters, parameter_names, regressor
from ..dynamics.regressor import PARAMS_PER_JOINT
from ..errors import ArgumentError, ModelError
from .._validate import as_int

__all__ = ["BaseParameters", "base_parameters", "DEFAULT_TOL", "sample_motion"]

#: Rank tolerance, relative to the largest pivot of the stacked regressor.
DEFAULT_TOL = 1e-8
#: Preferred order of the kinds of parameter when choosing the independent columns (indices into
#: :data:`kinedyn.dynamics.regressor.PARAMETER_KINDS`).
PREFERENCE = (9, 4, 7, 5, 6, 8, 1, 2, 3, 0, 11, 12, 13, 10)


def sample_motion(robot, count: int, rng) -> tuple:
    """Random ``(Q, QD, QDD)`` of ``count`` rows: ``q`` uniform in the limits (``[-pi, pi]`` where unlimited)."""
    lo, hi = robot.qlim
    lo = np.where(np.isfinite(lo), lo, -np.pi)
    hi = np.where(np.isfinite(hi), hi, np.pi)
    Q = rng.uniform(lo, hi, size=(count, robot.n))
    return Q, rng.normal(size=(count, robot.n)), rng.normal(size=(count, robot.n))


def _fmt(c: float) -> str:
    return f"{c:.4g}"


def _combination(names, kept: int, deps, betas) -> str:
    text = names[kept]
    for d, b in zip(deps, betas):
        if b == 0.0:
            continue
        sign = "-" if b < 0 else "+"
        mag = abs(b)
        term = names[d] if abs(mag - 1.0) < 1e-9 else f"{_fmt(mag)} {names[d]}"
        text += f" {sign} {term}"
    return text


@dataclass(frozen=True, eq=False)
class BaseParameters:
    """The identifiable combinations ``pi_b = K pi`` of a robot's dynamic parameters.

    Attributes
    ----------
    robot : Robot
    K : ndarray, shape (b, p)
        The map from the full parameters (:func:`~kinedyn.dynamics.dynamic_parameters`) to the base ones.
    independent : ndarray of int, shape (b,)
        The columns of ``Y`` kept: ``Y_b = Y[..., independent]`` and ``K[:, independent] = 1``.
    names : tuple of str
        Each base parameter as a readable combination, e.g. ``"I_zz1 + I_yy2 + 0.1866 m2 + Ia1"``.
    unidentifiable : tuple of str
        Parameters with no effect on the torques at all (their column of ``Y`` is zero).
    tol : float
        The rank tolerance used (relative to the largest pivot).
    samples : int
        Random samples stacked to find the rank.
    friction : bool
        Whether the friction columns were included.
    """

    robot: object = field(repr=False)
    K: np.ndarray = field(repr=False)
    independent: np.ndarray = field(repr=False)
    names: tuple = field(repr=False)
    unidentifiable: tuple = field(repr=False)
    tol: float
    samples: int
    friction: bool

    @property
    def count(self) -> int:
        """Number of base parameters ``b``."""
        return len(self.independent)

    def of(self, pi=None) -> np.ndarray:
        """``pi_b = K pi`` for full parameters ``pi`` (p,) (default: the robot's own)."""
        return self.K @ (dynamic_parameters(self.robot) if pi is None else np.asarray(pi, dtype=float))

    def regressor(self, q, qd, qdd, gravity=None) -> np.ndarray:
        """The base regressor ``Y_b`` (n, b) or (N, n, b): ``Y_b @ pi_b == Y @ pi``."""
        return regressor(self.robot, q, qd, qdd, gravity=gravity, friction=self.friction)[..., self.independent]

    def full(self, pi_b, prior=None) -> np.ndarray:
        """Full parameters ``pi`` with ``K pi = pi_b``: the dependent ones as in ``prior`` (default: the robot's).

        The parameters the torques do not see stay at their prior values; the
        independent ones absorb the rest: ``pi_i = pi_b - beta pi_d``.
        """
        prior = dynamic_parameters(self.robot) if prior is None else np.asarray(prior, dtype=float)
        pi = prior.copy()
        pi[self.independent] = 0.0
        pi[self.independent] = np.asarray(pi_b, dtype=float) - self.K @ pi
        return pi

    def __repr__(self) -> str:
        lines = [f"BaseParameters({self.robot.name!r}: {self.count} of {self.K.shape[1]} parameters identifiable,"
                 f" rank tolerance {self.tol:g}, {self.samples} random samples)"]
        lines += [f"  {i + 1:3d}  {name}" for i, name in enumerate(self.names)]
        return "\n".join(lines)

    def to_dict(self) -> dict:
        return {"robot": self.robot.name, "count": self.count, "parameters": self.K.shape[1],
                "names": list(self.names), "independent": self.independent.tolist(), "K": self.K.tolist(),
                "unidentifiable": list(self.unidentifiable), "tol": self.tol, "samples": self.samples,
                "friction": self.friction}


def base_parameters(robot, samples: int = 100, seed: int = 0, tol: float = DEFAULT_TOL,
                    friction: bool = True) -> BaseParameters:
    """The base parameters of ``robot``: which combinations of ``pi`` the joint torques determine.

    Parameters
    ----------
    robot : Robot
    samples : int
        Random configurations, rates and accelerations to stack (``samples * n`` rows, at least ``p``).
    seed : int
        Seed of the samples (the result does not depend on it, up to ``tol``).
    tol : float
        Rank tolerance: a pivot ``|R_kk| <= tol |R_00|`` of the pivoted QR counts as zero.
    friction : bool
        Include the friction columns (as :func:`~kinedyn.dynamics.regressor`).

    Returns
    -------
    BaseParameters

    Examples
    --------
    The planar two-link arm in a vertical plane (derivation in ``tests/test_identification_base.py``):

    >>> import kinedyn as kd
    >>> from kinedyn.identification import base_parameters
    >>> base = base_parameters(kd.load("planar2r"))
    >>> base.count                     # 3 inertial per link, the rotor of joint 2, 3 friction per joint
    13
    >>> base.names[2]                  # about the elbow (frame 1), moved to the shoulder axis (a1 = 1 m)
    'I_zz1 - m1 + Ia1 - m2'
    """
    samples = as_int(samples, "samples", low=1)
    if not (isinstance(tol, (int, float)) and 0 < tol < 1):
        raise ArgumentError(f"tol: expected a rank tolerance between 0 and 1, got {tol!r}")
    if not robot.has_dynamics:
        raise ModelError(f"{robot.name}: has no link masses; there are no dynamic parameters to identify")
    p = PARAMS_PER_JOINT * robot.n
    count = max(samples, int(np.ceil(2 * p / robot.n)))
    Q, QD, QDD = sample_motion(robot, count, np.random.default_rng(seed))
    W = regressor(robot, Q, QD, QDD, friction=friction).reshape(-1, p)
    W = W / max(1.0, float(np.abs(W).max()))
    from scipy.linalg import qr

    R = qr(W, mode="r", pivoting=True)[0]
    diag = np.abs(np.diag(R))
    rank = int(np.sum(diag > tol * diag[0]))
    order = [PARAMS_PER_JOINT * i + k for i in range(robot.n) for k in PREFERENCE]
    kept, basis = [], np.zeros((W.shape[0], 0))
    threshold = tol * diag[0]
    for c in order:
        col = W[:, c]
        for _ in range(2):   # Gram-Schmidt, twice for orthogonality
            col = col - basis @ (basis.T @ col)
        norm = np.linalg.norm(col)
        if norm > threshold:
            kept.append(c)
            basis = np.column_stack([basis, col / norm])
    if len(kept) != rank:
        raise ModelError(f"{robot.name}: the rank of the regressor is ill-defined at tol = {tol:g}"
                         f" ({rank} by pivoted QR, {len(kept)} by the greedy choice); try another tol")
    kept = np.array(sorted(kept))
    dep = np.setdiff1d(np.arange(p), kept)
    beta = np.linalg.lstsq(W[:, kept], W[:, dep], rcond=None)[0]
    beta[np.abs(beta) < 1e-9 * max(1.0, float(np.abs(beta).max(initial=0.0)))] = 0.0
    K = np.zeros((rank, p))
    K[np.arange(rank), kept] = 1.0
    K[:, dep] = beta
    names_all = parameter_names(robot)
    names = tuple(_combination(names_all, k, dep, beta[r]) for r, k in enumerate(kept))
    zero = tuple(names_all[d] for d in dep if not np.any(beta[:, list(dep).index(d)]))
    for arr in (K, kept):
        arr.setflags(write=False)
    return BaseParameters(robot=robot, K=K, independent=kept, names=names, unidentifiable=zero, tol=float(tol),
                          samples=count, friction=bool(friction))
