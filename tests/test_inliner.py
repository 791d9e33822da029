"""numba's IR inliner made linear (``kinedyn._kernels._inliner``): installed, and the same code comes out."""

import inspect

import numpy as np
from numba import njit
from numba.core.inline_closurecall import InlineWorker

from kinedyn._kernels import _inliner
from kinedyn._kernels.spatial_ops import add6


@njit(inline="always")
def _leaf(x, y):
    if x > y:
        return x * y, x - y
    return x + y, y - x


@njit(inline="always")
def _middle(x, y):
    a, b = _leaf(x, y)
    if a > 0.0:
        c, d = _leaf(b, a)
    else:
        c, d = _leaf(a, -b)
    return c + d, c * d


@njit(inline="always")
def _outer(x, y):
    s = 0.0
    for k in range(3):
        a, b = _middle(x + k, y - k)
        s += a - b
    return s


@njit
def _inlined(xs, ys):
    out = np.empty(xs.shape[0])
    for i in range(xs.shape[0]):
        out[i] = _outer(xs[i], ys[i])
    return out


def _outer_python(x, y):
    def leaf(x, y):
        return (x * y, x - y) if x > y else (x + y, y - x)

    def middle(x, y):
        a, b = leaf(x, y)
        c, d = leaf(b, a) if a > 0.0 else leaf(a, -b)
        return c + d, c * d

    s = 0.0
    for k in range(3):
        a, b = middle(x + k, y - k)
        s += a - b
    return s


def test_installed_on_this_numba():
    """This numba's inliner is the one the patch was written for (else kernels compile the slow way)."""
    import numba

    assert _inliner.install(), f"numba {numba.__version__}: InlineWorker.inline_ir is not as _inliner expects"
    assert InlineWorker.run_untyped_passes._kinedyn


def test_linear_source_differs_by_the_memo_only():
    """The installed inline_ir is numba's own source with one deepcopy memo per copied IR, nothing else."""
    import difflib
    import textwrap

    stock = textwrap.dedent(inspect.getsource(inspect.getmodule(InlineWorker)).split("\n    def inline_ir(")[1]
                            .split("\n    def ")[0])
    stock = "def inline_ir(" + stock
    linear = _inliner.linear_source(stock)
    changed = [line for line in difflib.ndiff(stock.splitlines(), linear.splitlines()) if line[:1] in "+-"]
    assert [line.split()[1:] for line in changed] == [
        ["memo", "=", "{}"],
        ["new_block", "=", "copy.deepcopy(the_ir.blocks[block_label])"],
        ["new_block", "=", "copy.deepcopy(the_ir.blocks[block_label],", "memo)"]], changed
    assert [line[0] for line in changed] == ["+", "-", "+"]
    assert _inliner.linear_source(linear) is None  # never patched twice
    assert _inliner.linear_source(stock.replace("copy.deepcopy", "deepcopy")) is None  # another numba: left alone


def test_inlined_code_computes_what_python_does(rng):
    """Helpers inlined three deep, in a loop and in branches: the same values as plain Python."""
    _inliner.install()
    xs, ys = rng.normal(size=200), rng.normal(size=200)
    got = _inlined(xs, ys)
    want = np.array([_outer_python(x, y) for x, y in zip(xs, ys)])
    np.testing.assert_array_equal(got, want)


@njit
def _twice(a, b):
    return add6(add6(a, b), b)


@njit
def _thrice(a, b):
    return add6(add6(add6(a, b), b), b)


def test_helpers_of_ours_are_built_once():
    """A kernel helper's untyped IR is built on its first inline and reused at every later one; others' are not."""
    _inliner.install()
    memo = _inliner._state["memo"]
    for key in [key for key in memo if key[0] is add6.py_func]:  # built by kernels compiled before this test
        del memo[key]
    a, b = (1.0, 2.0, 3.0, 4.0, 5.0, 6.0), (0.5, 0.25, 0.125, 1.0, 2.0, 4.0)
    assert _twice(a, b) == tuple(x + 2 * y for x, y in zip(a, b))
    built = {key: ir for key, ir in memo.items() if key[0] is add6.py_func}
    assert len(built) == 1  # two inlines, one build
    assert _thrice(a, b) == tuple(x + 3 * y for x, y in zip(a, b))
    again = {key: ir for key, ir in memo.items() if key[0] is add6.py_func}
    assert again.keys() == built.keys() and all(again[k] is built[k] for k in built)  # reused, not rebuilt
    _inlined(np.ones(2), np.zeros(2))
    assert not any(key[0] in (_leaf.py_func, _middle.py_func, _outer.py_func) for key in memo)  # not ours
