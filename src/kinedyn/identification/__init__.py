"""Identification of a robot's dynamic parameters from logged motion.

* :func:`base_parameters` — the identifiable combinations ``pi_b = K pi`` and the reduced regressor;
* :func:`excite` — an optimised excitation trajectory (finite Fourier series, Swevers et al. 1997);
* :func:`identify` — ordinary / weighted least squares, or a physically consistent fit (log-Cholesky);
* :func:`read_log`, :class:`MotionLog` — logged ``t, q, tau`` (and ``qd, qdd``) from CSV or a simulation.

See ``docs/identification.md``.
"""

from .base import BaseParameters, base_parameters

__all__ = ["BaseParameters", "base_parameters"]
