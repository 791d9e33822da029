"""The ``Robot`` facade: the immutable model plus one-line methods.

Each method is the free function of the same name with the robot as its
first argument: ``robot.jacobian(q)`` is ``kinedyn.kinematics.jacobian(robot, q)``
(the very same function object, so a method call costs nothing extra). Joint
values outside the joint limits get a :class:`~kinedyn.errors.JointLimitWarning`
naming the joint and the limit, once per call over the whole batch: the
kernels report them after computing (so the methods that are one kernel call,
fk, jacobian, rnea, fdyn, ..., check every ``q`` at no cost, the free functions
alike), and the analyses and ``velocity`` check first
(:func:`kinedyn.model.limits.checked`).
"""

from __future__ import annotations

from . import analysis, dynamics, kinematics
from . import model as _model
from .model import RobotModel
from .model import dh as _dh
from .model import robot_file as _robot_file
from .model import sampling as _sampling
from .model.limits import checked as _checked


class Robot(RobotModel):
    """A serial manipulator: immutable description, compiled arrays, and the algorithms.

    Build one with :func:`kinedyn.load` (a built-in name, a robot file or a
    URDF), :meth:`Robot.from_dh`, or from :class:`~kinedyn.model.Joint` and
    :class:`~kinedyn.model.Link` objects. It never holds a joint state: every
    method takes ``q`` (and ``qd``, ``qdd``) explicitly.

    >>> import kinedyn as kd
    >>> puma = kd.load("puma560")
    >>> puma.n, puma.joint_types
    (6, 'RRRRRR')
    """

    __slots__ = ()

    @classmethod
    def from_dh(cls, rows, convention="standard", **kwargs) -> "Robot":
        """A robot from a DH table; see :func:`kinedyn.model.dh.from_dh`.

        >>> arm = Robot.from_dh([{"a": 1.0}, {"a": 1.0}], name="two-link")
        >>> arm.fk([0.0, 0.0])[:3, 3]
        array([2., 0., 0.])
        """
        return _dh.from_dh(rows, convention, cls=cls, **kwargs)

    def to_yaml(self, path):
        """Write this robot as a robot file (whole or not at all); ``kd.load`` reads it back."""
        return _robot_file.write(self, path)

    # -- kinematics (foundation) --
    fk = kinematics.fk
    fk_all = kinematics.fk_all
    jacobian = kinematics.jacobian
    velocity = _checked(kinematics.velocity)
    # <urdf facade>
    def to_urdf(self, path):
        """Write this robot as a URDF file (whole or not at all); see :func:`kinedyn.model.urdf.to_string`.

        ``kd.load(path)`` reads it back with the same link frames, limits and inertias.
        """
        from .model import urdf as _urdf

        return _urdf.write(self, path)

    # <velocity-statics facade>
    solve_velocity = _checked(analysis.solve_velocity)
    singularity = _checked(analysis.singularity)
    find_singularities = analysis.find_singularities
    scan_singularities = analysis.scan_singularities
    manipulability_ellipsoid = _checked(analysis.manipulability_ellipsoid)
    manipulability = analysis.manipulability          # batched metrics: one Jacobian kernel call, one stacked SVD
    singular_values = analysis.singular_values
    condition = analysis.condition
    random_q = _sampling.random_q
    static_torques = _checked(analysis.static_torques)
    solve_statics = _checked(analysis.solve_statics)
    # <ik facade>
    ik = kinematics.ik
    ik_all = kinematics.ik_all
    # <dynamics facade>
    jacobian_dot = kinematics.jacobian_dot
    acceleration = kinematics.acceleration
    rnea = dynamics.rnea
    inertia = dynamics.inertia
    coriolis = dynamics.coriolis
    gravity_torques = dynamics.gravity_torques
    friction_torques = dynamics.friction_torques
    fdyn = dynamics.fdyn
    composite_jacobian = dynamics.composite_jacobian
    kinetic_energy = dynamics.kinetic_energy
    potential_energy = dynamics.potential_energy
    # <peers facade>: what users of Pinocchio and Robotics Toolbox reach for next
    hessian = analysis.hessian
    manipulability_gradient = analysis.manipulability_gradient
    task_inertia = analysis.task_inertia
    com = dynamics.com
    com_jacobian = dynamics.com_jacobian
    with_payload = _model.with_payload
    lock = _model.lock
    # <identification facade>
    regressor = dynamics.regressor
    dynamic_parameters = dynamics.dynamic_parameters


_model.library.register_robot_class(Robot)  # what kinedyn.model.library.load builds for the layers below
