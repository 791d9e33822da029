"""Physical consistency: the pseudo-inertia, its log-Cholesky parametrisation, and the consistent fit.

A link's ten parameters ``[m, h = m c, I_o]`` (about the link-frame origin)
are those of a real body — positive mass and a density that is nowhere
negative, which implies a positive-definite rotational inertia satisfying
the triangle inequalities — exactly when the pseudo-inertia

    J = [[Sigma, h], [h^T, m]],   Sigma = tr(I_o) / 2 * 1 - I_o   (the second moment of the mass)

is positive definite (Wensing, Kim & Slotine, "Linear matrix inequalities
for physically consistent inertial parameter identification", IEEE RA-L
3(1), 2018). C. Rucker and P. M. Wensing, "Smooth parameterization of
rigid-body inertia", IEEE RA-L 7(2), 2022, write every such ``J`` as
``U U^T`` with ``U`` upper triangular,

    U = e^alpha [[e^d1, s12, s13, t1], [0, e^d2, s23, t2], [0, 0, e^d3, t3], [0, 0, 0, 1]],

ten unconstrained numbers ``theta = (alpha, d1, d2, d3, s12, s23, s13, t1,
t2, t3)``, so that a least-squares fit over ``theta`` is physically
consistent by construction. The drive parameters keep to their signs
(``Ia, Fv, Fc_pos >= 0``, ``Fc_neg <= 0``) as ``+-u²``. The problem is
solved with ``scipy.optimize.least_squares`` (Levenberg–Marquardt, analytic
Jacobian): no solver beyond the scipy stack is needed.
"""

from __future__ import annotations

import numpy as np

from ..dynamics.regressor import LINK_PARAMS, PARAMS_PER_JOINT
from ..errors import ConvergenceError

__all__ = ["pseudo_inertia", "link_parameters_from_pseudo", "theta_to_pseudo", "pseudo_to_theta",
           "is_consistent", "consistency_margin", "fit_physical"]


def pseudo_inertia(pi10) -> np.ndarray:
    """The 4 x 4 pseudo-inertia ``J`` of ten link parameters ``[m, h, I_xx, I_xy, I_xz, I_yy, I_yz, I_zz]``.

    >>> J = pseudo_inertia([2.0, 0, 0, 0, 1.0, 0, 0, 1.0, 0, 1.0])
    >>> np.diag(J)                                   # Sigma = tr(I)/2 - I = 0.5 on the diagonal
    array([0.5, 0.5, 0.5, 2. ])
    """
    m, h = pi10[0], np.asarray(pi10[1:4], dtype=float)
    xx, xy, xz, yy, yz, zz = pi10[4:10]
    I = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]], dtype=float)
    J = np.zeros((4, 4))
    J[:3, :3] = 0.5 * np.trace(I) * np.eye(3) - I
    J[:3, 3] = J[3, :3] = h
    J[3, 3] = m
    return J


def link_parameters_from_pseudo(J) -> np.ndarray:
    """The ten link parameters of a pseudo-inertia (inverse of :func:`pseudo_inertia`); ``J`` may be a stack (..., 4, 4)."""
    J = np.asarray(J, dtype=float)
    tr = J[..., 0, 0] + J[..., 1, 1] + J[..., 2, 2]
    return np.stack([J[..., 3, 3], J[..., 0, 3], J[..., 1, 3], J[..., 2, 3], tr - J[..., 0, 0], -J[..., 0, 1],
                     -J[..., 0, 2], tr - J[..., 1, 1], -J[..., 1, 2], tr - J[..., 2, 2]], axis=-1)


def theta_to_pseudo(theta) -> np.ndarray:
    """``J = U U^T`` from the log-Cholesky parameters ``theta`` (10,) (Rucker & Wensing 2022, eq. 11)."""
    alpha, d1, d2, d3, s12, s23, s13, t1, t2, t3 = theta
    U = np.exp(alpha) * np.array([[np.exp(d1), s12, s13, t1], [0.0, np.exp(d2), s23, t2],
                                  [0.0, 0.0, np.exp(d3), t3], [0.0, 0.0, 0.0, 1.0]])
    return U @ U.T


def pseudo_to_theta(J) -> np.ndarray:
    """The log-Cholesky parameters of a positive-definite pseudo-inertia ``J``.

    >>> J = pseudo_inertia([2.0, 0.1, -0.2, 0.3, 1.0, 0.01, 0.02, 1.1, 0.03, 0.9])
    >>> bool(np.allclose(theta_to_pseudo(pseudo_to_theta(J)), J))
    True
    """
    P = np.eye(4)[::-1]
    L = np.linalg.cholesky(P @ J @ P)        # J = (P L P)(P L P)^T with P L P upper triangular
    U = P @ L @ P
    e = U[3, 3]
    V = U / e
    return np.array([np.log(e), np.log(V[0, 0]), np.log(V[1, 1]), np.log(V[2, 2]), V[0, 1], V[1, 2], V[0, 2],
                     V[0, 3], V[1, 3], V[2, 3]])


