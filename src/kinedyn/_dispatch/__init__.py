"""The one boundary between the public functions and the numba kernels: fast path, validating path, batches.

Every kinematics and dynamics wrapper (fk, fk_all, jacobian, jacobian_dot, acceleration, rnea, fdyn,
inertia, coriolis, gravity_torques) is one call of a function here:

1. **fast path**: ndarray arguments go, with every option (``friction=``, ``gravity=``, ``f_ext=``,
   ``link=``, ``point=``, ``frame=``), straight to a kernel entry point that takes the option as an
   argument or flag. The kernels' explicit signatures refuse other dtypes and layouts (``TypeError``);
   the kernels check lengths and the finiteness of inputs and result (status codes of
   :mod:`._kernels.abi`). Passing an array to a kernel costs about 0.1 µs, so an option entry point
   takes at most two arrays more than the default one.
2. **validating path** (lists, ints, read-only or strided arrays, batches, a refused status): every
   argument is validated once (:mod:`._validate`: shapes, finiteness; complex, bool, str, datetime
   and object arrays refused naming the argument), then the single or batched kernel runs.
3. **finite results**: a result that overflowed from finite inputs (``rnea(qd=1e200)``) raises
   :class:`~kinedyn.errors.NonFiniteError` naming the largest input.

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
