"""Rigid-body dynamics: kinedyn beside Pinocchio, per call and batched, in the same run.

    pip install -e ".[bench]"
    python benchmarks/bench_dynamics.py [--n 100000] [--robots puma560,ur5,panda]

For each robot a Pinocchio model is built from the same parameters
(``common.pinocchio_model``, rotor inertia as ``armature``) and the values
are compared before timing (friction is off on our side: Pinocchio has no
joint friction in these algorithms). Pairs timed:

* ``rnea``      vs ``pin.rnea``
* ``inertia``   vs ``pin.crba`` — from Python, Pinocchio 3+ returns the full
  symmetric matrix (its C++ ``crba`` fills the upper triangle; the binding
  copies it down): checked below, so no symmetrisation is added to its time.
* ``fdyn``      vs ``pin.aba``
* ``coriolis``  vs ``pin.computeCoriolisMatrix``

Per call: one configuration from Python, ours and the peer's timed in alternating rounds. Batched: one kinedyn call on (N, n)
arrays against a Python loop over Pinocchio (per configuration) and, for
rnea and aba, against Pinocchio's own batched API (``ModelPool`` +
``rneaInParallel`` / ``abaInParallel``) with the same thread count as numba's.
"""

from __future__ import annotations

import argparse

import numpy as np

import kinedyn as kd
from common import machine, once, per_call_pair, pinocchio_model, table, us

ROBOTS = ("puma560", "ur5", "panda")


def compare_values(robot, model, data, Q, QD, QDD, TAU) -> float:
    import pinocchio as pin

    worst = 0.0
    for q, qd, qdd, tau in zip(Q, QD, QDD, TAU):
        pairs = [
            (robot.rnea(q, qd, qdd, friction=False), pin.rnea(model, data, q, qd, qdd)),
            (robot.inertia(q), _full_checked(pin.crba(model, data, q))),
            (robot.fdyn(q, qd, tau, friction=False), pin.aba(model, data, q, qd, tau)),
            (robot.coriolis(q, qd), pin.computeCoriolisMatrix(model, data, q, qd)),
            (robot.gravity_torques(q), pin.computeGeneralizedGravity(model, data, q)),
        ]
        for ours, theirs in pairs:
            worst = max(worst, float(np.abs(ours - theirs).max() / max(1.0, np.abs(theirs).max())))
    return worst


def _full_checked(M):
    """``M`` itself: Pinocchio's Python ``crba`` returns both triangles (raises if a version does not)."""
    if not np.array_equal(M, M.T):
        raise AssertionError("pin.crba returned a non-symmetric matrix: compare against its upper triangle")
    return M