def consistency_margin(pi10) -> float:
    """Smallest eigenvalue of the pseudo-inertia relative to its largest: > 0 for a real body."""
    ev = np.linalg.eigvalsh(pseudo_inertia(pi10))
    return float(ev[0] / max(abs(ev[-1]), 1e-300))


def is_consistent(pi, tol: float = 0.0) -> bool:
    """Whether every link of the full parameters ``pi`` (14 n,) is a real body and every drive dissipates."""
    P = np.asarray(pi, dtype=float).reshape(-1, PARAMS_PER_JOINT)
    links = all(consistency_margin(row[:LINK_PARAMS]) > tol for row in P)
    drives = bool(np.all(P[:, 10:13] >= 0) and np.all(P[:, 13] <= 0))
    return links and drives


def _nearest_pd(J, floor) -> np.ndarray:
    """``J`` with its eigenvalues raised to at least ``floor``."""
    ev, V = np.linalg.eigh(0.5 * (J + J.T))
    return (V * np.maximum(ev, floor)) @ V.T


def consistent_projection(pi, rel_floor: float = 1e-6) -> np.ndarray:
    """Full parameters with every pseudo-inertia's eigenvalues raised to ``rel_floor`` of its trace, drives clipped."""
    P = np.array(pi, dtype=float).reshape(-1, PARAMS_PER_JOINT)
    for row in P:
        J = pseudo_inertia(row[:LINK_PARAMS])
        row[:LINK_PARAMS] = link_parameters_from_pseudo(_nearest_pd(J, rel_floor * max(np.trace(J), 1e-3)))
    P[:, 10:13] = np.maximum(P[:, 10:13], 0.0)
    P[:, 13] = np.minimum(P[:, 13], 0.0)
    return P.reshape(-1)


# U's entries as functions of theta: (row, col, index of theta or -1 for the constant 1, exponential?)
_U_ENTRIES = ((0, 0, 1, True), (1, 1, 2, True), (2, 2, 3, True), (0, 1, 4, False), (1, 2, 5, False),
              (0, 2, 6, False), (0, 3, 7, False), (1, 3, 8, False), (2, 3, 9, False), (3, 3, -1, False))


_ROWS = np.array([r for r, _, _, _ in _U_ENTRIES[:-1]])
_COLS = np.array([c for _, c, _, _ in _U_ENTRIES[:-1]])
_KEYS = np.array([k for _, _, k, _ in _U_ENTRIES[:-1]])
_EXP = np.array([x for _, _, _, x in _U_ENTRIES[:-1]])


def _links_and_jacobians(theta):
    """Ten link parameters of each row of ``theta`` (n, 10) and their derivatives (n, 10, 10) with respect to it."""
    n = len(theta)
    e = np.exp(theta[:, 0])[:, None, None]
    raw = theta[:, _KEYS]
    values = np.where(_EXP, np.exp(np.where(_EXP, raw, 0.0)), raw)
    V = np.zeros((n, 4, 4))
    V[:, _ROWS, _COLS] = values
    V[:, 3, 3] = 1.0
    U = e * V
    Ut = np.swapaxes(U, 1, 2)
    J = U @ Ut
    dU = np.zeros((n, LINK_PARAMS, 4, 4))
    dU[:, 0] = U                                                       # dU/dalpha = U
    dU[:, _KEYS, _ROWS, _COLS] = e[:, :, 0] * np.where(_EXP, values, 1.0)
    dJ = dU @ Ut[:, None]
    dJ = dJ + np.swapaxes(dJ, 2, 3)
    return link_parameters_from_pseudo(J), np.swapaxes(link_parameters_from_pseudo(dJ), 1, 2)


def _link_and_jacobian(theta):
    """One link: parameters (10,) and Jacobian (10, 10)."""
    pi, D = _links_and_jacobians(np.asarray(theta, dtype=float)[None, :])
    return pi[0], D[0]


#: Starting values of the log-Cholesky parameters are clipped to +-LOG_BOUND.
LOG_BOUND = 25.0


#: Drive parameters are ``sign * u²``: ``Ia, Fv, Fc_pos >= 0``, ``Fc_neg <= 0``.
DRIVE_SIGNS = np.array([1.0, 1.0, 1.0, -1.0])


