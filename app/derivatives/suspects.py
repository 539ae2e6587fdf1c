"""Suspect values: the plausibility checks of ``/compare`` and ``/quality`` (app/derivatives/plausibility.py), run once per
ingest on the α-sweeps the batch wrote, kept as ``suspect_flag`` rows (migration 0009), named in every analysis
that uses a flagged value, and silenced by a writer's review (docs/conventions.md, Suspect values).

The check is per series, never per row: the sign and bound checks use sums per sweep that ``SweepStats`` gathers
from the ingest's validated chunks as they pass (no value is read back); the per-degree check against another
source reads, of the sweeps another source also holds (the series catalogue says which), the values on the α
both hold, in one grouped query per 500 sweeps. A batch nothing else overlaps costs two catalogue queries.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import pyarrow as pa
import pyarrow.compute as pc
from sqlalchemy import Connection, and_, bindparam, case, exists, func, insert, select, update
from sqlalchemy.orm import Session, aliased

from app import read_cache, store_version
from app.configurations.models import Configuration
from app.derivatives.lookup import Found
from app.derivatives.models import OPTIONAL_INDEX, SERIES_KEY, DerivativeValue, IngestBatch, SuspectFlag, ValueSeries
from app.derivatives.plausibility import (
    EXPECTED_SIGN,
    MIN_MAGNITUDE_PER_RAD,
    bounds_suspect,
    near_degree_ratio,
    sign_suspect,
)
from app.errors import NotFound
from app.sources.models import Source
from app.timeutil import utcnow

SUSPECT_PREFIX = "suspect value used: "  # how an analysis's warning about one begins (the report and dashboard pick it)
_CHUNK = 500  # series ids per IN list (SQLite's parameter limit is far above it)


@dataclass(frozen=True)
class SeriesStats:
    """What the grouped query says of one α-sweep as it stands after the batch [values per rad]."""

    series_id: int
    points: int
    mean_abs: float
    positive: int
    negative: int


_SAME_CONDITION = ("offset_x", "offset_y", "offset_z", "delta_deg")


def _same_index(a: Any, b: Any) -> Any:
    """Two sweeps of one derivative of one configuration from two sources at the same Mach, β, offset and δ, as
    ``/compare`` puts them side by side: whatever their k, amplitude and Reynolds number (a DATCOM estimate states
    its Re, a tunnel upload often none; neither changes a derivative 57-fold)."""
    return and_(a.configuration_id == b.configuration_id, a.coefficient == b.coefficient, a.mach == b.mach,
                a.beta_deg == b.beta_deg, *(getattr(a, f).is_not_distinct_from(getattr(b, f)) for f in _SAME_CONDITION),
                a.source_id != b.source_id)


def _chunks(ids: Sequence[int]) -> Iterator[list[int]]:
    for i in range(0, len(ids), _CHUNK):
        yield list(ids[i:i + _CHUNK])


CHECKED = tuple(sorted({*EXPECTED_SIGN, *MIN_MAGNITUDE_PER_RAD}))  # derivatives with an expected sign or bound
SeriesKey = tuple[Any, ...]  # SERIES_KEY's twelve fields, None for NULL


class SweepStats:
    """Per α-sweep of the derivatives in ``CHECKED``: count, Σ|value|, positive and negative values, gathered from
    the ingest's validated chunks as they pass (on its reading thread, vectorised by Arrow), so no value is read
    back for the sign and bound checks. A chunk of other derivatives costs one membership test of its names."""

    def __init__(self) -> None:
        self.by_key: dict[SeriesKey, list[float]] = {}
        self._names = pa.array(CHECKED)

    def add(self, typed: pa.Table) -> None:
        rows = typed.filter(pc.is_in(typed.column("coefficient"), value_set=self._names))
        if rows.num_rows == 0:
            return
        value = rows.column("value")
        rows = (rows.select(list(SERIES_KEY)).append_column("abs", pc.abs(value))
                .append_column("pos", pc.cast(pc.greater(value, 0.0), pa.int64()))
                .append_column("neg", pc.cast(pc.less(value, 0.0), pa.int64())))
        grouped = rows.group_by(list(SERIES_KEY)).aggregate(
            [("abs", "count"), ("abs", "sum"), ("pos", "sum"), ("neg", "sum")]).to_pylist()
        for g in grouped:
            acc = self.by_key.setdefault(tuple(g[f] for f in SERIES_KEY), [0.0, 0.0, 0.0, 0.0])
            for i, name in enumerate(("abs_count", "abs_sum", "pos_sum", "neg_sum")):
                acc[i] += g[name]


def _pairs(conn: Connection, configuration_ids: Sequence[int], source_ids: Sequence[int]) -> list[int]:
    """From the series catalogue alone: the sweeps of the batch's configurations and sources that another source
    also holds (same derivative, same index)."""
    mine, theirs = aliased(ValueSeries), aliased(ValueSeries)
    return sorted({int(m) for m in conn.execute(select(mine.id).join(theirs, _same_index(mine, theirs)).where(
        mine.configuration_id.in_(configuration_ids), mine.source_id.in_(source_ids))).scalars()})


def _series_stats(conn: Connection, sweeps: SweepStats, configuration_ids: Sequence[int],
                  source_ids: Sequence[int]) -> list[SeriesStats]:
    """The gathered sweeps with their value_series ids (one catalogue query of the checked derivatives)."""
    if not sweeps.by_key:
        return []
    vs = ValueSeries.__table__.c
    ids = {tuple(r[1:]): int(r[0]) for r in conn.execute(select(vs.id, *(vs[f] for f in SERIES_KEY)).where(
        vs.configuration_id.in_(configuration_ids), vs.source_id.in_(source_ids), vs.coefficient.in_(CHECKED)))}
    return [SeriesStats(ids[k], int(n), total / n if n else 0.0, int(p), int(q))
            for k, (n, total, p, q) in sweeps.by_key.items() if k in ids]


def _ratios(conn: Connection, batch_id: int, ids: Sequence[int]) -> dict[int, list[tuple[int, int, float, float]]]:
    """Per paired sweep the batch wrote to: (other source id, common α, mean |other| / mean |this|, mean |this|) on
    the α both hold, one grouped query per 500 sweeps, driven from the sweeps (their (series, α) keys), never from
    the batch's rows."""
    mine, theirs = aliased(ValueSeries), aliased(ValueSeries)
    a, b = aliased(DerivativeValue), aliased(DerivativeValue)
    stmt = (select(mine.id, theirs.source_id, func.count(), func.sum(func.abs(a.value)), func.sum(func.abs(b.value)),
                   func.sum(case((a.batch_id == batch_id, 1), else_=0)))
            .select_from(mine).join(theirs, _same_index(mine, theirs))
            .join(a, a.series_id == mine.id)
            .join(b, and_(b.series_id == theirs.id, b.alpha_deg == a.alpha_deg))
            .where(mine.id.in_(bindparam("ids", expanding=True)))
            .group_by(mine.id, theirs.source_id))
    out: dict[int, list[tuple[int, int, float, float]]] = {}
    for chunk in _chunks(ids):
        for sid, other, n, s_mine, s_theirs, touched in conn.execute(stmt, {"ids": chunk}):
            if s_mine and touched:
                out.setdefault(int(sid), []).append((int(other), int(n), float(s_theirs) / float(s_mine),
                                                     float(s_mine) / int(n)))
    return out


