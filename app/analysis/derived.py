"""Derivatives taken from stored coefficient tables, and the trim solved from them (docs/conventions.md,
Derivatives from coefficient tables).

When a static or control derivative is not stored but its coefficient is stored over that variable (C_m over α,
C_Y, C_l, C_n over β, C_X, C_Z, C_L, C_D over α, C_X, C_Z, C_m over δ), the analysis takes the local slope of the
stored table at the reference point. The table is what the store interpolates: piecewise linear between its
breakpoints, so the slope used is that of the table itself (docs/conventions.md gives the error orders):

- inside an interval [x_i, x_i+1]: (C_i+1 − C_i)/(x_i+1 − x_i), exact for the table; first order as an
  estimate of a smooth C(x), second order at the interval's midpoint;
- on an inner breakpoint: the centred difference (C_i+1 − C_i−1)/(x_i+1 − x_i−1), second order;
- on the table's first or last breakpoint: the one interval there (first order).

Body-axis force coefficients turn into lift and drag at α (C_L = −C_Z cos α + C_X sin α, C_D = −C_X cos α
− C_Z sin α; docs/conventions.md, Linear model), so their α-derivatives carry the rotation of the reference
forces: C_Lα = −C_Zα cos α + C_Xα sin α + C_Z sin α + C_X cos α, C_Dα = −C_Xα cos α − C_Zα sin α + C_X sin α
− C_Z cos α [Etkin & Reid §4.5].

Every value is a linear combination of stored values; ``Lin`` keeps the stored points with their weights, so
``derivatives_used`` lists the points each derived value came from and how much each counted.
"""

from __future__ import annotations

import bisect
import contextlib
import functools
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

from sqlalchemy.orm import Session

from app import read_cache
from app.derivatives.lookup import Condition, Found, LookupResult, fetch, stored_breakpoints
from app.derivatives.sweeps import lookup_swept
from app.dynamics.interpolate import Interpolated, Keyed, OutOfRange, Point, interpolate_keyed, keyed
from app.sources.models import Source

RAD = 180.0 / math.pi  # [deg/rad]: a slope per degree of a table over degrees, per radian
TABLES = ("CX", "CZ", "CL", "CD", "Cm", "CY", "Cl", "Cn")  # coefficients a derivative can be taken from
_TOL = 1e-9  # [deg] breakpoints closer than this are one
_BODY_RATE_VARS = ("q", "alphadot", "u")  # C_X_v, C_Z_v pairs turned into C_L_v, C_D_v


class Lin(dict[int, tuple[Point, float]]):
    """A linear combination of stored points: row id → (point, weight); its value is Σ weight · value."""

    @classmethod
    def of(cls, used: Sequence[tuple[Point, float]]) -> Lin:
        out = cls()
        for p, w in used:
            out.add(p, w)
        return out

    def add(self, p: Point, w: float) -> None:
        key = p.ref["id"] if isinstance(p.ref, dict) else id(p)
        old = self.get(key)
        self[key] = (p, w + (old[1] if old else 0.0))

    def plus(self, other: Lin, scale: float = 1.0) -> Lin:
        out = Lin(self)
        for p, w in other.values():
            out.add(p, scale * w)
        return out

    def times(self, scale: float) -> Lin:
        return Lin({k: (p, w * scale) for k, (p, w) in self.items()})

    @property
    def value(self) -> float:
        return math.fsum(p.value * w for p, w in self.values())


def combine(*terms: tuple[float, Lin]) -> Lin:
    out = Lin()
    for scale, lin in terms:
        out = out.plus(lin, scale)
    return out


