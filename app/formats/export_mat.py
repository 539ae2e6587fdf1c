"""MATLAB files (v5, scipy.io): a configuration's tables from one source (a curves answer as MATLAB: app/query/files.py).

``export_mat``: one struct per coefficient, gridded over every index field that varies in its stored values
(``dims``, outermost first in the index's order: mach, alpha_deg, beta_deg, offset_x, …), with a breakpoint vector
per dimension and ``values``/``uncertainty`` as N-D arrays in ndgrid order, ``values(i, j, k)`` at
``(mach(i), alpha_deg(j), beta_deg(k))``: ready for ``interpn``, ``griddedInterpolant`` and Simulink n-D Lookup Table
blocks. A grid point with no stored value is NaN (never a number the store does not hold); a field with one value
is kept as a scalar beside the grid (``fixed``). A coefficient stored both for the single vehicle and at formation
offsets gives two structs, ``<name>`` and ``<name>_formation`` (a NULL offset is no breakpoint). Units: per radian
(derivatives) or absolute (coefficients), angles in degrees, as stored; axes as stored (``axes``).
"""

from __future__ import annotations

import io
from collections import defaultdict
from collections.abc import Sequence
from typing import Any

import numpy as np
import scipy.io
from sqlalchemy import select
from sqlalchemy.orm import Session

from app.derivatives.models import CONDITION_FIELDS, IN_SERIES, DerivativeValue, ValueSeries
from app.errors import Invalid
from app.formats.export import configuration_and_source, no_values

OFFSETS = ("offset_x", "offset_y", "offset_z")


def _table(name: str, rows: Sequence[Any]) -> dict[str, Any]:
    """One coefficient's rows as a gridded struct (the module docstring says the layout)."""
    dims: list[str] = []
    breakpoints: dict[str, np.ndarray] = {}
    fixed: dict[str, float] = {}
    for f in CONDITION_FIELDS:
        vals = {getattr(r, f) for r in rows}
        if vals == {None}:
            continue
        if None in vals:
            raise Invalid.at(f, None, f"{name}: stored both with and without {f}; a NULL is no breakpoint of a grid")
        if len(vals) == 1:
            fixed[f] = float(next(iter(vals)))
            continue
        dims.append(f)
        breakpoints[f] = np.array(sorted(vals), dtype=float)
    shape = tuple(len(breakpoints[d]) for d in dims)
    values = np.full(shape, np.nan)
    unc = np.full(shape, np.nan)
    index = {d: {v: i for i, v in enumerate(breakpoints[d].tolist())} for d in dims}
    seen: set[tuple[int, ...]] = set()
    for r in rows:
        at = tuple(index[d][float(getattr(r, d))] for d in dims)
        if at in seen:
            raise Invalid.at("configuration", name, f"{name}: two stored values at one grid point {at}")
        seen.add(at)
        values[at] = r.value
        if r.uncertainty is not None:
            unc[at] = r.uncertainty
    axes = sorted({r.axes for r in rows})
    return {"dims": np.array(dims, dtype=object), **{d: breakpoints[d] for d in dims}, "values": values,
            "uncertainty": unc, "fixed": fixed or np.zeros((0,)), "axes": "/".join(axes), "stored": len(rows)}


def _variable(name: str) -> str:
    return name.replace(".", "_")[:63]


def export_mat(db: Session, configuration: str, source: str) -> bytes:
    """The .mat file of a configuration's values from one source (module docstring)."""
    cfg, src = configuration_and_source(db, configuration, source)
    dv, vs = DerivativeValue, ValueSeries
    rows = db.execute(select(vs.coefficient, *(getattr(vs if f != "alpha_deg" else dv, f) for f in CONDITION_FIELDS),
                             dv.value, dv.uncertainty, dv.axes).join_from(vs, dv, IN_SERIES)
                      .where(vs.configuration_id == cfg.id, vs.source_id == src.id)).all()
    if not rows:
        raise no_values(configuration, source)
    groups: dict[str, list[Any]] = defaultdict(list)
    for r in rows:
        formation = any(getattr(r, f) is not None for f in OFFSETS)
        groups[_variable(r.coefficient + ("_formation" if formation else ""))].append(r)
    out: dict[str, Any] = {name: _table(name, rs) for name, rs in sorted(groups.items())}
    out["stabdb"] = {"configuration": cfg.slug, "source": src.slug, "source_kind": src.kind, "source_name": src.name,
                     "citation": src.citation or "", "s_ref": cfg.s_ref, "b_ref": cfg.b_ref, "c_ref": cfg.c_ref,
                     "units": "derivatives per rad, coefficients absolute, angles in deg, lengths in m",
                     "coefficients": np.array(sorted(groups), dtype=object)}
    buf = io.BytesIO()
    scipy.io.savemat(buf, out, format="5", long_field_names=True, do_compression=True, oned_as="column")
    return buf.getvalue()
