"""Compile the dynamics kernels in a second process while the demo's first steps run.

numba compiles in one thread. On a fresh install the demo's dynamics kernels
(about half of all its compile time) are needed only from the accelerations step on, so
``kinedyn demo`` starts ``python -m kinedyn.cli._warm`` beside itself: on a
second core it compiles them and writes numba's disk cache, and when the
demo reaches those steps it loads them from there instead of compiling.
With a warm cache the helper only loads and exits within a few seconds. Its
output goes nowhere and a failure changes nothing: the demo then compiles
what it needs itself.
"""

from __future__ import annotations

import os
import subprocess
import sys


def start():
    """Start the helper process; ``None`` if it cannot be started."""
    try:
        return subprocess.Popen([sys.executable, "-m", __name__], stdin=subprocess.DEVNULL,
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=dict(os.environ))
    except OSError:
        return None


def stop(proc) -> None:
    """End the helper if it is still running (numba writes its cache files atomically)."""
    if proc is None or proc.poll() is not None:
        return
    proc.terminate()
    try:
        proc.wait(timeout=5)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


def warm_up() -> None:
    """The calls of the demo's dynamics, acceleration, IK-path and batched steps, on small inputs."""
    import numpy as np

    import kinedyn as kd

    puma = kd.load("puma560")
    q = puma.configs["nominal"]
    Q = np.tile(q, (4, 1))
    puma.rnea(q, q, q)
    puma.rnea(Q, Q, Q)
    puma.inertia(Q)
    puma.fdyn(Q, Q, Q)
    puma.coriolis(q, q)
    puma.acceleration(q, q, q)
    puma.jacobian_dot(q, q)
    T = puma.fk(Q)  # the pick-and-place step: IK along a path and in batches, batched kinematics
    puma.ik(T, warm_start=True)
    puma.ik(T)
    puma.jacobian(Q, point=np.zeros(3))
    puma.fk_all(Q)


if __name__ == "__main__":
    try:
        warm_up()
    except Exception:  # a helper only: the demo compiles whatever is missing itself
        sys.exit(1)