@dataclass(frozen=True)
class Table:
    """One coefficient of one source at a condition's Mach, β and offset: its α-sweeps per stored control
    deflection δ [deg] (``None``: stored without δ)."""

    coefficient: str
    source: Source
    axes: str
    cond: Condition
    sweeps: Mapping[float | None, Sequence[Point]]
    # what the table gave at each (δ, α) asked, and each sweep keyed for interpolation: a table is only read, and
    # is shared by every condition at its Mach, β and offset while the store version holds (``load_tables``)
    _memo: dict[tuple[float | None, float], Lin] = field(default_factory=dict, compare=False, repr=False)
    _keyed: dict[float | None, list[Keyed]] = field(default_factory=dict, compare=False, repr=False)

    @functools.cached_property
    def deltas(self) -> list[float]:
        return sorted(d for d in self.sweeps if d is not None)

    @functools.cached_property
    def _alphas(self) -> list[float]:
        return sorted({float(p.coords[5]) for pts in self.sweeps.values() for p in pts if p.coords[5] is not None})

    def alphas(self) -> list[float]:
        return list(self._alphas)

    def _at(self, delta: float | None, alpha: float) -> Lin:
        hit = self._memo.get((delta, alpha))
        if hit is not None:
            return hit
        pts = self._keyed.get(delta)
        if pts is None:
            pts = self._keyed[delta] = keyed(self.sweeps[delta])
        target = Condition(self.cond.mach, alpha, self.cond.beta_deg, self.cond.offset).target()
        lin = self._memo[(delta, alpha)] = Lin.of(interpolate_keyed(pts, target).used)
        return lin

    def at(self, alpha: float, delta: float | None = None) -> Lin:
        """C at α [deg] and δ [deg], linear between the stored δ; δ None is the clean configuration (δ = 0)."""
        ds = self.deltas
        if not ds:
            return self._at(None, alpha)
        lo, hi, t = _between(ds, 0.0 if delta is None else delta, "delta_deg")
        if t == 0.0 or lo == hi:
            return self._at(lo, alpha)
        return combine((1.0 - t, self._at(lo, alpha)), (t, self._at(hi, alpha)))

    def slope_alpha(self, alpha: float, delta: float | None = None) -> Lin:
        """dC/dα [per rad] of the table at α [deg], δ [deg] (the stencil of the module docstring)."""
        return _slope(self.alphas(), alpha, "alpha_deg", lambda a: self.at(a, delta))

    def slope_delta(self, alpha: float, delta: float | None) -> Lin:
        """dC/dδ [per rad] at α, δ [deg] (δ None: 0)."""
        return _slope(self.deltas, 0.0 if delta is None else delta, "delta_deg", lambda d: self.at(alpha, d))


def _between(xs: Sequence[float], x: float, dim: str) -> tuple[float, float, float]:
    """(x_lo, x_hi, weight of x_hi) of x among sorted breakpoints; OutOfRange outside them."""
    if x < xs[0] - _TOL or x > xs[-1] + _TOL:
        raise OutOfRange(dim, x, (xs[0], xs[-1]))
    if len(xs) == 1:
        return xs[0], xs[0], 0.0
    i = min(max(bisect.bisect_left(xs, x), 1), len(xs) - 1)
    lo, hi = xs[i - 1], xs[i]
    return lo, hi, min(max((x - lo) / (hi - lo), 0.0), 1.0)


def stencil(xs: Sequence[float], x: float, dim: str) -> tuple[float, float]:
    """The two breakpoints the slope at x is taken between: the interval holding x, or x's two neighbours when
    x is an inner breakpoint, or the end interval when x is an end."""
    if len(xs) < 2 or x < xs[0] - _TOL or x > xs[-1] + _TOL:
        raise OutOfRange(dim, x, (xs[0] if xs else None, xs[-1] if xs else None))
    k = next((i for i, v in enumerate(xs) if abs(v - x) <= _TOL), None)
    if k is None:
        i = bisect.bisect_left(xs, x)
        return xs[i - 1], xs[i]
    return xs[max(k - 1, 0)], xs[min(k + 1, len(xs) - 1)]


def _slope(xs: Sequence[float], x: float, dim: str, f: Callable[[float], Lin]) -> Lin:
    lo, hi = stencil(xs, x, dim)
    return combine((RAD / (hi - lo), f(hi)), (-RAD / (hi - lo), f(lo)))


