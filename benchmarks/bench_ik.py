"""Benchmark of the numerical inverse kinematics on the Panda, side by side with its peers.

Run by hand: ``python benchmarks/bench_ik.py [--poses 10000] [--seed 1]``.

N random reachable poses (fk of uniform random q inside the joint limits)
are solved from one fixed initial guess (Franka's ``ready`` pose) by

* kinedyn ``robot.ik`` one pose per call, and batched (one call for all);
* Robotics Toolbox for Python ``ik_LM`` (C++), on ``rtb.models.Panda()``
  ending at ``panda_link8`` (the flange, checked equal to our model below),
  with its defaults (``tol = 1e-6`` on ``E = e^T e / 2``, i.e. up to
  1.4 mm / 1.4 mrad; 30 iterations x 100 searches, limits enforced) and
  with its ``tol`` tightened to our accuracy (``E < 5e-19``, |e| < 1e-9);
* Pinocchio's damped least squares (the CLIK loop of its documentation,
  in Python, no limits, no restarts), on a subset.

"verified" re-checks every returned q with our fk: success only if the
position and orientation errors are <= 1e-9 (m, rad) and q is inside the
limits. Each solver's own flag is shown too.

The ratio columns divide each time per solve by ik_LM's in the same run:
"/ ik_LM 1e-9" by ik_LM at our accuracy (tol tightened: the goal's peer,
at most 0.5), "/ ik_LM default" by ik_LM with its defaults (1.4 mm).
kinedyn is timed in the call forms users write: q0 as an array, as the
name "ready", and T as nested lists. A profile follows the table:
iterations per solve (distribution), restarts, the first run's success,
time per iteration and the Python cost of a call (a target already met at
q0: no iteration, one fk), beside ik_LM's iterations and searches. Last,
a path (``--path-poses`` poses along a joint-space line from ``ready``),
each pose solved from the previous solution: one warm-started batch call,
one call per pose, and ik_LM the same way.
"""

from __future__ import annotations

import argparse
import time
import warnings

import numpy as np

import kinedyn as kd
from common import machine, pinocchio_model, table

TOL = 1e-9


def verified(robot, Q, T):
    """Our independent check of returned solutions: errors <= TOL and inside the limits."""
    from scipy.spatial.transform import Rotation

    with warnings.catch_warnings():  # a peer without limits (Pinocchio's CLIK) returns q outside: counted below
        warnings.simplefilter("ignore", kd.errors.JointLimitWarning)
        F = robot.fk(Q)
    dp = np.linalg.norm(T[:, :3, 3] - F[:, :3, 3], axis=1)
    dr = np.linalg.norm(Rotation.from_matrix(T[:, :3, :3] @ np.transpose(F[:, :3, :3], (0, 2, 1))).as_rotvec(), axis=1)
    lo, hi = robot.qlim
    inside = np.all((Q >= lo - 1e-12) & (Q <= hi + 1e-12), axis=1)
    return (dp <= TOL) & (dr <= TOL) & inside


def run_kinedyn(robot, T, q0, tol=TOL):
    """One pose per call; ``T`` a sequence of targets (arrays or nested lists), ``q0`` an array or a name."""
    robot.ik(T[0], q0=q0, tol=tol)                          # compile / warm up
    best, sols = np.inf, None
    for _ in range(2):
        t = time.perf_counter()
        sols = [robot.ik(Tj, q0=q0, tol=tol) for Tj in T]
        best = min(best, time.perf_counter() - t)
    Q = np.array([s.q for s in sols])
    return (np.mean([s.success for s in sols]), Q, np.mean([s.iterations for s in sols]), best / len(T), sols)


def profile(robot, T, q0, sols, t_one, rtb_sols):
    """Iterations, restarts and time per iteration of the one-pose-per-call run; the Python cost of a call."""
    import timeit

    its = np.array([s.iterations for s in sols])
    rs = np.array([s.restarts for s in sols])
    status = np.bincount([s.status for s in sols], minlength=5)
    here = robot.fk(q0)
    call = min(timeit.repeat(lambda: robot.ik(here, q0=q0), number=2000, repeat=5)) / 2000
    fk = min(timeit.repeat(lambda: robot.fk(q0), number=2000, repeat=5)) / 2000
    first = robot.ik(T, q0=q0, restarts=0)
    print(f"kinedyn: iterations per solve mean {its.mean():.1f}, median {np.median(its):.0f}, p90"
          f" {np.percentile(its, 90):.0f}, p99 {np.percentile(its, 99):.0f}, max {its.max()};"
          f" restarts mean {rs.mean():.2f} (solves with none {np.mean(rs == 0):.3f}, max {rs.max()});"
          f" outcomes {dict(zip(('converged', 'max_iter', 'stalled', 'at_limit', 'out_of_reach'), status.tolist()))}")
    print(f"kinedyn: the first run (from q0, no restart) converges for {first.success.mean():.3f},"
          f" in {first.iterations[first.success].mean():.1f} iterations on average;"
          f" {t_one / its.mean() * 1e6:.2f} us per iteration (call cost included);"
          f" a call whose target is met at q0 (0 iterations) {call * 1e6:.2f} us, of which fk {fk * 1e6:.2f} us")
    if rtb_sols:
        its = np.array([s.iterations for s in rtb_sols])
        searches = np.array([s.searches for s in rtb_sols])
        print(f"RTB ik_LM (tol 5e-19): iterations per solve mean {its.mean():.1f}, median {np.median(its):.0f},"
              f" p90 {np.percentile(its, 90):.0f}; searches mean {searches.mean():.2f}"
              f" (one search {np.mean(searches == 1):.3f})")


