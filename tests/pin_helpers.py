"""Pinocchio models of kinedyn robots, built from the same parameters (the oracle of the peers' tests).

Pinocchio joint ``i`` sits where our joint ``i`` sits (``origin`` after the
previous link frame, our ``offset`` folded into the placement); our link frame
``i`` is the Pinocchio operational frame ``link{i}`` (placement ``frame`` on
the joint), the tool the frame ``tool``. Link inertias are appended to the
joint in the link frame; rotor inertia ``G² Jm`` is Pinocchio's ``armature``.
Pinocchio has no friction model: compare with ``friction=False``.
"""

import numpy as np

import pinocchio as pin


def _motion(joint, value):
    T = np.eye(4)
    axis = np.asarray(joint.axis, float)
    if joint.type in ("R", "H"):  # Rodrigues; a helical joint also slides pitch * value along the axis
        c, s = np.cos(value), np.sin(value)
        K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        T[:3, :3] = np.eye(3) + s * K + (1 - c) * K @ K
        T[:3, 3] = axis * (joint.pitch * value)
    else:
        T[:3, 3] = axis * value
    return T


def joint_model_of(joint):
    """Pinocchio's joint model of ``joint``: revolute, prismatic or helical (``JointModelHelicalUnaligned``)."""
    axis = np.array(joint.axis, float)
    if joint.type == "H":
        return pin.JointModelHelicalUnaligned(axis, joint.pitch)
    return pin.JointModelRevoluteUnaligned(axis) if joint.type == "R" else pin.JointModelPrismaticUnaligned(axis)


def se3(T):
    return pin.SE3(np.array(T[:3, :3]), np.array(T[:3, 3]))


def model_of(robot):
    """``(model, data, frame_ids)``: frame ids of link1..linkn and the tool."""
    model = pin.Model()
    model.gravity = pin.Motion(np.r_[robot.gravity, 0.0, 0.0, 0.0])
    parent, prev, ids = 0, np.asarray(robot.base), []
    for i, (j, link) in enumerate(zip(robot.joints, robot.links)):
        placement = prev @ j.origin @ _motion(j, j.offset)
        jid = model.addJoint(parent, joint_model_of(j), se3(placement), j.name)
        jframe = model.addJointFrame(jid, -1)          # buildReducedModel re-parents frames through these
        B = se3(np.asarray(j.frame))
        body = pin.Inertia(link.mass, np.array(link.com), np.array(link.inertia))
        model.appendBodyToJoint(jid, B.act(body), pin.SE3.Identity())
        ids.append(model.addFrame(pin.Frame(f"link{i + 1}", jid, jframe, B, pin.FrameType.OP_FRAME)))
        parent, prev, last = jid, np.asarray(j.frame), jframe
    tool = prev @ robot.tool
    ids.append(model.addFrame(pin.Frame("tool", parent, last, se3(tool), pin.FrameType.OP_FRAME)))
    model.armature = np.array([j.gear ** 2 * j.motor_inertia for j in robot.joints])
    return model, model.createData(), ids