def load_tables(db: Session, configuration_id: int, sources: Sequence[Source], cond: Condition,
                names: Sequence[str] = TABLES) -> Mapping[str, Table]:
    """The first source's table of each coefficient that covers the condition's Mach, β and offset, with its
    α-sweeps at every stored δ. They do not depend on α: kept in the result cache under the store version
    (app/read_cache.py), so the conditions of an envelope at one Mach, and the analyses at one Mach and β, read
    them once; the tables are only read."""
    at = Condition(cond.mach, 0.0, cond.beta_deg, cond.offset)
    key = ("tables", configuration_id, tuple(s.id for s in sources), tuple(names), at)
    return read_cache.cached(db, key, lambda: _load_tables(db, configuration_id, sources, at, names))


def _load_tables(db: Session, configuration_id: int, sources: Sequence[Source], cond: Condition,
                 names: Sequence[str]) -> dict[str, Table]:
    out: dict[str, Table] = {}
    clean = fetch(db, configuration_id, list(names), sources, cond, False, LookupResult())
    for name in names:
        for src in sources:
            deltas = stored_breakpoints(db, configuration_id, name, src.id, "delta_deg")
            sweeps: dict[float | None, list[Point]] = {}
            if clean.get((name, src.id)):  # δ absent or 0
                sweeps[0.0 if 0.0 in deltas else None] = list(clean[(name, src.id)])
            for d in deltas:
                got = [] if d in sweeps else fetch(db, configuration_id, [name], [src], cond, False, LookupResult(),
                                                   d).get((name, src.id), [])
                if got:
                    sweeps[d] = [Point(p.coords, p.value, p.uncertainty, {**p.ref, "delta_deg": d})
                                 if isinstance(p.ref, dict) else p for p in got]
            if sweeps:
                first = next(p for pts in sweeps.values() for p in pts)
                axes = first.ref.get("axes") if isinstance(first.ref, dict) else None
                out[name] = Table(name, src, str(axes or "body"), cond, sweeps)
                break
    return out


def lift_drag(tables: Mapping[str, Table], alpha: float, delta: float | None) -> tuple[Lin, Lin] | None:
    """(C_L, C_D) at α [deg], δ [deg]: stored as such, or turned from the body-axis C_X and C_Z at α."""
    if "CL" in tables:
        return tables["CL"].at(alpha, delta), tables["CD"].at(alpha, delta) if "CD" in tables else Lin()
    if "CX" in tables and "CZ" in tables:
        a = math.radians(alpha)
        cx, cz = tables["CX"].at(alpha, delta), tables["CZ"].at(alpha, delta)
        return combine((-math.cos(a), cz), (math.sin(a), cx)), combine((-math.cos(a), cx), (-math.sin(a), cz))
    return None


def has_lift(tables: Mapping[str, Table]) -> bool:
    return "CL" in tables or ("CX" in tables and "CZ" in tables)


@dataclass(frozen=True)
class Derived:
    """What the tables gave that the store does not hold as such: values as lookup results (stability axes
    unless ``axes`` says body), the note of each, and the reference C_D at the trim point."""

    found: dict[str, Found]
    notes: dict[str, str]
    points: dict[str, list[dict[str, float | int | None]]]
    cd0: float | None


def _found(name: str, lin: Lin, src: Source, axes: str) -> Found:
    return Found(name, src, Interpolated(lin.value, None, tuple(lin.values()), ()), axes)


def points_of(lin: Lin) -> list[dict[str, float | int | None]]:
    """The stored points a derived value came from, each with its weight in it (per rad where a slope)."""
    out: list[dict[str, float | int | None]] = []
    for p, w in lin.values():
        ref = p.ref if isinstance(p.ref, dict) else {}
        out.append({"mach": None if ref.get("any_mach") else p.coords[0], "beta_deg": p.coords[1],
                    "alpha_deg": p.coords[5], "delta_deg": ref.get("delta_deg"), "value": p.value, "weight": w,
                    "batch": ref.get("batch"), "id": ref.get("id")})
    return out


