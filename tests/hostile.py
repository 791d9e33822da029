"""Helpers of the hostile-input suite: a limited child process that runs the risky cases, and the cases' bodies.

Each case runs in a child Python process (one per test module, reused)
limited to :data:`MEMORY` bytes of address space (``RLIMIT_AS``), and each
call has a time limit: a case that hangs or eats memory fails its test
instead of stopping the suite or the machine. The child returns what
happened as plain data (:func:`outcome`), so that any exception, named or
not, is seen by the test.
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import importlib
import io
import multiprocessing
import os
import resource

#: Address-space limit of the child (numba and LLVM need about 1 GiB of it).
MEMORY = 3 * 2**30
#: Default time limit of one case, s (generous: CI machines are shared).
TIMEOUT = 60


def _limit_child():
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY, resource.RLIM_INFINITY))
    os.environ["KINEDYN_HOSTILE_CHILD"] = "1"


class Sandbox:
    """One limited child process; :meth:`call` runs ``module:function`` in it with a time limit."""

    def __init__(self):
        self._pool = None

    def _start(self):
        ctx = multiprocessing.get_context("spawn")
        self._pool = cf.ProcessPoolExecutor(max_workers=1, mp_context=ctx, initializer=_limit_child)

    def call(self, target: str, *args, timeout: float = TIMEOUT, **kwargs):
        """The return value of ``target(*args, **kwargs)`` in the child; AssertionError if it hangs or dies."""
        if self._pool is None:
            self._start()
        future = self._pool.submit(run_target, target, args, kwargs)
        try:
            return future.result(timeout=timeout)
        except cf.TimeoutError:
            self.close(kill=True)
            raise AssertionError(f"{target}{args}: did not finish within {timeout} s") from None
        except cf.process.BrokenProcessPool:
            self._pool = None
            raise AssertionError(f"{target}{args}: the child process died (memory limit {MEMORY >> 20} MiB?)"
                                 ) from None

    def outcome(self, target: str, *args, timeout: float = TIMEOUT, **kwargs):
        """``(kind, type name, message)`` of calling ``target`` in the child, see :func:`outcome`."""
        return self.call("hostile:outcome", target, *args, timeout=timeout, **kwargs)

    def cli(self, args, cwd=None, timeout: float = TIMEOUT):
        """``(exit code, stdout, stderr)`` of ``kinedyn ARGS`` run in the child."""
        return self.call("hostile:run_cli", list(args), None if cwd is None else str(cwd), timeout=timeout)

    def close(self, kill: bool = False):
        if self._pool is None:
            return
        if kill:
            for proc in list(getattr(self._pool, "_processes", {}).values()):
                proc.kill()
        self._pool.shutdown(wait=not kill, cancel_futures=True)
        self._pool = None


# -- run in the child ---------------------------------------------------------------------------
def run_target(target: str, args, kwargs):
    module, name = target.split(":")
    return getattr(importlib.import_module(module), name)(*args, **kwargs)


def outcome(target: str, *args, **kwargs):
    """``("ok", type name of the result, short repr)``, or ``("error", exception type, message, named)``.

    ``named`` is whether the exception is a :class:`kinedyn.errors.KinedynError`.
    """
    from kinedyn.errors import KinedynError

    try:
        result = run_target(target, args, kwargs)
    except BaseException as err:  # noqa: B036 - the test decides what was acceptable
        return ("error", type(err).__name__, " ".join(str(err).split())[:2000], isinstance(err, KinedynError))
    return ("ok", type(result).__name__, repr(result)[:300])


def run_cli(args, cwd=None):
    """``kinedyn ARGS`` in this process: ``(exit code, stdout, stderr)``."""
    from kinedyn._kernels import set_compile_notifier
    from kinedyn.cli import main

    set_compile_notifier(None)  # as in a new process: a command sets it where it wants compile notes
    out, err = io.StringIO(), io.StringIO()
    here = os.getcwd()
    try:
        if cwd is not None:
            os.chdir(cwd)
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            code = main(args)
    finally:
        os.chdir(here)
    return code, out.getvalue(), err.getvalue()


def load_with_xacro(path, timeout: int = 3, env=None):
    """``kd.load(path, allow_xacro=True)`` with the xacro time limit set to ``timeout`` s (and ``env`` set here)."""
    import kinedyn as kd
    from kinedyn.model import xacro_sandbox

    os.environ.update(env or {})
    xacro_sandbox.TIMEOUT = timeout
    return kd.load(path, allow_xacro=True)


def simulate_stiff(kp: float, t: float, budget: int):
    """A planar 2R arm under PD control with gains ``kp``, for ``t`` s, within ``budget`` evaluations."""
    import kinedyn as kd

    arm = kd.load("planar2r")
    law = kd.pd(kp, 2 * kp ** 0.5, [0.5, 0.5])
    sim = kd.simulate(arm, [0.0, 0.0], [0.0, 0.0], t, torque=law, friction=False, max_evaluations=budget)
    return sim.success, sim.message, sim.nfev, len(sim.t)


def solve(kind: str, robot: str, q, value):
    """``solve_velocity`` / ``solve_statics`` of a built-in robot: ``(status or equilibrium, answer is finite)``."""
    import numpy as np

    import kinedyn as kd

    r = kd.load(robot)
    if kind == "velocity":
        sol = r.solve_velocity(q, value)
        return sol.status, bool(np.isfinite(sol.qd).all())
    sol = r.solve_statics(q, value)
    return sol.equilibrium, bool(np.isfinite(sol.wrench).all())


def check_dt(path, dt):
    """Verdict and deepest penetration (mm) of the scenario at ``path`` checked every ``dt`` s."""
    from kinedyn.trajectory.scenario import check_scenario, read_scenario

    res = check_scenario(read_scenario(path), dt)
    deep = [e.depth for e in res.report.events if e.kind == "penetrating"]
    return res.verdict, 1e3 * max(deep, default=0.0)


def on_robot(robot: str, target: str, *args, **kwargs):
    """``target(kd.load(robot), *args, **kwargs)``."""
    import kinedyn as kd

    return run_target(target, (kd.load(robot), *args), kwargs)
