"""Pinocchio as the oracle: every built-in robot, a manufacturer URDF and random chains, to 1e-10.

The Pinocchio models are built from the same parameters by ``pin_helpers.model_of``
(joint ``i`` where ours is, link frames as operational frames, rotor inertia
``G² Jm`` as Pinocchio's ``armature``). Pinocchio has no friction model, so the
dynamics are compared with ``friction=False``. Compared: fk of every frame,
Jacobians (base and end frame, every link, a point on it), J̇, rnea (model and
explicit gravity, external wrenches), crba, aba, the Coriolis matrix and the
gravity torques.
"""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import kinedyn as kd
import pinocchio as pin
from kinedyn.model import Joint, Link

from pin_helpers import model_of

TOL = 1e-10


def _transform(rng, scale=0.3):
    T = np.eye(4)
    T[:3, :3] = Rotation.from_rotvec(rng.normal(size=3)).as_matrix()
    T[:3, 3] = rng.uniform(-scale, scale, 3)
    return T


def _random_chain(rng, n, helical=0.0):
    """A chain of ``n`` revolute/prismatic joints (a fraction ``helical`` of them helical, random pitches),
    arbitrary axes, placements, offsets, base, tool and masses."""
    joints, links = [], []
    for i in range(n):
        kind = "P" if rng.random() < 0.35 else "R"
        pitch = 0.0
        if helical and rng.random() < helical:
            kind, pitch = "H", rng.choice([-1.0, 1.0]) * rng.uniform(0.01, 0.3)
        A = rng.normal(size=(3, 3))
        joints.append(Joint(f"j{i + 1}", kind, origin=_transform(rng), axis=rng.normal(size=3),
                            offset=rng.uniform(-0.5, 0.5), frame=_transform(rng),
                            motor_inertia=rng.uniform(0, 0.01), gear=rng.uniform(1, 50), pitch=pitch))
        links.append(Link(f"l{i + 1}", mass=rng.uniform(0.5, 3.0), com=rng.uniform(-0.2, 0.2, 3),
                          inertia=A @ A.T * 0.01 + 0.01 * np.eye(3)))
    return kd.Robot(joints, links, base=_transform(rng, 1.0), tool=_transform(rng), name="random",
                    gravity=rng.normal(size=3) * 5)


def _ur5e():
    import airo_models
    return kd.load(airo_models.get_urdf_path("ur5e"))


ROBOTS = kd.models()
CHAINS = [(seed, n) for seed, n in ((1, 1), (2, 3), (3, 5), (4, 7), (5, 9))]
HELICAL_CHAINS = ((11, 1), (12, 4), (13, 7))  # random chains mixing R, P and H (helical) joints


def _robots():
    for name in ROBOTS:
        yield pytest.param(lambda name=name: kd.load(name), id=name)
    yield pytest.param(_ur5e, id="ur5e-urdf")
    for seed, n in CHAINS:
        yield pytest.param(lambda seed=seed, n=n: _random_chain(np.random.default_rng(seed), n), id=f"chain{n}")
    for seed, n in HELICAL_CHAINS:
        yield pytest.param(lambda seed=seed, n=n: _helical_chain(seed, n), id=f"helical{n}")


def _helical_chain(seed, n):
    """A random chain with at least one helical joint (the first is helical when the draw gave none)."""
    robot = _random_chain(np.random.default_rng(seed), n, helical=0.5)
    if "H" not in robot.joint_types:
        first = robot.joints[0]
        joints = (Joint(first.name, "H", origin=first.origin, axis=first.axis, offset=first.offset,
                        frame=first.frame, motor_inertia=first.motor_inertia, gear=first.gear, pitch=0.05),
                  *robot.joints[1:])
        robot = robot.replace(joints=joints)
    return robot


def _state(robot, rng):
    lo, hi = robot.qlim  # inside the joint limits (where there are some), so the facade does not warn
    q = rng.uniform(np.maximum(lo, -1.2), np.minimum(hi, 1.2))
    return q, rng.normal(size=robot.n), rng.normal(size=robot.n)


def _point_frame(model, fid, point):
    """A Pinocchio frame at ``point`` (in frame ``fid``), parented like ``fid``."""
    f = model.frames[fid]
    placement = f.placement * pin.SE3(np.eye(3), np.asarray(point, float))
    return model.addFrame(pin.Frame(f"{f.name}_pt", f.parentJoint, fid, placement, pin.FrameType.OP_FRAME))


def _world_fext(data, robot, q, F):
    """Our (n, 6) wrenches ``[f; m]`` at the link-frame origins, base coordinates -> Pinocchio's joint-local forces."""
    out = []
    fk = robot.fk_all(q)
    for k in range(robot.n):
        f, m = F[k, :3], F[k, 3:]
        p = fk[k + 1][:3, 3]
        world = pin.Force(f, m + np.cross(p, f))  # the same wrench, at the world origin
        out.append(data.oMi[k + 1].actInv(world))
    return pin.StdVec_Force([pin.Force.Zero()] + out)


