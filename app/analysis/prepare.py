"""Preparing a modal analysis: an inline model converted at the edge (units, ISA through ``ambiance``), or the
derivatives of a stored configuration looked up with source precedence and the combined-form policy of
docs/conventions.md, Non-dimensional derivatives; no silent zeros (docs/conventions.md, No silent zeros)."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, TypeVar

from pydantic import BaseModel
from sqlalchemy import select
from sqlalchemy.orm import Session

from app import registry
from app.analysis import derived
from app.analysis.schemas import ConditionIn, InlineModel, ModesRequest, StoredModel, UsedDerivative
from app.analysis.trim import reference_trim
from app.atmosphere import isa
from app.configurations.service import ConfigurationView, MassCaseView, configuration_view
from app.db import read_session_scope
from app.derivatives.lookup import Condition, LookupResult, points_used, resolve_sources
from app.derivatives.models import ValueSeries
from app.derivatives.suspects import suspect_warnings
from app.derivatives.sweeps import lookup_swept
from app.dynamics import (
    Aerodynamics,
    DimensionalDerivatives,
    FlightCondition,
    LinearModel,
    MassProperties,
    ModelError,
    ReferenceGeometry,
    ReferenceMotion,
    build_model,
    build_model_dimensional,
)
from app.dynamics.axes import body_to_stability
from app.dynamics.inputs import DIMENSIONAL_NAMES, ESSENTIAL_DERIVATIVES, MODEL_DERIVATIVES, missing_decisive
from app.dynamics.load_factor import LoadPerAlpha, from_heave_damping, from_lift_slope
from app.errors import Invalid, NotFound
from app.units import FT, G0, SLUG

COMBINED_NAMES = tuple(c.name for c in registry.REGISTRY.values() if c.parts)  # the forms a tunnel measures
Request = Mapping[str, Any]  # a request body as the API takes it (JSON object), before validation
R = TypeVar("R", bound=BaseModel)


def as_request(request: Request | R, model: type[R]) -> R:
    """The request validated as ``model`` (as the API does), or as given when already validated."""
    return request if isinstance(request, model) else model.model_validate(request)

# dimensional derivatives carrying a length in US units: factor to SI (Appendix B units)
_DIM_LENGTH_POWER = {"Xq": 1, "Zq": 1, "Yp": 1, "Yr": 1, "Ybeta": 1, "Xde": 1, "Zde": 1, "Yda": 1, "Ydr": 1,
                     "Mu": -1, "Mw": -1, "Mudot": -1, "Mwdot": -1, "Lv": -1, "Nv": -1, "Lu": -1, "Lw": -1, "Nu": -1,
                     "Nw": -1}


@dataclass
class Prepared:
    """A built model plus what the response must say about how it was obtained."""

    model: LinearModel
    cond: FlightCondition
    used: list[UsedDerivative]
    warnings: list[str] = field(default_factory=list)
    rebuild: Callable[[Mapping[str, float]], LinearModel] | None = None  # same model with other derivative values
    nominal: dict[str, float] = field(default_factory=dict)  # the derivative values the model was built from
    sweepable: tuple[str, ...] = ()  # names a sweep, sensitivity or Monte-Carlo may vary
    default_set: tuple[str, ...] = ()  # names a sensitivity table covers by default
    sigma: dict[str, float] = field(default_factory=dict)  # stated 1-σ per derivative [per rad]
    lengths: tuple[float, float] | None = None  # reference b, c̄ [m] of non-dimensional models
    assumed: tuple[str, ...] = ()  # derivatives taken as zero on the request's word (assume_zero / allow_missing)
    n_alpha: LoadPerAlpha | None = None  # [g/rad] for the short-period frequency requirement (MIL-F-8785C §3.2.2.1.1)


def flight_condition(c: ConditionIn, units: str = "si") -> FlightCondition:
    length = FT if units == "us" else 1.0
    density = SLUG / FT**3 if units == "us" else 1.0
    if c.V is not None and c.rho is not None:
        V, rho = c.V * length, c.rho * density
        mach = c.mach
        if mach is None and c.altitude is not None:
            mach = V / isa(c.altitude * length).speed_of_sound
        return FlightCondition(V=V, rho=rho, mach=mach)
    assert c.mach is not None and c.altitude is not None
    rho, a, _ = isa(c.altitude * length)
    return FlightCondition(V=c.mach * a, rho=rho, mach=c.mach)


def _model_error(exc: ModelError, prefix: str) -> Invalid:
    return Invalid.at(f"{prefix}.{exc.field}", None, exc.message)


def _check_missing(prefix: str, field_name: str, given: Mapping[str, float], dimensional: bool,
                   assume_zero: list[str], allow_missing: bool, looked_in: Callable[[], str],
                   reasons: Mapping[str, str] | None = None) -> tuple[tuple[str, ...], list[str]]:
    """No silent zeros (docs/conventions.md): the decisive derivatives nothing gave are a 422 naming each one and
    where it was looked for, unless the request assumes them zero. Returns the names assumed and the warnings.
    ``looked_in`` says where they were looked for; it is called only to refuse."""
    missing = missing_decisive(given, dimensional)
    refused = [n for n in missing if n not in assume_zero and not allow_missing]
    if refused:
        where = looked_in()
        reasons = reasons or {}
        details = [{"field": f"{prefix}.{field_name}", "value": n,
                    "message": f"missing ({where}){'; ' + reasons[n] if n in reasons else ''}: give it, list it in "
                               "assume_zero, or set allow_missing: true"} for n in refused]
        raise Invalid(f"{prefix}: the model lacks {', '.join(refused)}, without which its modes are not defined "
                      f"({where}); give them, list them in assume_zero, or set allow_missing: true", details)
    assumed = tuple(dict.fromkeys([*missing, *(n for n in assume_zero if n not in given)]))
    warnings = []
    if missing:
        warnings.append(f"assumed zero on request: {', '.join(missing)}: a mode that depends on them is not physically "
                        "meaningful (see each mode's warnings)")
    return assumed, warnings


def prepare_inline(m: InlineModel) -> Prepared:
    us = m.units == "us"
    length, mass_u = (FT, SLUG) if us else (1.0, 1.0)
    inertia = mass_u * length**2
    mass = MassProperties(m.mass.mass * mass_u, m.mass.Ix * inertia, m.mass.Iy * inertia, m.mass.Iz * inertia,
                          m.mass.Ixz * inertia)
    cond = flight_condition(m.condition, m.units)
    motion = ReferenceMotion(m.motion.alpha_deg or 0.0, m.motion.gamma_deg, m.motion.load_factor)
    try:
        if m.derivatives is not None:
            assert m.reference is not None
            geo = ReferenceGeometry(m.reference.S * length**2, m.reference.b * length, m.reference.c * length)
            coefs, axes = dict(m.coefficients), m.axes

            def rebuild(vals: Mapping[str, float]) -> LinearModel:
                return build_model(mass, geo, cond, motion, Aerodynamics(dict(vals), coefs, axes))

            model = rebuild(m.derivatives)
            used = [UsedDerivative(name=k, value=v, axes=m.axes, given_axes=m.axes, model_axes=model.axes, note="inline")
                    for k, v in model.used.items()]
            nominal, sweepable = dict(model.used), MODEL_DERIVATIVES
            default_set = tuple(dict.fromkeys([*model.used, *ESSENTIAL_DERIVATIVES]))
            lengths: tuple[float, float] | None = (geo.b, geo.c)
            n_alpha = from_lift_slope(model.trim.qbar, geo.S, mass.mass * cond.g, model.used)
        else:
            assert m.dimensional is not None
            primed = bool(m.dimensional.get("primed", False))
            values: dict[str, float] = {}
            for k, v in m.dimensional.items():
                if k == "primed":
                    continue
                if isinstance(v, bool):
                    raise Invalid.at(f"inline.dimensional.{k}", v, "must be a number")
                values[k] = float(v) * (length ** _DIM_LENGTH_POWER.get(k, 0))
            dim_axes = m.axes

            def rebuild(vals: Mapping[str, float]) -> LinearModel:
                return build_model_dimensional(mass, cond, motion, DimensionalDerivatives(dict(vals), primed, dim_axes))

            model = rebuild(values)
            note = "inline dimensional, SI" + (", primed" if primed else "")
            used = [UsedDerivative(name=k, value=v, axes=m.axes, given_axes=m.axes, model_axes=model.axes, note=note)
                    for k, v in model.used.items()]
            nominal, sweepable = dict(model.used), DIMENSIONAL_NAMES
            default_set = tuple(dict.fromkeys([*model.used, *model.assumed_zero]))
            lengths = None
            n_alpha = from_heave_damping(cond.V, cond.g, model.used, model.axes, math.radians(motion.alpha_deg))
    except ModelError as exc:
        raise _model_error(exc, "inline") from exc
    warnings = [f"not used by the 8-state model: {', '.join(model.not_used)}"] if model.not_used else []
    if m.dimensional is not None:
        unknown = [k for k in m.dimensional if k != "primed" and k not in DIMENSIONAL_NAMES]
        if unknown:
            warnings = [f"unknown dimensional names ignored: {', '.join(unknown)} (known: {', '.join(DIMENSIONAL_NAMES)})"]
    sigma = {k: v * (length ** _DIM_LENGTH_POWER.get(k, 0)) if m.dimensional is not None else v
             for k, v in m.uncertainties.items()}
    field_name = "derivatives" if m.derivatives is not None else "dimensional"
    assumed, more = _check_missing("inline", field_name, model.used, m.dimensional is not None, m.assume_zero,
                                   m.allow_missing, lambda: "not in the inline model")
    return Prepared(model, cond, used, [*more, *warnings], rebuild, nominal, sweepable, default_set, sigma, lengths,
                    assumed, n_alpha)


def _with_derived(db: Session, config_id: int, sources: list[Any], at: Condition, delta: float | None,
                  res: LookupResult) -> tuple[LookupResult, derived.Derived]:
    """The lookup with the derivatives the coefficient tables give added where nothing is stored as such."""
    got = derived.derive(db, config_id, sources, at, delta, res)
    if not got.found:
        return res, got
    merged = LookupResult({**res.found, **got.found}, dict(res.not_covered), res.rows_read)
    for name in got.found:
        merged.not_covered.pop(name, None)
    return merged, got


def _mark_derived(used: list[UsedDerivative], got: derived.Derived) -> list[UsedDerivative]:
    """Each value taken from a coefficient table, listed as derived, with its note and the stored points (and
    their weights) it came from."""
    out = []
    for u in used:
        if u.name in got.notes:
            rotated = "; rotated from body axes" if u.given_axes == "body" else ""
            u = u.model_copy(update={"kind": "derived", "note": got.notes[u.name] + rotated,
                                     "points": got.points[u.name]})
        out.append(u)
    return out


def _apply_combined(values: dict[str, float], found_combined: Mapping[str, float], policy: str, alpha0: float,
                    notes: dict[str, str]) -> None:
    """docs/conventions.md, Non-dimensional derivatives (combined forms): 'pure_rate' takes a combination
    as its first (pure) term, as AEDC missile sensitivity did;
    'split' solves for the one unknown part when the others are known."""
    for name, value in found_combined.items():
        coef = registry.get(name)
        if coef is None or not coef.parts:
            continue
        parts = list(coef.parts)
        if policy == "split":
            split = registry.split_combined(coef, value, values, alpha0)
            if split is not None:
                values[split[0]] = split[1]
                notes[split[0]] = f"split from {name} = {value:.6g} with the other parts stored"
        else:
            first = parts[0]
            f1 = first.factor_at(alpha0)
            if first.name in values or f1 is None or f1 == 0.0:
                continue
            values[first.name] = value / (first.sign * f1)
            others = ", ".join(p.name for p in parts[1:])
            notes[first.name] = f"pure-rate policy: {name} = {value:.6g} taken as {first.name}" + (
                f" ({others} assumed zero inside it)" if others else "")


def _mass_case(config: ConfigurationView, name: str | None) -> MassCaseView:
    """The named mass case of the configuration (its first when none is named)."""
    if not config.mass_cases:
        raise Invalid.at("stored.mass_case", None,
                         f"configuration {config.slug} has no mass case; add one or use an inline model")
    if name is None:
        return config.mass_cases[0]
    matches = [m for m in config.mass_cases if m.name == name]
    if not matches:
        raise NotFound(f"configuration {config.slug} has no mass case '{name}'",
                       [{"field": "stored.mass_case", "value": name, "message": "unknown mass case"}])
    return matches[0]


def _stability_values(res: LookupResult, alpha_deg: float, combined: str, warnings: list[str],
                      notes: dict[str, str]) -> dict[str, float]:
    """The looked-up derivatives in stability axes at α0: body-axis values rotated (docs/conventions.md, Body and
    stability axes), then the combined forms applied by the request's policy (``notes`` says what each gave)."""
    alpha0 = math.radians(alpha_deg)
    by_axes: dict[str, dict[str, float]] = {"stability": {}, "body": {}}
    for name, f in res.found.items():
        if name in MODEL_DERIVATIVES:
            by_axes[f.axes if f.axes in by_axes else "body"][name] = f.result.value
    values = dict(by_axes["stability"])
    if by_axes["body"]:
        for k, v in body_to_stability(by_axes["body"], alpha0).items():
            values.setdefault(k, v)
        warnings.append(f"{len(by_axes['body'])} body-axis values rotated to stability axes at α0 = {alpha_deg:g} deg")
    combined_found = {n: f.result.value for n, f in res.found.items() if n in COMBINED_NAMES}
    _apply_combined(values, combined_found, combined, alpha0, notes)
    return values


