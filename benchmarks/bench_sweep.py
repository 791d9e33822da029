"""Benchmark of kd.sweep: configurations per second against the direct batched call, and the client's memory.

Run by hand: ``python benchmarks/bench_sweep.py [--samples 1e7] [--metric reach,gravity_torque_margin]
[--memory 1e6,1e7,1e8]``.

* **direct**: the same work in this process without Dask — draw the random
  configurations, ``fk`` / ``jacobian`` / ``gravity_torques`` on batches of
  131072 (``numpy.linalg.svd`` for singular values) — with numba on 1 thread,
  then on every core;
* **sweep**: ``kd.sweep`` on the embedded LocalCluster with 1 worker process,
  then one per core (one thread each), reductions included;
* overhead = sweep time per configuration / direct time per configuration on
  the same number of cores (goal <= 1.3);
* memory: the peak resident memory of this (client) process while sweeps of
  growing size run on the workers (goal: flat, <= 500 MB).

The default metrics are the cheapest per configuration (fk and gravity, no
SVD), so the reductions weigh the most: the worst case for the overhead.
"""

from __future__ import annotations

import argparse
import os
import threading
import time

import numpy as np

import kinedyn as kd
from common import machine, table


def direct(robot, plan, samples, chunk=131072):
    """Seconds for the work of a sweep without Dask or reductions (draw, evaluate) in this process."""
    from kinedyn.analysis import sweep_metrics as SM

    t0 = time.perf_counter()
    for a in range(0, samples, chunk):
        b = min(a + chunk, samples)
        SM.evaluate(robot, plan, SM.draw(plan, a, b))
    return time.perf_counter() - t0


class PeakRSS:
    """Peak resident set size of this process, sampled every 20 ms in a thread."""

    def __init__(self):
        import psutil

        self.proc = psutil.Process()
        self.peak = self.proc.memory_info().rss
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self.run, daemon=True)

    def run(self):
        while not self.stop.wait(0.02):
            self.peak = max(self.peak, self.proc.memory_info().rss)

    def __enter__(self):
        self.thread.start()
        return self

    def __exit__(self, *exc):
        self.stop.set()
        self.thread.join()


def main():
    import numba

    from kinedyn.analysis import sweep_engine as E
    from kinedyn.analysis.sweep_plan import make_plan

    ap = argparse.ArgumentParser()
    ap.add_argument("--robot", default="ur5")
    ap.add_argument("--metric", default="reach,gravity_torque_margin")
    ap.add_argument("--samples", default="1e7")
    ap.add_argument("--memory", default="1e6,1e7,1e8", help="sample counts of the client-memory scan ('' for none)")
    ap.add_argument("--memory-metric", default="reach")
    args = ap.parse_args()
    robot = kd.load(args.robot)
    N = int(float(args.samples))
    cores = E.usable_cores()
    print(machine())
    print(f"{robot.name}, metrics {args.metric}, {N:.3g} samples; {cores} usable cores;"
          f" load average {os.getloadavg()[0]:.2f} at start")
    plan = make_plan(robot, args.metric, samples=N)
    kd.sweep(robot, args.metric, samples=4096, client="inline")   # compile or load every kernel once
    rows = []
    base = {}
    for k in sorted({1, cores}):
        numba.set_num_threads(k)
        t = direct(robot, plan, N)
        base[k] = t
        rows.append([f"direct batched call, numba {k} thread{'s' if k > 1 else ''}", k, f"{N / t:,.0f}",
                     f"{t / N * 1e6:.3f}", "1.00"])
        print(f"  ({rows[-1][0]}: {t:.1f} s; load average {os.getloadavg()[0]:.2f})", flush=True)
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    for w in sorted({1, cores}):
        E.embedded_client(w)      # start the cluster outside the timing (once per process in real use)
        kd.sweep(robot, args.metric, samples=4096, workers=w)  # workers load their kernels
        t0 = time.perf_counter()
        kd.sweep(robot, args.metric, samples=N, workers=w)
        t = time.perf_counter() - t0
        rows.append([f"kd.sweep, LocalCluster of {w} worker{'s' if w > 1 else ''}", w, f"{N / t:,.0f}",
                     f"{t / N * 1e6:.3f}", f"{t / base[w]:.2f}"])
        print(f"  ({rows[-1][0]}: {t:.1f} s; load average {os.getloadavg()[0]:.2f})", flush=True)
        E._close_embedded()
    print()
    print(table(rows, ["run", "cores", "configurations/s", "us per configuration", "time / direct (same cores)"]))
    print()
    if not args.memory.strip():
        return
    mem = []
    E.embedded_client(cores)
    kd.sweep(robot, args.memory_metric, samples=4096)
    for text in args.memory.split(","):
        n = int(float(text))
        with PeakRSS() as p:
            t0 = time.perf_counter()
            r = kd.sweep(robot, args.memory_metric, samples=n)
            t = time.perf_counter() - t0
        mem.append([f"{n:.0e}", r.summary["blocks"], f"{t:.1f}", f"{n / t:,.0f}", f"{p.peak / 2 ** 20:.0f}"])
    E._close_embedded()
    print(table(mem, ["samples", "blocks", "seconds", "configurations/s", "client peak RSS (MB)"]))
    print(f"\nmetric of the memory scan: {args.memory_metric}; {cores} workers;"
          f" load average {os.getloadavg()[0]:.2f} at the end")


if __name__ == "__main__":
    main()
