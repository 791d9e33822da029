"""Kernels compiled at first use, and a report of each compilation as it starts.

:func:`kernel` is ``numba.njit`` deferred: importing a kernel module compiles
nothing; a kernel is compiled (or loaded from numba's disk cache) the first
time the Python side reaches it through :class:`kinedyn._kernels.Lazy`, so a
command compiles only the kernels it calls (``kinedyn fk`` compiles one).
Before a kernel is compiled, the deferred kernels its code reaches through
its globals (the compiled cores of the batched twins, say) are resolved
first, since numba must type them.

Whether numba compiles or loads from its cache is numba's own decision; the
listener installed by :func:`watch` hears numba's ``numba:compile`` event,
which numba raises only on a cache miss, and tells the notifier which kernel
group (module) and which of its kernels is being compiled: "dynamics 3 of 9
(rnea_ext)". A warm run raises no event, so it prints nothing.
"""

from __future__ import annotations

import sys
import threading
import time
import types

from . import _inliner

PREFIX = __name__.rsplit(".", 1)[0] + "."

#: Compile units (kernel x explicit signature) of each group, registered as the modules are imported.
UNITS: dict[str, int] = {}
_lock = threading.RLock()  # re-entrant: building a kernel builds the kernels it calls
_state = {"notifier": None, "observer": None, "before_compile": None, "watching": False, "count": 0, "seconds": 0.0,
          "done": {}}


def group_of(module: str) -> str:
    """``"kinedyn._kernels.dynamics"`` -> ``"dynamics"``."""
    return module[len(PREFIX):] if module.startswith(PREFIX) else module


class Deferred:
    """A kernel that numba compiles (or loads from its disk cache) on first use, not at import.

    ``resolve()`` returns the numba dispatcher (built once) and puts it in
    place of this object in the kernel's module, so later lookups get the
    dispatcher itself: no extra cost per call. Calling the object resolves it
    too (a slower route, for code that imported the name directly).
    """

    def __init__(self, py_func, signatures, options):
        self.py_func = py_func
        self.signatures = signatures
        self.options = options
        self.dispatcher = None
        self.__name__ = py_func.__name__
        self.__qualname__ = py_func.__qualname__
        self.__module__ = py_func.__module__
        self.__doc__ = py_func.__doc__

    def resolve(self):
        """The numba dispatcher, compiled (or loaded from the cache) now if it was not yet."""
        if self.dispatcher is None:
            from numba.core.compiler_lock import global_compiler_lock

            with global_compiler_lock, _lock:  # numba's lock first, as when numba types a Deferred (no deadlock)
                if self.dispatcher is None:
                    self.dispatcher = _build(self)
        return self.dispatcher

    def __call__(self, *args):
        return self.resolve()(*args)

    def __repr__(self) -> str:
        state = "compiled" if self.dispatcher is not None else "not compiled yet"
        return f"<kernel {group_of(self.__module__)}.{self.__name__} ({state})>"


def kernel(signatures=None, **options):
    """``numba.njit(signatures, **options)``, compiled at first use (see :class:`Deferred`).

    Parameters
    ----------
    signatures : str or list of str, optional
        numba signatures; with them, arguments of other types raise
        ``TypeError`` (nothing else is compiled). Without them the kernel is
        compiled for the argument types of its first call.
    **options
        ``numba.njit`` options (``cache=True``, ``parallel=True``, ...).

    >>> from kinedyn._kernels._compile import kernel
    >>> @kernel("float64(float64)", cache=False)
    ... def twice(x):
    ...     return 2.0 * x
    >>> twice.dispatcher is None
    True
    >>> twice.resolve()(1.5)
    3.0
    """
    if isinstance(signatures, str):
        signatures = [signatures]
    _make_typeable()
    _inliner.install()  # before anything of ours is compiled

    def wrap(py_func):
        group = group_of(py_func.__module__)
        UNITS[group] = UNITS.get(group, 0) + (len(signatures) if signatures else 1)
        return Deferred(py_func, list(signatures) if signatures else None, options)

    return wrap


def _make_typeable() -> None:
    """Let numba type a :class:`Deferred` met as a global (in jitted code that did not come through ``Lazy``).

    numba then builds it on the spot and types the call as one to its dispatcher, so any ``@njit``
    function may call our kernels, not only those built through :func:`_prepare`.
    """
    if _state.get("typeable"):
        return
    from numba.core.typing.typeof import typeof_impl

    @typeof_impl.register(Deferred)
    def _typeof_deferred(value, context):
        return typeof_impl(value.resolve(), context)

    _state["typeable"] = True


