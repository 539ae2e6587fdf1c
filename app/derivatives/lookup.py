"""Values at an arbitrary flight condition from the store: source precedence + linear interpolation.

A lookup reads only what it interpolates, whatever else is stored: the catalogue of α-sweeps (value_series,
cached under the store version) gives each (coefficient, source)'s Mach × β × offset grid; the interpolation's
own bracketing rule (``app.dynamics.interpolate.bracketing``) picks the ≤ 2 breakpoints per dimension it uses;
one query then reads, of those sweeps only, the two stored α around the request (two seeks on the (series, α)
key each). Every coefficient of a request shares that one query; a coefficient whose first source does not cover
the condition moves to its next source in another. Interpolation itself is the pure ``app.dynamics.interpolate``
(nested linear, never silent extrapolation).
"""

from __future__ import annotations

import functools
from collections import defaultdict
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, cast

from sqlalchemy import ColumnElement, Double, and_, bindparam, exists, func, literal, or_, select
from sqlalchemy.orm import Session, aliased

from app import read_cache
from app.derivatives.models import IN_SERIES, DerivativeValue, ValueSeries, absent, absent_or, present
from app.dynamics.interpolate import GridIndex, Interpolated, OutOfRange, Point, bracketing, grid_index, interpolate
from app.errors import Invalid, NotFound
from app.sources.models import Source

KIND_PRECEDENCE = ("measured", "cfd", "estimated", "illustrative")


@dataclass(frozen=True)
class Condition:
    """Where to look: Mach, α [deg], β [deg], formation offset (None = single vehicle)."""

    mach: float
    alpha_deg: float
    beta_deg: float = 0.0
    offset: tuple[float, float, float] | None = None

    def target(self) -> tuple[float | None, ...]:
        ox, oy, oz = self.offset if self.offset is not None else (None, None, None)
        return (self.mach, self.beta_deg, ox, oy, oz, self.alpha_deg)


@dataclass(frozen=True)
class Found:
    coefficient: str
    source: Source
    result: Interpolated
    axes: str


@dataclass
class LookupResult:
    found: dict[str, Found] = field(default_factory=dict)
    # coefficient → [(source slug, reason)] for sources that hold it but do not cover the condition
    not_covered: dict[str, list[tuple[str, str]]] = field(default_factory=dict)
    rows_read: int = 0  # stored values read to answer (only the bracketing points of the sweeps used)


def all_sources(db: Session) -> list[Source]:
    """Every source row, kept in the result cache under the store version (loaded objects, only read)."""
    return read_cache.cached(db, ("sources",), lambda: list(db.scalars(select(Source))))


def resolve_sources(db: Session, slugs: Sequence[str] | None) -> list[Source]:
    """Sources in precedence order: as listed, or by kind (measured > cfd > estimated > illustrative)."""
    sources = all_sources(db)
    by_slug = {s.slug: s for s in sources}
    if slugs:
        missing = [s for s in slugs if s not in by_slug]
        if missing:
            raise NotFound(f"unknown source '{missing[0]}'", [{"field": "sources", "value": missing[0],
                                                               "message": "no source with this slug"}])
        return [by_slug[s] for s in slugs]
    return sorted(sources, key=lambda s: (KIND_PRECEDENCE.index(s.kind) if s.kind in KIND_PRECEDENCE else 99, s.slug))


def _offset_filter(offset: tuple[float, float, float] | None) -> ColumnElement[bool]:
    # written in the series key's own terms (app.derivatives.models), so the index answers the filter
    vs = ValueSeries
    if offset is None:
        return and_(absent(vs.offset_x), absent(vs.offset_y), absent(vs.offset_z))
    return present(vs.offset_x)


