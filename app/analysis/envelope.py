"""The flight envelope at a glance: the modal analysis of POST /api/v1/analysis/modes at every condition of a
stored configuration's grid, its modes and MIL-F-8785C levels per condition (docs/envelope.md).

``envelope(request, db=None)`` is a pure function of the request and the store, like ``modes``: each condition is
the very modes request a client would send for it (``condition_request``), prepared, analysed and presented by
the same code (``app.analysis.prepare``, ``app.dynamics``, ``app.analysis.present``), so the envelope is equal to
the per-condition answers it summarises. A condition the modes request refuses (422: a derivative not stored
there, no trim) is kept, unanalysed, with that refusal's message; anything else (an unknown configuration, mass
case or source) refuses the whole request.
"""

from __future__ import annotations

from sqlalchemy import select
from sqlalchemy.orm import Session

from app.analysis.envelope_schemas import (
    EnvelopeConditionOut,
    EnvelopeMapOut,
    EnvelopeModeOut,
    EnvelopeRequest,
    EnvelopeResponse,
    ReportRequest,
)
from app.analysis.prepare import Request, _mass_case, as_request, prepare_stored
from app.analysis.present import respond
from app.analysis.schemas import ConditionIn, ModeOut, ModesRequest, ModesResponse, MotionIn, StoredModel
from app.config import get_settings
from app.configurations.service import configuration_view, get_configuration
from app.db import read_session_scope
from app.derivatives.lookup import resolve_sources
from app.derivatives.models import DerivativeValue, ValueSeries
from app.dynamics import analyse
from app.errors import Invalid

# What one condition costs against STABDB_ANALYSIS_MAX_POINTS: a stored analysis (lookup, build, eigen-solve,
# verdicts) takes about as long as 50 root-locus points (docs/benchmarks.md, Flight envelope).
POINTS_PER_CONDITION = 50


def condition_request(req: EnvelopeRequest, mach: float, altitude: float, alpha_deg: float | None) -> ModesRequest:
    """The modes request of one condition of the envelope (``alpha_deg`` None: the trim α solved)."""
    stored = StoredModel(configuration=req.configuration, mass_case=req.mass_case, sources=req.sources,
                         beta_deg=req.beta_deg, offset=req.offset, combined=req.combined, extrapolate=req.extrapolate,
                         fill_missing=req.fill_missing, assume_zero=req.assume_zero, allow_missing=req.allow_missing,
                         condition=ConditionIn(mach=mach, altitude=altitude),
                         motion=MotionIn(alpha_deg=alpha_deg, gamma_deg=req.gamma_deg, load_factor=req.load_factor))
    return ModesRequest(stored=stored, criteria=req.criteria)


def for_report(req: ReportRequest) -> EnvelopeRequest:
    """The envelope a report asks for: its stored model (without the condition and α) over its grid."""
    s, grid = req.stored, req.envelope
    assert s is not None and grid is not None and req.criteria is not None  # ReportRequest checks it
    return EnvelopeRequest(**grid.model_dump(exclude_unset=True), configuration=s.configuration, mass_case=s.mass_case,
                           sources=s.sources, beta_deg=s.beta_deg, offset=s.offset, combined=s.combined,
                           extrapolate=s.extrapolate, fill_missing=s.fill_missing, assume_zero=s.assume_zero,
                           allow_missing=s.allow_missing, gamma_deg=s.motion.gamma_deg,
                           load_factor=s.motion.load_factor, criteria=req.criteria)


def stored_grid(db: Session, configuration_id: int, source_ids: list[int]) -> tuple[list[float], list[float]]:
    """The Mach numbers and α [deg] stored for the configuration in these sources (a Mach-independent table holds
    at every Mach, so it adds α but no Mach)."""
    rows = db.execute(select(DerivativeValue.mach, DerivativeValue.alpha_deg, ValueSeries.mach_independent)
                      .join(ValueSeries, ValueSeries.id == DerivativeValue.series_id)
                      .where(DerivativeValue.configuration_id == configuration_id,
                             DerivativeValue.source_id.in_(source_ids)).distinct()).all()
    machs = sorted({float(m) for m, _, free in rows if not free and 1e-3 <= m < 30})
    alphas = sorted({float(a) for _, a, _ in rows if -90 < a < 90})
    return machs, alphas


