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
    cached_lookup,
)
from app.dynamics.interpolate import Keyed, OutOfRange, interpolate_keyed, keyed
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


# per α-sweep of a (coefficient, source): its stored α ascending and the interpolation point at each, keyed
Sweep = tuple[list[float], list[Keyed]]
# what a lookup at a Mach, β and offset needs whatever its α: the refusals of the bracketing, and per coefficient
# its candidate sources in order, each with the α-sweeps that bracket the condition and its axes
Plan = tuple[list[tuple[str, str, str]], dict[str, list[tuple[int, list[Sweep], str]]]]


def _plan(db: Session, configuration_id: int, coefficients: Sequence[str], sources: Sequence[Source],
          cond: Condition, nearest: bool) -> Plan:
    """The α-free part of a lookup at ``cond`` (its α unused), kept under the store version: the bracketing of
    Mach, β and offset (``_bracketing_series``), and the points of the sweeps it picks, as ``_points`` makes them
    (those of a Mach-independent pair at the Mach asked) and keyed for ``interpolate_keyed``."""
    def compute() -> Plan:
        probe = LookupResult()
        brackets, mach_free = _bracketing_series(db, configuration_id, coefficients, sources, cond, nearest, probe)
        ids = sorted({i for v in brackets.values() for i in v})
        rows = _sweep_rows(db, ids) if ids else {}
        refused = [(coef, slug, msg) for coef, reasons in probe.not_covered.items() for slug, msg in reasons]
        pairs: dict[str, list[tuple[int, list[Sweep], str]]] = {}
        source_ids = [s.id for s in sources]  # once: an ORM attribute read costs more than the membership test
        for coef in coefficients:
            for sid in source_ids:
                picked = brackets.get((coef, sid))
                if picked is None:
                    continue
                sweeps: list[Sweep] = []
                axes = "body"
                for i in picked:
                    alphas, sweep_rows = rows[i]
                    points, axes_of = _points(sweep_rows, mach_free, cond.mach)
                    sweeps.append((alphas, keyed(points[(coef, sid)])))
                    axes = axes_of[(coef, sid)]
                pairs.setdefault(coef, []).append((sid, sweeps, axes))
        return refused, pairs

    key = ("lookup-plan", configuration_id, tuple(coefficients), tuple(s.id for s in sources), cond.mach,
           cond.beta_deg, cond.offset, nearest)
    return read_cache.cached(db, key, compute)


def _around(sweep: Sweep, alpha: float, nearest: bool) -> list[Keyed]:
    """The points of one sweep the value query of ``app.derivatives.lookup._bracketing_rows`` reads at ``alpha``:
    the greatest stored α ≤ it and the least ≥ it (one point when equal); beyond an end and not clamped, both
    ends too."""
    alphas, points = sweep
    i = bisect.bisect_right(alphas, alpha) - 1  # greatest α ≤ alpha, or -1
    j = bisect.bisect_left(alphas, alpha)  # least α ≥ alpha, or len
    n = len(points)
    if i == j or (j == i + 1 and i >= 0 and j < n):
        return [points[i]] if i == j else [points[i], points[j]]
    picked = [k for k in dict.fromkeys((i, j)) if 0 <= k < n]
    if not nearest and (i < 0 or j >= n):
        picked = list(dict.fromkeys([*picked, 0, n - 1]))
    return [points[k] for k in picked]


def lookup_swept(db: Session, configuration_id: int, coefficients: Sequence[str], sources: Sequence[Source],
                 cond: Condition, nearest: bool = False) -> LookupResult:
    """``app.derivatives.lookup.lookup``'s answer (every coefficient at ``cond``, the first source in ``sources``
    that covers it winning; ``rows_read`` counts the points interpolated from), from the α-free ``_plan`` at its
    Mach, β and offset. Kept in the result cache under the store version; callers only read it."""
    return cached_lookup("lookup-swept", _lookup, db, configuration_id, coefficients, sources, cond, nearest)


def _lookup(db: Session, configuration_id: int, coefficients: Sequence[str], sources: Sequence[Source],
            cond: Condition, nearest: bool) -> LookupResult:
    out = LookupResult()
    refused, pairs = _plan(db, configuration_id, coefficients, sources, cond, nearest)
    for coef, slug, msg in refused:
        out.not_covered.setdefault(coef, []).append((slug, msg))
    by_id = {s.id: s for s in sources}
    alpha = round(cond.alpha_deg, 9)  # breakpoints are compared to 1e-9, as the interpolation compares them
    target = cond.target()
    for coef in coefficients:
        for sid, sweeps, axes in pairs.get(coef, ()):
            points = [p for sweep in sweeps for p in _around(sweep, alpha, nearest)]
            out.rows_read += len(points)
            try:
                res = interpolate_keyed(points, target, nearest=nearest)
            except OutOfRange as exc:
                out.not_covered.setdefault(coef, []).append((by_id[sid].slug, str(exc)))
                continue
            out.found[coef] = Found(coef, by_id[sid], res, axes)
            break
    return out