def _base(configuration_id: int, coefficients: Sequence[str], source_ids: Sequence[int],
          offset: tuple[float, float, float] | None, delta_deg: float | None = None) -> ColumnElement[bool]:
    """The series of these coefficients and sources (clean configuration: δ absent or 0; or at δ = ``delta_deg``)."""
    return and_(
        ValueSeries.configuration_id == configuration_id,
        ValueSeries.coefficient.in_(list(coefficients)),
        ValueSeries.source_id.in_(list(source_ids)),
        _offset_filter(offset),
        absent_or(ValueSeries.delta_deg, literal(0.0)) if delta_deg is None else ValueSeries.delta_deg == delta_deg,
    )


Catalogue = dict[tuple[str, int], GridIndex]
# (coefficient, source) → the Mach its series are keyed at, for pairs whose every series is Mach-independent
# (migration 0010): they answer at any Mach from that one key
MachFree = dict[tuple[str, int], float]


def _catalogue(db: Session, configuration_id: int, coefficients: Sequence[str], source_ids: Sequence[int],
               offset: tuple[float, float, float] | None, delta_deg: float | None = None
               ) -> tuple[Catalogue, MachFree]:
    """Per (coefficient, source): every stored α-sweep (value_series row) by its Mach, β and offset, indexed for
    bracketing. It changes only when the store does, so it is kept in the result cache under the store version;
    the values themselves are read every time, and only those an interpolation uses. A pair whose every series is
    Mach-independent (and keyed at one Mach) is listed with that Mach in the second dict."""
    def compute() -> tuple[Catalogue, MachFree]:
        vs = ValueSeries
        coords: dict[tuple[str, int], list[tuple[float | None, ...]]] = defaultdict(list)
        ids: dict[tuple[str, int], list[int]] = defaultdict(list)
        free: dict[tuple[str, int], set[float | None]] = defaultdict(set)
        holds_values = exists().where(IN_SERIES)
        for sid_, coef, src, m, b, ox, oy, oz, independent in db.execute(
                select(vs.id, vs.coefficient, vs.source_id, vs.mach, vs.beta_deg, vs.offset_x, vs.offset_y, vs.offset_z,
                       vs.mach_independent)
                .where(_base(configuration_id, coefficients, source_ids, offset, delta_deg), holds_values)):
            coords[(coef, src)].append((m, b, ox, oy, oz))
            ids[(coef, src)].append(sid_)
            free[(coef, src)].add(m if independent else None)
        mach_free = {k: next(iter(v)) for k, v in free.items() if len(v) == 1 and None not in v}
        return {k: grid_index(v, ids[k]) for k, v in coords.items()}, cast(MachFree, mach_free)

    key = ("series", configuration_id, tuple(coefficients), tuple(source_ids), offset is None, delta_deg)
    return read_cache.cached(db, key, compute)


def _bracketing_series(db: Session, configuration_id: int, coefficients: Sequence[str], sources: Sequence[Source],
                       cond: Condition, nearest: bool, out: LookupResult, delta_deg: float | None = None
                       ) -> tuple[dict[tuple[str, int], list[int]], MachFree]:
    """Per (coefficient, source): the ids of the α-sweeps an interpolation at ``cond`` uses, picked from the
    catalogue by the interpolation's own bracketing rule (at most two per dimension: ≤ 32 of the Mach × β ×
    offset grid); a source that does not cover the condition is listed in ``out.not_covered`` with the reason.
    A Mach-independent pair is bracketed at the Mach it is keyed at, whatever Mach is asked (returned with it)."""
    catalogue, mach_free = _catalogue(db, configuration_id, coefficients, [s.id for s in sources], cond.offset,
                                      delta_deg)
    slug_of = {s.id: s.slug for s in sources}
    target = cond.target()[:-1]  # everything but α, which the value query brackets
    picked: dict[tuple[str, int], list[int]] = {}
    for (coef, sid), index in catalogue.items():
        at = (mach_free[(coef, sid)], *target[1:]) if (coef, sid) in mach_free else target
        try:
            picked[(coef, sid)] = bracketing(index, at, nearest)
        except OutOfRange as exc:
            out.not_covered.setdefault(coef, []).append((slug_of[sid], str(exc)))
    return picked, mach_free


