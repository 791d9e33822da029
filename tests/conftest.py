"""Shared fixtures: a seeded ``rng``, random configurations inside the joint limits, and leave to step past them."""

import contextlib
import warnings

import numpy as np
import pytest

import kinedyn as kd
from kinedyn.errors import JointLimitWarning

ROBOTS = kd.models()


@pytest.fixture
def rng():
    """A seeded random generator: every test is reproducible."""
    return np.random.default_rng(20261213)


@contextlib.contextmanager
def past_the_limits():
    """Computations outside the joint limits on purpose (finite differences at a limit, every branch of a
    closed-form IK, a simulation nothing stops): no JointLimitWarning, which the test settings make an error."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", JointLimitWarning)
        yield


def random_q(robot, rng, size=None, margin=0.0):
    """Uniform configurations inside ``robot.qlim`` (unlimited joints: [-pi, pi])."""
    lo, hi = robot.qlim
    lo = np.where(np.isfinite(lo), lo, -np.pi) + margin
    hi = np.where(np.isfinite(hi), hi, np.pi) - margin
    shape = (robot.n,) if size is None else (size, robot.n)
    return rng.uniform(lo, hi, size=shape)


@pytest.fixture(params=ROBOTS)
def robot(request):
    """Every built-in robot in turn."""
    return kd.load(request.param)
