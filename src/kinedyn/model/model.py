"""RobotModel: the immutable description of a serial chain and its compiled arrays.

Like Pinocchio's ``Model``, a model is built once and never holds a joint
state. Every algorithm takes it together with ``q`` (and ``qd``, ``qdd``).
:class:`kinedyn.Robot` is this class plus thin one-line methods.
"""

from __future__ import annotations

import difflib
from collections.abc import Mapping
from types import MappingProxyType

import numpy as np

from .._kernels import abi as L
from .._rows import ALL_ROWS, parse_rows, row_labels
from ..errors import ArgumentError, ModelError
from .joint import Joint, Link, _check_bound, _check_transform, _frozen_array
from . import limits as _limits
from .limits import padded_limits

__all__ = ["RobotModel"]

CONVENTIONS = ("standard", "modified", "general")


def _pack_transform(row: np.ndarray, start: int, T: np.ndarray) -> None:
    row[start:start + 9] = T[:3, :3].ravel()
    row[start + 9:start + 12] = T[:3, 3]


def compile_kinematics(joints, base, tool) -> np.ndarray:
    """Pack joint placements, axes, types, offsets, pitches and padded limits into the ``kin`` array."""
    n = len(joints)
    kin = np.zeros((n + 2, L.KIN_WIDTH))
    for i, j in enumerate(joints):
        _pack_transform(kin[i], L.ORIGIN, j.origin)
        kin[i, L.AXIS:L.AXIS + 3] = j.axis
        if j.type not in L.TYPE_CODES:  # never a silent default: the kernels know these codes only
            raise ModelError(f"joint {j.name!r}: type: no kernel type code for {j.type!r}"
                             f" (expected one of {', '.join(L.TYPE_CODES)})")
        kin[i, L.TYPE] = L.TYPE_CODES[j.type]
        kin[i, L.OFFSET] = j.offset
        kin[i, L.PITCH] = j.pitch
        kin[i, L.QMIN], kin[i, L.QMAX] = padded_limits(*j.qlim)  # the kernels report q outside them (OUTSIDE_LIMITS)
        _pack_transform(kin[i], L.FRAME, j.frame)
        flags = 0
        if np.array_equal(j.origin, np.eye(4)):
            flags |= L.ORIGIN_IDENTITY
        if np.array_equal(j.frame, np.eye(4)):
            flags |= L.FRAME_IDENTITY
        if np.array_equal(j.axis, [0.0, 0.0, 1.0]):
            flags |= L.AXIS_Z
        kin[i, L.FLAGS] = flags
    _pack_transform(kin[n], 0, base)
    _pack_transform(kin[n + 1], 0, tool)
    return kin


def compile_dynamics(joints, links) -> np.ndarray:
    """Pack link inertial data and joint-side drive data into the ``dyn`` array."""
    dyn = np.zeros((len(joints), L.DYN_WIDTH))
    for i, (j, link) in enumerate(zip(joints, links)):
        I = link.inertia
        dyn[i, L.MASS] = link.mass
        dyn[i, L.COM:L.COM + 3] = link.com
        dyn[i, L.INERTIA:L.INERTIA + 6] = [I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2]]
        g2 = j.gear * j.gear
        dyn[i, L.ARMATURE] = g2 * j.motor_inertia
        dyn[i, L.VISCOUS] = g2 * j.viscous
        dyn[i, L.COULOMB_POS] = abs(j.gear) * j.coulomb[0]
        dyn[i, L.COULOMB_NEG] = abs(j.gear) * j.coulomb[1]
    return dyn


def _rebuild(cls, joints, links, base, tool, kwargs):
    """Unpickle a model (see :meth:`RobotModel.__reduce__`)."""
    return cls(joints, links, base, tool, **kwargs)


class Configs(Mapping):
    """The named configurations: a read-only mapping that hands out copies.

    ``robot.configs["ready"]`` is a fresh writable array each time, so it can
    be changed freely (``q[0] += 0.1``) without changing the robot, and it
    takes the kernels' fast path like any array the user makes.
    """

    __slots__ = ("_q",)

    def __init__(self, q: dict):
        self._q = q

    def __getitem__(self, name) -> np.ndarray:
        return self._q[name].copy()

    def __iter__(self):
        return iter(self._q)

    def __len__(self) -> int:
        return len(self._q)

    def __repr__(self) -> str:
        return "Configs(" + ", ".join(f"{k}={np.round(v, 4).tolist()}" for k, v in self._q.items()) + ")"