_VALUE_COLUMNS = (ValueSeries.id.label("sweep"), ValueSeries.coefficient, ValueSeries.source_id, ValueSeries.mach,
                  ValueSeries.beta_deg, ValueSeries.offset_x, ValueSeries.offset_y, ValueSeries.offset_z,
                  DerivativeValue.alpha_deg, DerivativeValue.value, DerivativeValue.uncertainty, DerivativeValue.axes,
                  DerivativeValue.batch_id, DerivativeValue.id.label("row"))


@functools.cache
def _alpha_points_statement(ends: bool) -> Any:  # a Select of _VALUE_COLUMNS
    """The value query of ``_alpha_points``, built once (its parameters: ``ids``, and ``alpha`` unless ``ends``)."""
    dv, vs, d2 = DerivativeValue, ValueSeries, aliased(DerivativeValue)
    if ends:
        lo = select(func.min(d2.alpha_deg)).where(d2.series_id == vs.id).scalar_subquery()
        hi = select(func.max(d2.alpha_deg)).where(d2.series_id == vs.id).scalar_subquery()
    else:
        alpha: Any = bindparam("alpha", type_=Double())
        lo = select(func.max(d2.alpha_deg)).where(d2.series_id == vs.id, d2.alpha_deg <= alpha).scalar_subquery()
        hi = select(func.min(d2.alpha_deg)).where(d2.series_id == vs.id, d2.alpha_deg >= alpha).scalar_subquery()
    # OFFSET 0 keeps the planner from folding this into the join: PostgreSQL would otherwise run both seeks once
    # per stored α of every sweep instead of once per sweep
    around = (select(vs.id.label("sid"), lo.label("lo"), hi.label("hi"))
              .where(vs.id.in_(bindparam("ids", expanding=True))).offset(0).subquery())
    return (select(*_VALUE_COLUMNS).select_from(around).join(vs, vs.id == around.c.sid)
            .join(dv, dv.series_id == around.c.sid).where(or_(dv.alpha_deg == around.c.lo, dv.alpha_deg == around.c.hi)))


def _alpha_points(db: Session, series_ids: Sequence[int], alpha: float | None) -> list[Any]:
    """The stored values of these α-sweeps at the two α breakpoints around ``alpha`` (the one equal to it; the
    sweep's end when it lies outside), or with ``alpha`` None at each sweep's first and last α: one query, each
    breakpoint found by a seek on the (series, α) key."""
    params: dict[str, Any] = {"ids": list(series_ids)}
    if alpha is not None:
        params["alpha"] = alpha
    return list(db.execute(_alpha_points_statement(alpha is None), params).all())


def _bracketing_rows(db: Session, pairs: dict[tuple[str, int], list[int]], alpha: float, nearest: bool,
                     mach_free: MachFree, mach: float
                     ) -> tuple[dict[tuple[str, int], list[Point]], dict[tuple[str, int], str]]:
    """The stored points an interpolation at α uses, of the given α-sweeps: the bracketing α of each. Where α
    lies outside a sweep and no clamping is asked, that sweep's two ends are read as well, so the refusal names
    the range the sweep covers."""
    ids = sorted({i for v in pairs.values() for i in v})
    if not ids:
        return {}, {}
    alpha = round(alpha, 9)  # breakpoints are compared to 1e-9, as the interpolation compares them
    rows = _alpha_points(db, ids, alpha)
    if not nearest:
        below = {r.sweep for r in rows if r.alpha_deg <= alpha}
        above = {r.sweep for r in rows if r.alpha_deg >= alpha}
        outside = sorted(below ^ above)  # α beyond one end of the sweep: only that end came back
        if outside:
            seen = {r.row for r in rows}
            rows += [r for r in _alpha_points(db, outside, None) if r.row not in seen]
    return _points(rows, mach_free, mach)


