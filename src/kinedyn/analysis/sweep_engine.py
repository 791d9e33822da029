"""Running the blocks of a sweep: on the workers of a Dask cluster, or in this process.

``client=None`` starts (once per process, closed at exit) a
``distributed.LocalCluster`` sized to the machine: one worker *process* per
usable core, one thread each, and ``NUMBA_NUM_THREADS=1`` (and the BLAS
thread counts 1) in the workers' environment, so the batched kernels'
``prange`` loops do not oversubscribe the cores Dask already fills. Each
task also sets numba's thread count to 1 for its own thread, which covers
workers started by hand (``dask worker``). ``NUMBA_CACHE_DIR``, when set
here, is passed on to the local workers, so they load the kernels numba
compiled and cached on disk instead of compiling them again; on a cluster
set it on each worker's machine (a local disk, not a shared one).

``client="tcp://host:8786"`` connects to a running scheduler,
a ``distributed.Client`` is used as it is, and ``client="inline"`` runs
every block in this process without Dask (the reference for tests, and for
small sweeps). dask and distributed are imported here only, on first use.
"""

from __future__ import annotations

import atexit
import logging
import os
import time
import warnings

import numpy as np

from ..errors import ArgumentError
from ..kinematics import fk, ik
from . import sweep_metrics as SM
from .sweep_reduce import reduce_block

log = logging.getLogger("kinedyn.sweep")
_WARM: set = set()
_EMBEDDED: dict = {}
#: Environment of the embedded cluster's workers: one thread for numba and BLAS per worker process.
WORKER_ENV = {"NUMBA_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
              "MKL_NUM_THREADS": "1"}


def usable_cores() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def _one_numba_thread() -> None:
    try:
        import numba

        if numba.get_num_threads() != 1:
            numba.set_num_threads(1)
    except (ImportError, ValueError):
        pass


def _first_task(robot, plan) -> bool:
    """Prepare the kernels on the first task of a process (numba compiles them, or loads its disk cache)."""
    key = plan.robot_digest
    if key in _WARM:
        return False
    log.warning("kinedyn: first task on this worker: preparing the kernels for %s (numba compiles them on a fresh"
                " install, or loads them from its on-disk cache)", plan.robot_name)
    warm(robot, plan)
    _WARM.add(key)
    return True


def warm(robot, plan) -> float:
    """Evaluate two samples (and one IK target for dexterity): compiles or loads every kernel the sweep needs."""
    t0 = time.perf_counter()
    _one_numba_thread()
    Q = SM.draw(plan, 0, min(2, plan.samples)) if plan.samples >= 1 else np.zeros((1, plan.n))
    SM.evaluate(robot, plan, Q)
    if "dexterity" in plan.metrics:
        ik(robot, fk(robot, Q[:1]), restarts=0)
    _WARM.add(plan.robot_digest)
    return time.perf_counter() - t0


def run_block(robot, plan, b: int):
    """Sample, evaluate and reduce block ``b`` (on a worker); write its per-sample rows when asked."""
    warmed = _first_task(robot, plan)
    _one_numba_thread()
    t0 = time.perf_counter()
    start, stop = plan.block_range(b)
    Q = SM.draw(plan, start, stop)
    P, values = SM.evaluate(robot, plan, Q)
    if plan.save_samples and plan.out:
        from .sweep_store import write_samples

        write_samples(plan, start, stop, Q, P, values)
    part = reduce_block(plan, b, np.arange(start, stop, dtype=np.int64), Q, P, values)
    part.seconds = time.perf_counter() - t0
    part.warmed = warmed
    part.worker = _worker_name()
    return part