def _parameters(x, n):
    """Full parameters (p,) of the optimisation variables ``x`` and the block-diagonal Jacobian (p, p)."""
    X = x.reshape(n, PARAMS_PER_JOINT)
    p = PARAMS_PER_JOINT * n
    pi = np.empty((n, PARAMS_PER_JOINT))
    links, DL = _links_and_jacobians(X[:, :LINK_PARAMS])
    pi[:, :LINK_PARAMS] = links
    u = X[:, LINK_PARAMS:]
    pi[:, LINK_PARAMS:] = DRIVE_SIGNS * u * u
    D = np.zeros((n, PARAMS_PER_JOINT, n, PARAMS_PER_JOINT))
    idx = np.arange(n)
    D[idx, :LINK_PARAMS, idx, :LINK_PARAMS] = DL
    k = np.arange(LINK_PARAMS, PARAMS_PER_JOINT)
    D[idx[:, None], k[None, :], idx[:, None], k[None, :]] = 2.0 * DRIVE_SIGNS * u
    return pi.reshape(-1), D.reshape(p, p)


def fit_physical(R, c, K, start, prior, max_nfev: int = 400) -> tuple:
    """Physically consistent parameters minimising ``|R K pi - c|²`` (plus a weak pull towards ``prior``).

    Parameters
    ----------
    R, c : ndarray, shapes (b, b) and (b,)
        The (weighted) least-squares problem in the base parameters, compressed:
        ``|A pi_b - y|² = |R pi_b - c|² + const``.
    K : ndarray, shape (b, p)
        Full to base parameters.
    start, prior : ndarray, shape (p,)
        Starting full parameters and the model whose unidentifiable part the
        fit keeps (both made consistent first): only the component of
        ``pi - prior`` in the null space of ``K`` — which the torques do not
        see — is penalised, weakly (``1e-4`` of the largest singular value of ``R K``).
    max_nfev : int
        Budget of evaluations. The fit stops when an iteration lowers the cost by
        less than 1e-4 of itself (``ftol``): where the data would like a link on
        the boundary of the consistent set (a vanishing mass or principal moment)
        the log-Cholesky variables only approach it, and the cost by then changes
        by a statistically meaningless amount.

    Returns
    -------
    (pi, result) : the consistent full parameters (p,) and scipy's OptimizeResult.
    """
    from scipy.optimize import least_squares

    p = K.shape[1]
    n = p // PARAMS_PER_JOINT
    prior = consistent_projection(prior)
    start = consistent_projection(start).reshape(n, PARAMS_PER_JOINT)
    scale = np.maximum(np.abs(prior), 1e-3)
    _, sv, Vt = np.linalg.svd(K * scale)
    rank = int(np.sum(sv > 1e-10 * sv[0]))
    N = Vt[rank:] / scale                             # null space of K (scaled coordinates), applied to pi - prior
    RK = R @ K
    weight = 1e-4 * np.linalg.norm(RK * scale, 2)
    x0 = np.empty((n, PARAMS_PER_JOINT))
    for i in range(n):
        x0[i, :LINK_PARAMS] = np.clip(pseudo_to_theta(pseudo_inertia(start[i, :LINK_PARAMS])), -LOG_BOUND, LOG_BOUND)
    x0[:, LINK_PARAMS:] = np.sqrt(np.abs(start[:, LINK_PARAMS:]))
    x0 = x0.reshape(-1)

    # a very weak pull of the variables themselves towards the prior keeps directions the data and the
    # null-space term hardly see (a vanishing mass: alpha -> -inf) from running away
    x_prior = np.empty((n, PARAMS_PER_JOINT))
    P = prior.reshape(n, PARAMS_PER_JOINT)
    for i in range(n):
        x_prior[i, :LINK_PARAMS] = np.clip(pseudo_to_theta(pseudo_inertia(P[i, :LINK_PARAMS])), -LOG_BOUND, LOG_BOUND)
    x_prior[:, LINK_PARAMS:] = np.sqrt(np.abs(P[:, LINK_PARAMS:]))
    x_prior = x_prior.reshape(-1)
    _, D0 = _parameters(x0, n)
    tiny = 1e-6 * np.linalg.norm(RK @ D0) / np.sqrt(p)

    def residual(x):
        pi, _ = _parameters(x, n)
        return np.concatenate([RK @ pi - c, weight * (N @ (pi - prior)), tiny * (x - x_prior)])

    def jacobian(x):
        _, D = _parameters(x, n)
        return np.vstack([RK @ D, weight * (N @ D), tiny * np.eye(p)])

    # Levenberg-Marquardt (MINPACK): the drive signs are kept by squares, not bounds, so that no
    # LAPACK factorisation runs per iteration (multi-threaded BLAS on small matrices is slow on busy machines)
    res = least_squares(residual, x0, jac=jacobian, method="lm", max_nfev=max_nfev, xtol=1e-8, ftol=1e-4,
                        gtol=1e-10)
    pi, _ = _parameters(res.x, n)
    if not np.isfinite(pi).all():
        raise ConvergenceError("physical fit: the parameters diverged (non-finite values)")
    return pi, res