def check_batch(conn: Connection, batch_id: int, configuration_ids: Iterable[int | None],
                source_ids: Iterable[int | None], sweeps: SweepStats) -> list[dict[str, Any]]:
    """Flag the implausible sweeps among those batch ``batch_id`` wrote (inside its transaction, after its rows;
    ``configuration_ids`` and ``source_ids``: those its rows named) and return them as the ingest report lists
    them. Each sweep: looks per degree against another source of the same derivative (the band of ``/compare``),
    else against the physical bound of its derivative, and separately a sign no conventional vehicle has
    (app/derivatives/plausibility.py). Bounded by the sweeps, not the rows: the catalogue says which sweeps a check applies
    to, and only theirs are read."""
    configs_ = sorted({c for c in configuration_ids if c is not None})
    sources_ = sorted({s for s in source_ids if s is not None})
    if not configs_ or not sources_:
        return []
    stats = {s.series_id: s for s in _series_stats(conn, sweeps, configs_, sources_)}
    ratios = _ratios(conn, batch_id, _pairs(conn, configs_, sources_))
    for sid, rs in ratios.items():  # a paired sweep of a derivative nothing else checks: its mean on the common α
        stats.setdefault(sid, SeriesStats(sid, max(n for _, n, _, _ in rs), rs[0][3], 0, 0))
    if not stats:
        return []
    series: dict[int, Any] = {}
    for chunk in _chunks(sorted(stats)):
        series.update({r.id: r for r in conn.execute(select(ValueSeries.__table__).where(ValueSeries.id.in_(chunk)))})
    slugs = dict(conn.execute(select(Source.id, Source.slug)).all())
    flags: list[dict[str, Any]] = []
    for sid, st in sorted(stats.items()):
        s = series[sid]
        found: list[tuple[str, str, float | None, int | None, int]] = []
        per_degree = [(o, n, r) for o, n, r, _ in ratios.get(sid, []) if near_degree_ratio(r) and r > 1.0]
        if per_degree:
            o, n, r = per_degree[0]
            found.append(("per_degree_vs_source",
                          f"looks per degree: {r:.3g}× smaller than source {slugs[o]} on {n} common α "
                          f"(57.3 is the per-degree factor; stored without a units line?)", r, o, n))
        elif (why := bounds_suspect(s.coefficient, st.mean_abs)) is not None:
            found.append(("per_degree_bounds", why, None, None, st.points))
        if (why := sign_suspect(s.coefficient, st.positive, st.negative)) is not None:
            found.append(("sign", why, None, None, st.points))
        for check, reason, ratio, other, n in found:
            flags.append({"batch_id": batch_id, "series_id": sid, "configuration_id": s.configuration_id,
                          "source_id": s.source_id, "coefficient": s.coefficient, "mach": s.mach,
                          "beta_deg": s.beta_deg, **{f: getattr(s, f) for f in OPTIONAL_INDEX},
                          "check_name": check, "reason": reason[:500], "ratio": ratio, "other_source_id": other,
                          "points": n, "typical": st.mean_abs, "created_at": utcnow()})
    if not flags:
        return []
    ids = conn.execute(insert(SuspectFlag).returning(SuspectFlag.id), flags).scalars().all()
    configs = dict(conn.execute(select(Configuration.id, Configuration.slug).where(
        Configuration.id.in_({f["configuration_id"] for f in flags}))).all())
    return [_entry(i, f, configs, slugs) for i, f in zip(ids, flags, strict=True)]