def _fill_from_estimate(db: Session, config: ConfigurationView, mach: float, alpha_deg: float,
                        values: dict[str, float], warnings: list[str], altitude_m: float | None = None) -> dict[str, str]:
    """Add to ``values`` the derivatives the store lacks that the DATCOM-method estimate gives (name → the note
    that says so); the estimate is made on request from the configuration's latest geometry, never stored."""
    from app.estimates.service import estimate_for_analysis

    e, version = estimate_for_analysis(db, config.id, config.slug, mach, alpha_deg, altitude_m)
    added: dict[str, str] = {}
    for name, table in e.values.items():
        if name in MODEL_DERIVATIVES and name not in values:
            values[name] = table[0][0]  # the one Mach and α asked for
            added[name] = (f"estimated from geometry v{version} by the DATCOM methods ({', '.join(e.sections[name])}), "
                           "not stored")
    if added:
        warnings.append(f"fill_missing: {', '.join(added)} estimated from the geometry (DATCOM methods); the "
                        f"estimate's notes: {'; '.join(e.notes)}")
    else:
        warnings.append("fill_missing: the store already holds every derivative the DATCOM-method estimate gives")
    return added


def _used(model: LinearModel, res: LookupResult, notes: dict[str, str],
          estimated: Mapping[str, str] | None = None) -> list[UsedDerivative]:
    """Every derivative the model used, with where it came from (a stored value, a rotation, a combined form, an
    estimate on request)."""
    used: list[UsedDerivative] = []
    for name, value in model.used.items():
        if estimated and name in estimated:
            used.append(UsedDerivative(name=name, value=value, axes="stability", given_axes="stability",
                                       model_axes=model.axes, source=None, kind="estimated", note=estimated[name]))
            continue
        hit = res.found.get(name)
        if hit is not None:
            note = ("extrapolated (nearest) in " + ", ".join(hit.result.extrapolated)) if hit.result.extrapolated else (
                "rotated from body axes" if hit.axes == "body" else None)
            used.append(UsedDerivative(name=name, value=value, axes="stability", given_axes=hit.axes, model_axes=model.axes,
                                       source=hit.source.slug, kind=hit.source.kind, points=points_used(hit), note=note))
        else:
            used.append(UsedDerivative(name=name, value=value, axes="stability", given_axes="body" if name not in notes
                                       else "stability", model_axes=model.axes, note=notes.get(name, "from rotation")))
    return used


