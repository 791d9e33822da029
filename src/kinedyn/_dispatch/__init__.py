"""The one boundary between the public functions and the numba kernels: fast path, validating path, batches.

Every kinematics and dynamics function (fk, fk_all, jacobian, jacobian_dot, acceleration, rnea, fdyn,
inertia, coriolis, gravity_torques) *is* a function here: its public module binds the name to it with
:func:`public` (the stub there holds the signature and the docstring), and the ``Robot`` method is the
same function again. So a call is one Python frame and one kernel call:

1. **fast path**: ndarray arguments go, with every option (``friction=``, ``gravity=``, ``f_ext=``,
   ``link=``, ``point=``, ``frame=``), straight to the kernel entry point with the fewest array
   arguments for the options given (passing an array to a kernel costs about 0.1 µs, more than an
   option's own work): an option takes at most one array more than the default call. The kernels'
   explicit signatures refuse other dtypes and layouts (``TypeError``); the kernels check lengths and
   the finiteness of inputs and result (status codes of :mod:`._kernels.abi`).
2. **validating path** (lists, ints, read-only or strided arrays, batches, a refused status): every
   argument is validated once (:mod:`._validate`: shapes, finiteness; complex, bool, str, datetime
   and object arrays refused naming the argument), then the single or batched kernel runs.
3. **finite results**: a result that overflowed from finite inputs (``rnea(qd=1e200)``) raises
   :class:`~kinedyn.errors.NonFiniteError` naming the largest input.
4. **joint limits**: the kernels compare ``q`` with the model's padded limits after computing and say
   ``OUTSIDE_LIMITS`` (a batched kernel returns how many configurations are outside); the result is
   returned after a :class:`~kinedyn.errors.JointLimitWarning` (:mod:`.limits`), unless the call is
   kinedyn's own (a simulation, a search) or ``q`` names a configuration. So every ``q`` is checked,
   at no cost when it is inside.

Nothing here imports numba: the kernel modules load on first use (:class:`._kernels.Lazy`).
"""

from .._kernels.abi import FEXT, FEXT_SHARED, FRICTION, LOCAL, MODEL_GRAVITY  # noqa: F401 - the flag bits
from .args import (STATUS, fext_arg, finite_result, friction_flag, gravity_arg, joint_vectors,  # noqa: F401
                   link_code, public, shaped)
from .dynamics import coriolis, fdyn, gravity_torques, inertia, rnea  # noqa: F401
from .kinematics import acceleration, fk, fk_all, jacobian, jacobian_dot  # noqa: F401

__all__ = ["FRICTION", "FEXT", "MODEL_GRAVITY", "FEXT_SHARED", "LOCAL", "STATUS", "rnea", "fdyn", "gravity_torques",
           "inertia", "coriolis", "fk", "fk_all", "jacobian", "jacobian_dot", "acceleration", "link_code",
           "friction_flag", "gravity_arg", "fext_arg", "joint_vectors", "shaped", "finite_result", "public"]
