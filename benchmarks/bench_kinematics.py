"""Forward kinematics and Jacobians: kinedyn beside Pinocchio, per call, batched, cold start.

    pip install -e ".[bench]"
    python benchmarks/bench_kinematics.py [--n 100000]

For each robot a Pinocchio model is built from the same parameters
(``common.pinocchio_model``) and the values are compared before timing. The
peer's per-call time is its fastest way to the same answer from Python:
``fk`` against ``forwardKinematics`` + ``updateFramePlacement`` (the 4x4 of
the tool frame), the base-frame Jacobian against ``computeFrameJacobian``
in ``LOCAL_WORLD_ALIGNED`` (``LOCAL`` for ``frame="end"``). Batched: one
kinedyn call on (N, n) against a Python loop over Pinocchio.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile

import numpy as np

import kinedyn as kd
from common import machine, once, per_call, per_call_pair, pinocchio_model, table, us

ROBOTS = ("puma560", "ur5", "panda")


def compare_values(robot, model, data, ids, Q) -> float:
    import pinocchio as pin

    worst = 0.0
    for q in Q:
        pin.forwardKinematics(model, data, q)
        T = pin.updateFramePlacement(model, data, ids[-1]).homogeneous
        worst = max(worst, np.abs(T - robot.fk(q)).max())
        for rf, frame in ((pin.LOCAL_WORLD_ALIGNED, "base"), (pin.LOCAL, "end")):
            J = pin.computeFrameJacobian(model, data, q, ids[-1], rf)
            worst = max(worst, np.abs(J - robot.jacobian(q, frame=frame)).max())
    return worst


def bench_robot(name: str, N: int, rng) -> list:
    import pinocchio as pin

    robot = kd.load(name)
    model, data, ids = pinocchio_model(robot)
    tool = ids[-1]
    lo, hi = robot.qlim
    Q = rng.uniform(lo, hi, size=(N, robot.n))
    q = Q[0]
    diff = compare_values(robot, model, data, ids, Q[:200])

    def pin_fk(q=q):
        pin.forwardKinematics(model, data, q)
        return pin.updateFramePlacement(model, data, tool).homogeneous

    def pin_fk_frames(q=q):
        pin.framesForwardKinematics(model, data, q)
        return data.oMf[tool].homogeneous

    def pin_jac(q=q, rf=pin.LOCAL_WORLD_ALIGNED):
        return pin.computeFrameJacobian(model, data, q, tool, rf)

    rows = []
    fastest_fk = pin_fk if per_call(pin_fk) <= per_call(pin_fk_frames) else pin_fk_frames
    cases = [
        ("fk", lambda: robot.fk(q), fastest_fk, robot.fk, pin_fk),
        ("jacobian", lambda: robot.jacobian(q), pin_jac, robot.jacobian, pin_jac),
        ("jacobian end", lambda: robot.jacobian(q, frame="end"), lambda: pin_jac(q, pin.LOCAL),
         lambda Q: robot.jacobian(Q, frame="end"), lambda q: pin_jac(q, pin.LOCAL)),
    ]
    for label, ours, peer_fn, batch, peer_one in cases:
        t_ours, peer = per_call_pair(ours, peer_fn)   # alternating rounds: the ratio holds on a busy machine
        t_batch = once(lambda: batch(Q)) / N
        m = min(N, 20000)
        t_loop = once(lambda: [peer_one(x) for x in Q[:m]], repeat=2) / m
        rows.append([name, label, us(t_ours), us(peer), f"{t_ours / peer:.2f}", us(t_batch), us(t_loop),
                     f"{t_loop / t_batch:.1f}", f"{diff:.1e}"])
    return rows, floor(robot, q, fastest_fk)


def floor(robot, q, pin_fk) -> list:
    """What any fk called from Python costs at least: crossing into numba with fk's arguments, the kernel."""
    from numba import njit

    from kinedyn._dispatch.args import KIN

    robot.fk(q)                                    # binds the compiled kernel on the dispatch's namespace
    kernel, kin, k, out = KIN.fk, robot._kin, robot.n + 1, np.empty((4, 4))

    @njit(kernel.nopython_signatures[0])           # fk's own signature, no work
    def nothing(kin, q, k, out):
        return 0

    rows = []
    for label, fn in (("numba call, empty kernel, fk's arguments", lambda: nothing(kin, q, k, out)),
                      ("fk kernel, result array given", lambda: kernel(kin, q, k, out)),
                      ("fk kernel + np.empty((4, 4))", lambda: kernel(kin, q, k, np.empty((4, 4)))),
                      ("robot.fk", lambda: robot.fk(q))):
        t, t_pin = per_call_pair(fn, pin_fk)
        rows.append([robot.name, label, us(t), f"{t / t_pin:.2f}"])
    return rows


def fresh_process(code: str, env: dict) -> float:
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True)
    return float(out.stdout.strip().splitlines()[-1])


def cold_start() -> list:
    """import time, and the first fk call in a fresh process with an empty and a warm numba cache."""
    first = ("import time; t = time.perf_counter(); import kinedyn as kd; r = kd.load('puma560'); "
             "r.fk(r.configs['ready']); print(time.perf_counter() - t)")
    imp = "import time; t = time.perf_counter(); import kinedyn; print(time.perf_counter() - t)"
    rows = []
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        rows.append(["import kinedyn", f"{min(fresh_process(imp, env) for _ in range(5)):.3f}"])
        rows.append(["import + load + first fk, empty cache", f"{fresh_process(first, env):.3f}"])
        rows.append(["import + load + first fk, warm cache", f"{min(fresh_process(first, env) for _ in range(3)):.3f}"])
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=100_000, help="batch size")
    args = parser.parse_args()
    import pinocchio as pin

    rng = np.random.default_rng(0)
    print(f"machine: {machine()}; peer: Pinocchio {pin.__version__}\n")
    rows, floors = [], []
    for name in ROBOTS:
        more, low = bench_robot(name, args.n, rng)
        rows, floors = rows + more, floors + low
    print(table(rows, ["robot", "function", "kinedyn µs", "pinocchio µs", "ratio", f"kinedyn batch µs/cfg (N={args.n})",
                       "pinocchio loop µs/cfg", "loop/batch", "max |diff|"]))
    print("\nratio = kinedyn per call / Pinocchio per call (target <= 1.0); loop/batch: target >= 5\n")
    print(table(floors, ["robot", "the floor of fk from Python", "µs", "/ Pinocchio fk"]))
    print("\nrobot.fk is one Python frame over the kernel: the rest is numba's call and the result's allocation\n")
    print(table(cold_start(), ["cold start", "seconds"]))


if __name__ == "__main__":
    main()