def run_kinedyn_batch(robot, T, q0):
    robot.ik(T[:2], q0=q0)
    best, sol = np.inf, None
    for _ in range(3):
        t = time.perf_counter()
        sol = robot.ik(T, q0=q0)
        best = min(best, time.perf_counter() - t)
    return sol.success.mean(), sol.q, sol.iterations.mean(), best / len(T)


def run_rtb(ets, T, q0, tol):
    ets.ik_LM(T[0], q0=q0.copy(), tol=tol)
    dt, sols = np.inf, None
    for _ in range(2):                                      # best of 2, as for kinedyn
        t = time.perf_counter()
        sols = [ets.ik_LM(Tj, q0=q0.copy(), tol=tol) for Tj in T]
        dt = min(dt, time.perf_counter() - t)
    return (np.mean([s.success for s in sols]), np.array([s.q for s in sols]),
            np.mean([s.iterations for s in sols]), dt / len(T), sols)


def run_path(robot, ets, n_poses=1000):
    """A path: poses along a joint-space line, each solved from the previous solution (warm start)."""
    a = np.array(robot.configs["ready"])
    Qp = np.linspace(a, a + np.array([0.8, -0.4, 0.6, 0.5, -0.7, 0.4, 0.9]), n_poses)
    T = robot.fk(Qp)
    rows = []
    robot.ik(T[:2], q0=Qp[0], warm_start=True)
    best, sol = np.inf, None
    for _ in range(3):
        t = time.perf_counter()
        sol = robot.ik(T, q0=Qp[0], warm_start=True)
        best = min(best, time.perf_counter() - t)
    rows.append(("kinedyn ik(path, warm_start=True), one call", sol.success, sol.q, sol.iterations.mean(),
                 best / len(T)))
    best = np.inf
    for _ in range(2):
        t = time.perf_counter()
        q, Q, ok, its = Qp[0], [], [], []
        for Tj in T:
            s = robot.ik(Tj, q0=q)
            q = s.q if s.success else Qp[0]
            Q.append(s.q), ok.append(s.success), its.append(s.iterations)
        best = min(best, time.perf_counter() - t)
    rows.append(("kinedyn ik, one pose per call, q0 = previous", np.array(ok), np.array(Q), np.mean(its),
                 best / len(T)))
    if ets is not None:
        best = np.inf
        for _ in range(2):
            t = time.perf_counter()
            q, Q, ok, its = Qp[0].copy(), [], [], []
            for Tj in T:
                s = ets.ik_LM(Tj, q0=q, tol=5e-19)
                q = s.q.copy() if s.success else Qp[0].copy()
                Q.append(s.q), ok.append(s.success), its.append(s.iterations)
            best = min(best, time.perf_counter() - t)
        rows.append(("RTB ik_LM (tol 5e-19), q0 = previous", np.array(ok), np.array(Q), np.mean(its),
                     best / len(T)))
    return T, rows


