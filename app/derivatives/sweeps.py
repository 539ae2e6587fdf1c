"""The lookup of an analysis: ``lookup``'s answer, from whole α-sweeps read once per store version.

An analysis asks for some eighty coefficients at one condition, and the next analysis (another α of an envelope,
a sweep of α, a client moving along a trajectory) asks for the same ones at a new α with the same Mach, β and
offset, so the same α-sweeps bracket it. ``lookup_swept`` reads every value of those sweeps, of every candidate
source, in one query, and keeps them in the result cache under the store version (app/read_cache.py) keyed by
the sweeps' ids; the α-interpolation is then done from them. Each sweep gives the interpolation the same stored
points the value query of ``app.derivatives.lookup`` would have read (the α breakpoints around the request, and
the sweep's ends where the request lies outside it and is not clamped), so the answer is the same: the same
values, the same points used, the same refusals (``tests/analysis/test_swept_lookup.py``).

A write bumps the store version, so no sweep read before it is used after it.
"""

from __future__ import annotations

import bisect
from collections.abc import Sequence
from typing import Any

from sqlalchemy.orm import Session

from app import read_cache
from app.derivatives.lookup import (
    Condition,
    Found,
    LookupResult,
    _bracketing_series,
    _points,
    _sweeps_statement,
)
from app.dynamics.interpolate import OutOfRange, interpolate
from app.sources.models import Source

# per α-sweep (value_series id): its stored α ascending, and the value row at each (one per α: the unique
# (series, α) key of derivative_value)
SweepRows = dict[int, tuple[list[float], list[tuple[Any, ...]]]]


def _sweep_rows(db: Session, ids: Sequence[int]) -> SweepRows:
    """Every stored value of these α-sweeps, by sweep and α: one query, kept under the store version."""
    def compute() -> SweepRows:
        by_sweep: dict[int, list[tuple[Any, ...]]] = {}
        for r in db.execute(_sweeps_statement(), {"ids": list(ids)}).all():
            by_sweep.setdefault(r[0], []).append(tuple(r))
        out: SweepRows = {}
        for sweep, rows in by_sweep.items():
            rows.sort(key=lambda r: r[8])  # alpha_deg (_VALUE_COLUMNS)
            out[sweep] = ([float(r[8]) for r in rows], rows)
        return out

    return read_cache.cached(db, ("sweep-rows", tuple(ids)), compute)


def _around(sweep: tuple[list[float], list[tuple[Any, ...]]], alpha: float, nearest: bool) -> list[tuple[Any, ...]]:
    """The rows of one sweep the value query of ``app.derivatives.lookup._bracketing_rows`` reads at ``alpha``: the
    greatest stored α ≤ it and the least ≥ it (one row when equal); beyond an end and not clamped, both ends too."""
    alphas, rows = sweep
    i = bisect.bisect_right(alphas, alpha) - 1  # greatest α ≤ alpha, or -1
    j = bisect.bisect_left(alphas, alpha)  # least α ≥ alpha, or len
    picked = [k for k in dict.fromkeys((i, j)) if 0 <= k < len(rows)]
    if not nearest and (i < 0 or j >= len(rows)):
        picked = list(dict.fromkeys([*picked, 0, len(rows) - 1]))
    return [rows[k] for k in picked]


def lookup_swept(db: Session, configuration_id: int, coefficients: Sequence[str], sources: Sequence[Source],
                 cond: Condition, nearest: bool = False) -> LookupResult:
    """``app.derivatives.lookup.lookup``'s answer (every coefficient at ``cond``, the first source in ``sources``
    that covers it winning; ``rows_read`` counts the points interpolated from), its α-sweeps read by
    ``_sweep_rows``. Kept in the result cache under the store version; callers only read it."""
    if not coefficients or not sources:
        return LookupResult()
    key = ("lookup-swept", configuration_id, tuple(coefficients), tuple(s.id for s in sources), cond, nearest)
    return read_cache.cached(db, key, lambda: _lookup(db, configuration_id, coefficients, sources, cond, nearest))


def _lookup(db: Session, configuration_id: int, coefficients: Sequence[str], sources: Sequence[Source],
            cond: Condition, nearest: bool) -> LookupResult:
    out = LookupResult()
    brackets, mach_free = _bracketing_series(db, configuration_id, coefficients, sources, cond, nearest, out)
    ids = sorted({i for v in brackets.values() for i in v})
    sweeps = _sweep_rows(db, ids) if ids else {}
    by_id = {s.id: s for s in sources}
    source_ids = [s.id for s in sources]  # once: an ORM attribute read costs more than the membership test
    alpha = round(cond.alpha_deg, 9)  # breakpoints are compared to 1e-9, as the interpolation compares them
    target = cond.target()
    for coef in coefficients:
        for sid in source_ids:
            picked = brackets.get((coef, sid))
            if picked is None:
                continue
            rows = [r for i in picked for r in _around(sweeps[i], alpha, nearest)]
            points, axes_of = _points(rows, mach_free, cond.mach)
            out.rows_read += len(rows)
            try:
                res = interpolate(points.get((coef, sid), []), target, nearest=nearest)
            except OutOfRange as exc:
                out.not_covered.setdefault(coef, []).append((by_id[sid].slug, str(exc)))
                continue
            out.found[coef] = Found(coef, by_id[sid], res, axes_of.get((coef, sid), "body"))
            break
    return out
