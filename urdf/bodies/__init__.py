"""Every body of the thesis (Table 4.1), one record each, in one module each.

Adding a body is adding its module here (a :class:`~bipeds.urdf.record.BodyRecord`
named ``RECORD``) and listing it in ``_MODULES``; the registry, the URDF writer,
the reference dispatch and the report read it from :data:`RECORDS`.
"""

from __future__ import annotations

import importlib

from bipeds.urdf.parameters import BodyParameters
from bipeds.urdf.record import BodyRecord

_MODULES = ("m2d_2link", "m2d_3link", "m2d_4link", "b2d_3link", "b2d_5link", "b2d_7link", "bf2d_3link",
            "m3d_2link", "m3d_3link", "m3d_4link", "b3d_3link", "b3d_3link_10dof", "b3d_5link", "b3d_7link",
            "b3d_8link", "b3d_8link_17dof", "b3d_10link")

RECORDS: dict[str, BodyRecord] = {}
for _name in _MODULES:
    _record = importlib.import_module(f"{__name__}.{_name}").RECORD
    RECORDS[_record.key] = _record

# the planar bodies' default link tables, by key
BODIES: dict[str, BodyParameters] = {key: r.parameters for key, r in RECORDS.items()
                                     if isinstance(r.parameters, BodyParameters)}


def record(key: str) -> BodyRecord:
    """The record of body ``key`` (e.g. ``"m2d-2link"``)."""
    if key not in RECORDS:
        raise ValueError(f"body must be one of {sorted(RECORDS)}, got {key!r}")
    return RECORDS[key]


def body_parameters(key: str, variant: str | None = None):
    """The link table of body ``key``, and of its ``variant`` where it has several (``b2d-3link``:
    ``"balance"``, Table 6.7, the default, or ``"walk"``, Table 6.16)."""
    body = record(key)
    if variant is None:
        return body.parameters
    if variant not in body.variants:
        allowed = sorted(body.variants) or "none (the body has one parameter set)"
        raise ValueError(f"variant must be one of {allowed} for body {key!r}, got {variant!r}")
    return body.variants[variant]


def all_parameter_sets() -> list:
    """Every shipped link table: each body's, and each variant of those with several."""
    return [params for r in RECORDS.values() for params in r.parameter_sets]
