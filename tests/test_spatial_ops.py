"""Helpers of the dynamics kernels: the fused sine/cosine and the fast x-rotation compose."""

import numpy as np
from numba import njit

import kinedyn as kd
from kinedyn import spatial
from kinedyn._kernels import load

load("dynamics")
from kinedyn._kernels.pose_ops import FASTMATH, compose, compose_fast, sincos  # noqa: E402


@njit(fastmath=FASTMATH)
def _sincos_all(x, s, c):
    for i in range(x.shape[0]):
        s[i], c[i] = sincos(x[i])


def test_sincos_matches_libm(rng):
    """sincos agrees with numpy's sin and cos within 2 ulp, and passes NaN and infinity through as NaN."""
    x = np.concatenate([rng.uniform(-4, 4, 20000), rng.uniform(-2e5, 2e5, 20000), np.arange(-64, 65) * np.pi / 4,
                        [0.0, -0.0, 1e-300, -1e-12, 99999.9, -1e5]])
    s, c = np.empty_like(x), np.empty_like(x)
    _sincos_all(x, s, c)
    for ours, ref in ((s, np.sin(x)), (c, np.cos(x))):
        assert np.all(np.abs(ours - ref) <= 2 * np.spacing(np.maximum(np.abs(ref), 2.0 ** -1022)) + 1e-300)
    bad = np.array([np.nan, np.inf, -np.inf])
    s, c = np.empty(3), np.empty(3)
    _sincos_all(bad, s, c)
    assert np.isnan(s).all() and np.isnan(c).all()


@njit
def _compose_both(T, kin, i, s):
    return compose_fast(T, kin, i, s), compose(T, kin, i, s)


def test_fast_compose_equals_general_compose(rng):
    """The x-rotation shortcut gives the general product, and only applies to pure x-rotations."""
    T = spatial.transform(spatial.rpy_to_matrix(rng.normal(size=3)), rng.normal(size=3))
    Ttuple = tuple(np.r_[T[:3, :3].ravel(), T[:3, 3]])
    kin = np.zeros((3, 32))
    for row, B in enumerate([spatial.transform(spatial.rotx(0.7), [0.1, -0.2, 0.3]),
                             spatial.transform(spatial.roty(0.7), [0.1, -0.2, 0.3]),
                             spatial.transform(spatial.rotz(1e-9), [0.0, 0.0, 0.0])]):
        kin[row, 18:27] = B[:3, :3].ravel()
        kin[row, 27:30] = B[:3, 3]
        fast, general = _compose_both(Ttuple, kin, row, 18)
        np.testing.assert_allclose(fast, general, rtol=0, atol=1e-15)
        np.testing.assert_allclose(np.array(fast[:9]).reshape(3, 3), T[:3, :3] @ B[:3, :3], atol=1e-15)


def test_kernels_agree_with_forward_kinematics(rng):
    """The dynamics kernels' own pose recursion puts the links where fk does (via the Jacobian of frame n)."""
    puma = kd.load("puma560")
    q = np.clip(rng.uniform(-2, 2, 6), *puma.qlim)      # inside the limits (outside: a JointLimitWarning)
    Jbar = puma.composite_jacobian(q)
    zero = np.zeros(6)
    F = np.array([0.0, 0.0, -1.0, 0.0, 0.0, 0.0])
    f_ext = np.zeros((6, 6))
    f_ext[5] = F
    np.testing.assert_allclose(puma.rnea(q, zero, zero, gravity=0, f_ext=f_ext), -Jbar[30:36].T @ F, atol=1e-13)


def test_python_flags_match_the_kernels():
    """The flag and status values the dynamics wrappers pass (kept apart so numba loads lazily) are the kernels'."""
    from kinedyn._kernels import articulated_body, spatial_ops
    from kinedyn.dynamics import _args

    for name in ("FRICTION", "FEXT", "MODEL_GRAVITY", "FEXT_SHARED"):
        assert getattr(_args, name) == getattr(spatial_ops, name), name
    assert _args.SINGULAR == articulated_body.SINGULAR
