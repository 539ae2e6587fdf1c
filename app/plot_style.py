"""One visual language for every plot, the dashboard's and the HTML report's: colour by coefficient, dash by
source kind, marker by source, colour by mode, and the words a legend shows ("C_mq · Digital DATCOM (estimated)").

Defined here once. The dashboard reads the same table from frontend/js/plot-style.js, written from here by
``python -m app.plot_style`` (tests/test_plot_style.py fails when the two differ); frontend/js/style.js applies it."""

from __future__ import annotations

import json
import sys
from typing import Any

# colour by coefficient: the derivatives a person compares most get fixed, well-separated colours; any other
# coefficient takes one from PALETTE by a hash of its name (the same function in style.js), so it too is the same
# colour in every view
COEFFICIENT_COLOURS: dict[str, str] = {
    "Cm_q": "#1f77b4", "Cm_alphadot": "#ff7f0e", "Cm_alpha": "#2ca02c", "Cm_q+Cm_alphadot": "#9467bd",
    "CL_alpha": "#d62728", "CL_q": "#8c564b", "CL_alphadot": "#e377c2", "CL": "#d62728", "CD": "#7f7f7f", "Cm": "#2ca02c",
    "Cn_r": "#17becf", "Cn_beta": "#bcbd22", "Cn_p": "#7b4173", "Cl_p": "#393b79", "Cl_beta": "#637939",
    "Cl_r": "#8c6d31", "CY_beta": "#843c39", "Cl_da": "#3182bd", "Cn_dr": "#e6550d",
}
PALETTE: list[str] = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#17becf",
                      "#bcbd22", "#393b79", "#637939", "#8c6d31", "#843c39", "#7b4173"]
# dash by source kind (app/sources: measured, cfd, estimated, illustrative)
KIND_DASH: dict[str, str] = {"measured": "solid", "cfd": "dash", "estimated": "dot", "illustrative": "dashdot"}
KIND_WORDS: dict[str, str] = {"measured": "measured", "cfd": "CFD", "estimated": "estimated", "illustrative": "illustrative"}
# marker by source: a source takes SOURCE_MARKERS[hash(slug) % n], the next free one when another source of the
# same plot holds it
SOURCE_MARKERS: list[str] = ["circle", "square", "diamond", "triangle-up", "triangle-down", "cross", "x", "star",
                             "pentagon", "hexagon"]
MODE_COLOURS: dict[str, str] = {"short_period": "#1f77b4", "phugoid": "#17becf", "dutch_roll": "#d62728",
                                "roll": "#2ca02c", "spiral": "#9467bd", "roll_spiral": "#8c564b", "coupled": "#7f7f7f"}
MODE_WORDS: dict[str, str] = {"short_period": "short period", "phugoid": "phugoid", "dutch_roll": "Dutch roll",
                              "roll": "roll subsidence", "spiral": "spiral", "roll_spiral": "roll–spiral (coupled)",
                              "coupled": "coupled"}
# a coefficient's name as an engineer writes it: Cm_alphadot → C_mα̇, CL → C_L, Cm_q+Cm_alphadot → C_mq + C_mα̇
VARIABLE_SYMBOLS: dict[str, str] = {"alpha": "α", "alphadot": "α̇", "beta": "β", "betadot": "β̇", "qdot": "q̇",
                                    "de": "δe", "da": "δa", "dr": "δr"}


def table() -> dict[str, Any]:
    """The whole visual language as the dashboard reads it."""
    return {"coefficient_colours": COEFFICIENT_COLOURS, "palette": PALETTE, "kind_dash": KIND_DASH,
            "kind_words": KIND_WORDS, "source_markers": SOURCE_MARKERS, "mode_colours": MODE_COLOURS,
            "mode_words": MODE_WORDS, "variable_symbols": VARIABLE_SYMBOLS}


def coefficient_label(name: str) -> str:
    """``Cm_alphadot`` → ``C_mα̇`` (style.js coefficientLabel is the same rule)."""
    def one(part: str) -> str:
        base, _, var = part.partition("_")
        if not base.startswith("C") or len(base) < 2:
            return part
        return f"C_{base[1:]}{VARIABLE_SYMBOLS.get(var, var)}"
    return " + ".join(one(p) for p in name.split("+"))


def mode_words(name: str) -> str:
    return MODE_WORDS.get(name, name.replace("_", " "))


def javascript() -> str:
    """frontend/js/plot-style.js: the table as an ES module."""
    return ("// Written by `python -m app.plot_style` from app/plot_style.py (the one definition): do not edit by hand.\n"
            f"export const STYLE = {json.dumps(table(), ensure_ascii=False, indent=1)};\n")


if __name__ == "__main__":
    sys.stdout.write(javascript())