def bench_robot(name: str, N: int, rng) -> tuple[list, float]:
    import pinocchio as pin

    robot = kd.load(name)
    model, data, _ = pinocchio_model(robot)
    lo, hi = robot.qlim
    Q = rng.uniform(np.maximum(lo, -np.pi), np.minimum(hi, np.pi), size=(N, robot.n))
    QD, QDD, TAU = (rng.normal(size=(N, robot.n)) for _ in range(3))
    diff = compare_values(robot, model, data, Q[:200], QD[:200], QDD[:200], TAU[:200])
    q, qd, qdd, tau = Q[0], QD[0], QDD[0], TAU[0]
    cases = [
        ("rnea", lambda: robot.rnea(q, qd, qdd), lambda: pin.rnea(model, data, q, qd, qdd),
         lambda: robot.rnea(Q, QD, QDD), lambda i: pin.rnea(model, data, Q[i], QD[i], QDD[i])),
        ("inertia / crba (full matrix both)", lambda: robot.inertia(q), lambda: pin.crba(model, data, q),
         lambda: robot.inertia(Q), lambda i: pin.crba(model, data, Q[i])),
        ("fdyn / aba", lambda: robot.fdyn(q, qd, tau), lambda: pin.aba(model, data, q, qd, tau),
         lambda: robot.fdyn(Q, QD, TAU), lambda i: pin.aba(model, data, Q[i], QD[i], TAU[i])),
        ("coriolis", lambda: robot.coriolis(q, qd), lambda: pin.computeCoriolisMatrix(model, data, q, qd),
         lambda: robot.coriolis(Q, QD), lambda i: pin.computeCoriolisMatrix(model, data, Q[i], QD[i])),
        ("gravity_torques", lambda: robot.gravity_torques(q), lambda: pin.computeGeneralizedGravity(model, data, q),
         lambda: robot.gravity_torques(Q), lambda i: pin.computeGeneralizedGravity(model, data, Q[i])),
    ]
    import numba

    threads = numba.get_num_threads()
    pool = pin.ModelPool(model, threads)
    QT, QDT, QDDT, TAUT = Q.T, QD.T, QDD.T, TAU.T            # (n, N) Fortran-ordered views: Pinocchio's layout
    out = np.empty((robot.n, N), order="F")
    pin.rneaInParallel(threads, pool, QT, QDT, QDDT, out)
    worst = float(np.abs(out.T - robot.rnea(Q, QD, QDD, friction=False)).max())
    pin.abaInParallel(threads, pool, QT, QDT, TAUT, out)
    worst = max(worst, float(np.abs(out.T - robot.fdyn(Q, QD, TAU, friction=False)).max()
                             / max(1.0, np.abs(out).max())))
    pooled = {"rnea": (lambda: pin.rneaInParallel(threads, pool, QT, QDT, QDDT, out),
                       lambda: robot.rnea(Q, QD, QDD, friction=False)),
              "fdyn / aba": (lambda: pin.abaInParallel(threads, pool, QT, QDT, TAUT, out),
                             lambda: robot.fdyn(Q, QD, TAU, friction=False))}
    rows = []
    m = min(N, 20000)
    for label, ours, peer, batch, peer_one in cases:
        t_ours, t_peer = per_call_pair(ours, peer)    # alternating rounds: the ratio holds on a busy machine
        t_batch = once(batch) / N
        t_loop = once(lambda: [peer_one(i) for i in range(m)], repeat=2) / m
        if label in pooled:
            t_pool = once(pooled[label][0]) / N
            t_same = once(pooled[label][1]) / N        # friction off, as in Pinocchio
            pool_cols = [us(t_pool), f"{t_same / t_pool:.2f}"]
        else:
            pool_cols = ["—", "—"]
        rows.append([name, label, us(t_ours), us(t_peer), f"{t_ours / t_peer:.2f}", us(t_batch), us(t_loop),
                     f"{t_loop / t_batch:.1f}", *pool_cols])
    return rows, max(diff, worst)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=100_000, help="batch size")
    parser.add_argument("--robots", default=",".join(ROBOTS), help="comma-separated built-in robots")
    args = parser.parse_args()
    import pinocchio as pin

    rng = np.random.default_rng(0)
    print(f"machine: {machine()}; peer: Pinocchio {pin.__version__}\n")
    rows, diffs = [], []
    for name in args.robots.split(","):
        r, d = bench_robot(name.strip(), args.n, rng)
        rows += r
        diffs.append(f"{name}: {d:.1e}")
    print(table(rows, ["robot", "function", "kinedyn µs", "pinocchio µs", "ratio",
                       f"kinedyn batch µs/cfg (N={args.n})", "pinocchio loop µs/cfg", "loop/batch",
                       "ModelPool µs/cfg", "kinedyn / ModelPool"]))
    import numba

    print("\nratio = kinedyn per call / Pinocchio per call (target <= 1.0); loop/batch: target >= 5;"
          f" kinedyn / ModelPool: batched, friction off, {numba.get_num_threads()} threads each (target <= 1)")
    print("largest difference to Pinocchio (relative to max(1, |value|)) over 200 random states: " + "; ".join(diffs))


if __name__ == "__main__":
    main()
