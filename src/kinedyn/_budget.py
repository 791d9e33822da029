"""Budgets: how much work and memory one call may ask for, checked before the work starts.

An option such as ``--dt 1e-12``, ``--samples 1e10`` or ``--find 1e8`` asks for
more samples, starts or memory than any machine has. Each count is checked
against its cap here (and the memory the call would allocate is estimated
before allocating), and a request over a cap is an
:class:`~kinedyn.errors.ArgumentError` naming the argument (or option) and
the cap, instead of a ``MemoryError``, an ``OverflowError`` or a hang.

The caps (:data:`CAPS`) are generous for real use; change one for a process
with :func:`caps` (a context manager) if a machine can take more.

This module sits at the bottom layer, beside ``errors``, ``_io`` and
``_validate`` (DESIGN.md lists those three; budgets are argument checking of
the same kind, kept apart so the kernel branch's ``_validate`` is untouched).

>>> samples(1.0, 0.01, "dt")
101
>>> try:
...     samples(1.0, 1e-12, "--dt")
... except ArgumentError as err:
...     print(err)
--dt: 1 s every 1e-12 s is 1e+12 samples, over the cap of 10000000 samples
"""

from __future__ import annotations

import contextlib
import math
import numbers

from .errors import ArgumentError

__all__ = ["CAPS", "caps", "count", "samples", "memory"]

#: The caps. ``samples``: samples of one trajectory, simulation or sweep; ``iterations``: iterations of an
#: iterative solver; ``restarts``: restarts of IK; ``starts``: random starts of a search; ``evaluations``:
#: right-hand-side evaluations of one simulation; ``bytes``: memory one call may allocate for its results.
CAPS = {
    "samples": 10_000_000,
    "iterations": 1_000_000,
    "restarts": 100_000,
    "starts": 1_000_000,
    "evaluations": 200_000,
    "bytes": 4 * 2**30,
}


@contextlib.contextmanager
def caps(**changes):
    """Change :data:`CAPS` for a ``with`` block, e.g. ``caps(samples=10**8)``."""
    unknown = set(changes) - set(CAPS)
    if unknown:
        raise ArgumentError(f"caps: unknown budgets {sorted(unknown)}; expected some of {sorted(CAPS)}")
    saved = dict(CAPS)
    for key, value in changes.items():
        if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value <= 0:
            raise ArgumentError(f"caps: {key}: expected a positive integer, got {value!r}")
        CAPS[key] = int(value)
    try:
        yield CAPS
    finally:
        CAPS.clear()
        CAPS.update(saved)


def count(x, name: str, kind: str, low: int = 1) -> int:
    """``x`` as an int in ``[low, CAPS[kind]]``, or an ArgumentError naming ``name`` and the cap.

    >>> count(100, "--find", "starts", low=0)
    100
    """
    if isinstance(x, bool) or not isinstance(x, numbers.Integral):
        if isinstance(x, float) and x.is_integer():
            x = int(x)
        else:
            raise ArgumentError(f"{name}: expected an integer, got {x!r}")
    x = int(x)
    if x < low:
        raise ArgumentError(f"{name}: expected an integer >= {low}, got {x}")
    if x > CAPS[kind]:
        raise ArgumentError(f"{name}: {x} is over the cap of {CAPS[kind]} {kind}")
    return x


def samples(duration: float, dt: float, name: str = "dt") -> int:
    """Number of samples ``ceil(duration / dt) + 1``, refused over the cap before anything is allocated."""
    duration, dt = float(duration), float(dt)
    if not (math.isfinite(dt) and dt > 0):
        raise ArgumentError(f"{name}: expected a positive time step in seconds, got {dt!r}")
    with_ratio = duration / dt if math.isfinite(duration) else math.inf
    if not math.isfinite(with_ratio) or with_ratio + 1 > CAPS["samples"]:
        raise ArgumentError(f"{name}: {duration:.6g} s every {dt:.6g} s is {with_ratio:.3g} samples, over the cap"
                            f" of {CAPS['samples']} samples")
    return int(math.ceil(with_ratio - 1e-9)) + 1


def memory(nbytes: float, name: str, what: str = "its results") -> None:
    """Refuse a call that would allocate more than ``CAPS["bytes"]`` for ``what`` (estimated beforehand)."""
    if not nbytes <= CAPS["bytes"]:
        raise ArgumentError(f"{name}: this would allocate about {nbytes / 2**30:.3g} GiB for {what}, over the cap of"
                            f" {CAPS['bytes'] / 2**30:.3g} GiB")
