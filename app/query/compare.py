"""One coefficient from two or more sources on the points they all hold: differences against the combined stated
uncertainty, and the median ratio that gives away a per-degree value stored as per-radian."""

from __future__ import annotations

import math
import statistics

from sqlalchemy.orm import Session

from app.derivatives.plausibility import near_degree_ratio
from app.errors import Invalid
from app.query.curves import CurveQuery, curves
from app.query.schemas import CompareOut, ComparePoint, CurvePoint


def compare(db: Session, q: CurveQuery) -> CompareOut:
    """The same coefficient from two or more sources on the x values they all hold."""
    if not q.sources or len(q.sources) < 2:
        raise Invalid.at("sources", q.sources, "give at least two source slugs")
    if len(q.coefficients) != 1:
        raise Invalid.at("coefficient", list(q.coefficients), "compare takes exactly one coefficient")
    res = curves(db, q)
    by_source: dict[str, dict[float, list[CurvePoint]]] = {s: {} for s in q.sources}
    for ser in res.series:
        for p in ser.points:
            by_source[ser.source].setdefault(round(float(getattr(p, q.x)), 9), []).append(p)
    common = sorted(set.intersection(*(set(v) for v in by_source.values()))) if by_source else []
    points = []
    ratios = []
    first, last = q.sources[0], q.sources[-1]
    for x in common:
        vals = {src: statistics.fmean(p.value for p in by_source[src][x]) for src in q.sources}
        uncs: dict[str, float | None] = {}
        for src in q.sources:
            us = [p.uncertainty for p in by_source[src][x]]
            uncs[src] = None if any(u is None for u in us) else statistics.fmean(u for u in us if u is not None)
        diff = vals[last] - vals[first]
        ua, ub = uncs[first], uncs[last]
        comb = None if ua is None or ub is None else math.hypot(ua, ub)
        points.append(ComparePoint(x=x, values=vals, uncertainties=uncs, difference=diff, combined_uncertainty=comb,
                                   exceeds=None if comb is None else abs(diff) > comb))
        if vals[first] != 0.0:
            ratios.append(abs(vals[last] / vals[first]))
    med = statistics.median(ratios) if ratios else None
    return CompareOut(configuration=res.configuration, coefficient=q.coefficients[0], x=q.x, sources=list(q.sources),  # type: ignore[arg-type]
                      points=points, max_abs_difference=max((abs(p.difference) for p in points), default=None),
                      exceeding=sum(1 for p in points if p.exceeds), ratio_median=med,
                      unit_suspect=med is not None and near_degree_ratio(med))