def _points(rows: Sequence[Any], mach_free: MachFree | None = None, at_mach: float = 0.0
            ) -> tuple[dict[tuple[str, int], list[Point]], dict[tuple[str, int], str]]:
    """Rows of ``_VALUE_COLUMNS`` as interpolation points per (coefficient, source), and each pair's axes. The
    points of a Mach-independent pair (``mach_free``) stand at the Mach asked, ``at_mach``: they hold at every
    Mach, so the interpolation there is exact and nothing is extrapolated (their ``ref`` says ``any_mach``)."""
    points: dict[tuple[str, int], list[Point]] = defaultdict(list)
    axes_of: dict[tuple[str, int], str] = {}
    free = mach_free or {}
    # plain tuple unpacking: Row attribute access costs more than the rest of the loop
    for _sweep, coef, sid, mach, beta, ox, oy, oz, a, value, unc, axes, batch, rid in rows:
        if (coef, sid) in free:
            points[(coef, sid)].append(Point((at_mach, beta, ox, oy, oz, a), value, unc,
                                             {"id": rid, "batch": batch, "axes": axes, "any_mach": True}))
        else:
            points[(coef, sid)].append(Point((mach, beta, ox, oy, oz, a), value, unc,
                                             {"id": rid, "batch": batch, "axes": axes}))
        axes_of[(coef, sid)] = axes
    return points, axes_of


@functools.cache
def _sweeps_statement() -> Any:  # a Select of _VALUE_COLUMNS
    """Every stored value of the α-sweeps ``ids``, built once."""
    return (select(*_VALUE_COLUMNS).join_from(ValueSeries, DerivativeValue, IN_SERIES)
            .where(ValueSeries.id.in_(bindparam("ids", expanding=True))))


def fetch(db: Session, configuration_id: int, coefficients: Sequence[str], sources: Sequence[Source],
          cond: Condition, nearest: bool, out: LookupResult, delta_deg: float | None = None
          ) -> dict[tuple[str, int], list[Point]]:
    """Every stored α of the α-sweeps that bracket ``cond`` in Mach, β and offset (by the interpolation's own
    rule), per (coefficient, source): what a trim solve, which scans α, needs. The clean configuration (δ absent
    or 0), or the sweeps stored at control deflection ``delta_deg``."""
    picked, mach_free = _bracketing_series(db, configuration_id, coefficients, sources, cond, nearest, out, delta_deg)
    ids = sorted({i for v in picked.values() for i in v})
    if not ids:
        return {}
    return dict(_points(db.execute(_sweeps_statement(), {"ids": ids}).all(), mach_free, cond.mach)[0])


def stored_breakpoints(db: Session, configuration_id: int, coefficient: str, source_id: int, column: str
                       ) -> list[float]:
    """The distinct stored values of one series field (``beta_deg`` or ``delta_deg``; NULL left out) of a
    coefficient of one source: the breakpoints a slope over that variable is taken on. Those of every coefficient
    and source of the configuration are read by one query, kept under the store version."""
    col = ValueSeries.__table__.c[column]

    def compute() -> dict[tuple[str, int], list[float]]:
        out: dict[tuple[str, int], list[float]] = defaultdict(list)
        for coef, sid, v in db.execute(select(ValueSeries.coefficient, ValueSeries.source_id, col).where(
                ValueSeries.configuration_id == configuration_id, col.is_not(None)).distinct()):
            out[(coef, sid)].append(float(v))
        return {k: sorted(v) for k, v in out.items()}

    every = read_cache.cached(db, ("breakpoints", configuration_id, column), compute)
    return list(every.get((coefficient, source_id), ()))


def lookup(db: Session, configuration_id: int, coefficients: Sequence[str], sources: Sequence[Source],
           cond: Condition, nearest: bool = False) -> LookupResult:
    """Interpolate every coefficient at ``cond``; the first source in ``sources`` that covers it wins.

    Rows are read in rounds: first only each coefficient's first candidate source; a coefficient whose
    candidate does not cover the point (e.g. α outside its table) moves to its next source. The answer is
    kept in the result cache under the store version; callers only read it.
    """
    return cached_lookup("lookup", _lookup, db, configuration_id, coefficients, sources, cond, nearest)


