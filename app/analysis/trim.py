"""The reference α (and trim δ) of a stored analysis that gives none: from the stored C_L, or from the coefficient
tables (docs/conventions.md, Derivatives from coefficient tables); C_L(α, δ) = C_L required and, when the pitching
moment is stored over δ, C_m(α, δ) = 0, each crossing closed by Brent's method (Brent 1973, ch. 4)."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from scipy.optimize import brentq
from sqlalchemy.orm import Session

from app.analysis.derived import Table, has_lift, lift_drag, load_tables
from app.analysis.schemas import StoredModel
from app.derivatives.lookup import Condition, LookupResult, fetch
from app.dynamics.interpolate import OutOfRange, interpolate
from app.errors import Invalid


@dataclass(frozen=True)
class Trim:
    alpha_deg: float
    delta_deg: float | None  # the trim deflection [deg] when the pitching moment is stored over δ
    note: str


def _first_root(f: Callable[[float], float], xs: Sequence[float]) -> float | None:
    """The first x (ascending) where f changes sign between consecutive breakpoints, by Brent's method."""
    vals = [f(x) for x in xs]
    for i, (x0, f0) in enumerate(zip(xs, vals, strict=True)):
        if f0 == 0.0:
            return x0
        if i + 1 < len(xs) and not math.isnan(f0) and f0 * vals[i + 1] < 0.0:
            return float(brentq(f, x0, xs[i + 1], xtol=1e-10))
    return None


def solve_trim(tables: Mapping[str, Table], cl_required: float) -> Trim | None:
    """The reference α [deg] (and δ [deg], when C_m is stored over δ) from the stored tables: C_L(α, δ) = C_L
    required and, with δ, C_m(α, δ) = 0. None when no lift is stored in any form. C_L is that of ``lift_drag``
    (the exact rotation of the interpolated C_X, C_Z), solved by Brent's method in the interval where it crosses."""
    if not has_lift(tables):
        return None
    lift = tables["CL"] if "CL" in tables else tables["CZ"]
    src = lift.source.slug

    def alpha_at(delta: float | None) -> float | None:
        def f(a: float) -> float:
            got = lift_drag(tables, a, delta)
            assert got is not None
            return got[0].value - cl_required
        return _first_root(f, lift.alphas())

    cm = tables.get("Cm")
    if cm is not None and len(cm.deltas) >= 2:
        def moment(d: float) -> float:
            a = alpha_at(d)
            return math.nan if a is None else cm.at(a, d).value

        d = _first_root(moment, cm.deltas)
        if d is None:
            raise Invalid.at("stored.motion.alpha_deg", None, f"the stored C_m of {src} is not zero at the required "
                             f"C_L {cl_required:.4g} for any stored δ from {cm.deltas[0]:g} to {cm.deltas[-1]:g} deg")
        a = alpha_at(d)
        assert a is not None
        return Trim(a, d, f"trim α = {a:.4f} deg and δ = {d:.4f} deg solved from the stored tables of {src} "
                          f"(C_L = {cl_required:.4f}, C_m = 0)")
    a = alpha_at(None)
    if a is None:
        raise Invalid.at("stored.motion.alpha_deg", None, f"the lift of {src} derived from its stored tables never "
                         f"reaches the required C_L {cl_required:.4g}")
    return Trim(a, None, f"trim α = {a:.4f} deg solved from the stored tables of {src} (C_L = {cl_required:.4f})")


def _solve_trim_alpha(db: Session, config_id: int, sources: list[Any], mach: float, beta: float,
                      offset: tuple[float, float, float] | None, cl_required: float) -> tuple[float, str]:
    """α where the stored C_L(α) (first source holding it) meets the required lift; exact on a piecewise-linear curve."""
    probe = LookupResult()
    got = fetch(db, config_id, ["CL"], sources, Condition(mach, 0.0, beta, offset), False, probe)
    for src in sources:
        pts = got.get(("CL", src.id))
        if not pts:
            continue
        alphas = sorted({float(p.coords[5]) for p in pts if p.coords[5] is not None})
        vals = []
        for a in alphas:
            try:
                vals.append(interpolate(pts, Condition(mach, a, beta, offset).target()).value)
            except OutOfRange:
                vals.append(math.nan)
        for (a0, c0), (a1, c1) in zip(zip(alphas, vals, strict=True), zip(alphas[1:], vals[1:], strict=True), strict=False):
            if math.isnan(c0) or math.isnan(c1) or c0 == c1:
                continue
            if min(c0, c1) <= cl_required <= max(c0, c1):
                return a0 + (cl_required - c0) * (a1 - a0) / (c1 - c0), src.slug
        raise Invalid.at("stored.motion.alpha_deg", None, f"the stored CL of source {src.slug} at Mach {mach} "
                       f"(from {min(vals):.4g} to {max(vals):.4g}) never reaches the required CL {cl_required:.4g}")
    raise Invalid.at("stored.motion.alpha_deg", None, f"no CL stored at Mach {mach} to solve the trim α from; give alpha_deg")


def reference_trim(db: Session, config_id: int, sources: list[Any], mach: float, s: StoredModel, cl_required: float
          ) -> tuple[float, float | None, str]:
    """The reference α [deg], the trim δ [deg] or None, and the note saying how (docs/conventions.md,
    Derivatives from coefficient tables): α and δ from the tables when the pitching moment is stored over δ;
    else α from the stored C_L, or from the lift the body-axis C_X, C_Z give when no C_L is stored."""
    tables = load_tables(db, config_id, sources, Condition(mach, 0.0, s.beta_deg, s.offset))
    cm = tables.get("Cm")
    if not has_lift(tables) or cm is None or len(cm.deltas) < 2:
        try:
            alpha, src = _solve_trim_alpha(db, config_id, sources, mach, s.beta_deg, s.offset, cl_required)
            return alpha, None, f"trim α = {alpha:.4f} deg solved from the stored CL of {src} (CL = {cl_required:.4f})"
        except Invalid:
            if "CL" in tables or not has_lift(tables):
                raise
    try:
        trim = solve_trim(tables, cl_required)
    except (OutOfRange, ValueError) as exc:  # a table not covering δ = 0, or a crossing Brent's method cannot close
        raise Invalid.at("stored.motion.alpha_deg", None, f"no trim from the stored tables: {exc}; give alpha_deg") \
            from exc
    assert trim is not None  # has_lift
    return trim.alpha_deg, trim.delta_deg, trim.note
