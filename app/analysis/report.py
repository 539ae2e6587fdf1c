"""A modes analysis as one standalone HTML file: mode table, s-plane with the root locus, plotly.js inlined."""

from __future__ import annotations

import html
import math
from typing import Any

import numpy as np
import plotly.graph_objects as go
from sqlalchemy.orm import Session

from app.analysis.envelope import envelope, for_report
from app.analysis.envelope_report import envelope_section
from app.analysis.envelope_schemas import ReportRequest
from app.analysis.schemas import ModeOut
from app.analysis.service import modes as analyse
from app.analysis.studies import root_locus
from app.derivatives.suspects import SUSPECT_PREFIX

MODE_COLOURS = {"short_period": "#1f77b4", "phugoid": "#17becf", "dutch_roll": "#d62728", "roll": "#2ca02c",
                "spiral": "#9467bd", "roll_spiral": "#8c564b", "coupled": "#7f7f7f"}


def plot_text(s: str) -> str:
    """``s`` for a Plotly label: plotly.js reads titles, legend entries and hover text as a subset of HTML (<b>,
    <a href>, <br>, …) with character references (src/lib/svg_text_utils.js), so ``&<>"'%`` are written as numeric
    references and a name is drawn as typed, never as markup (the dashboard's plotText, frontend/js/plots.js)."""
    return "".join(f"&#{ord(c)};" if c in "&<>\"'%" else c for c in s)


def _fmt(x: float | None, spec: str = ".4g") -> str:
    return "—" if x is None else format(x, spec)


def _of(req: ReportRequest, db: Session | None) -> str:
    """What the report is of: the stored configuration's name (user text: escaped wherever it goes), or an inline
    model."""
    if req.stored is None:
        return "an inline model"
    from app.configurations.service import get_configuration
    from app.db import read_session_scope

    if db is not None:
        return get_configuration(db, req.stored.configuration).name
    with read_session_scope() as s:
        return get_configuration(s, req.stored.configuration).name


def _roots(m: ModeOut) -> str:
    """λ [1/s] of a mode: a conjugate pair, a real root, or an overdamped pair's two roots with their time constants."""
    if m.overdamped:
        return ", ".join(f"{r.re:.4g} (τ {r.time_constant:.3g} s)" for r in m.roots)
    return f"{m.eigenvalue.re:.4g} ± {abs(m.eigenvalue.im):.4g}j" if m.eigenvalue.im else f"{m.eigenvalue.re:.4g}"


