"""The envelope in the HTML report: one map per criterion coloured by level, the sentence each map's verdicts come
to, and every warning of every condition (docs/envelope.md). plotly.js is inlined once, by the report's first
figure; these figures only call it."""

from __future__ import annotations

import html
from collections import Counter

import plotly.graph_objects as go

from app.analysis.envelope_schemas import EnvelopeConditionOut, EnvelopeMapOut, EnvelopeResponse
from app.analysis.schemas import VerdictOut

# z of a cell: 0 no verdict (the mode is absent there, or the condition not analysed), 1-3 the level, 4 none met
LEVEL_NAMES = ("no verdict", "Level 1", "Level 2", "Level 3", "no level met")
LEVEL_COLOURS = ("#c8c8c8", "#1a9850", "#fdae61", "#d73027", "#67001f")  # the dashboard's (frontend/js/envelope.js)


def plot_text(s: str) -> str:
    from app.analysis.report import plot_text as escape  # one escape for Plotly labels (the report's)

    return escape(s)


def level_z(v: VerdictOut | None) -> int:
    """The cell's colour index of a verdict (None: no verdict there)."""
    if v is None:
        return 0
    return v.level if v.level is not None else 4


def verdict_at(c: EnvelopeConditionOut, m: EnvelopeMapOut) -> VerdictOut | None:
    return next((v for v in c.verdicts if (v.criterion, v.mode, v.quantity) == (m.criterion, m.mode, m.quantity)), None)


def where(env: EnvelopeResponse, c: EnvelopeConditionOut) -> str:
    """A condition as a reader names it."""
    if env.grid == "mach_alpha":
        return f"Mach {c.mach:g}, α {c.alpha_deg:.4g}°"
    alpha = f", trim α {c.alpha_deg:.3g}°" if c.alpha_deg is not None else ""
    return f"Mach {c.mach:g}, {c.altitude:g} m{alpha}"


def _colourscale() -> list[list[float | str]]:
    """Discrete: each z in 0 … 4 one flat colour (zmin −0.5, zmax 4.5)."""
    out: list[list[float | str]] = []
    for i, colour in enumerate(LEVEL_COLOURS):
        out += [[i / len(LEVEL_COLOURS), colour], [(i + 1) / len(LEVEL_COLOURS), colour]]
    return out


def _figure(env: EnvelopeResponse, m: EnvelopeMapOut) -> go.Figure:
    ys = env.alpha_deg if env.grid == "mach_alpha" else env.altitude
    z: list[list[int]] = [[0] * len(env.mach) for _ in ys]
    text = [[""] * len(env.mach) for _ in ys]
    for k, c in enumerate(env.conditions):  # Mach-major
        i, j = k % len(ys), k // len(ys)
        v = verdict_at(c, m)
        z[i][j] = level_z(v)
        said = v.sentence if v else (f"not analysed: {c.error}" if not c.analysed else f"no {m.mode} here")
        text[i][j] = plot_text(f"{where(env, c)}: {said}")
    fig = go.Figure(go.Heatmap(
        z=z, x=env.mach, y=ys, text=text, hoverinfo="text", zmin=-0.5, zmax=4.5, colorscale=_colourscale(),
        xgap=1, ygap=1, colorbar={"tickvals": list(range(5)), "ticktext": list(LEVEL_NAMES), "title": {"text": "level"}}))
    y_title = "α [deg]" if env.grid == "mach_alpha" else "altitude [m] (ISA)"
    fig.update_layout(title=plot_text(f"{m.mode.replace('_', ' ')} {m.quantity}, {m.paragraph}"), xaxis_title="Mach",
                      yaxis_title=y_title, template="plotly_white", height=360, margin={"t": 50, "b": 50})
    return fig


def summary(env: EnvelopeResponse, m: EnvelopeMapOut) -> str:
    """What a map comes to, in one sentence: conditions per level, and the worst one's verdict."""
    judged = [(c, v) for c in env.conditions if (v := verdict_at(c, m)) is not None]
    if not judged:
        return f"{m.mode.replace('_', ' ')} {m.quantity}: no verdict at any condition"
    counts = Counter(level_z(v) for _, v in judged)
    spread = ", ".join(f"{LEVEL_NAMES[z]} at {counts[z]}" for z in sorted(counts))
    c, v = max(judged, key=lambda cv: level_z(cv[1]))
    return (f"{m.mode.replace('_', ' ')} {m.quantity} ({m.paragraph}): {spread} of {len(env.conditions)} conditions; "
            f"worst at {where(env, c)}: {v.sentence}")


def condition_warnings(c: EnvelopeConditionOut) -> list[str]:
    """Every warning the analysis gave at a condition: its refusal, assumed zeros, derived slopes, the modes answer's
    warnings (suspect values, trim, …) and each mode's."""
    out = [f"not analysed: {c.error}"] if c.error else []
    if c.assumed_zero:
        out.append(f"assumed zero: {', '.join(c.assumed_zero)}")
    out += c.derived + c.warnings
    out += [f"{m.name}: {w}" for m in c.modes for w in m.warnings]
    return out


def envelope_section(env: EnvelopeResponse) -> str:
    """The report's envelope: maps, their sentences, and the warnings per condition."""
    y_axis = "α" if env.grid == "mach_alpha" else "altitude (trim α solved)"
    at = f" at {env.altitude[0]:g} m (ISA)" if env.grid == "mach_alpha" else ""
    parts = [f"<h2 id='envelope'>Flight envelope: Mach × {y_axis}{at}, {len(env.conditions)} conditions, MIL-F-8785C "
             f"class {html.escape(env.criteria.vehicle_class)}, category {html.escape(env.criteria.category)}</h2>"]
    parts += [f"<p>{html.escape(w)}</p>" for w in env.warnings]
    parts.append("<ul class='envelope-verdicts'>" + "".join(f"<li>{html.escape(summary(env, m))}</li>" for m in env.maps)
                 + "</ul>")
    parts += [_figure(env, m).to_html(include_plotlyjs=False, full_html=False) for m in env.maps]
    rows = "".join(f"<tr><td>{html.escape(where(env, c))}</td><td><ul>"
                   + "".join(f"<li>{html.escape(w)}</li>" for w in ws) + "</ul></td></tr>"
                   for c in env.conditions if (ws := condition_warnings(c)))
    count = sum(bool(condition_warnings(c)) for c in env.conditions)
    parts.append(f"<details class='envelope-warnings' open><summary>Warnings at {count} of {len(env.conditions)} "
                 "conditions</summary><table><tr><th>condition</th><th>warnings</th></tr>" + rows + "</table></details>")
    return "".join(parts)