def _entry(flag_id: int | None, f: Mapping[str, Any], configs: Mapping[int, str],
           slugs: Mapping[int, str]) -> dict[str, Any]:
    """A flag as the ingest report, the listing and the CLI give it."""
    other = f.get("other_source_id")
    return {"id": flag_id, "series": f["series_id"], "batch": f["batch_id"],
            "configuration": configs.get(f["configuration_id"]), "source": slugs.get(f["source_id"]),
            "coefficient": f["coefficient"], "mach": f["mach"], "beta_deg": f["beta_deg"],
            **{k: f.get(k) for k in OPTIONAL_INDEX}, "check": f["check_name"], "reason": f["reason"],
            "ratio": f.get("ratio"), "other_source": slugs.get(other) if other is not None else None,
            "points": f["points"], "typical": f["typical"], "reviewed_by": f.get("reviewed_by"),
            "reviewed_at": f.get("reviewed_at")}


def _as_dicts(db: Session, flags: Sequence[SuspectFlag]) -> list[dict[str, Any]]:
    slugs = dict(db.execute(select(Source.id, Source.slug)).all())
    configs = dict(db.execute(select(Configuration.id, Configuration.slug)).all())
    return [_entry(f.id, {c.key: getattr(f, c.key) for c in SuspectFlag.__table__.c}, configs, slugs) for f in flags]


def list_suspects(db: Session, configuration: str | None, reviewed: bool | None) -> list[dict[str, Any]]:
    """The flags of a configuration (every one without), newest first, of committed batches whose values still
    stand in the flagged sweep (a batch that replaced them all ends the flag, as it ends the warning; rolling that
    batch back brings both back); ``reviewed``: only the reviewed (True) or only the open (False) ones, None both."""
    standing = exists().where(DerivativeValue.series_id == SuspectFlag.series_id,
                              DerivativeValue.batch_id == SuspectFlag.batch_id)
    stmt = (select(SuspectFlag).join(IngestBatch, IngestBatch.id == SuspectFlag.batch_id)
            .where(IngestBatch.status == "committed", standing).order_by(SuspectFlag.id.desc()))
    if configuration is not None:
        cid = db.scalar(select(Configuration.id).where(Configuration.slug == configuration))
        if cid is None:
            raise NotFound(f"unknown configuration '{configuration}'",
                           [{"field": "configuration", "value": configuration, "message": "no such configuration"}])
        stmt = stmt.where(SuspectFlag.configuration_id == cid)
    if reviewed is not None:
        stmt = stmt.where(SuspectFlag.reviewed_at.is_not(None) if reviewed else SuspectFlag.reviewed_at.is_(None))
    return _as_dicts(db, list(db.scalars(stmt)))