def orientation_set(count: int) -> np.ndarray:
    """``count`` tool orientations ``(count, 3, 3)``: z axes spread evenly on the sphere (Fibonacci lattice)."""
    k = np.arange(count) + 0.5
    z = 1.0 - 2.0 * k / count
    phi = np.pi * (3.0 - np.sqrt(5.0)) * k
    r = np.sqrt(1.0 - z * z)
    zax = np.stack([r * np.cos(phi), r * np.sin(phi), z], -1)
    helper = np.where(np.abs(zax[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    xax = np.cross(helper, zax)
    xax /= np.linalg.norm(xax, axis=1, keepdims=True)
    yax = np.cross(zax, xax)
    return np.stack([xax, yax, zax], -1)


def run_dexterity(robot, plan, voxels: np.ndarray):
    """Fraction of :func:`orientation_set` poses at each voxel centre that verified IK reaches."""
    _first_task(robot, plan)
    _one_numba_thread()
    R = orientation_set(plan.orientations)
    centres = np.stack(np.unravel_index(voxels, plan.dims), -1) * plan.voxel + plan.origin + 0.5 * plan.voxel
    T = np.zeros((len(voxels), len(R), 4, 4))
    T[:, :, :3, :3] = R
    T[:, :, :3, 3] = centres[:, None, :]
    T[:, :, 3, 3] = 1.0
    sol = ik(robot, T.reshape(-1, 4, 4), restarts=plan.ik_restarts, seed=0)
    return voxels, sol.success.reshape(len(voxels), len(R)).mean(axis=1)


def _worker_name() -> str:
    try:
        from distributed import get_worker

        return get_worker().address
    except (ImportError, ValueError):
        return "inline"


def _close_embedded():
    for client, cluster in _EMBEDDED.values():
        try:
            client.close()
            cluster.close()
        except Exception:  # at exit, a cluster already gone is fine
            pass
    _EMBEDDED.clear()


def embedded_client(workers: int | None = None):
    """The process's embedded LocalCluster client (started on first use, closed at exit)."""
    from distributed import Client, LocalCluster

    n = usable_cores() if workers is None else workers
    hit = _EMBEDDED.get(n)
    if hit is not None and hit[0].status == "running":
        return hit[0]
    env = dict(WORKER_ENV)
    if os.environ.get("NUMBA_CACHE_DIR"):
        env["NUMBA_CACHE_DIR"] = os.environ["NUMBA_CACHE_DIR"]
    with warnings.catch_warnings():  # "port 8787 in use, serving on another": not the user's concern here
        warnings.filterwarnings("ignore", message=".*already in use", category=UserWarning)
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1",
                               scheduler_port=0, dashboard_address=None, silence_logs=logging.CRITICAL, env=env)
    client = Client(cluster)
    if not _EMBEDDED:
        atexit.register(_close_embedded)
    _EMBEDDED[n] = (client, cluster)
    return client


def connect(client, workers=None):
    """``(client, close_after)`` for the ``client`` argument of a sweep; ``(None, False)`` inline."""
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise ArgumentError(f"workers: expected a positive number of worker processes, got {workers!r}")
    if isinstance(client, str) and client == "inline":
        return None, False
    if client is None:
        return embedded_client(workers), False
    if workers is not None:
        raise ArgumentError("workers: only for the embedded cluster (client=None); a running cluster has its own")
    from distributed import Client

    if isinstance(client, Client):
        return client, False
    if isinstance(client, str) and "://" in client:
        try:
            return Client(client, timeout="20s"), True
        except (OSError, TimeoutError) as err:
            raise ArgumentError(f"client: no Dask scheduler answers at {client} ({type(err).__name__}: {err})")\
                from None
    raise ArgumentError(f"client: expected None (a local cluster), 'inline', a scheduler address like"
                        f" 'tcp://host:8786' or a distributed.Client, got {client!r}")


def run_tasks(client, robot, plan, tasks, on_result, token: str):
    """Run ``tasks`` (``(function, argument)`` pairs) and pass each result to ``on_result`` as it arrives.

    At most a few tasks per worker thread are in flight (submitted as others
    finish), so neither the client nor the scheduler holds more than that,
    however many blocks the sweep has. A worker that dies takes its tasks
    with it; the scheduler runs them again elsewhere.
    """
    tasks = list(tasks)
    if client is None:
        for fn, arg in tasks:
            on_result(fn(robot, plan, arg))
        return
    from distributed import as_completed

    threads = max(1, sum(client.nthreads().values()))
    window = 3 * threads + 2
    pending = iter(enumerate(tasks))
    # the robot and the plan travel once to every worker (not with each task); a worker that joins later
    # fetches them from a peer
    shared_robot, shared_plan = client.scatter([robot, plan], broadcast=True, hash=False)

    def submit(item):
        i, (fn, arg) = item
        return client.submit(fn, shared_robot, shared_plan, arg, key=f"kinedyn-{fn.__name__}-{token}-{i}",
                             pure=False, retries=2)

    live = {}
    for _, item in zip(range(window), pending):
        f = submit(item)
        live[f.key] = f
    queue = as_completed(list(live.values()))
    try:
        for fut in queue:
            result = fut.result()
            live.pop(fut.key, None)
            fut.release()
            on_result(result)
            nxt = next(pending, None)
            if nxt is not None:
                f = submit(nxt)
                live[f.key] = f
                queue.add(f)
    except BaseException:
        queue.clear()
        client.cancel(list(live.values()))
        raise


def warm_workers(client, robot, plan) -> int:
    """Prepare the kernels on every worker of ``client`` before the first block; returns the number of workers."""
    if client is None:
        warm(robot, plan)
        return 0
    workers = list(client.scheduler_info()["workers"])
    futures = [client.submit(warm, robot, plan, key=f"kinedyn-warm-{plan.robot_digest[:12]}-{i}-{time.time_ns()}",
                             workers=[w], allow_other_workers=True, pure=False) for i, w in enumerate(workers)]
    client.gather(futures)
    return len(workers)
