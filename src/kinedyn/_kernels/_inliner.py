"""numba's IR inliner made linear for the kernels, which inline small helpers into one another many times.

The kernels inline their helpers at numba's IR level (``inline="always"``:
a 12-tuple pose step inlined in a loop is what makes an entry point as fast
as one hand-written function). numba's inliner (``numba.core.
inline_closurecall.InlineWorker``, 0.58 to 0.68 at least) spends most of a
first compile on two things, measured on a first ``fk`` + ``rnea`` of the
Puma 560 with an empty cache (4.9-5.5 + 8.1-8.4 CPU s over three runs; LLVM
took about 0.7 s of it):

* **copying the callee.** ``inline_ir`` deep-copies the callee's IR block by
  block, each with a fresh memo, so each block drags a copy of the whole
  function scope (every variable) along: blocks x variables, and a helper
  that inlines helpers has many of both. One memo for all the blocks of
  one copy makes it linear (it is what ``copy.deepcopy`` of the whole IR
  would do; the blocks share one scope, as ``inline_ir`` asserts).
* **rebuilding the callee.** ``inline_function`` runs numba's untyped
  passes over the callee again at every call site (bytecode to IR, its own
  inlines, SSA off); ``next_pose_inline`` is rebuilt for every entry point.
  :func:`install` keeps the result per helper of ``kinedyn._kernels``; the
  inliner copies it before it changes anything (its first statement).

With both, the same two first compiles take 3.3-3.6 + 4.8-5.3 CPU s and
give the same results, bit for bit (``tests/test_inliner.py``; every kernel
test compiles through it).
Like :mod:`._cache`, this changes numba's behaviour only if its internals
are exactly what is expected (the source lines replaced are checked); else
nothing is installed and numba compiles as it always did, only slower.
Other numba users in the process are not affected by the second change
(only our helpers are remembered) and only made faster by the first.
"""

from __future__ import annotations

import inspect
import re
import textwrap

PREFIX = __name__.rsplit(".", 1)[0] + "."
_state: dict = {"installed": None, "memo": {}}

#: The lines of ``InlineWorker.inline_ir``'s ``copy_ir`` that copy block by block, each with a fresh memo.
COPY_LINE = "new_block = copy.deepcopy(the_ir.blocks[block_label])"
BLOCKS_LINE = re.compile(r"\n([ \t]*)kernel_copy\.blocks = \{\}\n")


def linear_source(source: str) -> str | None:
    """``inline_ir``'s source with one deepcopy memo per copied IR, or None if it is not the expected source."""
    if source.count(COPY_LINE) != 1 or len(BLOCKS_LINE.findall(source)) != 1 or "memo" in source:
        return None
    source = BLOCKS_LINE.sub(lambda m: f"\n{m[1]}kernel_copy.blocks = {{}}\n{m[1]}memo = {{}}\n", source)
    return source.replace(COPY_LINE, COPY_LINE[:-1] + ", memo)")


def linear_inline_ir(worker_class):
    """``worker_class.inline_ir`` compiled from :func:`linear_source`, or None if its source is not as expected."""
    try:
        source = linear_source(textwrap.dedent(inspect.getsource(worker_class.inline_ir)))
        module = inspect.getmodule(worker_class)
    except (OSError, TypeError):  # pragma: no cover - numba installed without its sources
        return None
    if source is None:
        return None
    namespace: dict = {}
    exec(compile(source, f"<kinedyn linear {module.__name__}.inline_ir>", "exec"), vars(module), namespace)
    return namespace.get("inline_ir")


def remembered_untyped_passes(original):
    """``run_untyped_passes`` that builds the IR of each helper of ours once per set of compiler flags."""
    memo = _state["memo"]

    def run_untyped_passes(self, func, enable_ssa=False):
        if not (getattr(func, "__module__", None) or "").startswith(PREFIX):
            return original(self, func, enable_ssa)
        flags = re.sub(r"enable_ssa=\w+,? ?", "", repr(self.flags))  # the runner sets it from its argument
        key = (func, enable_ssa, flags, repr(sorted(self.locals.items())))
        ir = memo.get(key)
        if ir is None:
            ir = memo[key] = original(self, func, enable_ssa)
        return ir

    run_untyped_passes.__doc__ = original.__doc__
    run_untyped_passes._kinedyn = True
    return run_untyped_passes


def install() -> bool:
    """Make numba's inliner linear (see the module docstring); True if installed, False if numba differs."""
    if _state["installed"] is not None:
        return _state["installed"]
    try:
        from numba.core.inline_closurecall import InlineWorker
    except ImportError:  # pragma: no cover - numba is a dependency
        _state["installed"] = False
        return False
    inline_ir = linear_inline_ir(InlineWorker)
    runner = getattr(InlineWorker, "run_untyped_passes", None)
    if inline_ir is None or runner is None or "func" not in inspect.signature(runner).parameters:
        _state["installed"] = False
        return False
    InlineWorker.inline_ir = inline_ir
    InlineWorker.run_untyped_passes = remembered_untyped_passes(runner)
    _state["installed"] = True
    return True
