"""The numba-free interface module ``_kernels.abi``: Python and the kernels agree on every shared constant."""

import numpy as np
import pytest

import kinedyn as kd
from kinedyn import _dispatch
from kinedyn._kernels import abi, load
from kinedyn.errors import ModelError
from kinedyn.model import Joint, Link
from kinedyn.model.model import compile_kinematics


def test_kernel_modules_use_the_abi_values():
    """Flags, frame code, IK row layout and outcomes in the kernel modules are the abi's own objects."""
    spatial_ops, kinematics, ik, ik_step, dynamics = (load(m) for m in
                                                      ("spatial_ops", "kinematics", "ik", "ik_step", "dynamics"))
    for name in ("FRICTION", "FEXT", "MODEL_GRAVITY", "FEXT_SHARED"):
        assert getattr(spatial_ops, name) == getattr(abi, name) == getattr(_dispatch, name)
    assert kinematics.LOCAL == abi.LOCAL == _dispatch.LOCAL
    for name in ("POS_ERR", "ROT_ERR", "ITERATIONS", "RESTARTS", "STATUS", "INFO", "CONVERGED", "MAX_ITER",
                 "STALLED", "AT_LIMIT", "OUT_OF_REACH", "CENTRE", "REACH", "TASK", "BAD_OPTION"):
        assert getattr(ik, name) == getattr(abi, name), name
    assert ik_step.BAD_TARGET == abi.BAD_TARGET and dynamics.SINGULAR == abi.SINGULAR
    assert dynamics.ABA_WIDTH == abi.ABA_WIDTH
    from kinedyn.kinematics import ik_solution
    assert (ik_solution.CONVERGED, ik_solution.AT_LIMIT, ik_solution.OUT_OF_REACH) == \
        (abi.CONVERGED, abi.AT_LIMIT, abi.OUT_OF_REACH)


def test_status_codes_have_one_meaning_each():
    """Every entry-point status code is distinct and named."""
    codes = [abi.OK, abi.BAD_SHAPE, abi.NOT_FINITE, abi.SINGULAR, abi.OVERFLOW, abi.BAD_TARGET, abi.BAD_OPTION,
             abi.OUTSIDE_LIMITS]
    assert len(set(codes)) == len(codes) and set(codes) == set(abi.STATUS_NAMES)
    assert len(set(abi.STATUS_NAMES.values())) == len(abi.STATUS_NAMES)


def test_kernels_return_the_abi_status_codes():
    """Each status is what the kernel returns in its situation: shape, NaN, singular inertia, overflow, bad T."""
    robot = kd.load("ur5")
    K, IK = load("dynamics"), load("ik")
    out, q = np.empty(6), np.zeros(6)
    assert K.rnea(robot._kd, q, q, q, out) == abi.OK
    assert K.rnea(robot._kd, np.zeros(5), np.zeros(5), np.zeros(5), out) == abi.BAD_SHAPE
    assert K.rnea(robot._kd, np.full(6, np.nan), q, q, out) == abi.NOT_FINITE
    assert K.rnea(robot._kd, q, np.full(6, 1e200), q, out) == abi.OVERFLOW
    massless = kd.Robot([Joint("a", "R"), Joint("b", "R", origin=np.eye(4))], [Link("l1"), Link("l2")])
    assert K.aba(massless._kd, np.zeros(2), np.zeros(2), np.zeros(2), np.empty(2)) == abi.SINGULAR
    from kinedyn.kinematics.ik_task import setup
    s = setup(robot)
    bad_T = np.eye(4) * 2.0
    status = IK.solve(robot._kin, bad_T, q, s.lim, s.task, 1e-9, 1e-9, 10, 0, 0, np.empty(6 + abi.INFO))
    assert status == abi.BAD_TARGET


