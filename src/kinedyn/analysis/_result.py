"""Shared pieces of the result dataclasses: ``to_dict`` with plain Python values, number formatting."""

from __future__ import annotations

from dataclasses import fields

import numpy as np


def plain(x):
    """``x`` with arrays, numpy scalars and nested results as lists, floats, ints; non-finite floats as None."""
    if hasattr(x, "to_dict"):
        return plain(x.to_dict())
    if isinstance(x, dict):
        return {str(k): plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [plain(v) for v in x]
    if isinstance(x, np.ndarray):
        return plain(x.tolist())
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        x = float(x)
        return x + 0.0 if np.isfinite(x) else None
    return x


class Result:
    """Mixin: ``to_dict()`` over the dataclass fields (``None`` for infinite values, e.g. unbounded axes)."""

    def to_dict(self) -> dict:
        return {f.name: plain(getattr(self, f.name)) for f in fields(self)}


def num(x, digits: int = 4) -> str:
    """A number to ``digits`` significant digits (``-0`` as ``0``)."""
    if x is None:
        return "-"
    x = float(x)
    if not np.isfinite(x):
        return "unbounded" if x > 0 else "-unbounded"
    return f"{x + 0.0:.{digits}g}"


def vec(v, digits: int = 4, zero: float = 1e-13) -> str:
    """A vector as ``[a, b, c]``; entries below ``zero`` times the largest printed as 0."""
    v = np.asarray(v, dtype=float).ravel()
    big = float(np.abs(v).max()) if v.size else 0.0
    return "[" + ", ".join("0" if abs(c) <= zero * big or c == 0 else f"{c + 0.0:.{digits}g}" for c in v) + "]"


def joints_text(indices) -> str:
    """``joints 1-3`` / ``joint 2`` / ``joints 1, 3`` from 0-based indices."""
    idx = [int(i) + 1 for i in indices]
    if not idx:
        return "no joints"
    if len(idx) == 1:
        return f"joint {idx[0]}"
    if idx == list(range(idx[0], idx[-1] + 1)):
        return f"joints {idx[0]}-{idx[-1]}"
    return "joints " + ", ".join(map(str, idx))


def check_answer(x, residual, given, name: str, what: str, index) -> None:
    """Never a status with an infinite answer: a :class:`NonFiniteError` naming the input that overflowed.

    A finite but huge ``twist`` (or ``tau``, e.g. 1e308) can overflow in the
    solve; the answer would be inf or NaN under a "unique" status.
    """
    if np.isfinite(x).all() and np.isfinite(residual).all():
        return
    from ..errors import NonFiniteError

    at = "" if index is None else f" (configuration {index})"
    size = float(np.max(np.abs(given))) if given.size else 0.0
    raise NonFiniteError(f"{name}: the {what} overflow (not finite) for this {name}{at}, whose largest component is"
                         f" {size:.3g}; scale it down (the problem is linear: the answer scales with it)")


def overflow_checked(solver):
    """Run ``solver`` without numpy's overflow warnings: its answers are checked with :func:`check_answer` instead."""
    import functools

    @functools.wraps(solver)
    def run(*args, **kwargs):
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            return solver(*args, **kwargs)

    return run