def prepare_stored(db: Session, s: StoredModel) -> Prepared:
    config = configuration_view(db, s.configuration)
    mc = _mass_case(config, s.mass_case)
    cond = flight_condition(s.condition)
    if cond.mach is None:
        raise Invalid.at("stored.condition.mach", None, "the store is indexed by Mach: give mach (or altitude with V and rho)")
    sources = resolve_sources(db, s.sources)
    mass = MassProperties(mc.mass, mc.ix, mc.iy, mc.iz, mc.ixz)
    geo = ReferenceGeometry(config.s_ref, config.b_ref, config.c_ref)
    qbar = 0.5 * cond.rho * cond.V**2
    cl_required = s.motion.load_factor * mass.mass * G0 * math.cos(math.radians(s.motion.gamma_deg)) / (qbar * geo.S)
    warnings: list[str] = []
    trim_delta: float | None = None
    if s.motion.alpha_deg is None:
        alpha_deg, trim_delta, trim_note = reference_trim(db, config.id, sources, cond.mach, s, cl_required)
        warnings.append(trim_note)
    else:
        alpha_deg = s.motion.alpha_deg
    wanted = [*MODEL_DERIVATIVES, *COMBINED_NAMES, "CL", "CD"]
    res = lookup_swept(db, config.id, wanted, sources, Condition(cond.mach, alpha_deg, s.beta_deg, s.offset),
                       nearest=s.extrapolate == "nearest")
    if not any(n in MODEL_DERIVATIVES for n in res.found) and s.fill_missing == "none":
        misses = [(n, sl, msg) for n, rs in sorted(res.not_covered.items()) for sl, msg in rs]
        details = [{"field": "stored.condition", "value": n, "message": f"{sl}: {msg}"} for n, sl, msg in misses[:50]]
        first = misses[0][2] if misses else "nothing stored for this configuration and these sources"
        raise Invalid(f"no stored derivative of {config.slug} covers this condition ({first}); "
                      "use extrapolate='nearest' to clamp, or another condition", details)
    res, from_tables = _with_derived(db, config.id, sources, Condition(cond.mach, alpha_deg, s.beta_deg, s.offset),
                                     trim_delta, res)
    notes: dict[str, str] = {}
    values = _stability_values(res, alpha_deg, s.combined, warnings, notes)
    estimated: dict[str, str] = {}
    if s.fill_missing == "estimate":
        altitude = float(s.condition.altitude) if s.condition.altitude is not None else None  # SI: [m]
        estimated = _fill_from_estimate(db, config, cond.mach, alpha_deg, values, warnings, altitude)
        notes.update(estimated)
    coefficients: dict[str, float] = {"CL": cl_required}
    if "CL" in res.found:
        cl_stored = res.found["CL"].result.value
        if abs(cl_stored - cl_required) > 0.05 * max(abs(cl_required), 1e-3):
            warnings.append(f"stored CL at α0 is {cl_stored:.4g} but the reference motion needs {cl_required:.4g}; "
                            "the model uses the trim value")
    if "CD" in res.found:
        coefficients["CD"] = res.found["CD"].result.value
    elif from_tables.cd0 is not None:
        coefficients["CD"] = from_tables.cd0
    motion = ReferenceMotion(alpha_deg, s.motion.gamma_deg, s.motion.load_factor)

    def rebuild(vals: Mapping[str, float]) -> LinearModel:
        return build_model(mass, geo, cond, motion, Aerodynamics(dict(vals), coefficients, "stability"))

    try:
        model = rebuild(values)
    except ModelError as exc:
        raise _model_error(exc, "stored") from exc
    used = _mark_derived(_used(model, res, notes, estimated), from_tables)
    for name, reasons in res.not_covered.items():
        if name not in res.found and (name in ESSENTIAL_DERIVATIVES or name in ("CL", "CD")):
            warnings.append(f"{name} stored but not at this condition: " + "; ".join(f"{sl}: {msg}" for sl, msg in reasons))
    warnings += suspect_warnings(db, config.id, {n: f for n, f in res.found.items()
                                                 if n in model.used or n in COMBINED_NAMES})
    sigma = {n: f.result.uncertainty for n, f in res.found.items()
             if n in model.used and f.result.uncertainty is not None and f.axes == "stability"}
    default_set = tuple(dict.fromkeys([*model.used, *ESSENTIAL_DERIVATIVES]))

    def where() -> str:  # a query of its own, run only when the analysis is refused
        held = set(db.scalars(select(ValueSeries.source_id).where(ValueSeries.configuration_id == config.id)
                              .distinct()))
        src_names = ", ".join(src.slug for src in sources if src.id in held) or "none with values of it"
        return (f"configuration {config.slug}, sources {src_names}, Mach {cond.mach:g}, α {alpha_deg:g} deg, "
                f"β {s.beta_deg:g} deg" + (f", offset {tuple(s.offset)}" if s.offset is not None else ""))

    uncovered = {n: "stored but not at this condition: " + "; ".join(f"{sl}: {msg}" for sl, msg in rs)
                 for n, rs in res.not_covered.items()}
    assumed, more = _check_missing("stored", "derivatives", model.used, False, s.assume_zero, s.allow_missing, where,
                                   uncovered)
    n_alpha = from_lift_slope(model.trim.qbar, geo.S, mass.mass * cond.g, model.used)
    return Prepared(model, cond, used, [*more, *warnings], rebuild, dict(model.used), MODEL_DERIVATIVES, default_set,
                    sigma, (geo.b, geo.c), assumed, n_alpha)


def prepare(db: Session | None, req: ModesRequest) -> Prepared:
    if req.inline is not None:
        return prepare_inline(req.inline)
    assert req.stored is not None
    if db is None:
        with read_session_scope() as s:  # reads only: no transaction on PostgreSQL (app/db.py)
            return prepare_stored(s, req.stored)
    return prepare_stored(db, req.stored)


