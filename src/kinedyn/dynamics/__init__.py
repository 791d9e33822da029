"""Dynamics: inverse and forward dynamics, terms of the equation of motion, Euler–Lagrange, simulation.

The lecture's equation of motion, in kinedyn's sign convention::

    tau = M(q) qdd + C(q, qd) qd + G(q) + tau_friction(qd) - Jbar(q)^T F_ext

=================================  ====================================================
:func:`rnea`                       ``tau`` from ``qdd`` (inverse dynamics, Newton–Euler)
:func:`fdyn`                       ``qdd`` from ``tau`` (forward dynamics, ABA / Cholesky)
:func:`inertia`                    ``M(q)`` (composite-rigid-body algorithm)
:func:`coriolis`                   ``C(q, qd)``, Christoffel-consistent
:func:`gravity_torques`            ``G(q)``
:func:`friction_torques`           ``tau_friction(qd)``
:func:`composite_jacobian`         ``Jbar(q)``
:func:`com`, :func:`com_jacobian`  centre of mass of the arm and its Jacobian
:func:`kinetic_energy`,            energies (rotor inertia included)
:func:`potential_energy`
:func:`regressor`,                 ``Y(q, qd, qdd)`` with ``Y @ pi == rnea`` and its parameters ``pi``
:func:`dynamic_parameters`
:func:`lagrange`                   symbolic ``M``, ``C``, ``G`` by Euler–Lagrange (sympy)
:func:`simulate`                   integrate the forward dynamics (scipy)
:func:`computed_torque`, :func:`pd`  ready-made torque laws for :func:`simulate`
=================================  ====================================================
"""

from .com import com, com_jacobian
from .composite_jacobian import composite_jacobian
from .controllers import computed_torque, pd
from .coriolis import coriolis
from .energy import kinetic_energy, potential_energy
from .fdyn import fdyn
from .friction import friction_torques
from .gravity import gravity_torques
from .inertia import inertia
from .lagrange import LagrangeModel, NumericDynamics, lagrange
from .regressor import dynamic_parameters, parameter_names, regressor
from .rnea import rnea
from .simulate import SimulationResult, simulate

__all__ = ["rnea", "fdyn", "inertia", "coriolis", "gravity_torques", "friction_torques", "composite_jacobian",
           "kinetic_energy", "potential_energy", "lagrange", "LagrangeModel", "NumericDynamics", "simulate",
           "SimulationResult", "computed_torque", "pd", "com", "com_jacobian", "regressor", "dynamic_parameters",
           "parameter_names"]