def _build(deferred: Deferred):
    from numba import njit

    watch()
    _prepare(deferred.py_func, set())
    if _state["before_compile"] is not None:  # e.g. wait for a helper process compiling this very kernel
        _state["before_compile"](group_of(deferred.__module__), deferred.__name__)
    dispatcher = njit(**deferred.options)(deferred.py_func)  # what njit(signatures) does, in two steps:
    _announce_saves(dispatcher)
    if deferred.signatures:
        from numba.core import typeinfer

        with typeinfer.register_dispatcher(dispatcher):
            for signature in deferred.signatures:
                dispatcher.compile(signature)
            dispatcher.disable_compile()
    module = sys.modules.get(deferred.py_func.__module__)
    if module is not None and getattr(module, deferred.__name__, None) is deferred:
        setattr(module, deferred.__name__, dispatcher)
    return dispatcher


def _announce_saves(dispatcher) -> None:
    """Tell the observer ``end`` once numba has *saved* a compilation to its cache (numba's compile event
    ends before the save, and another process waiting for the kernel must find it on disk)."""
    cache = getattr(dispatcher, "_cache", None)
    save = getattr(cache, "save_overload", None)
    if save is None:  # pragma: no cover - other numba internals: the compile event's end is used instead
        return
    func = dispatcher.py_func

    def save_then_tell(sig, data):
        try:
            save(sig, data)
        finally:
            if _state["observer"] is not None:
                _state["observer"]("end", group_of(func.__module__), func.__name__)

    cache.save_overload = save_then_tell
    dispatcher._kinedyn_announces = True


def _prepare(func, seen: set) -> None:
    """Resolve every deferred kernel that ``func``'s code reaches through globals, helpers included."""
    codes = [func.__code__]
    names = func.__globals__
    while codes:
        code = codes.pop()
        codes.extend(c for c in code.co_consts if isinstance(c, types.CodeType))
        for name in code.co_names:
            obj = names.get(name)
            if isinstance(obj, Deferred):
                names[name] = obj.resolve()
            elif hasattr(obj, "py_func") and hasattr(obj, "targetoptions") and id(obj) not in seen:
                seen.add(id(obj))  # a numba dispatcher (an inlined helper, say): look at its globals too
                _prepare(obj.py_func, seen)


def set_notifier(fn) -> None:
    """Call ``fn(message)`` each time numba starts compiling one of our kernels (``None``: stop)."""
    _state["notifier"] = fn


def set_observer(fn) -> None:
    """Call ``fn(phase, group, name)``: ``"start"`` when numba starts compiling a kernel of ours, ``"end"`` once
    it has written the result to its disk cache (so that another process can load it from there)."""
    _state["observer"] = fn


def set_before_compile(fn) -> None:
    """Call ``fn(group, name)`` before a deferred kernel is built (compiled or loaded from the cache)."""
    _state["before_compile"] = fn


def compiled() -> tuple[int, float]:
    """``(kernels compiled, seconds spent compiling them)`` in this process so far (cache misses only)."""
    return _state["count"], _state["seconds"]


def watch() -> bool:
    """Listen to numba's compile events (once per process); False if this numba has none."""
    if _state["watching"]:
        return True
    try:
        from numba.core import event
    except ImportError:  # pragma: no cover - numba is a dependency
        return False
    if not hasattr(event, "Listener") or not hasattr(event, "register"):  # pragma: no cover - older numba
        return False
    event.register("numba:compile", _listener_class(event.Listener)())
    _state["watching"] = True
    return True


def _listener_class(base):
    class CompileListener(base):
        """Counts our kernels' compilations (numba raises the event on cache misses only) and tells the notifier."""

        def __init__(self):
            self.started = []

        def on_start(self, event):
            func = getattr(event.data.get("dispatcher"), "py_func", None)
            module = getattr(func, "__module__", "") or ""
            if not module.startswith(PREFIX):
                return
            group = group_of(module)
            done = _state["done"]
            done[group] = done.get(group, 0) + 1
            _state["count"] += 1
            self.started.append(time.perf_counter())
            total = max(UNITS.get(group, 0), done[group])
            if _state["observer"] is not None:
                _state["observer"]("start", group, func.__name__)
            if _state["notifier"] is not None:
                _state["notifier"](f"compiling kernels, first run only (then cached on disk): {group} {done[group]}"
                                   f" of {total} ({func.__name__})")

        def on_end(self, event):
            func = getattr(event.data.get("dispatcher"), "py_func", None)
            if not (getattr(func, "__module__", "") or "").startswith(PREFIX) or not self.started:
                return
            t0 = self.started.pop()
            if not self.started:
                _state["seconds"] += time.perf_counter() - t0
            disp = event.data.get("dispatcher")
            failed = (getattr(event, "_exc_details", None) or (None,))[0] is not None  # (numba's is_failed is inverted)
            if _state["observer"] is not None and (not getattr(disp, "_kinedyn_announces", False) or failed):
                _state["observer"]("end", group_of(func.__module__), func.__name__)

    return CompileListener
