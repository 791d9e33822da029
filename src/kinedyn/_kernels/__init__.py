"""numba kernels over the compiled model arrays: the only place with ``@njit``.

Nothing here imports numba at ``import kinedyn``: each kernel module is
imported on first use through a :class:`Lazy` namespace, and each kernel in
it is compiled (or loaded from numba's on-disk cache) when it is first
called there (:func:`._compile.kernel`), then found by a plain attribute
lookup. So a command compiles only the kernels it calls. Each time numba
starts compiling one of them (a cache miss: numba's own ``numba:compile``
event, never a guess from timing), the callable given to
:func:`set_compile_notifier` is told which group and kernel, "dynamics 3 of
9 (rnea_ext)", so the CLI can show progress. Cached kernels are stamped with
a hash of all kernel files (see :mod:`._cache`), so editing one never leaves
another's cache stale.
"""

from __future__ import annotations

import importlib
import sys

from ._compile import Deferred, compiled  # noqa: F401 - compiled: the CLI's summary


def set_compile_notifier(fn) -> None:
    """Call ``fn(message)`` each time numba starts compiling a kernel (never when it loads one from its cache).

    >>> from kinedyn._kernels import set_compile_notifier
    >>> set_compile_notifier(None)  # no notes (the default)
    """
    from ._compile import set_notifier

    set_notifier(fn)


def load(module: str):
    """Import ``kinedyn._kernels.<module>`` (its kernels are compiled on first use, see :class:`Lazy`)."""
    full = f"{__name__}.{module}"
    if full in sys.modules:
        return sys.modules[full]
    from . import _cache, _compile

    _cache.install()
    _compile.watch()
    return importlib.import_module(full)


class Lazy:
    """Attribute access to a kernel module that is imported on first access; kernels compile on first call.

    The first access imports the module and binds its names on this namespace (a kernel not built yet
    as a :class:`FirstCall` stand-in), then turns the namespace into a :class:`LoadedKernels`, a plain
    class: later lookups are plain attribute reads, without the ``__getattr__`` hook (which costs about
    35 ns per lookup, a tenth of a kernel call's own cost).
    """

    def __init__(self, module: str):
        object.__setattr__(self, "_module", module)

    def __getattr__(self, name):
        if name.startswith("__"):  # copy, pickle and inspect probes: not a kernel, and no numba import for them
            raise AttributeError(name)
        module = load(self._module)
        for key, value in vars(module).items():
            if not key.startswith("__"):
                object.__setattr__(self, key, FirstCall(self, key, value) if isinstance(value, Deferred) else value)
        self.__class__ = LoadedKernels
        return getattr(self, name)


class LoadedKernels:
    """A :class:`Lazy` namespace once its module is imported: the module's names as plain attributes."""

    def __repr__(self) -> str:
        return f"<kernels {self._module}>"


class FirstCall:
    """A kernel on a :class:`Lazy` namespace before its first call, which builds it (compiles it, or loads it
    from numba's cache) and puts the numba dispatcher itself in its place on the namespace."""

    __slots__ = ("namespace", "name", "deferred")

    def __init__(self, namespace, name: str, deferred: Deferred):
        self.namespace, self.name, self.deferred = namespace, name, deferred

    def resolve(self):
        """The numba dispatcher, built now if it was not yet, and bound on the namespace."""
        dispatcher = self.deferred.resolve()
        object.__setattr__(self.namespace, self.name, dispatcher)
        return dispatcher

    def __call__(self, *args):
        return self.resolve()(*args)


kinematics = Lazy("kinematics")
kinematics_batch = Lazy("kinematics_batch")
