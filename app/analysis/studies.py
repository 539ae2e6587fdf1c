"""Root loci, sensitivities, uncertainty and time responses on request: glue around the pure core."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from sqlalchemy.orm import Session

from app.analysis.prepare import Prepared, Request, as_request, prepare
from app.analysis.present import mode_out
from app.analysis.schemas import Complex
from app.analysis.study_schemas import (
    DerivativeSensitivityOut,
    ModeCloudColumnarOut,
    ModeCloudOut,
    ModeSensitivityOut,
    ResponseOut,
    ResponseRequest,
    RootLocusRequest,
    SensitivityRequest,
    SensitivityResponse,
    TermRatioOut,
    UncertaintyColumnarResponse,
    UncertaintyRequest,
    UncertaintyResponse,
)
from app.dynamics import analyse
from app.dynamics import locus as core_locus
from app.dynamics.family import AffineFamily, affine_family
from app.dynamics.locus import Locus, default_range, rate_scale
from app.dynamics.response import Input, simulate
from app.dynamics.sensitivity import RELATIVE_THRESHOLD, TEST_FRACTION, ZETA_THRESHOLD, eigen_sensitivities, ranking, term_ratios
from app.dynamics.uncertainty import QUANTILES, monte_carlo
from app.errors import Invalid


def _check_names(prep: Prepared, names: list[str], field: str) -> None:
    for n in names:
        if n not in prep.sweepable:
            raise Invalid(f"{field}: '{n}' is not a derivative this model can vary",
                          [{"field": field, "value": n, "message": "known: " + ", ".join(prep.sweepable[:40]) + ", …"}])


def _family(prep: Prepared, names: list[str]) -> AffineFamily:
    assert prep.rebuild is not None
    return affine_family(prep.rebuild, prep.nominal, names)


def _polar(col: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """ω_n = |λ| [rad/s] and ζ = -Re λ / |λ| (0 at the origin) of a branch's roots."""
    wn = np.abs(col)
    return wn, np.where(wn > 0, -col.real / np.where(wn > 0, wn, 1.0), 0.0)


def _locus_out(loc: Locus, lo: float, hi: float, steps: int) -> dict[str, Any]:
    """JSON-ready dict in the shape of LocusOut (thousands of points: plain dicts, serialised once in Rust)."""
    branches = []
    values = loc.values.tolist()
    for j in range(loc.roots.shape[1]):
        col = loc.roots[:, j]
        wn, zeta = _polar(col)
        pts = [{"value": v, "re": re, "im": im, "mode": loc.names[k][j], "wn": w, "zeta": ze}
               for k, (v, re, im, w, ze) in enumerate(zip(values, col.real.tolist(), col.imag.tolist(), wn.tolist(),
                                                          zeta.tolist(), strict=True))]
        branches.append({"mode": loc.nominal_names[j], "upper": loc.upper[j], "points": pts})
    return {"derivative": loc.derivative, "range": [lo, hi], "steps": steps, "branches": branches, **_locus_extras(loc)}


def _locus_extras(loc: Locus) -> dict[str, Any]:
    """The nominal roots and the crossings, the same in every format."""
    nominal = {"value": loc.nominal_value, "roots": [{"re": float(z.real), "im": float(z.imag), "mode": loc.nominal_names[j]}
                                                      for j, z in enumerate(loc.nominal_roots)]}

    def cross(kind: str) -> list[dict[str, Any]]:
        return [{"value": c.value, "mode": c.mode, "direction": c.direction, "re": c.eigenvalue.real, "im": c.eigenvalue.imag}
                for c in loc.crossings if c.kind == kind]

    return {"nominal": nominal, "neutral": cross("neutral"), "zeta_crossings": cross("zeta")}


def _runs(names: list[str]) -> list[tuple[str, int]]:
    """Run-length encoding of a mode name along a branch: ["dutch_roll", "dutch_roll", "roll"] → [(dutch_roll, 2), (roll, 1)]."""
    out: list[tuple[str, int]] = []
    for n in names:
        if out and out[-1][0] == n:
            out[-1] = (n, out[-1][1] + 1)
        else:
            out.append((n, 1))
    return out


def _locus_columnar(loc: Locus, lo: float, hi: float, steps: int) -> dict[str, Any]:
    """JSON-ready dict in the shape of ColumnarLocusOut: one array per branch and quantity."""
    branches = []
    for j in range(loc.roots.shape[1]):
        col = loc.roots[:, j]
        wn, zeta = _polar(col)
        branches.append({"mode": loc.nominal_names[j], "upper": loc.upper[j], "re": col.real.tolist(),
                         "im": col.imag.tolist(), "wn": wn.tolist(), "zeta": zeta.tolist(),
                         "modes": _runs([loc.names[k][j] for k in range(len(loc.values))])})
    return {"derivative": loc.derivative, "range": [lo, hi], "steps": steps, "values": loc.values.tolist(),
            "branches": branches, **_locus_extras(loc)}