class _Derived:
    """What ``derive`` gathers: each derived value as a lookup result, its note and its stored points; a name the
    lookup found, or derived already, is kept as it is."""

    def __init__(self, res: LookupResult, at: str) -> None:
        self.res, self.at = res, at
        self.found: dict[str, Found] = {}
        self.notes: dict[str, str] = {}
        self.lins: dict[str, Lin] = {}

    def put(self, name: str, lin: Lin, src: Source, axes: str, note: str) -> None:
        if name in self.res.found or name in self.found:
            return
        self.found[name], self.notes[name], self.lins[name] = _found(name, lin, src, axes), note, lin

    def slope_note(self, what: str, var: str, t: Table, where: str | None = None) -> str:
        return (f"derived: slope of the stored {what} table of {t.source.slug} over {var} at {where or self.at} "
                "(piecewise-linear table: the interval's slope, or the centred difference on a breakpoint; "
                "docs/conventions.md, Derivatives from coefficient tables)")


def _safely(f: Callable[[], None]) -> None:
    with contextlib.suppress(OutOfRange):  # not derivable here: the name stays missing, and is reported so
        f()


def derive(db: Session, configuration_id: int, sources: Sequence[Source], cond: Condition, delta: float | None,
           res: LookupResult) -> Derived:
    """The static and control derivatives the lookup ``res`` lacks, from the coefficient tables at ``cond`` (α
    the reference) and trim δ; and the body-axis rate pairs C_X_v, C_Z_v turned into C_L_v, C_D_v at α."""
    alpha = cond.alpha_deg
    tables = load_tables(db, configuration_id, sources, cond)
    out = _Derived(res, f"α = {alpha:.4g} deg" + (f", δ = {delta:.4g} deg" if delta is not None else ""))
    _lift_and_drag(tables, alpha, delta, out)
    cd0: float | None = None
    if has_lift(tables):
        def drag() -> None:
            got = lift_drag(tables, alpha, delta)
            if got is not None and got[1]:
                nonlocal cd0
                cd0 = got[1].value
        _safely(drag)
    if "Cm" in tables:
        m = tables["Cm"]
        _safely(lambda: out.put("Cm_alpha", m.slope_alpha(alpha, delta), m.source, m.axes, out.slope_note("Cm", "α", m)))
        if len(m.deltas) >= 2:
            _safely(lambda: out.put("Cm_de", m.slope_delta(alpha, delta), m.source, m.axes,
                                    out.slope_note("Cm", "δ (the elevator)", m)))
    _lateral(db, configuration_id, sources, cond, out.put, out.slope_note)
    _body_rates(db, configuration_id, sources, cond, out)
    return Derived(out.found, out.notes, {n: points_of(v) for n, v in out.lins.items()}, cd0)


def _lift_and_drag(tables: Mapping[str, Table], alpha: float, delta: float | None, out: _Derived) -> None:
    """C_Lα, C_Dα from the C_L, C_D tables, or from C_X, C_Z (body axes) turned to lift and drag at α [deg] with the
    rotation; and then C_Lδe, C_Dδe from C_X, C_Z stored over δ."""
    a = math.radians(alpha)
    ca, sa = math.cos(a), math.sin(a)
    if "CL" in tables:
        t = tables["CL"]
        _safely(lambda: out.put("CL_alpha", t.slope_alpha(alpha, delta), t.source, "stability",
                                out.slope_note("CL", "α", t)))
        if "CD" in tables:
            d = tables["CD"]
            _safely(lambda: out.put("CD_alpha", d.slope_alpha(alpha, delta), d.source, "stability",
                                    out.slope_note("CD", "α", d)))
    elif "CX" in tables and "CZ" in tables:
        x, z = tables["CX"], tables["CZ"]
        note = (f"derived: C_X, C_Z of {x.source.slug} (body axes) turned to lift and drag at {out.at} and their "
                "slopes over α taken with the rotation (C_Lα = −C_Zα cos α + C_Xα sin α + C_Z sin α + C_X cos α; "
                "docs/conventions.md, Derivatives from coefficient tables)")

        def lift_alpha() -> None:
            cx, cz = x.at(alpha, delta), z.at(alpha, delta)
            cxa, cza = x.slope_alpha(alpha, delta), z.slope_alpha(alpha, delta)
            out.put("CL_alpha", combine((-ca, cza), (sa, cxa), (sa, cz), (ca, cx)), x.source, "stability", note)
            out.put("CD_alpha", combine((-ca, cxa), (-sa, cza), (sa, cx), (-ca, cz)), x.source, "stability",
                    note.replace("C_Lα = −C_Zα cos α + C_Xα sin α + C_Z sin α + C_X cos α",
                                 "C_Dα = −C_Xα cos α − C_Zα sin α + C_X sin α − C_Z cos α"))
        _safely(lift_alpha)
        if len(x.deltas) >= 2 and len(z.deltas) >= 2:
            def lift_delta() -> None:
                cxd, czd = x.slope_delta(alpha, delta), z.slope_delta(alpha, delta)
                dn = note.replace("their slopes over α taken with the rotation", "their slopes over δ (the "
                                  "elevator) rotated at α").split(" (C_L")[0]
                out.put("CL_de", combine((-ca, czd), (sa, cxd)), x.source, "stability", dn)
                out.put("CD_de", combine((-ca, cxd), (-sa, czd)), x.source, "stability", dn)
            _safely(lift_delta)


