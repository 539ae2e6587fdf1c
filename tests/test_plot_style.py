"""The one visual language (app/plot_style.py): the dashboard's copy (frontend/js/plot-style.js) is the module's
own rendering, the report draws with it, and its rules separate what they must."""

from __future__ import annotations

from app import plot_style
from app.config import REPO_ROOT


def test_the_dashboard_reads_the_same_table() -> None:
    shipped = (REPO_ROOT / "frontend/js/plot-style.js").read_text(encoding="utf-8")
    assert shipped == plot_style.javascript(), "run `python -m app.plot_style > frontend/js/plot-style.js`"


def test_kinds_dash_apart_and_modes_colour_apart() -> None:
    assert len(set(plot_style.KIND_DASH.values())) == len(plot_style.KIND_DASH)
    assert len(set(plot_style.MODE_COLOURS.values())) == len(plot_style.MODE_COLOURS)
    assert len(set(plot_style.SOURCE_MARKERS)) == len(plot_style.SOURCE_MARKERS)
    assert plot_style.COEFFICIENT_COLOURS["Cm_q"] != plot_style.COEFFICIENT_COLOURS["Cm_alphadot"]


def test_coefficient_labels_read_as_written() -> None:
    assert plot_style.coefficient_label("Cm_q") == "C_mq"
    assert plot_style.coefficient_label("Cm_alphadot") == "C_mα̇"
    assert plot_style.coefficient_label("CL") == "C_L"
    assert plot_style.coefficient_label("Cm_q+Cm_alphadot") == "C_mq + C_mα̇"
    assert plot_style.mode_words("short_period") == "short period"


def test_the_report_uses_the_table() -> None:
    from app.analysis import report

    assert report.MODE_COLOURS is plot_style.MODE_COLOURS
