"""What users of the peers reach for next: Hessian, manipulability gradient, centre of mass, task inertia, lock.

Run by hand: ``python benchmarks/bench_peers.py``. Each peer route is what a
Pinocchio user writes: ``computeJointKinematicHessians`` +
``getJointKinematicHessian``; the manipulability gradient ``w tr(J^+ H_i)``
from Pinocchio's Jacobian and Hessian with numpy; ``centerOfMass``,
``jacobianCenterOfMass``; ``(J M^-1 J^T)^-1`` from ``crba`` and
``computeFrameJacobian`` with numpy; ``buildReducedModel``. Values are compared
first. Times are the best of several repeats, microseconds per configuration;
quote the ratios.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
from common import machine, once, per_call, pinocchio_model, table, us

import kinedyn as kd


def main() -> None:
    import pinocchio as pin

    print(machine())
    rows = []
    N = 1000
    for name in ("puma560", "panda"):
        robot = kd.load(name)
        model, data, ids = pinocchio_model(robot)
        n, tool = robot.n, ids[-1]
        rng = np.random.default_rng(0)
        lo, hi = robot.qlim
        q = rng.uniform(lo, hi)
        Q = rng.uniform(lo, hi, size=(N, n))
        origin = np.linalg.inv(robot.joints[-1].frame)[:3, 3]     # the last joint's origin, in link n's frame

        def pin_hessian(x):
            pin.computeJointJacobians(model, data, x)
            pin.computeJointKinematicHessians(model, data)
            raw = pin.getJointKinematicHessian(model, data, n, pin.LOCAL_WORLD_ALIGNED)
            return raw.ravel().reshape(n, n, 6).transpose(0, 2, 1)   # the binding's buffer, see tests/test_hessian.py

        def pin_gradient(x):
            H = pin_hessian(x)
            J = pin.getJointJacobian(model, data, n, pin.LOCAL_WORLD_ALIGNED)
            w = np.sqrt(np.linalg.det(J @ J.T))
            P = np.linalg.pinv(J)
            return w * np.einsum("ba,iab->i", P, H)

        def pin_task_inertia(x):
            M = pin.crba(model, data, x)
            M = np.triu(M) + np.triu(M, 1).T
            J = pin.computeFrameJacobian(model, data, x, tool, pin.LOCAL_WORLD_ALIGNED)
            return np.linalg.inv(J @ np.linalg.solve(M, J.T))

        assert np.allclose(robot.hessian(q, link=n, point=origin), pin_hessian(q), atol=1e-12)
        assert np.allclose(robot.manipulability_gradient(q, link=n, point=origin), pin_gradient(q), atol=1e-10)
        assert np.allclose(robot.com(q), pin.centerOfMass(model, data, q), atol=1e-13)
        assert np.allclose(robot.com_jacobian(q), pin.jacobianCenterOfMass(model, data, q), atol=1e-12)
        assert np.allclose(robot.task_inertia(q), pin_task_inertia(q), rtol=1e-8, atol=1e-8)

        cases = [
            ("hessian", lambda: robot.hessian(q, n, origin), lambda: pin_hessian(q),
             lambda: robot.hessian(Q, n, origin), lambda: [pin_hessian(x) for x in Q]),
            ("manipulability_gradient", lambda: robot.manipulability_gradient(q, link=n, point=origin),
             lambda: pin_gradient(q), lambda: robot.manipulability_gradient(Q, link=n, point=origin),
             lambda: [pin_gradient(x) for x in Q]),
            ("com", lambda: robot.com(q), lambda: pin.centerOfMass(model, data, q),
             lambda: robot.com(Q), lambda: [pin.centerOfMass(model, data, x) for x in Q]),
            ("com_jacobian", lambda: robot.com_jacobian(q), lambda: pin.jacobianCenterOfMass(model, data, q),
             lambda: robot.com_jacobian(Q), lambda: [pin.jacobianCenterOfMass(model, data, x) for x in Q]),
            ("task_inertia", lambda: robot.task_inertia(q), lambda: pin_task_inertia(q),
             lambda: robot.task_inertia(Q), lambda: [pin_task_inertia(x) for x in Q]),
        ]
        for label, ours, peer, ours_b, peer_b in cases:
            a, b = per_call(ours, number=500), per_call(peer, number=500)
            ab, bb = once(ours_b) / N, once(peer_b) / N
            rows.append([name, label, us(a), us(b), f"{a / b:.2f}", us(ab), us(bb), f"{ab / bb:.2f}"])
        locked = [1, n - 2]
        with tempfile.TemporaryDirectory() as folder:   # buildReducedModel wants a model with joint frames: a URDF's
            path = robot.to_urdf(Path(folder) / f"{name}.urdf")
            umodel = pin.buildModelFromUrdf(str(path))
        a = per_call(lambda: robot.lock(locked, q), number=200)
        b = per_call(lambda: pin.buildReducedModel(umodel, [i + 1 for i in locked], q), number=200)
        rows.append([name, "lock vs buildReducedModel", us(a), us(b), f"{a / b:.2f}", "-", "-", "-"])
    print(table(rows, ["robot", "function", "kinedyn us", "peer us", "ratio", "kinedyn batch us/q",
                       "peer loop us/q", "ratio"]))
    print(f"batch: N = {N} configurations in one kinedyn call, against a Python loop over the peer route.")
    print("lock builds and compiles a new Robot (validated joints and links); buildReducedModel a new pin.Model.")


if __name__ == "__main__":
    main()