def _axes(db: Session, req: EnvelopeRequest, configuration_id: int) -> tuple[list[float], list[float], list[float]]:
    """Mach, α and altitude axes of the grid, each sorted and without repeats; the budget checked on their product."""
    sources = resolve_sources(db, req.sources)  # an unknown source: 404 before anything is analysed
    from_store = req.mach is None or (req.grid == "mach_alpha" and req.alpha_deg is None)
    stored_machs, stored_alphas = stored_grid(db, configuration_id, [s.id for s in sources]) if from_store else ([], [])
    machs = sorted(set(req.mach or stored_machs))
    if not machs:
        raise Invalid.at("mach", None, f"no Mach number is stored for {req.configuration} in these sources (a "
                         "Mach-independent table holds at every Mach): give 'mach'")
    if req.grid == "mach_alpha":
        alphas = sorted(set(req.alpha_deg or stored_alphas))
        if not alphas:
            raise Invalid.at("alpha_deg", None, f"no α is stored for {req.configuration} in these sources: give 'alpha_deg'")
        assert req.altitude is not None
        altitudes = [float(req.altitude)]
    else:
        assert req.altitudes is not None
        alphas, altitudes = [], sorted(set(req.altitudes))
    n = len(machs) * (len(alphas) or len(altitudes))
    limit = get_settings().analysis_max_points
    if n * POINTS_PER_CONDITION > limit:
        raise Invalid.at("grid", n, f"{len(machs)} Mach × {len(alphas) or len(altitudes)} "
                         f"{'α' if alphas else 'altitudes'} = {n} conditions, at {POINTS_PER_CONDITION} points each, is "
                         f"over the budget of {limit} points per request (STABDB_ANALYSIS_MAX_POINTS): at most "
                         f"{limit // POINTS_PER_CONDITION} conditions; give fewer 'mach' or "
                         f"{'alpha_deg' if alphas else 'altitudes'}")
    return machs, alphas, altitudes


def _mode(m: ModeOut) -> EnvelopeModeOut:
    return EnvelopeModeOut(name=m.name, eigenvalue=m.eigenvalue, wn=m.wn, zeta=m.zeta, overdamped=m.overdamped,
                           roots=m.roots, period=m.period, t_half=m.t_half, t_double=m.t_double,
                           cycles_to_half=m.cycles_to_half, time_constant=m.time_constant, stable=m.stable,
                           warnings=m.warnings)


def summarise(answer: ModesResponse, mach: float, altitude: float, alpha_deg: float | None) -> EnvelopeConditionOut:
    """One condition of the envelope from the modes answer there (``alpha_deg`` None: the trim α it solved)."""
    derived = [f"{u.name} derived: {u.note}" for u in answer.derivatives_used if u.kind == "derived"]
    return EnvelopeConditionOut(mach=mach, altitude=altitude, alpha_deg=answer.trim.alpha_deg if alpha_deg is None else alpha_deg,
                                analysed=True,
                                V=answer.trim.V, rho=answer.trim.rho, modes=[_mode(m) for m in answer.modes],
                                verdicts=answer.criteria, warnings=answer.warnings, assumed_zero=answer.assumed_zero,
                                derived=derived)


def _condition(db: Session, req: EnvelopeRequest, mach: float, altitude: float,
               alpha_deg: float | None) -> EnvelopeConditionOut:
    one = condition_request(req, mach, altitude, alpha_deg)
    assert one.stored is not None
    try:
        prep = prepare_stored(db, one.stored)
    except Invalid as exc:
        return EnvelopeConditionOut(mach=mach, altitude=altitude, alpha_deg=alpha_deg, analysed=False, error=exc.message)
    return summarise(respond(prep, analyse(prep.model), one.criteria), mach, altitude, alpha_deg)


def _maps(conditions: list[EnvelopeConditionOut]) -> list[EnvelopeMapOut]:
    """Every verdict judged by levels, in the order the modes answer lists them: one that gives a level at some
    condition, or says at one that it meets none (app/dynamics/criteria.py words that "No level: …")."""
    seen: dict[tuple[str, str, str], EnvelopeMapOut] = {}
    for c in conditions:
        for v in c.verdicts:
            key = (v.criterion, v.mode, v.quantity)
            if (v.level is not None or v.sentence.startswith("No level")) and key not in seen:
                seen[key] = EnvelopeMapOut(criterion=v.criterion, mode=v.mode, quantity=v.quantity, paragraph=v.paragraph)
    return list(seen.values())


def envelope_in(db: Session, req: EnvelopeRequest) -> EnvelopeResponse:
    config = configuration_view(db, req.configuration)
    _mass_case(config, req.mass_case)  # an unknown (or no) mass case refuses the whole request, not each condition
    machs, alphas, altitudes = _axes(db, req, config.id)
    if alphas:
        conditions = [_condition(db, req, m, altitudes[0], a) for m in machs for a in alphas]
    else:
        conditions = [_condition(db, req, m, h, None) for m in machs for h in altitudes]
    refused = sum(not c.analysed for c in conditions)
    warnings = [f"{refused} of {len(conditions)} conditions could not be analysed (each one's 'error' says why)"] \
        if refused else []
    return EnvelopeResponse(configuration=config.slug, name=get_configuration(db, config.slug).name, grid=req.grid,
                            mach=machs, alpha_deg=alphas, altitude=altitudes, criteria=req.criteria,
                            maps=_maps(conditions), conditions=conditions, warnings=warnings)


def envelope(request: Request | EnvelopeRequest, db: Session | None = None) -> EnvelopeResponse:
    """``envelope({...})`` → the answer of POST /api/v1/analysis/envelope (``db``: a session to read the store with;
    without one the envelope opens its own, reads only)."""
    req = as_request(request, EnvelopeRequest)
    if db is None:
        with read_session_scope() as s:
            return envelope_in(s, req)
    return envelope_in(db, req)