def test_kernels_report_outside_limits_after_computing():
    """OUTSIDE_LIMITS (7) comes with the result computed (that of the robot without limits); batches count rows."""
    import dataclasses

    robot = kd.load("puma560")
    free = robot.replace(joints=tuple(dataclasses.replace(j, qlim=[-np.inf, np.inf]) for j in robot.joints))
    lo, hi = robot.qlim
    assert np.array_equal(robot._kin[:6, abi.QMIN], lo - 1e-9 * (hi - lo)) and np.isinf(free._kin[:6, abi.QMAX]).all()
    K, KIN, KB = load("dynamics"), load("kinematics"), load("kinematics_batch")
    q, z = robot.config("ready"), np.zeros(6)
    q[1] = hi[1] + 0.1
    for model, status in ((robot, abi.OUTSIDE_LIMITS), (free, abi.OK)):
        outs = [np.empty((4, 4)), np.empty((6, 6)), np.empty(6), np.empty(6), np.empty((6, 6))]
        assert KIN.fk(model._kin, q, 7, outs[0]) == status
        assert KIN.jacobian(model._kin, q, 7, outs[1]) == status
        assert K.rnea(model._kd, q, z + 0.3, z, outs[2]) == status
        assert K.aba(model._kd, q, z + 0.3, z, outs[3]) == status
        assert K.crba(model._kd, q, outs[4]) == status
        if model is robot:
            first = outs
        else:
            assert all(np.array_equal(a, b) for a, b in zip(first, outs))
    assert K.rnea(robot._kd, np.full(6, np.nan), z, z, np.empty(6)) == abi.NOT_FINITE   # an error comes first
    assert K.rnea(robot._kd, q, np.full(6, 1e200), z, np.empty(6)) == abi.OVERFLOW
    Q = np.stack([robot.config("ready"), q, q, robot.config("zero")])
    assert KB.fk(robot._kin, Q, 7, np.empty((4, 4, 4))) == 2 and KB.fk(free._kin, Q, 7, np.empty((4, 4, 4))) == 0
    assert load("dynamics_batch").rnea(robot._kd, Q, Q * 0, Q * 0, z[:3], np.zeros((0, 6)), abi.MODEL_GRAVITY,
                                       np.empty((4, 6))) == 2


def test_type_codes_are_compiled_from_the_abi():
    """Column TYPE of the compiled array holds abi.TYPE_CODES of each joint; an unknown type is an error."""
    robot = kd.load("stanford")
    assert robot._kin[:robot.n, abi.TYPE].tolist() == [abi.TYPE_CODES[j.type] for j in robot.joints]
    assert abi.PRISMATIC in robot._kin[:robot.n, abi.TYPE]

    screw = kd.Robot([Joint("h", "H", pitch=0.25)])
    assert screw._kin[0, abi.TYPE] == abi.HELICAL and screw._kin[0, abi.PITCH] == 0.25

    class Spherical:  # a joint type the kernels do not have
        name, type, origin, frame, axis, offset = "s", "S", np.eye(4), np.eye(4), np.array([0.0, 0.0, 1.0]), 0.0
        pitch = 0.0

    with pytest.raises(ModelError, match="s.*type.*'S'"):
        compile_kinematics([Spherical()], np.eye(4), np.eye(4))


def test_one_compiled_array_owned_by_the_model():
    """The kinematics and dynamics kernels read the same array; the dyn block is a read-only view of it."""
    robot = kd.load("puma560")
    assert robot._kin is robot._kd
    assert np.shares_memory(robot._dyn, robot._kd) and not robot._dyn.flags.writeable
    assert robot._kd.shape == (robot.n + 2, abi.KD_WIDTH)


def test_the_compiled_array_is_read_only_and_the_kernels_take_it_as_it_is():
    """``_kin``/``_kd`` is not writeable (writing raises); the kernels are compiled for read-only arrays, one copy."""
    robot = kd.load("ur5")
    assert not robot._kin.flags.writeable and not robot._kd.flags.writeable
    with pytest.raises(ValueError, match="read-only"):
        robot._kd[0, abi.OFFSET] = 1.0
    with pytest.raises(ValueError, match="read-only"):
        robot._kin[: robot.n, abi.TYPE] = abi.PRISMATIC
    K, D = load("kinematics"), load("dynamics")
    for kernel in (K.fk, K.jacobian, D.rnea, D.crba, D.aba, D.coriolis):
        kernel = kernel.resolve() if hasattr(kernel, "resolve") else kernel  # a deferred kernel: compile it
        assert len(kernel.signatures) == 1 and not kernel.signatures[0][0].mutable, kernel
    q, out = np.full(6, 0.2), np.empty(6)
    assert D.rnea(robot._kd, q, q, q, out) == abi.OK
    again = np.empty(6)
    assert D.rnea(robot._kd.copy(), q, q, q, again) == abi.OK   # a writable array converts: same compiled copy
    assert np.array_equal(out, again) and len(load("dynamics").rnea.signatures) == 1


def test_derived_caches_live_with_the_model():
    """The IK setup and the closed-form match are kept on the model; a pickled copy rebuilds them identically."""
    import pickle

    robot = kd.Robot(kd.load("ur5").joints, kd.load("ur5").links, name="fresh-ur5")
    assert not robot._derived
    T = robot.fk(np.full(6, 0.3))
    sol = robot.ik(T, q0=np.zeros(6), restarts=0)
    assert "ik_setup" in robot._derived
    from kinedyn.kinematics.ik_closed import family_of
    assert family_of(robot) is family_of(robot) and "closed_form" in robot._derived
    copy = pickle.loads(pickle.dumps(robot, protocol=5))
    assert not copy._derived
    again = copy.ik(T, q0=np.zeros(6), restarts=0)
    assert np.array_equal(sol.q, again.q)