def cached_lookup(tag: str, compute: Callable[[Session, int, Sequence[str], Sequence[Source], Condition, bool],
                                              LookupResult],
                  db: Session, configuration_id: int, coefficients: Sequence[str], sources: Sequence[Source],
                  cond: Condition, nearest: bool) -> LookupResult:
    """``compute``'s answer for these arguments from the result cache (keyed by ``tag`` and them, under the store
    version), computed on a miss; nothing to look up is an empty answer. The one cache door of both lookups."""
    if not coefficients or not sources:
        return LookupResult()
    key = (tag, configuration_id, tuple(coefficients), tuple(s.id for s in sources), cond, nearest)
    return read_cache.cached(db, key, lambda: compute(db, configuration_id, coefficients, sources, cond, nearest))


def _lookup(db: Session, configuration_id: int, coefficients: Sequence[str], sources: Sequence[Source],
            cond: Condition, nearest: bool) -> LookupResult:
    out = LookupResult()
    brackets, mach_free = _bracketing_series(db, configuration_id, coefficients, sources, cond, nearest, out)
    by_id = {s.id: s for s in sources}
    ids = [s.id for s in sources]  # once: an ORM attribute read costs more than the membership test
    queue = {coef: [i for i in ids if (coef, i) in brackets] for coef in coefficients}
    while True:
        pending = {(coef, sids[0]): brackets[(coef, sids[0])] for coef, sids in queue.items() if sids}
        if not pending:
            break
        points, axes_of = _bracketing_rows(db, pending, cond.alpha_deg, nearest, mach_free, cond.mach)
        out.rows_read += sum(len(v) for v in points.values())
        for coef, sid in pending:
            queue[coef].pop(0)
            try:
                res = interpolate(points.get((coef, sid), []), cond.target(), nearest=nearest)
            except OutOfRange as exc:
                out.not_covered.setdefault(coef, []).append((by_id[sid].slug, str(exc)))
                continue
            out.found[coef] = Found(coef, by_id[sid], res, axes_of.get((coef, sid), "body"))
            queue[coef] = []
    return out


def single_value(db: Session, configuration_id: int, coefficient: str, sources: Sequence[Source], cond: Condition,
                 nearest: bool = False) -> tuple[Found, LookupResult]:
    """One coefficient at ``cond`` with the lookup that found it (its ``not_covered`` names the sources skipped);
    a 404 when nothing is stored, a 422 naming the dimension and covered range when no source covers it."""
    res = lookup(db, configuration_id, [coefficient], sources, cond, nearest)
    if coefficient in res.found:
        return res.found[coefficient], res
    reasons = res.not_covered.get(coefficient, [])
    if not reasons:
        raise NotFound(f"no stored values of {coefficient} for this configuration and these sources",
                       [{"field": "coefficient", "value": coefficient, "message": "nothing stored"}])
    details = [{"field": _dimension(msg), "value": None, "message": f"source {slug}: {msg}"} for slug, msg in reasons]
    raise Invalid(f"{coefficient}: the condition is outside the stored data ({reasons[0][1]}); "
                  "ask for extrapolate=nearest to clamp", details)


def _dimension(msg: str) -> str:
    return msg.split(" ", 1)[0]


def points_used(found: Found) -> list[dict[str, float | int | None]]:
    """The stored points an interpolated value used, with their weights, batch and row id."""
    out: list[dict[str, float | int | None]] = []
    for p, w in found.result.used:
        ref = p.ref if isinstance(p.ref, dict) else {}
        out.append({"mach": None if ref.get("any_mach") else p.coords[0],  # None: a Mach-independent table
                    "beta_deg": p.coords[1], "offset_x": p.coords[2], "offset_y": p.coords[3],
                    "offset_z": p.coords[4], "alpha_deg": p.coords[5], "value": p.value, "weight": w,
                    "batch": ref.get("batch"), "id": ref.get("id")})
    return out
