"""What is stored for a configuration: coefficients and their counts, Mach numbers, β, offsets, sources, α range."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from sqlalchemy import func, select
from sqlalchemy.orm import Session

from app.configurations.service import configuration_ref
from app.derivatives.models import IN_SERIES, DerivativeValue, ValueSeries
from app.query.schemas import IndexEntry, IndexOut, SourceEntry
from app.sources.models import Source


def stored_index(db: Session, configuration: str, coefficients: Sequence[str] | None) -> IndexOut:
    """Distinct index values stored for a configuration (and coefficients): counts, Mach, β, offsets, sources."""
    config = configuration_ref(db, configuration)
    dv, vs = DerivativeValue, ValueSeries
    where = [vs.configuration_id == config.id]
    if coefficients:
        where.append(vs.coefficient.in_(list(coefficients)))

    def values(*cols: Any) -> Any:  # the configuration's values, picked through their series
        return select(*cols).join_from(vs, dv, IN_SERIES).where(*where)

    coefs = db.execute(values(vs.coefficient, func.count()).group_by(vs.coefficient).order_by(vs.coefficient)).all()
    machs = [m for (m,) in db.execute(values(vs.mach).distinct().order_by(vs.mach))]
    betas = [b for (b,) in db.execute(values(vs.beta_deg).distinct().order_by(vs.beta_deg))]
    offsets = [tuple(r) for r in db.execute(values(vs.offset_x, vs.offset_y, vs.offset_z).distinct())]
    offsets.sort(key=lambda o: tuple(-1e300 if v is None else v for v in o))
    srcs = db.execute(values(Source.slug, Source.kind, Source.name, func.count()).join(Source, Source.id == vs.source_id)
                      .group_by(Source.slug, Source.kind, Source.name).order_by(Source.slug)).all()
    lo, hi = db.execute(values(func.min(dv.alpha_deg), func.max(dv.alpha_deg))).one()
    return IndexOut(configuration=config.slug, coefficients=[IndexEntry(name=c, count=n) for c, n in coefs], machs=machs,
                    betas=betas, offsets=offsets,  # type: ignore[arg-type]
                    sources=[SourceEntry(slug=s, kind=k, name=nm, count=n) for s, k, nm, n in srcs],
                    alpha_range=None if lo is None else (lo, hi))