def _loci(db: Session | None, req: RootLocusRequest) -> tuple[list[tuple[Locus, float, float]], list[str]]:
    """Each requested derivative's locus with its swept range [lo, hi], and the model's warnings."""
    names = ([req.derivative] if req.derivative else []) + list(req.derivatives or [])
    if not names:
        raise Invalid("give 'derivative' (or 'derivatives')", [{"field": "derivative", "value": None, "message": "required"}])
    prep = prepare(db, req.modes_request())
    _check_names(prep, names, "derivative")
    fam = _family(prep, names)
    loci = []
    for name in names:
        nominal = prep.nominal.get(name, 0.0)
        lo, hi = req.range if req.range is not None else default_range(name, nominal, rate_scale(prep.nominal))
        if not lo < hi:
            raise Invalid("range: lo must be below hi", [{"field": "range", "value": [lo, hi], "message": "empty range"}])
        loci.append((core_locus.root_locus(fam, name, np.linspace(lo, hi, req.steps), prep.model.V, req.zeta_target), lo, hi))
    return loci, prep.warnings


def root_locus(request: Request | RootLocusRequest, db: Session | None = None) -> dict[str, Any]:
    """The root-locus answer as a JSON-ready dict in the shape of RootLocusResponse."""
    req = as_request(request, RootLocusRequest)
    loci, warnings = _loci(db, req)
    shape = _locus_columnar if req.format == "columnar" else _locus_out
    out = [shape(loc, lo, hi, req.steps) for loc, lo, hi in loci]
    # one derivative: the answer is its locus; several: the first at top level and all of them in "loci"
    # (not repeated for one, which would double a 1,000-step answer)
    return {**out[0], "loci": out if len(out) > 1 else None, "warnings": warnings}


def root_locus_arrow(request: Request | RootLocusRequest, db: Session | None = None) -> bytes:
    """The root locus as an Arrow IPC stream: one row per (locus, branch, swept value) with columns
    derivative, branch, mode_at_nominal, upper, value [per rad], re [1/s], im [rad/s], wn [rad/s], zeta, mode;
    the nominal roots, crossings and warnings as JSON in the schema metadata. Built from the loci's arrays
    directly, never through the JSON shapes."""
    req = as_request(request, RootLocusRequest)
    import pyarrow as pa

    loci, warnings = _loci(db, req)
    # text columns as dictionary arrays built from integer codes (a few names, 8,000 rows a locus): turning
    # 24,000 Python strings into Arrow strings and then encoding them cost more than every numeric column
    codes: dict[str, dict[str, int]] = {"derivative": {}, "mode_at_nominal": {}, "mode": {}}
    text: dict[str, list[np.ndarray]] = {k: [] for k in codes}
    numbers: dict[str, list[np.ndarray]] = {k: [] for k in ("branch", "upper", "value", "re", "im", "wn", "zeta")}

    def code(kind: str, names: list[str]) -> np.ndarray:
        book = codes[kind]
        return np.array([book.setdefault(x, len(book)) for x in names], dtype=np.int32)

    for loc, _, _ in loci:
        n, nb = loc.roots.shape
        text["derivative"].append(np.full(n * nb, code("derivative", [loc.derivative])[0], np.int32))
        text["mode_at_nominal"].append(np.repeat(code("mode_at_nominal", list(loc.nominal_names)), n))
        rows: dict[tuple[str, ...], int] = {}  # the names change at a few steps: code each distinct row once
        at = np.array([rows.setdefault(row, len(rows)) for row in loc.names], dtype=np.int64)
        per_row = code("mode", [x for row in rows for x in row]).reshape(len(rows), nb)
        text["mode"].append(per_row[at].T.ravel())
        wn, zeta = _polar(loc.roots.T.ravel())
        for k, v in (("branch", np.repeat(np.arange(nb, dtype=np.int16), n)), ("upper", np.repeat(np.array(loc.upper), n)),
                     ("value", np.tile(loc.values, nb)), ("re", loc.roots.T.real.ravel()),
                     ("im", loc.roots.T.imag.ravel()), ("wn", wn), ("zeta", zeta)):
            numbers[k].append(v)
    columns = {k: pa.DictionaryArray.from_arrays(np.concatenate(text[k]), pa.array(list(codes[k]), pa.string()))
               if k in text else pa.array(np.concatenate(numbers[k]))
               for k in ("derivative", "branch", "mode_at_nominal", "upper", "value", "re", "im", "wn", "zeta", "mode")}
    meta = {"loci": [{"derivative": loc.derivative, "range": [lo, hi], "steps": req.steps, **_locus_extras(loc)}
                     for loc, lo, hi in loci], "warnings": warnings}
    return _arrow_stream(columns, meta)