def run_pinocchio(robot, T, q0, it_max=1000, damp=1e-6, dt=0.1):
    """Pinocchio's documented CLIK: v = -J^T (J J^T + damp I)^-1 err, q <- integrate(q, v dt)."""
    import pinocchio as pin

    model, data, ids = pinocchio_model(robot)
    tool = ids[-1]
    Q, ok, its = [], [], []
    t = time.perf_counter()
    for Tj in T:
        target = pin.SE3(Tj[:3, :3], Tj[:3, 3])
        q = q0.copy()
        success = False
        for i in range(it_max):
            pin.forwardKinematics(model, data, q)
            pin.updateFramePlacement(model, data, tool)
            iMd = data.oMf[tool].actInv(target)
            err = pin.log(iMd).vector
            if np.linalg.norm(err) < TOL:
                success = True
                break
            J = pin.computeFrameJacobian(model, data, q, tool)
            J = -np.dot(pin.Jlog6(iMd.inverse()), J)
            v = -J.T.dot(np.linalg.solve(J.dot(J.T) + damp * np.eye(6), err))
            q = pin.integrate(model, q, v * dt)
        Q.append(q)
        ok.append(success)
        its.append(i + 1)
    return np.mean(ok), np.array(Q), np.mean(its), (time.perf_counter() - t) / len(T)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--poses", type=int, default=10000)
    parser.add_argument("--pinocchio-poses", type=int, default=300)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--path-poses", type=int, default=1000)
    args = parser.parse_args()

    robot = kd.load("panda")
    rng = np.random.default_rng(args.seed)
    Q = rng.uniform(*robot.qlim, size=(args.poses, robot.n))
    T = robot.fk(Q)
    q0 = np.array(robot.configs["ready"])
    print(machine())
    print(f"panda, {args.poses} random reachable poses (seed {args.seed}), all from q0 = ready\n")

    rows = []
    ok, Qs, its, t_one, sols = run_kinedyn(robot, T, q0)
    rows.append(["kinedyn ik (one pose per call)", ok, verified(robot, Qs, T).mean(), its, t_one])
    ok, Qs, its, t, _ = run_kinedyn(robot, T, "ready")
    rows.append(["kinedyn ik, q0='ready' (by name)", ok, verified(robot, Qs, T).mean(), its, t])
    ok, Qs, its, t, _ = run_kinedyn(robot, [Tj.tolist() for Tj in T], q0)
    rows.append(["kinedyn ik, T as nested lists", ok, verified(robot, Qs, T).mean(), its, t])
    ok, Qs, its, t_batch = run_kinedyn_batch(robot, T, q0)
    rows.append(["kinedyn ik (batched, one call)", ok, verified(robot, Qs, T).mean(), its, t_batch])
    ok, Qs, its, t_loose, _ = run_kinedyn(robot, T, q0, tol=1.4e-3)
    rows.append(["kinedyn ik, tol 1.4e-3 (~ RTB's default)", ok, verified(robot, Qs, T).mean(), its, t_loose])
    t_rtb = t_tight = None
    rtb_sols = None
    try:
        import roboticstoolbox as rtb

        ets = rtb.models.Panda().ets(end="panda_link8")
        Qc = rng.uniform(*robot.qlim, size=(100, robot.n))
        diff = max(np.abs(ets.fkine(q).A - robot.fk(q)).max() for q in Qc)
        print(f"RTB Panda (ETS, to panda_link8) vs kinedyn panda: max |fk difference| {diff:.1e}")
        ok, Qs, its, t_rtb, _ = run_rtb(ets, T, q0, 1e-6)
        rows.append(["RTB ik_LM (defaults: tol 1e-6 on E)", ok, verified(robot, Qs, T).mean(), its, t_rtb])
        ok, Qs, its, t_tight, rtb_sols = run_rtb(ets, T, q0, 5e-19)
        rows.append(["RTB ik_LM (tol 5e-19 on E: |e| < 1e-9)", ok, verified(robot, Qs, T).mean(), its, t_tight])
    except ImportError as err:
        print(f"roboticstoolbox not available ({err}); skipped")
    try:
        m = min(args.pinocchio_poses, args.poses)
        ok, Qs, its, t = run_pinocchio(robot, T[:m], q0)
        rows.append([f"Pinocchio CLIK/DLS (Python loop, {m} poses)", ok, verified(robot, Qs, T[:m]).mean(), its, t])
    except ImportError as err:
        print(f"pinocchio not available ({err}); skipped")

    body = [[name, f"{ok:.4f}", f"{ver:.4f}", f"{its:.1f}", f"{t * 1e6:.1f}",
             f"{t / t_tight:.2f}" if t_tight else "-", f"{t / t_rtb:.2f}" if t_rtb else "-"]
            for name, ok, ver, its, t in rows]
    print()
    print(table(body, ["solver", "success (own)", "success (verified)", "mean iterations", "us per solve",
                       "/ ik_LM 1e-9", "/ ik_LM default"]))
    print("\nverified: fk(q) within 1e-9 m and 1e-9 rad of the target and q inside the joint limits."
          " '/ ik_LM 1e-9': time per solve over ik_LM's at the same accuracy (tol 5e-19 on E), same run;"
          " '/ ik_LM default': over ik_LM's with its defaults (1.4 mm). Targets: '/ ik_LM 1e-9' at most 0.5,"
          " verified success at least ik_LM's.\n")
    profile(robot, T, q0, sols, t_one, rtb_sols)

    ets = None
    try:
        import roboticstoolbox as rtb

        ets = rtb.models.Panda().ets(end="panda_link8")
    except ImportError:
        pass
    Tp, path_rows = run_path(robot, ets, args.path_poses)
    t_ref = path_rows[-1][-1] if ets is not None else None
    body = [[name, f"{np.mean(ok):.4f}", f"{verified(robot, Q, Tp).mean():.4f}", f"{its:.1f}", f"{t * 1e6:.1f}",
             f"{t / t_ref:.2f}" if t_ref else "-"] for name, ok, Q, its, t in path_rows]
    print(f"\npanda, a path of {len(Tp)} poses (a joint-space line from ready), each from the previous solution\n")
    print(table(body, ["solver", "success (own)", "success (verified)", "mean iterations", "us per pose",
                       "/ ik_LM 1e-9"]))


if __name__ == "__main__":
    main()
