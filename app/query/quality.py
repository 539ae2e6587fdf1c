"""Data-quality checks on a configuration's stored values: β-symmetry by parity (Orlik-Rückemann Fig. 9) and pairs
of sources whose values differ by the per-degree factor."""

from __future__ import annotations

import statistics
from collections import defaultdict
from typing import Any

from sqlalchemy import select
from sqlalchemy.orm import Session

from app import registry
from app.configurations.service import configuration_ref
from app.derivatives.lookup import all_sources as lookup_sources
from app.derivatives.models import CONDITION_FIELDS, IN_SERIES, OPTIONAL_INDEX, DerivativeValue, ValueSeries
from app.derivatives.plausibility import near_degree_ratio
from app.errors import NotFound
from app.query.schemas import QualityOut, SymmetryFinding, UnitSuspect
from app.registry import Coupling, Family


def parity(c: registry.Coefficient) -> str:
    """Orlik-Rückemann Fig. 9: longitudinal-only and lateral-only derivatives are even in β, cross-coupling odd;
    absolute lateral coefficients (C_Y, C_l, C_n) are odd, absolute longitudinal ones even."""
    if c.family == Family.absolute:
        return "even" if c.coupling == Coupling.longitudinal else "odd"
    return "odd" if c.coupling == Coupling.cross_coupling else "even"


def quality(db: Session, configuration: str, source: str | None, tolerance: float) -> QualityOut:
    config = configuration_ref(db, configuration)
    sources = {s.id: s for s in lookup_sources(db)}
    dv = DerivativeValue
    stmt = select(dv.source_id, dv.coefficient, *(getattr(dv, f) for f in CONDITION_FIELDS), dv.value).join_from(
        ValueSeries, dv, IN_SERIES).where(ValueSeries.configuration_id == config.id)
    if source is not None:
        match = [s for s in sources.values() if s.slug == source]
        if not match:
            raise NotFound(f"unknown source '{source}'", [{"field": "source", "value": source, "message": "no such source"}])
        stmt = stmt.where(ValueSeries.source_id == match[0].id)
    pairs: dict[tuple[Any, ...], dict[int, float]] = defaultdict(dict)
    by_index: dict[tuple[Any, ...], dict[int, float]] = defaultdict(dict)
    for r in db.execute(stmt):
        rest = tuple(getattr(r, f) for f in OPTIONAL_INDEX)
        if r.beta_deg != 0.0:
            side = 1 if r.beta_deg > 0 else -1
            pairs[(r.source_id, r.coefficient, r.mach, abs(r.beta_deg), *rest, r.alpha_deg)][side] = r.value
        by_index[(r.coefficient, r.mach, r.alpha_deg, r.beta_deg, *rest)][r.source_id] = r.value
    curves_: dict[tuple[Any, ...], list[tuple[float, float, float]]] = defaultdict(list)
    for key, sides in pairs.items():
        if len(sides) != 2:
            continue
        sid, coef, mach, beta, ox, oy, oz = key[:7]
        c = registry.get(coef)
        if c is None:
            continue
        viol = abs(sides[1] - sides[-1]) if parity(c) == "even" else abs(sides[1] + sides[-1])
        scale = max(abs(sides[1]), abs(sides[-1]))
        curves_[(sid, coef, mach, beta, ox, oy, oz)].append((key[-1], viol, scale))
    findings = []
    for (sid, coef, mach, beta, ox, oy, oz), pts in sorted(curves_.items(), key=lambda kv: (sources[kv[0][0]].slug, kv[0][1:4])):
        worst = max(pts, key=lambda p: p[1])
        scale = max(p[2] for p in pts)
        rel = worst[1] / scale if scale > 0 else 0.0
        c = registry.REGISTRY[coef]
        findings.append(SymmetryFinding(source=sources[sid].slug, coefficient=coef, parity=parity(c), mach=mach,  # type: ignore[arg-type]
                                        beta_deg=beta, offset=(ox, oy, oz), points=len(pts), max_violation=worst[1],
                                        max_relative=rel, worst_alpha_deg=worst[0], flagged=rel > tolerance))
    ratios: dict[tuple[str, int, int], list[float]] = defaultdict(list)
    for (coef, *_rest), vals in by_index.items():
        ids = sorted(vals)
        for i, a in enumerate(ids):
            for b in ids[i + 1:]:
                if vals[a] != 0.0 and vals[b] != 0.0:
                    ratios[(coef, a, b)].append(abs(vals[b] / vals[a]))
    suspects = []
    for (coef, a, b), rs in sorted(ratios.items()):
        med = statistics.median(rs)
        suspects.append(UnitSuspect(coefficient=coef, sources=(sources[a].slug, sources[b].slug), points=len(rs),
                                    median_ratio=med, flagged=near_degree_ratio(med)))
    return QualityOut(configuration=config.slug, tolerance=tolerance, symmetry=findings,
                      unit_suspects=[s for s in suspects if s.flagged] + [s for s in suspects if not s.flagged])
