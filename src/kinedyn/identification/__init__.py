"""Identification of a robot's dynamic parameters from logged motion.

* :func:`base_parameters` — the identifiable combinations ``pi_b = K pi`` and the reduced regressor;
* :func:`excite` — an optimised excitation trajectory (finite Fourier series, Swevers et al. 1997);
* :func:`identify` — ordinary / weighted least squares, or a physically consistent fit (log-Cholesky);
* :func:`read_log`, :class:`MotionLog` — logged ``t, q, tau`` (and ``qd, qdd``) from CSV or a simulation;
* :func:`simulated_log` — a synthetic log from kinedyn's simulator, with noise and encoder rounding.

Layer: above :mod:`kinedyn.trajectory`, below :mod:`kinedyn.parallel`. See ``docs/identification.md``.
"""

from .base import BaseParameters, base_parameters
from .data import LogError, MotionLog, differentiate, read_log
from .excitation import Excitation, FourierTrajectory, excite
from .fit import identify, validate
from .physical import is_consistent
from .result import IdentificationResult, Validation, robot_with_parameters
from .synthetic import simulated_log

__all__ = ["BaseParameters", "base_parameters", "MotionLog", "read_log", "differentiate", "LogError", "excite",
           "Excitation", "FourierTrajectory", "identify", "validate", "IdentificationResult", "Validation",
           "robot_with_parameters", "is_consistent", "simulated_log"]
