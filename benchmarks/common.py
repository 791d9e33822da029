"""Shared pieces of the benchmarks: peers built from our parameters, timing, tables.

Run by hand (``pip install -e ".[bench]"``), never by the test suite. Times
are the best of several repeats; quote the ratios, not the absolute times:
these machines are shared and noisy.
"""

from __future__ import annotations

import os
import platform
import timeit

import numpy as np


def machine() -> str:
    """One line naming the machine, the Python and the library versions."""
    import numba
    import numpy

    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as fh:
            names = [line.split(":", 1)[1].strip() for line in fh if line.startswith("model name")]
        cpu = names[0] if names else cpu
    except OSError:
        pass
    return (f"{cpu}, {os.cpu_count()} cores; Python {platform.python_version()}, numpy {numpy.__version__},"
            f" numba {numba.__version__}, numba threads {numba.get_num_threads()}")


def per_call(fn, number: int = 20000, repeat: int = 5) -> float:
    """Best time per call of ``fn()`` in seconds."""
    fn()
    return min(timeit.repeat(fn, number=number, repeat=repeat)) / number


def per_call_pair(ours, peer, number: int = 20000, rounds: int = 7) -> tuple[float, float]:
    """Best time per call of ``ours()`` and ``peer()`` in seconds, timed in alternating rounds, so that the
    noise of a shared machine hits both alike and their ratio holds."""
    ours(), peer()
    best = [np.inf, np.inf]
    for _ in range(rounds):
        for i, fn in enumerate((ours, peer)):
            best[i] = min(best[i], timeit.timeit(fn, number=number) / number)
    return best[0], best[1]


def once(fn, repeat: int = 3) -> float:
    """Best time of one call of ``fn()`` in seconds (for batched calls)."""
    fn()
    return min(timeit.repeat(fn, number=1, repeat=repeat))


def motion(joint, value: float) -> np.ndarray:
    """The 4x4 motion of ``joint`` at ``value`` (rotation about / translation along its axis)."""
    from kinedyn import spatial

    T = np.eye(4)
    if joint.type == "R":
        T[:3, :3] = spatial.axis_angle(joint.axis, value)
    else:
        T[:3, 3] = np.asarray(joint.axis) * value
    return T


def pinocchio_model(robot):
    """A Pinocchio model of ``robot`` built from the same parameters.

    Pinocchio joint ``i``'s frame is our joint frame (``origin`` after the
    previous link frame), with our offset folded into its placement; our link
    frame ``i`` is the Pinocchio frame ``link{i}`` (placement ``frame``) and
    the tool the frame ``tool``. Rotor inertia ``G² Jm`` goes to ``armature``.
    Returns ``(model, data, ids)`` with ``ids`` the frame ids of link1..n and tool.
    """
    import pinocchio as pin

    model = pin.Model()
    model.gravity = pin.Motion(np.r_[robot.gravity, 0.0, 0.0, 0.0])
    parent, prev = 0, robot.base
    ids = []
    for j, link in zip(robot.joints, robot.links):
        placement = prev @ j.origin @ motion(j, j.offset)
        axis = np.asarray(j.axis)
        if j.type == "R":
            jm = pin.JointModelRZ() if np.allclose(axis, [0, 0, 1]) else pin.JointModelRevoluteUnaligned(axis)
        else:
            jm = pin.JointModelPZ() if np.allclose(axis, [0, 0, 1]) else pin.JointModelPrismaticUnaligned(axis)
        jid = model.addJoint(parent, jm, pin.SE3(placement[:3, :3], placement[:3, 3]), j.name)
        B = pin.SE3(j.frame[:3, :3], j.frame[:3, 3])
        inertia = pin.Inertia(link.mass, np.asarray(link.com), np.asarray(link.inertia))
        model.appendBodyToJoint(jid, B.act(inertia), pin.SE3.Identity())
        ids.append(model.addFrame(pin.Frame(f"link{len(ids) + 1}", jid, 0, B, pin.FrameType.OP_FRAME)))
        parent, prev = jid, j.frame
    tool = prev @ robot.tool
    ids.append(model.addFrame(pin.Frame("tool", parent, 0, pin.SE3(tool[:3, :3], tool[:3, 3]),
                                        pin.FrameType.OP_FRAME)))
    model.armature = np.array([j.gear ** 2 * j.motor_inertia for j in robot.joints])
    return model, model.createData(), ids


def table(rows, headers) -> str:
    """A plain-text table (Markdown-compatible)."""
    cells = [[str(c) for c in r] for r in rows]
    widths = [max(len(h), *(len(r[i]) for r in cells)) for i, h in enumerate(headers)]
    line = "| " + " | ".join(h.ljust(w) for h, w in zip(headers, widths)) + " |"
    sep = "|" + "|".join("-" * (w + 2) for w in widths) + "|"
    body = ["| " + " | ".join(c.rjust(w) for c, w in zip(r, widths)) + " |" for r in cells]
    return "\n".join([line, sep, *body])


def us(seconds: float) -> str:
    return f"{seconds * 1e6:.3f}"