class Immutable:
    """Mixin: attributes are set once in ``__init__`` (with ``object.__setattr__``) and never again."""

    __slots__ = ()

    def __setattr__(self, key, value):
        raise AttributeError(f"{type(self).__name__} is immutable; use .replace({key}=...) for a changed copy")

    def __delattr__(self, key):
        raise AttributeError(f"{type(self).__name__} is immutable")


class RobotModel(Immutable):
    """Immutable serial-chain model: joints, links, base and tool, compiled once.

    Parameters
    ----------
    joints : sequence of Joint
    links : sequence of Link, optional
        One per joint: link ``i`` is the link joint ``i`` moves. Default: massless.
    base, tool : array_like, shape (4, 4), optional
        Pose of frame 0 in the world, and of the tool in frame ``n``.
    name, description, source : str
    convention : {"standard", "modified", "general"}
        How the joints were described (kept for writing robot files back).
    gravity : array_like, shape (3,)
        Gravity in the base frame, default ``[0, 0, -9.81]``.
    configs : mapping of str to array_like (n,), optional
        Named joint configurations (``"zero"`` is always present); ``robot.configs[name]``
        returns a copy.
    base_name : str
        Name of link 0.
    extras : mapping, optional
        Free-form provenance (e.g. the URDF chain and merged fixed joints).
    task : str or sequence of int, optional
        The task space the arm is meant for: the rows of ``[vx, vy, vz, wx, wy, wz]``
        its analyses use when no ``rows`` is given (grammar of
        :mod:`kinedyn.analysis.rows`), e.g. ``"xy"`` for a planar arm's tip,
        ``"xyz"`` for a position-only arm. Default: all six rows.

    >>> from kinedyn.model import Joint
    >>> m = RobotModel([Joint("q1", "R"), Joint("q2", "P")])
    >>> m.n, m.joint_types
    (2, 'RP')
    """

    __slots__ = ("name", "description", "source", "convention", "joints", "links", "base", "tool",
                 "gravity", "configs", "base_name", "extras", "task", "_kin", "_dyn", "_tool_index",
                 "_link_lookup", "_zero3", "_jac_shapes", "_kd", "_derived", "_frozen")

    def __init__(self, joints, links=None, base=None, tool=None, *, name="robot", description="",
                 source="", convention="general", gravity=(0.0, 0.0, -9.81), configs=None,
                 base_name="base", extras=None, task=None):
        joints = tuple(joints)
        if not joints:
            raise ModelError(f"{name}: joints: expected at least one joint")
        if not all(isinstance(j, Joint) for j in joints):
            raise ModelError(f"{name}: joints: expected Joint objects")
        n = len(joints)
        if links is None:
            links = [Link(f"link{i + 1}") for i in range(n)]
        links = tuple(links)
        if len(links) != n or not all(isinstance(k, Link) for k in links):
            raise ModelError(f"{name}: links: expected {n} Link objects, one per joint, got {len(links)}")
        if convention not in CONVENTIONS:
            raise ModelError(f"{name}: convention: expected one of {CONVENTIONS}, got {convention!r}")
        if convention != "general" and any(j.dh is None for j in joints):
            raise ModelError(f"{name}: convention: {convention!r} needs every joint built from a DH row"
                             " (Joint.dh); joints given by origin and axis are convention 'general'")
        names = [j.name for j in joints]
        if len(set(names)) != n:
            raise ModelError(f"{name}: joints: names must be unique, got {names}")
        base = _frozen_array(np.eye(4) if base is None else base, (4, 4), f"{name}: base")
        tool = _frozen_array(np.eye(4) if tool is None else tool, (4, 4), f"{name}: tool")
        _check_transform(base, f"{name}: base")
        _check_transform(tool, f"{name}: tool")
        gravity = _frozen_array(gravity, (3,), f"{name}: gravity")
        if not np.isfinite(gravity).all():
            raise ModelError(f"{name}: gravity: expected finite values")
        _check_bound(gravity, "gravity", f"{name}: gravity", " m/s²")
        try:
            task = ALL_ROWS if task is None else parse_rows(task)
        except ArgumentError as err:
            raise ModelError(f"{name}: task: {str(err).removeprefix('rows: ')}") from None
        set_ = object.__setattr__
        set_(self, "_frozen", False)
        set_(self, "task", task)
        for key, value in (("name", str(name)), ("description", str(description)), ("source", str(source)),
                           ("convention", convention), ("joints", joints), ("links", links),
                           ("base", base), ("tool", tool), ("gravity", gravity),
                           ("base_name", str(base_name)),
                           ("extras", MappingProxyType(dict(extras or {})))):
            set_(self, key, value)
        set_(self, "configs", Configs(self._check_configs(configs or {})))
        # one compiled array, read-only: kd = [kin | dyn] (see _kernels.abi); the kinematics kernels read its
        # first KIN_WIDTH columns, so ``_kin`` is the same array, and ``_dyn`` a view of its dyn block. Every
        # kernel takes it as a read-only array (KIN_RO), so it is passed as it is: no copy, no second array.
        kd = np.zeros((n + 2, L.KD_WIDTH))
        kd[:, :L.KIN_WIDTH] = compile_kinematics(joints, base, tool)
        kd[:n, L.KD_DYN:] = compile_dynamics(joints, links)
        kd[n, L.KD_DYN + L.GRAVITY:L.KD_DYN + L.GRAVITY + 3] = gravity
        kd.setflags(write=False)
        dyn = kd[:n, L.KD_DYN:]
        set_(self, "_kd", kd)
        set_(self, "_kin", kd)
        set_(self, "_dyn", dyn)
        set_(self, "_derived", {})
        set_(self, "_tool_index", n + 1)
        lookup = {self.base_name: 0, "tool": n + 1}
        for i, link in enumerate(links):
            lookup.setdefault(link.name, i + 1)
        for i, joint in enumerate(joints):  # a joint's name also names the link it moves
            lookup.setdefault(joint.name, i + 1)
        set_(self, "_link_lookup", MappingProxyType(lookup))
        set_(self, "_zero3", np.zeros(3))
        set_(self, "_jac_shapes", tuple((6, min(k, n)) for k in range(n + 2)))
        set_(self, "_frozen", True)

    def _check_configs(self, configs) -> dict:
        n = len(self.joints)
        out = {"zero": np.zeros(n)}
        for key, q in dict(configs).items():
            arr = _frozen_array(q, (n,), f"{self.name}: configs: {key}")
            if not np.isfinite(arr).all():
                raise ModelError(f"{self.name}: configs: {key}: expected finite values")
            out[str(key)] = arr
        out["zero"].setflags(write=False)
        return out

    # -- description -----------------------------------------------------------------------
    @property
    def n(self) -> int:
        """Number of joints."""
        return len(self.joints)

    @property
    def joint_types(self) -> str:
        """Joint types as a string, e.g. ``"RRPRRR"``."""
        return "".join(j.type for j in self.joints)

    @property
    def joint_names(self) -> tuple:
        return tuple(j.name for j in self.joints)

    @property
    def link_names(self) -> tuple:
        """Names of links 0..n (link 0 is the base)."""
        return (self.base_name,) + tuple(k.name for k in self.links)

    @property
    def task_labels(self) -> tuple:
        """The declared task rows by name, e.g. ``('vx', 'vy')`` for a planar arm."""
        return row_labels(self.task)

    @property
    def qlim(self) -> np.ndarray:
        """Joint position limits, shape (2, n): row 0 lower, row 1 upper."""
        return np.array([j.qlim for j in self.joints]).T

    @property
    def qd_max(self) -> np.ndarray:
        return np.array([j.qd_max for j in self.joints])

    @property
    def tau_max(self) -> np.ndarray:
        return np.array([j.tau_max for j in self.joints])

    @property
    def has_dynamics(self) -> bool:
        """Whether any link has mass."""
        return any(k.mass > 0 for k in self.links)

    def config(self, name) -> np.ndarray:
        """Named configuration, or a :class:`ArgumentError` listing the names."""
        try:
            return self.configs[name]
        except KeyError:
            close = difflib.get_close_matches(str(name), list(self.configs), n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise ArgumentError(f"q: {self.name} has no configuration {name!r}{hint};"
                                f" expected one of {', '.join(self.configs)}") from None

    def link_index(self, link) -> int:
        """Index 0..n of a link (``n + 1`` for the tool) from an int, a name or ``None`` (tool).

        A name is a link name, ``"tool"``, or the name of the joint that moves the link.
        """
        if link is None:
            return self._tool_index
        if isinstance(link, str):
            try:
                return self._link_lookup[link]
            except KeyError:
                raise ArgumentError(f"link: expected an integer 0..{self.n}, 'tool', a link name"
                                    f" ({', '.join(self.link_names)}) or a joint name"
                                    f" ({', '.join(self.joint_names)}), got {link!r}") from None
        if isinstance(link, (int, np.integer)) and not isinstance(link, bool) and 0 <= link <= self.n:
            return int(link)
        raise ArgumentError(f"link: expected an integer 0..{self.n}, 'tool' or a link name, got {link!r}")

    def _warn_outside_limits(self, q, stacklevel: int = 2) -> bool:
        """Warn (:class:`~kinedyn.errors.JointLimitWarning`) if ``q`` is outside the joint limits; whether it warned.

        What the dispatch asks when a kernel says ``OUTSIDE_LIMITS`` (the sentence is
        :func:`kinedyn.model.limits.limit_message`'s); ``stacklevel`` counts from this method's caller.
        """
        return _limits.warn_outside_limits(self, q, stacklevel=stacklevel + 1)

    def _cached(self, key: str, build):
        """A value derived from this immutable model, built once by ``build(model)`` and kept with it.

        The model's caches (IK setup, closed-form match) live here, not in module dicts keyed by ``id()``;
        a pickled or copied model starts with an empty cache.
        """
        try:
            return self._derived[key]
        except KeyError:
            value = self._derived[key] = build(self)
            return value

    def replace(self, **changes):
        """A copy with some fields changed, e.g. ``robot.replace(tool=T)``.

        >>> import kinedyn as kd
        >>> kd.load("planar2r").replace(name="arm").name
        'arm'
        """
        keys = ("joints", "links", "base", "tool", "name", "description", "source", "convention",
                "gravity", "configs", "base_name", "extras", "task")
        unknown = set(changes) - set(keys)
        if unknown:
            raise ArgumentError(f"replace: unknown fields {sorted(unknown)}; expected some of {keys}")
        kwargs = {k: getattr(self, k) for k in keys}
        kwargs["configs"] = {k: v for k, v in self.configs.items() if k != "zero"}
        kwargs.update(changes)
        joints, links, base, tool = (kwargs.pop(k) for k in ("joints", "links", "base", "tool"))
        return type(self)(joints, links, base, tool, **kwargs)

    def __eq__(self, other):
        if not isinstance(other, RobotModel):
            return NotImplemented
        simple = ("name", "description", "source", "convention", "joints", "links", "base_name", "task")
        if any(getattr(self, k) != getattr(other, k) for k in simple):
            return False
        if not all(np.array_equal(getattr(self, k), getattr(other, k)) for k in ("base", "tool", "gravity")):
            return False
        if self.configs.keys() != other.configs.keys():
            return False
        return all(np.array_equal(v, other.configs[k]) for k, v in self.configs.items())

    __hash__ = None

    def __reduce__(self):
        """Pickle, deep-copy and cloudpickle by rebuilding from the description.

        The compiled arrays are not pickled: the copy compiles them again from
        the same joints and links, so it is equal and gives bit-identical results.

        >>> import pickle, kinedyn as kd
        >>> ur5 = kd.load("ur5")
        >>> pickle.loads(pickle.dumps(ur5, protocol=5)) == ur5
        True
        """
        configs = {k: v for k, v in self.configs.items() if k != "zero"}
        kwargs = dict(name=self.name, description=self.description, source=self.source,
                      convention=self.convention, gravity=self.gravity, configs=configs,
                      base_name=self.base_name, extras=dict(self.extras), task=self.task)
        return _rebuild, (type(self), self.joints, self.links, self.base, self.tool, kwargs)

    def __str__(self) -> str:
        """The joint table, the link table and the configurations, as ``kinedyn info`` shows them."""
        from .describe import describe

        return describe(self)

    def __repr__(self) -> str:
        mass = sum(k.mass for k in self.links)
        dyn = f", {mass:.3g} kg" if mass else ", no dynamics"
        return f"{type(self).__name__}({self.name!r}, {self.n} joints {self.joint_types}{dyn})"