def _arrow_stream(columns: dict[str, Any], meta: dict[str, Any]) -> bytes:
    """One Arrow IPC stream of these columns, with ``meta`` (JSON-encoded, each key) in the schema metadata."""
    import json

    import pyarrow as pa

    table = pa.table({k: v if isinstance(v, pa.Array) else pa.array(v) for k, v in columns.items()})
    table = table.replace_schema_metadata({k: json.dumps(v) for k, v in meta.items()})
    sink = pa.BufferOutputStream()
    with pa.ipc.new_stream(sink, table.schema) as writer:
        writer.write_table(table)
    return bytes(sink.getvalue().to_pybytes())


def sensitivity(request: Request | SensitivityRequest, db: Session | None = None) -> SensitivityResponse:
    req = as_request(request, SensitivityRequest)
    prep = prepare(db, req.modes_request())
    names = list(dict.fromkeys(req.derivatives)) if req.derivatives else list(prep.default_set)  # each name once
    _check_names(prep, names, "derivatives")
    fam = _family(prep, names)
    result = analyse(prep.model)
    sens = eigen_sensitivities(fam, prep.model.A, result)
    out = [DerivativeSensitivityOut(
        name=s.name, value=s.value, delta=s.delta, verdict=s.verdict, matters_for=list(s.matters_for),
        modes=[ModeSensitivityOut(mode=m.mode, dlambda=Complex(re=m.dlambda.real, im=m.dlambda.imag), dwn=m.dwn,
                                  dzeta=m.dzeta, shift=m.shift, dzeta_test=m.dzeta_test) for m in s.modes]) for s in sens]
    ratios = []
    if prep.lengths is not None:
        geo_b, geo_c = prep.lengths
        values = {**{n: 0.0 for n in names}, **prep.nominal}
        alpha0 = prep.model.trim.alpha if prep.model.axes == "body" else 0.0
        ratios += term_ratios(values, alpha0, geo_b, geo_c)
        for m in result.modes:  # the same ratios at the rates of each mode (|r|/|q| from its eigenvector)
            comp = {c.state: c.magnitude for c in m.eigenvector}
            if comp["q"] > 0 and comp["r"] > 0 and m.name in ("short_period", "dutch_roll", "coupled"):
                ratios += term_ratios(values, alpha0, geo_b, geo_c, comp["r"] / comp["q"], f"|r|/|q| of the {m.name} mode")
    return SensitivityResponse(
        modes=[mode_out(m, prep.assumed) for m in result.modes], derivatives=out, ranking=ranking(sens),
        thresholds={"relative_wn_change": RELATIVE_THRESHOLD, "zeta_change": ZETA_THRESHOLD, "test_fraction": TEST_FRACTION},
        term_ratios=[TermRatioOut(equation=t.equation, expression=t.expression, rate_ratio=t.rate_ratio, r_over_q=t.r_over_q,
                                  value=t.value) for t in ratios],
        warnings=prep.warnings)


def uncertainty(request: Request | UncertaintyRequest, db: Session | None = None
                ) -> UncertaintyResponse | UncertaintyColumnarResponse:
    """The Monte-Carlo of the modes; ``"format": "columnar"`` gives each cloud as two arrays."""
    req = as_request(request, UncertaintyRequest)
    answer = _uncertainty(req, db)
    if req.format != "columnar":
        return answer
    return UncertaintyColumnarResponse(samples=answer.samples, sigma=answer.sigma, warnings=answer.warnings, modes=[
        ModeCloudColumnarOut(**m.model_dump(exclude={"cloud"}), cloud_re=[z.re for z in m.cloud],
                             cloud_im=[z.im for z in m.cloud]) for m in answer.modes])


def uncertainty_arrow(request: Request | UncertaintyRequest, db: Session | None = None) -> bytes:
    """The returned cloud samples as an Arrow IPC stream, one row per (mode, sample): columns mode, re [1/s],
    im [rad/s]; each mode's nominal root, quantiles and probabilities, sigma, samples and warnings as JSON in the
    schema metadata."""
    import pyarrow as pa

    answer = _uncertainty(as_request(request, UncertaintyRequest), db)
    columns = {"mode": pa.array([m.mode for m in answer.modes for _ in m.cloud]).dictionary_encode(),
               "re": [z.re for m in answer.modes for z in m.cloud], "im": [z.im for m in answer.modes for z in m.cloud]}
    return _arrow_stream(columns, {"modes": [m.model_dump(exclude={"cloud"}) for m in answer.modes],
                                   "sigma": answer.sigma, "samples": answer.samples, "warnings": answer.warnings})


