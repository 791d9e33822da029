"""Builders from Denavit–Hartenberg tables (standard and modified/Craig)."""

from __future__ import annotations

from ..errors import ModelError
from .model import RobotModel
from .spec import joint_from_spec


def from_dh(rows, convention: str = "standard", cls=RobotModel, **kwargs) -> RobotModel:
    """A model from DH rows.

    Parameters
    ----------
    rows : sequence of dict
        One mapping per joint with ``a``, ``alpha``, ``d``, ``theta`` (missing
        ones are 0), ``type`` ("R" default, "P", or "H" helical with its
        ``pitch`` in m/rad) and optionally ``name``,
        ``qlim``, ``qd_max``, ``tau_max``, ``mass``, ``com``, ``inertia``,
        ``motor_inertia``, ``gear``, ``viscous``, ``coulomb`` — or the nested
        ``link``/``motor``/``friction`` sections of a robot file. For a
        revolute or helical joint ``theta`` is the offset added to ``q`` (a
        helical joint also slides ``pitch * (q + theta)`` along ``z``); for a
        prismatic joint ``d`` is.
    convention : {"standard", "modified"}
        Standard: ``Rz(theta) Tz(d) Tx(a) Rx(alpha)``. Modified (Craig):
        ``Rx(alpha) Tx(a) Rz(theta) Tz(d)``, the row holding ``a_{i-1}``,
        ``alpha_{i-1}``, ``theta_i``, ``d_i``.
    **kwargs
        ``base``, ``tool``, ``name``, ``configs``, ``gravity``, ... as for
        :class:`~kinedyn.model.RobotModel`.

    >>> m = from_dh([{"a": 1.0}, {"a": 0.5, "type": "P"}], name="two-link")
    >>> m.n, m.joint_types, float(m.joints[1].frame[0, 3])
    (2, 'RP', 0.5)
    """
    if convention not in ("standard", "modified"):
        raise ModelError(f"convention: expected 'standard' or 'modified', got {convention!r}")
    try:
        rows = list(rows)
    except TypeError:
        raise ModelError(f"rows: expected a sequence of DH rows, got {type(rows).__name__}") from None
    if not rows:
        raise ModelError("rows: expected at least one DH row")
    pairs = [joint_from_spec(row, i, convention, "from_dh") for i, row in enumerate(rows)]
    return cls([p[0] for p in pairs], [p[1] for p in pairs], convention=convention, **kwargs)