def report_html(req: ReportRequest, db: Session | None = None) -> str:
    modes = analyse(req.modes_request(), db)
    of = _of(req, db)
    fig = go.Figure()
    if req.derivative or req.derivatives:
        loc = root_locus(req.model_copy(update={"format": "points"}), db)  # the figure draws points
        for b in loc["branches"]:
            pts = b["points"]
            fig.add_trace(go.Scatter(x=[p["re"] for p in pts], y=[p["im"] for p in pts], mode="lines",
                                     line={"color": MODE_COLOURS.get(b["mode"], "#444"), "width": 1.5},
                                     name=plot_text(f"{b['mode']} ({loc['derivative']} sweep)"), legendgroup=b["mode"],
                                     showlegend=b["upper"]))
        for c in loc["neutral"]:
            fig.add_trace(go.Scatter(x=[c["re"]], y=[c["im"]], mode="markers",
                                     marker={"symbol": "x", "size": 11, "color": "#000"},
                                     name=plot_text(f"neutral: {loc['derivative']} = {c['value']:.4g}")))
        title = plot_text(f"Root locus: {loc['derivative']} from {loc['range'][0]:g} to {loc['range'][1]:g} per rad, {of}")
    else:
        title = plot_text(f"Modes in the s-plane, {of}")
    for m in modes.modes:
        for sign in (1, -1):
            fig.add_trace(go.Scatter(x=[m.eigenvalue.re], y=[sign * m.eigenvalue.im], mode="markers",
                                     marker={"size": 10, "color": MODE_COLOURS.get(m.name, "#444"), "line": {"width": 1}},
                                     name=plot_text(m.name), showlegend=sign == 1, legendgroup=m.name))
    wmax = max([abs(z.im) for z in modes.eigenvalues] + [1.0])
    for zeta in (0.1, 0.2, 0.35, 0.5, 0.7):  # lines of constant damping ratio
        th = math.acos(zeta)
        r = np.array([0.0, 1.5 * wmax / math.sin(th)])
        fig.add_trace(go.Scatter(x=-r * zeta, y=r * math.sin(th), mode="lines", hoverinfo="skip", showlegend=False,
                                 line={"color": "#ccc", "width": 0.8, "dash": "dot"}))
    fig.update_layout(title=title, xaxis_title="σ [1/s]", yaxis_title="ω [rad/s]", template="plotly_white", height=560)
    rows = "".join(
        f"<tr><td>{html.escape(m.name)}{' (overdamped)' if m.overdamped else ''}</td><td>{_roots(m)}</td><td>{m.wn:.4g}</td>"
        f"<td>{m.zeta:.3f}</td><td>{_fmt(m.period)}</td><td>{_fmt(m.t_half if m.t_half is not None else m.t_double)}</td>"
        f"<td>{_fmt(m.cycles_to_half, '.3g')}</td><td>{m.longitudinal_participation:.2f}</td></tr>" for m in modes.modes)
    verdicts = "".join(  # the sentence a reviewer reads, not the code's names of the quantities
        f"<tr class='{'pass' if v.passed else 'fail'}'><td>{html.escape(v.mode.replace('_', ' '))}</td>"
        f"<td>{html.escape(v.sentence)}</td><td>{html.escape(v.limits)}</td></tr>" for v in modes.criteria)
    t = modes.trim
    used = "".join(f"<tr><td>{html.escape(u.name)}</td><td>{u.value:.5g}</td>"
                   f"<td>{html.escape(u.source or u.note or '')}</td></tr>" for u in modes.derivatives_used)
    figure = fig.to_html(include_plotlyjs=True, full_html=False)
    derived = [f"{u.name} derived: {u.note}" for u in modes.derivatives_used if u.kind == "derived"]
    section = envelope_section(envelope(for_report(req), db)) if req.envelope is not None else ""
    parts: list[Any] = [
        f"<!doctype html><html lang='en'><head><meta charset='utf-8'><title>StabDB modes report: {html.escape(of)}</title>",
        "<style>body{font-family:system-ui,sans-serif;margin:1.5rem;color:#1b2430}table{border-collapse:collapse;margin:.5rem 0}"
        "td,th{border:1px solid #ccd;padding:.2rem .5rem;text-align:right}td:first-child{text-align:left}"
        ".pass{background:#e6f4ea}.fail{background:#fce8e6}</style></head><body>",
        f"<h1>StabDB modes report: {html.escape(of)}</h1>",
        f"<p>V = {t.V:.2f} m/s, ρ = {t.rho:.4g} kg/m³, Mach {_fmt(t.mach)}, α0 = {t.alpha_deg:.3f}°, φ0 = {t.phi_deg:.2f}°, "
        f"turn rate {t.turn_rate_deg_s:.3f}°/s; states in {html.escape(modes.state_axes)} axes.</p>",
        _suspects_block(modes.warnings),
        "<h2>Modes</h2><table><tr><th>mode</th><th>λ [1/s]</th><th>ω_n [rad/s]</th><th>ζ</th><th>period [s]</th>"
        "<th>T½ / T2 [s]</th><th>C½</th><th>long. share</th></tr>", rows, "</table>",
        "<h2>Criteria</h2><table><tr><th>mode</th><th>verdict</th><th>limits</th></tr>",
        verdicts, "</table>", figure,
        "<h2>Derivatives used</h2><table><tr><th>name</th><th>value [per rad]</th><th>source</th></tr>", used, "</table>",
        f"<p>Assumed zero: {html.escape(', '.join(modes.assumed_zero)) or 'none'}.</p>",
        "".join(f"<p>Note: {html.escape(w)}</p>" for w in [*derived, *modes.warnings] if not w.startswith(SUSPECT_PREFIX)),
        "".join(f"<p>Note: {html.escape(m.name)}: {html.escape(w)}</p>" for m in modes.modes for w in m.warnings),
        section,
        "</body></html>",
    ]
    return "".join(parts)


def _suspects_block(warnings: list[str]) -> str:
    """The suspect stored values the analysis used (app.derivatives.suspects), above everything they affect."""
    items = [w for w in warnings if w.startswith(SUSPECT_PREFIX)]
    if not items:
        return ""
    return ("<div class='suspects' id='suspects' style='background:#fff4e5;border:1px solid #e8a33d;padding:.3rem 1rem'>"
            "<h2>Warnings: suspect values used</h2><ul>"
            + "".join(f"<li>{html.escape(w)}</li>" for w in items) + "</ul></div>")