def _uncertainty(req: UncertaintyRequest, db: Session | None) -> UncertaintyResponse:
    prep = prepare(db, req.modes_request())
    sigma = dict(prep.sigma)
    if req.uncertainties:
        sigma.update(req.uncertainties)
    names = [n for n, s in sigma.items() if s > 0]
    _check_names(prep, names, "uncertainties")
    for c in req.correlations:
        for n in (c.a, c.b):
            if n not in names:
                raise Invalid(f"correlations: '{n}' has no uncertainty", [{"field": "correlations", "value": n,
                                                                           "message": "give it a 1-σ first"}])
    warnings = list(prep.warnings)
    if not names:
        warnings.append("no derivative has a stated uncertainty: every sample is the nominal model")
    fam = _family(prep, names or list(prep.nominal)[:1] or ["CL_alpha"])
    result = analyse(prep.model)
    crit = req.criteria
    try:
        mc = monte_carlo(fam, result, sigma, req.samples, req.seed, {(c.a, c.b): c.rho for c in req.correlations},
                         crit.vehicle_class if crit else None, crit.category if crit else None)
    except ValueError as exc:
        raise Invalid(f"correlations: {exc}", [{"field": "correlations", "value": None, "message": str(exc)}]) from exc
    rng = np.random.default_rng(req.seed + 1)
    modes = []
    for cl in mc.clouds:
        pick = rng.choice(len(cl.samples), size=min(req.cloud_points, len(cl.samples)), replace=False)
        modes.append(ModeCloudOut(
            mode=cl.mode, nominal=Complex(re=cl.nominal.real, im=cl.nominal.imag), quantile_levels=list(QUANTILES),
            quantiles={k: [v if math.isfinite(v) else float("nan") for v in vals] for k, vals in cl.quantiles.items()},
            p_unstable=cl.p_unstable, p_fails_one_cycle=cl.p_fails_one_cycle, p_fails_level1=cl.p_fails_level1,
            cloud=[Complex(re=float(z.real), im=float(z.imag)) for z in cl.samples[np.sort(pick)]]))
    return UncertaintyResponse(samples=mc.n, sigma={k: v for k, v in mc.sigma.items() if k in names}, modes=modes,
                               warnings=warnings)


def response_arrow(request: Request | ResponseRequest, db: Session | None = None) -> bytes:
    """The time response as an Arrow IPC stream: one row per time step, columns t [s], each state (SI), alpha_deg,
    beta_deg [deg] and each control [rad]; the warnings as JSON in the schema metadata."""
    r = response(request, db)
    return _arrow_stream({"t": r.t, **r.states, "alpha_deg": r.alpha_deg, "beta_deg": r.beta_deg, **r.controls},
                         {"warnings": r.warnings})


def response(request: Request | ResponseRequest, db: Session | None = None) -> ResponseOut:
    req = as_request(request, ResponseRequest)
    prep = prepare(db, req.modes_request())
    model = prep.model
    if req.overrides:
        _check_names(prep, list(req.overrides), "overrides")
        assert prep.rebuild is not None
        model = prep.rebuild({**prep.nominal, **req.overrides})
    steps = req.duration / req.dt
    if steps > 200_000:
        raise Invalid("duration/dt: at most 200,000 steps", [{"field": "dt", "value": req.dt, "message": "too many steps"}])
    if req.input is None and not req.initial:
        raise Invalid("give an 'input' or an 'initial' perturbation", [{"field": "input", "value": None, "message": "required"}])
    inp = None
    warnings = list(prep.warnings)
    if req.input is not None:
        inp = Input(req.input.control, req.input.shape, math.radians(req.input.amplitude_deg), req.input.width, req.input.start)
        col = ("de", "da", "dr").index(req.input.control)
        if not np.any(model.B[:, col]):
            warnings.append(f"the model has no {req.input.control} control derivatives: the input does nothing")
    if req.initial:
        bad = [k for k in req.initial if k not in model.states]
        if bad:
            raise Invalid(f"initial: unknown state '{bad[0]}'", [{"field": "initial", "value": bad[0],
                                                                  "message": "states: " + ", ".join(model.states)}])
    r = simulate(model, req.duration, req.dt, inp, req.initial)
    return ResponseOut(t=r.t.tolist(), states={s: r.x[:, i].tolist() for i, s in enumerate(model.states)},
                       alpha_deg=np.degrees(r.alpha).tolist(), beta_deg=np.degrees(r.beta).tolist(),
                       controls={c: r.u[:, i].tolist() for i, c in enumerate(model.controls)}, warnings=warnings)