def _body_rates(db: Session, configuration_id: int, sources: Sequence[Source], cond: Condition, out: _Derived) -> None:
    """The body-axis rate derivatives of C_X, C_Z turned to the lift and drag ones at α (C_L = −C_Z cos α + C_X sin α)."""
    a = math.radians(cond.alpha_deg)
    ca, sa = math.cos(a), math.sin(a)
    rates = lookup_swept(db, configuration_id, [f"{c}_{v}" for v in _BODY_RATE_VARS for c in ("CX", "CZ")], sources,
                         cond)
    for var in _BODY_RATE_VARS:
        bx, bz = rates.found.get(f"CX_{var}"), rates.found.get(f"CZ_{var}")
        if bx is None or bz is None:
            continue
        lx, lz = Lin.of(bx.result.used), Lin.of(bz.result.used)
        note = (f"derived: CX_{var}, CZ_{var} of {bx.source.slug} (body axes) turned at α = {cond.alpha_deg:.4g} deg "
                f"(C_L_{var} = −CZ_{var} cos α + CX_{var} sin α, C_D_{var} = −CX_{var} cos α − CZ_{var} sin α)")
        out.put(f"CL_{var}", combine((-ca, lz), (sa, lx)), bx.source, "stability", note)
        out.put(f"CD_{var}", combine((-ca, lx), (-sa, lz)), bx.source, "stability", note)


def _lateral(db: Session, configuration_id: int, sources: Sequence[Source], cond: Condition,
             put: Callable[[str, Lin, Source, str, str], None],
             slope_note: Callable[[str, str, Table, str | None], str]) -> None:
    """C_Yβ, C_lβ, C_nβ from C_Y, C_l, C_n stored over β (clean configuration): the tables at the two stored β
    of the stencil around the reference β."""
    for coef in ("CY", "Cl", "Cn"):
        for src in sources:
            betas = stored_breakpoints(db, configuration_id, coef, src.id, "beta_deg")
            if len(betas) < 2:
                continue
            try:
                lo, hi = stencil(betas, cond.beta_deg, "beta_deg")
                t_lo = load_tables(db, configuration_id, [src], Condition(cond.mach, cond.alpha_deg, lo, cond.offset),
                                   [coef]).get(coef)
                t_hi = load_tables(db, configuration_id, [src], Condition(cond.mach, cond.alpha_deg, hi, cond.offset),
                                   [coef]).get(coef)
                if t_lo is None or t_hi is None:
                    continue
                lin = combine((RAD / (hi - lo), t_hi.at(cond.alpha_deg)), (-RAD / (hi - lo), t_lo.at(cond.alpha_deg)))
            except OutOfRange:
                continue
            put(f"{coef}_beta", lin, src, t_lo.axes,
                slope_note(coef, "β", t_lo, f"α = {cond.alpha_deg:.4g} deg, β = {cond.beta_deg:g} deg (clean configuration)"))
            break
