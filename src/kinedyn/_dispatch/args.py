"""Arguments of the dispatch: the helpers of the validating path, and the kernel modules (loaded on first use)."""

from __future__ import annotations

import inspect

import numpy as np

from .._kernels import Lazy
from .._kernels.abi import (FEXT, FEXT_SHARED, FRICTION, LOCAL, MODEL_GRAVITY, OK, OUTSIDE_LIMITS, OVERFLOW, SINGULAR,
                            STATUS_NAMES)
from .._validate import as_array, as_batch, as_like, as_q
from ..errors import ArgumentError, NonFiniteError, ShapeError
from .limits import warn_user

DYN = Lazy("dynamics")
DYN_BATCH = Lazy("dynamics_batch")
KIN = Lazy("kinematics")
KIN_BATCH = Lazy("kinematics_batch")
ACC = Lazy("acceleration")
ACC_BATCH = Lazy("acceleration_batch")

#: What each kernel status means (the flag bits, the frame code ``LOCAL`` and the codes are :mod:`._kernels.abi`'s).
STATUS = STATUS_NAMES

_NO_FEXT = np.zeros((0, 6))


# -- argument helpers of the validating path --------------------------------------------------------------------

def friction_flag(friction) -> int:
    """``FRICTION`` or 0 for ``friction`` True/False, else an :class:`ArgumentError`."""
    if friction is True or friction is False or isinstance(friction, np.bool_):
        return FRICTION if friction else 0
    raise ArgumentError(f"friction: expected True or False, got {friction!r}")


def gravity_arg(robot, gravity):
    """``(g, flag)``: a writable (3,) vector and the ``MODEL_GRAVITY`` flag when ``gravity`` is None."""
    if gravity is None:
        return robot._zero3, MODEL_GRAVITY
    if isinstance(gravity, (int, float, np.integer, np.floating)) and not isinstance(gravity, bool) \
            and gravity == 0:
        return np.zeros(3), 0
    return as_array(gravity, "gravity", (3,)), 0


def fext_arg(robot, f_ext, count: int, batched: bool):
    """``(F, flags)`` for the kernels: (n, 6) or (N * n, 6) rows ``[f; m]``, and FEXT / FEXT_SHARED."""
    if f_ext is None:
        return _NO_FEXT, 0
    n = robot.n
    F, many = as_batch(f_ext, "f_ext", (n, 6))
    if not many:
        return F[0], FEXT | (FEXT_SHARED if batched else 0)
    if not batched:
        raise ShapeError(f"f_ext: expected shape ({n}, 6) like q, got {F.shape}")
    if len(F) != count:
        raise ShapeError(f"f_ext: expected shape ({count}, {n}, 6) like q, got {F.shape}")
    return F.reshape(count * n, 6), FEXT


def joint_vectors(robot, q, named):
    """``q`` and its companions ``[(value, name), ...]`` as (N, n) arrays, and whether it was a batch."""
    Q, batched = as_q(robot, q)
    return Q, batched, [as_like(robot, x, name, len(Q), batched) for x, name in named]


def shaped(out: np.ndarray, batched: bool) -> np.ndarray:
    """The first item of a one-item batch, else the batch."""
    return out if batched else out[0]


def link_of(robot, link) -> int:
    """The link index 0..n+1 of ``link`` (a non-negative int below the tool's is taken as it is)."""
    if link.__class__ is int and 0 <= link < robot._tool_index:
        return link
    return robot.link_index(link)


def link_code(robot, link, frame) -> tuple[int, int]:
    """``(k, code)``: the link index 0..n+1 and the kernels' code (``k``, plus :data:`LOCAL` for ``"end"``)."""
    k = robot._tool_index if link is None else link_of(robot, link)
    if frame == "base":
        return k, k
    if frame == "end":
        return k, k + LOCAL
    raise ArgumentError(f"frame: expected 'base' or 'end', got {frame!r}")


def _point(robot, point):
    return robot._zero3 if point is None else as_array(point, "point", (3,))  # a writable (3,) for the kernels


def finite_result(what: str, out: np.ndarray, inputs) -> np.ndarray:
    """``out`` if it is finite, else a :class:`NonFiniteError` naming the largest of ``inputs`` ``[(name, array)]``."""
    if np.isfinite(out).all():
        return out
    raise _overflow(what, inputs)


def _overflow(what: str, inputs) -> NonFiniteError:
    sizes = [(float(np.max(np.abs(x), initial=0.0)), name) for name, x in inputs if x is not None]
    size, name = max(sizes) if sizes else (0.0, "the model")
    return NonFiniteError(f"{what}: the result is not finite although every input is: it overflowed; the largest"
                          f" input is {name} (up to {size:.3g} in magnitude); use smaller values")


def public(dispatch):
    """Decorator: the public function documented by the decorated stub *is* ``dispatch`` (no call layer more).

    The stub, in its public module, states the signature and the docstring; its body never runs. The
    name is bound to ``dispatch`` itself, which takes the docstring, so ``robot.fk``,
    ``kinedyn.kinematics.fk`` and the dispatch's fk are one function object. The two signatures must
    agree (names, kinds and defaults), else this raises at import.
    """
    def bind(stub):
        def params(fn):
            return [(p.name, p.kind, p.default) for p in inspect.signature(fn).parameters.values()]

        if params(stub) != params(dispatch):
            raise TypeError(f"{stub.__module__}.{stub.__name__}: the stub's signature {inspect.signature(stub)}"
                            f" is not the dispatch's {inspect.signature(dispatch)}")
        dispatch.__doc__, dispatch.__module__ = stub.__doc__, stub.__module__
        dispatch.__annotations__ = dict(stub.__annotations__)
        return dispatch

    return bind


def outside(robot, q, out, depth: int = 2):
    """``out``, after the warning that ``q`` is outside the joint limits (a kernel's ``OUTSIDE_LIMITS``).

    ``depth`` (see :func:`.limits.warn_user`): 2 when the public function calls this directly.
    """
    warn_user(robot, q, depth)
    return out


def result(what, status, robot, q, out, inputs, singular=None, where="", depth: int = 2):
    """``out`` for a kernel's ``status`` on validated input: raise for an error, warn for ``OUTSIDE_LIMITS``.

    After validation only ``OVERFLOW``, ``SINGULAR`` (ABA) and ``OUTSIDE_LIMITS`` remain.
    """
    if status == OK:
        return out
    if status == OUTSIDE_LIMITS:
        return outside(robot, q, out, depth + 1)   # one frame more: result, then outside
    if status == SINGULAR and singular is not None:
        raise singular(robot, where)
    if status == OVERFLOW:
        raise _overflow(what, inputs)
    # validated arguments cannot be refused: a disagreement between Python and the kernels
    raise RuntimeError(f"{what}: kernel status {status} ({STATUS.get(status, 'unknown')}) on validated input")


def batch_result(what, outside_count, robot, q, out, inputs, depth: int = 2):
    """A batched kernel's ``out`` if finite (see :func:`finite_result`), after the joint-limit warning if
    ``outside_count`` (its return value: configurations outside their limits) is not 0."""
    out = finite_result(what, out, inputs)
    if outside_count:
        warn_user(robot, q, depth)
    return out
