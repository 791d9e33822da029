"""The interface between the Python side and the kernels, in one numba-free module.

Everything both sides must agree on is defined here once and imported by
both: the layout of the compiled model arrays, the joint type codes, the
flag bits of the dynamics entry points, the frame code of the Jacobians, the
status codes of the entry points (one meaning each), the layout of an IK
output row and the IK outcomes, and the scratch widths of the algorithms.
``tests/test_abi.py`` checks the kernels use these values.

``kin`` has shape ``(n + 2, KIN_WIDTH)``: row ``i < n`` is joint ``i + 1``,
row ``n`` the base transform, row ``n + 1`` the tool transform. A transform
occupies 12 slots: its rotation row-major, then its translation.

``dyn`` has shape ``(n, DYN_WIDTH)``: row ``i`` holds link ``i + 1``'s mass,
centre of mass and inertia about the centre of mass (link frame), and the
joint's drive data: reflected rotor inertia ``G² Jm``, joint-side viscous
friction ``G² B`` and Coulomb friction ``|G| Tc±``.
"""

KIN_WIDTH = 34
ORIGIN = 0      # 12 slots: joint placement in the previous link frame
AXIS = 12       # 3 slots: unit axis in the joint frame
TYPE = 15       # the joint type code: REVOLUTE, PRISMATIC or HELICAL
OFFSET = 16
FLAGS = 17      # bit field: which of the shortcuts below apply
FRAME = 18      # 12 slots: link frame in the moved joint frame
QMIN = 30       # the joint's lower limit, padded by model.limits.MARGIN (-inf: none)
QMAX = 31       # the joint's upper limit, padded likewise (+inf: none)
PITCH = 32      # helical joints: translation along the axis per radian, m/rad (0 for R and P); slot 33 spare

ORIGIN_IDENTITY = 1
FRAME_IDENTITY = 2
AXIS_Z = 4

DYN_WIDTH = 16
MASS = 0
COM = 1         # 3 slots
INERTIA = 4     # 6 slots: xx, yy, zz, xy, xz, yz about the com
ARMATURE = 10   # G^2 Jm
VISCOUS = 11    # G^2 B
COULOMB_POS = 12  # |G| Tc+
COULOMB_NEG = 13  # |G| Tc-

# ``kd`` = ``kin`` and ``dyn`` side by side, shape (n + 2, KD_WIDTH), so a dynamics
# kernel takes one model array: columns [0, KIN_WIDTH) are ``kin``, columns
# [KD_DYN, KD_DYN + DYN_WIDTH) are ``dyn`` (rows n and n + 1 zero there, except
# the default gravity in row n at KD_DYN + GRAVITY).
KD_DYN = KIN_WIDTH
KD_WIDTH = KIN_WIDTH + DYN_WIDTH
GRAVITY = 0     # 3 slots in row n of the dyn block

# Joint type codes (column TYPE of ``kin``). Python compiles only these; an unknown type is a ModelError there.
REVOLUTE = 0.0
PRISMATIC = 1.0
HELICAL = 2.0       # a screw: rotation th = q + offset about the axis and translation PITCH * th along it
TYPE_CODES = {"R": REVOLUTE, "P": PRISMATIC, "H": HELICAL}

# Flag bits of the dynamics entry points (``flags``).
FRICTION = 1        # add joint friction
FEXT = 2            # subtract the external wrenches ``fext``
MODEL_GRAVITY = 4   # use the model's gravity (row n of ``kd``) instead of ``g``
FEXT_SHARED = 8     # batched only: one (n, 6) fext for every configuration

# Frame code of the Jacobian entry points: ``code = k`` (base frame) or ``k + LOCAL`` (the link's own frame).
LOCAL = 1 << 16

# Status codes returned by the entry points: one meaning each.
OK = 0
BAD_SHAPE = 1       # an argument has the wrong length or shape
NOT_FINITE = 2      # an input holds NaN or infinity
SINGULAR = 3        # the joint-space inertia matrix is singular (ABA)
OVERFLOW = 4        # the inputs were finite, the result is not (it overflowed)
BAD_TARGET = 5      # IK: T is not a rigid transform
BAD_OPTION = 6      # IK: max_iter < 1, restarts < 0, seed < 0 or a tolerance <= 0
OUTSIDE_LIMITS = 7  # computed (``out`` holds the result), but a value of q is outside its joint's limits
STATUS_NAMES = {OK: "ok", BAD_SHAPE: "wrong shape", NOT_FINITE: "non-finite input", SINGULAR: "singular inertia",
                OVERFLOW: "result overflowed", BAD_TARGET: "not a rigid transform", BAD_OPTION: "bad option",
                OUTSIDE_LIMITS: "q outside its limits"}

# An IK output row: the n joint values, then these offsets.
POS_ERR = 0
ROT_ERR = 1
ITERATIONS = 2
RESTARTS = 3
STATUS = 4          # the outcome of the solve (below), not an entry-point status
INFO = 5            # numbers after the joint values

# Outcomes of an IK solve (out[n + STATUS]).
CONVERGED = 0
MAX_ITER = 1        # the best run was still descending when its iterations ran out
STALLED = 2         # every run stalled at a local minimum of the error above the tolerance
AT_LIMIT = 3        # the best run stalled with joint limits blocking the descent
OUT_OF_REACH = 4    # the target is farther from the reach centre than the arm reaches

# The IK ``task`` array (TASK,): 6 weights [x, y, z, wx, wy, wz], a point c (3) on joint 1's axis, a radius r.
CENTRE = 6
REACH = 9
TASK = 10

# Scratch widths (columns per joint) of the algorithms' work arrays.
RNEA_WIDTH = 12
GRAVITY_WIDTH = 10
CRBA_WIDTH = 16
CORIOLIS_WIDTH = 34
ABA_WIDTH = 62
ACCELERATION_WIDTH = 12

# The joint-torque regressor (kinedyn.dynamics.regressor): columns per joint, the link's
# ten inertial parameters first, then the drive's four (rotor inertia, viscous, Coulomb +, Coulomb -).
REGRESSOR_LINK = 10
REGRESSOR_WIDTH = 14