@pytest.mark.parametrize("make", list(_robots()))
def test_kinematics_match_pinocchio(make):
    """fk of every frame, Jacobians (base/end, every link, a point) and J̇ agree with Pinocchio to 1e-10."""
    robot = make()
    rng = np.random.default_rng(robot.n + 11)
    model, data, ids = model_of(robot)
    point = rng.uniform(-0.3, 0.3, 3)
    pids = [_point_frame(model, fid, point) for fid in ids]
    data = model.createData()
    for _ in range(3):
        q, qd, _qdd = _state(robot, rng)
        pin.forwardKinematics(model, data, q, qd)
        pin.updateFramePlacements(model, data)
        pin.computeJointJacobians(model, data, q)
        pin.computeJointJacobiansTimeVariation(model, data, q, qd)
        frames = robot.fk_all(q)
        assert np.abs(frames[0] - robot.base).max() < TOL
        for k in range(1, robot.n + 2):
            fid, pid = ids[k - 1], pids[k - 1]
            link = k if k <= robot.n else "tool"
            ref = data.oMf[fid].homogeneous
            assert np.abs(robot.fk(q, link=link) - ref).max() < TOL, k
            if k <= robot.n:
                assert np.abs(frames[k] - ref).max() < TOL, k
            m = min(k, robot.n)
            for frame, ref_frame in (("base", pin.LOCAL_WORLD_ALIGNED), ("end", pin.LOCAL)):
                for pt, f in ((None, fid), (point, pid)):
                    J = pin.getFrameJacobian(model, data, f, ref_frame).reshape(6, -1)  # (6,) when nv = 1
                    dJ = pin.getFrameJacobianTimeVariation(model, data, f, ref_frame).reshape(6, -1)
                    got = robot.jacobian(q, link=link, point=pt, frame=frame)
                    assert got.shape == (6, m)
                    assert np.abs(got - J[:, :m]).max() < TOL, (k, frame, pt)
                    assert not J[:, m:].any()  # later joints do not move link k
                    got = robot.jacobian_dot(q, qd, link=link, point=pt, frame=frame)
                    assert np.abs(got - dJ[:, :m]).max() < TOL, (k, frame, pt, "Jdot")


@pytest.mark.parametrize("make", list(_robots()))
def test_dynamics_match_pinocchio(make):
    """rnea (gravity, f_ext), crba, aba, Coriolis matrix and gravity torques agree with Pinocchio to 1e-10."""
    robot = make()
    rng = np.random.default_rng(robot.n + 23)
    model, data, _ = model_of(robot)
    g = rng.normal(size=3) * 9.81
    other = model.copy()
    other.gravity = pin.Motion(np.r_[g, 0.0, 0.0, 0.0])
    odata = other.createData()
    for _ in range(3):
        q, qd, qdd = _state(robot, rng)
        scale = max(1.0, np.abs(pin.rnea(model, data, q, qd, qdd)).max())
        tol = TOL * scale
        tau = pin.rnea(model, data, q, qd, qdd)
        assert np.abs(robot.rnea(q, qd, qdd, friction=False) - tau).max() < tol
        assert np.abs(robot.rnea(q, qd, qdd, gravity=g, friction=False)
                      - pin.rnea(other, odata, q, qd, qdd)).max() < tol
        assert np.abs(robot.rnea(q, qd, qdd, gravity=0, friction=False)
                      - pin.rnea(model, data, q, qd, qdd) + pin.computeGeneralizedGravity(model, data, q)).max() < tol
        F = rng.normal(size=(robot.n, 6))
        pin.forwardKinematics(model, data, q)
        fext = _world_fext(data, robot, q, F)
        assert np.abs(robot.rnea(q, qd, qdd, f_ext=F, friction=False)
                      - pin.rnea(model, data, q, qd, qdd, fext)).max() < tol
        M = pin.crba(model, data, q)  # Pinocchio 3+: the full symmetric matrix from Python
        assert np.abs(robot.inertia(q) - M).max() < tol
        tau = rng.normal(size=robot.n) * scale
        qdd_ref = pin.aba(model, data, q, qd, tau)
        assert np.abs(robot.fdyn(q, qd, tau, friction=False) - qdd_ref).max() < TOL * max(1.0, np.abs(qdd_ref).max())
        qdd_ref = pin.aba(model, data, q, qd, tau, fext)
        got = robot.fdyn(q, qd, tau, f_ext=F, friction=False)
        assert np.abs(got - qdd_ref).max() < TOL * max(1.0, np.abs(qdd_ref).max())
        C = pin.computeCoriolisMatrix(model, data, q, qd)
        assert np.abs(robot.coriolis(q, qd) - C).max() < tol
        assert np.abs(robot.gravity_torques(q) - pin.computeGeneralizedGravity(model, data, q)).max() < tol
        assert np.abs(robot.gravity_torques(q, gravity=g)
                      - pin.computeGeneralizedGravity(other, odata, q)).max() < tol


def test_batches_match_pinocchio():
    """Batched rnea, aba, crba and fk of a random chain agree row by row with Pinocchio."""
    rng = np.random.default_rng(7)
    robot = _random_chain(rng, 6)
    model, data, ids = model_of(robot)
    Q, QD, QDD = (rng.normal(size=(5, robot.n)) for _ in range(3))
    tau, qdd, M, T = (robot.rnea(Q, QD, QDD, friction=False), robot.fdyn(Q, QD, QDD, friction=False),
                      robot.inertia(Q), robot.fk(Q))
    for i in range(len(Q)):
        assert np.abs(tau[i] - pin.rnea(model, data, Q[i], QD[i], QDD[i])).max() < 1e-9
        assert np.abs(qdd[i] - pin.aba(model, data, Q[i], QD[i], QDD[i])).max() < 1e-9
        assert np.abs(M[i] - pin.crba(model, data, Q[i])).max() < 1e-10
        pin.framesForwardKinematics(model, data, Q[i])
        assert np.abs(T[i] - data.oMf[ids[-1]].homogeneous).max() < TOL

