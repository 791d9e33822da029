"""Physical consistency: the pseudo-inertia test against closed forms, and the log-Cholesky parametrisation."""

import numpy as np

import kinedyn as kd
from kinedyn.dynamics.regressor import link_parameters
from kinedyn.identification.physical import (consistency_margin, is_consistent, link_parameters_from_pseudo,
                                             pseudo_inertia, pseudo_to_theta, theta_to_pseudo, _link_and_jacobian)


def _box(m, a, b, c, com=(0.0, 0.0, 0.0)):
    """A uniform box a x b x c: I = m/12 diag(b²+c², a²+c², a²+b²) about its centre."""
    return link_parameters(m, com, m / 12 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b]))


def test_a_box_is_a_body_and_the_published_puma_link3_is_not():
    """A uniform box (anywhere) has a positive-definite pseudo-inertia; the Puma's link 3 data do not.

    The Puma 560's published link 3 inertia about its centre of mass (Armstrong, Khatib & Burdick 1986,
    as in kinedyn's robot file) has I_xx + I_zz = 0.0785 < I_yy = 0.086: no density gives it.
    """
    assert consistency_margin(_box(2.0, 0.3, 0.1, 0.05, com=(0.2, -0.1, 0.4))) > 0
    puma = kd.load("puma560")
    link3 = puma.dynamic_parameters()[28:38]
    assert consistency_margin(link3) < 0
    assert not is_consistent(puma.dynamic_parameters())
    assert is_consistent(kd.load("planar2r").dynamic_parameters(), tol=-1e-12)   # thin rods: on the boundary


def test_pseudo_inertia_is_the_second_moment_of_point_masses(rng):
    """For point masses, J = sum m [p; 1][p; 1]^T (an independent route to the map)."""
    pts, ms = rng.normal(size=(5, 3)), rng.uniform(0.1, 1.0, 5)
    m = ms.sum()
    h = ms @ pts
    Io = sum(mi * (p @ p * np.eye(3) - np.outer(p, p)) for mi, p in zip(ms, pts))
    pi = np.array([m, *h, Io[0, 0], Io[0, 1], Io[0, 2], Io[1, 1], Io[1, 2], Io[2, 2]])
    J = sum(mi * np.outer([*p, 1.0], [*p, 1.0]) for mi, p in zip(ms, pts))
    assert np.allclose(pseudo_inertia(pi), J)
    assert np.allclose(link_parameters_from_pseudo(J), pi)


def test_log_cholesky_covers_the_consistent_set(rng):
    """Every theta gives a positive-definite J, and every consistent J has a theta (round trip)."""
    for _ in range(20):
        theta = rng.normal(size=10)
        J = theta_to_pseudo(theta)
        assert np.linalg.eigvalsh(J).min() > 0
        assert np.allclose(pseudo_to_theta(J), theta)
    box = pseudo_inertia(_box(1.5, 0.2, 0.3, 0.4, com=(0.1, 0.0, -0.2)))
    assert np.allclose(theta_to_pseudo(pseudo_to_theta(box)), box)


def test_parameter_jacobian_by_finite_differences(rng):
    """The analytic derivatives of the link parameters with respect to theta match central differences."""
    theta = rng.normal(size=10) * 0.5
    _, D = _link_and_jacobian(theta)
    h = 1e-6
    Dn = np.column_stack([(_link_and_jacobian(theta + h * e)[0] - _link_and_jacobian(theta - h * e)[0]) / (2 * h)
                          for e in np.eye(10)])
    assert np.abs(D - Dn).max() < 1e-7 * max(1.0, np.abs(D).max())