def review(db: Session, flag_id: int, by: str) -> dict[str, Any]:
    """Mark flag ``flag_id`` reviewed by ``by`` (a key's name, or the CLI's user) now: analyses stop warning of
    it. Reviewing it again keeps the first review."""
    flag = db.get(SuspectFlag, flag_id)
    if flag is None:
        raise NotFound(f"no suspect flag {flag_id}", [{"field": "id", "value": flag_id, "message": "unknown flag"}])
    if flag.reviewed_at is None:
        db.execute(update(SuspectFlag).where(SuspectFlag.id == flag_id, SuspectFlag.reviewed_at.is_(None))
                   .values(reviewed_by=by[:200] or "unnamed", reviewed_at=utcnow()))
        store_version.bump(db)
        db.commit()
        db.refresh(flag)
    return _as_dicts(db, [flag])[0]


@dataclass(frozen=True)
class _OpenFlag:
    id: int
    coefficient: str
    source_id: int
    batch_id: int
    mach: float
    beta_deg: float
    offset_x: float | None
    offset_y: float | None
    offset_z: float | None
    reason: str


def _open_flags(db: Session, configuration_id: int) -> tuple[_OpenFlag, ...]:
    """The configuration's unreviewed flags, from the result cache while the store version holds (a flag is
    written, and reviewed, with a version bump): one query per configuration and version, not one per analysis
    (an envelope analyses hundreds of conditions)."""
    def compute() -> tuple[_OpenFlag, ...]:
        rows = db.scalars(select(SuspectFlag).where(SuspectFlag.configuration_id == configuration_id,
                                                    SuspectFlag.reviewed_at.is_(None)).order_by(SuspectFlag.id)).all()
        return tuple(_OpenFlag(f.id, f.coefficient, f.source_id, f.batch_id, f.mach, f.beta_deg, f.offset_x, f.offset_y,
                               f.offset_z, f.reason) for f in rows)

    return read_cache.cached(db, ("open_suspect_flags", configuration_id), compute)


def suspect_warnings(db: Session, configuration_id: int, found: Mapping[str, Found]) -> list[str]:
    """A warning for every open flag on a stored value an analysis used: the flag's batch wrote one of the points
    the value was interpolated from (with a weight), in the sweep of that derivative, source, Mach, β and
    offset. Names the derivative, the source and the reason."""
    used: dict[tuple[str, int, int], set[tuple[Any, ...]]] = {}
    for name, hit in found.items():
        sid = hit.source.id  # once per derivative: an ORM attribute read costs more than the rest of the loop
        for p, w in hit.result.used:
            batch = p.ref.get("batch") if isinstance(p.ref, dict) else None
            if w != 0.0 and batch is not None:
                used.setdefault((name, sid, int(batch)), set()).add(tuple(p.coords[:5]))
    if not used:
        return []
    batches, names = {b for _, _, b in used}, {n for n, _, _ in used}
    flags = [f for f in _open_flags(db, configuration_id) if f.batch_id in batches and f.coefficient in names]
    out = []
    for f in flags:
        where = (f.mach, f.beta_deg, f.offset_x, f.offset_y, f.offset_z)
        if where in used.get((f.coefficient, f.source_id, f.batch_id), set()):
            out.append(f"{SUSPECT_PREFIX}{f.coefficient} from source {found[f.coefficient].source.slug} "
                       f"(batch {f.batch_id}, Mach {f.mach:g}, β {f.beta_deg:g} deg): {f.reason}; if it is right, "
                       f"mark it reviewed: POST /api/v1/derivatives/suspects/{f.id}/review or stabdb suspects "
                       f"review {f.id}")
    return out
