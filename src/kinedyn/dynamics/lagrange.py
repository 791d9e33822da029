"""Symbolic equations of motion by the Euler–Lagrange route (sympy).

With the Lagrangian ``L = T - V`` — kinetic energy
``T = 1/2 sum_k (m_k |v_ck|² + w_k^T I_k w_k) + 1/2 sum_i G_i² Jm_i qd_i²`` and
potential energy ``V = -sum_k m_k g . c_k`` — the Euler–Lagrange equations
``d/dt dL/dqd - dL/dq = tau`` take the form ``tau = M(q) qdd + C(q, qd) qd + G(q)``
with ``M = d²T/dqd²`` (the Hessian of the kinetic energy, formed from the
link Jacobians ``v_ck = Jv_k qd``, ``w_k = Jw_k qd``), ``G = dV/dq`` and
``C`` from the Christoffel symbols of the first kind
``c_ijk = (dM_kj/dq_i + dM_ki/dq_j - dM_ij/dq_k) / 2``, ``C_kj = sum_i c_ijk qd_i``
(M. W. Spong, S. Hutchinson and M. Vidyasagar, *Robot Modeling and Control*,
2nd ed., Wiley 2020, ch. 6). Friction and external forces are not part of
the Lagrangian; add :func:`~kinedyn.dynamics.friction_torques` and
``-Jbar^T F`` for them.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from .._validate import as_array, as_batch
from ..errors import ArgumentError, ShapeError

#: Up to this many joints ``simplify=None`` simplifies (a 3-joint arm takes a few seconds, six joints minutes).
AUTO_SIMPLIFY_JOINTS = 4


def _exact(x):
    """A model number as a sympy number: 0 and small-denominator rationals exactly, otherwise a Float."""
    import sympy as sp

    x = float(x)
    if abs(x) < 1e-12:
        return sp.Integer(0)
    r = sp.nsimplify(x, rational=True, tolerance=1e-12 * max(1.0, abs(x)))
    if isinstance(r, sp.Rational) and r.q <= 1000:
        return r
    return sp.Float(x)


def _matrix(T):
    import sympy as sp

    T = np.asarray(T, dtype=float)
    return sp.Matrix(T.shape[0], T.shape[1], [_exact(v) for v in T.ravel()])


def _motion(joint, qi):
    """The symbolic 4x4 motion of ``joint`` at ``qi``: a translation (prismatic), Rodrigues' rotation
    (revolute), or both (helical: the rotation ``th`` and the translation ``pitch * th`` along the axis)."""
    import sympy as sp

    th = qi + _exact(joint.offset)
    x, y, z = (_exact(v) for v in joint.axis)
    T = sp.eye(4)
    if joint.type not in ("R", "P", "H"):
        raise ArgumentError(f"robot: joint {joint.name!r}: no symbolic motion for joint type {joint.type!r}")
    if joint.type != "R":
        lead = th if joint.type == "P" else _exact(joint.pitch) * th
        T[0, 3], T[1, 3], T[2, 3] = x * lead, y * lead, z * lead
        if joint.type == "P":
            return T
    c, s = sp.cos(th), sp.sin(th)
    v = 1 - c
    T[:3, :3] = sp.Matrix([[c + v * x * x, v * x * y - s * z, v * x * z + s * y],
                           [v * x * y + s * z, c + v * y * y, v * y * z - s * x],
                           [v * x * z - s * y, v * y * z + s * x, c + v * z * z]])
    return T


@dataclass(frozen=True)
class NumericDynamics:
    """Numeric functions of a :class:`LagrangeModel` (``sympy.lambdify`` with numpy, common subexpressions shared).

    ``M(q)``, ``C(q, qd)``, ``G(q)`` and ``tau(q, qd, qdd) = M qdd + C qd + G``;
    each takes (n,) arrays (or (N, n) batches, evaluated row by row).
    """

    n: int
    _terms: object = field(repr=False)

    def _like(self, x, name: str, count: int) -> np.ndarray:
        """``x``, (n,) or one row per configuration (count, n), as a (count, n) array."""
        X, batched = as_batch(x, name, (self.n,))
        if batched and len(X) != count:
            raise ShapeError(f"{name}: expected shape ({self.n},) or ({count}, {self.n}) like q, got {X.shape}")
        return np.broadcast_to(X, (count, self.n))

    def _rows(self, q, qd=None):
        """(M, C, G) for every configuration, whether ``q`` was a batch, and the rates used."""
        Q, batched = as_batch(q, "q", (self.n,))
        QD = np.zeros_like(Q) if qd is None else self._like(qd, "qd", len(Q))
        rows = []
        for a, b in zip(Q, QD):
            M, C, G = (np.array(x, dtype=float) for x in self._terms(a, b))
            rows.append((M, C, G.reshape(-1)))
        return rows, batched, QD

    def _pick(self, index, *args):
        rows, batched, _ = self._rows(*args)
        out = np.array([r[index] for r in rows])
        return out if batched else out[0]

    def M(self, q) -> np.ndarray:
        return self._pick(0, q)

    def C(self, q, qd) -> np.ndarray:
        return self._pick(1, q, qd)

    def G(self, q) -> np.ndarray:
        return self._pick(2, q)

    def tau(self, q, qd, qdd) -> np.ndarray:
        rows, batched, QD = self._rows(q, qd)
        QDD = self._like(qdd, "qdd", len(rows))
        tau = np.array([M @ a + C @ b + G for (M, C, G), a, b in zip(rows, QDD, QD)])
        return tau if batched else tau[0]


@dataclass(frozen=True)
class LagrangeModel:
    """Symbolic ``M(q)``, ``C(q, qd)``, ``G(q)`` of a robot: ``tau = M qdd + C qd + G``.

    Attributes
    ----------
    robot : str
    q, qd, qdd : tuple of sympy.Symbol
        ``q1..qn``, ``qd1..qdn``, ``qdd1..qddn``.
    M, C : sympy.ImmutableMatrix, (n, n)
        Inertia matrix (rotor inertia on the diagonal) and Christoffel-consistent Coriolis matrix.
    G : sympy.ImmutableMatrix, (n, 1)
        Gravity torques.
    V : sympy.Expr
        Potential energy.
    gravity : tuple of float
    simplified : bool
    seconds : float
        Time the derivation took.
    """

    robot: str
    q: tuple
    qd: tuple
    qdd: tuple
    M: object = field(repr=False)
    C: object = field(repr=False)
    G: object = field(repr=False)
    V: object = field(repr=False)
    gravity: tuple
    simplified: bool
    seconds: float

    @property
    def n(self) -> int:
        return len(self.q)

    @property
    def kinetic_energy(self):
        """``T = qd^T M qd / 2``."""
        import sympy as sp

        qd = sp.Matrix(self.qd)
        return (qd.T * self.M * qd)[0] / 2

    def torque(self):
        """The right-hand side ``M qdd + C qd + G`` as an (n, 1) sympy matrix."""
        import sympy as sp

        return sp.ImmutableMatrix(self.M * sp.Matrix(self.qdd) + self.C * sp.Matrix(self.qd) + self.G)

    def _names(self):
        names = {}
        for i in range(self.n):
            names[self.qd[i]] = rf"\dot{{q}}_{{{i + 1}}}"
            names[self.qdd[i]] = rf"\ddot{{q}}_{{{i + 1}}}"
        return names

    def latex(self) -> str:
        r"""LaTeX of ``\tau = M(q)\ddot q + C(q,\dot q)\dot q + G(q)`` and of the three terms."""
        import sympy as sp

        opts = {"symbol_names": self._names(), "full_prec": False, "mat_delim": "["}
        return "\n".join([
            r"\tau = M(q)\,\ddot{q} + C(q, \dot{q})\,\dot{q} + G(q)",
            "M(q) = " + sp.latex(self.M, **opts),
            r"C(q, \dot{q}) = " + sp.latex(self.C, **opts),
            "G(q) = " + sp.latex(self.G, **opts),
        ])

    def numeric(self) -> NumericDynamics:
        """Numeric callables ``M(q)``, ``C(q, qd)``, ``G(q)``, ``tau(q, qd, qdd)`` (``sympy.lambdify``, numpy)."""
        import sympy as sp

        f = sp.lambdify([self.q, self.qd], [self.M, self.C, self.G], modules="numpy", cse=True)
        return NumericDynamics(self.n, f)

    def to_dict(self) -> dict:
        def text(X):
            return [[str(X[i, j]) for j in range(X.shape[1])] for i in range(X.shape[0])]

        return {"robot": self.robot, "q": [str(s) for s in self.q], "qd": [str(s) for s in self.qd],
                "M": text(self.M), "C": text(self.C), "G": [str(g) for g in self.G], "V": str(self.V),
                "gravity": list(self.gravity), "simplified": self.simplified, "seconds": self.seconds}

    def __repr__(self) -> str:
        import sympy as sp

        ops = int(sp.count_ops(self.M) + sp.count_ops(self.C) + sp.count_ops(self.G))
        how = "simplified" if self.simplified else "not simplified"
        return (f"LagrangeModel({self.robot!r}, {self.n} joints, tau = M qdd + C qd + G; {how}, {ops} operations,"
                f" derived in {self.seconds:.2g} s)")


def lagrange(robot, simplify=None, gravity=None) -> LagrangeModel:
    """Derive ``M(q)``, ``C(q, qd)`` and ``G(q)`` symbolically from the kinetic and potential energy.

    Parameters
    ----------
    robot : Robot
    simplify : bool or None
        Simplify with trigonometric identities (``sympy.trigsimp``): compact,
        readable entries (``cos(q1 + q2)``), but slow beyond four joints.
        ``None`` (default): simplify up to ``AUTO_SIMPLIFY_JOINTS`` joints.
        Unsimplified, a six-joint arm takes about 10 s.
    gravity : array_like, shape (3,), optional
        Default ``robot.gravity``.

    Returns
    -------
    LagrangeModel
        With ``latex()`` and ``numeric()``.

    Examples
    --------
    The two-link arm of Spong, Hutchinson & Vidyasagar (uniform 1 kg, 1 m rods):

    >>> import kinedyn as kd
    >>> model = kd.lagrange(kd.load("planar2r"))
    >>> model.M
    Matrix([
    [  cos(q2) + 5/3, cos(q2)/2 + 1/3],
    [cos(q2)/2 + 1/3,             1/3]])
    >>> model.numeric().G([0.0, 0.0])
    array([19.62 ,  4.905])
    """
    import sympy as sp

    start = time.perf_counter()
    n = robot.n
    if simplify is None:
        simplify = n <= AUTO_SIMPLIFY_JOINTS
    if simplify is not True and simplify is not False:
        raise ArgumentError(f"simplify: expected True, False or None, got {simplify!r}")
    g_num = robot.gravity if gravity is None else as_array(gravity, "gravity", (3,))
    q = sp.symbols(f"q1:{n + 1}", real=True)
    qd = sp.symbols(f"qd1:{n + 1}", real=True)
    qdd = sp.symbols(f"qdd1:{n + 1}", real=True)

    def simp(e):
        return sp.trigsimp(sp.expand(e)) if simplify else e

    g = _matrix(np.asarray(g_num).reshape(3, 1))
    T = _matrix(robot.base)
    M = sp.zeros(n, n)
    V = sp.Integer(0)
    axes = []                                   # world joint axes: the columns of Jw
    for i, (joint, link) in enumerate(zip(robot.joints, robot.links)):
        J = T * _matrix(joint.origin)
        z = J[:3, :3] * _matrix(np.asarray(joint.axis).reshape(3, 1))
        axes.append(sp.zeros(3, 1) if joint.type == "P" else z)   # revolute and helical joints turn
        T = (J * _motion(joint, q[i]) * _matrix(joint.frame)).applyfunc(simp)
        R, p = T[:3, :3], T[:3, 3]
        c = (p + R * _matrix(np.asarray(link.com).reshape(3, 1))).applyfunc(simp)
        m = _exact(link.mass)
        Jv = c.jacobian(q)
        Jw = sp.zeros(3, n)
        for k in range(i + 1):
            Jw[:, k] = axes[k]
        Jw_link = (R.T * Jw).applyfunc(simp)    # angular velocity in the link frame, where I_k is constant
        M += m * Jv.T * Jv + Jw_link.T * _matrix(link.inertia) * Jw_link
        V -= m * (g.T * c)[0]
    for i, joint in enumerate(robot.joints):
        M[i, i] += _exact(joint.gear ** 2 * joint.motor_inertia)
    M = M.applyfunc(simp)
    V = simp(V)
    G = sp.Matrix([sp.diff(V, qi) for qi in q]).applyfunc(simp)
    dM = [M.diff(qk) for qk in q]
    C = sp.zeros(n, n)
    for k in range(n):
        for j in range(n):
            C[k, j] = sum((dM[i][k, j] + dM[j][k, i] - dM[k][i, j]) * qd[i] for i in range(n)) / 2
    if simplify:
        C = C.applyfunc(lambda e: sp.collect(sp.expand(e), qd))
    return LagrangeModel(robot=robot.name, q=q, qd=qd, qdd=qdd, M=sp.ImmutableMatrix(M), C=sp.ImmutableMatrix(C),
                         G=sp.ImmutableMatrix(G), V=V, gravity=tuple(float(x) for x in g_num),
                         simplified=bool(simplify), seconds=time.perf_counter() - start)
