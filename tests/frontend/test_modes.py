"""The modes view in a real browser (both engines): the mode table in words, the class asked once, missing or
out-of-range data said once with the control that acts on it, and nothing of a previous vehicle left after a switch."""

from __future__ import annotations

import json
from typing import Any

import httpx
import pytest

from tests.helpers.browser import NEEDS_BROWSER, Page

pytestmark = NEEDS_BROWSER


def test_modes_view_refuses_then_flags_assumed_zero_derivatives(live: str, browser: Any) -> None:
    """The seeded yaw-to-turn missile has no static derivatives: the view says which are missing and how to go
    on; with "allow missing" ticked the warnings stand above the mode table and the affected rows are marked."""
    pg = Page(browser)
    pg.page.goto(f"{live}/?view=modes&configuration=ytt-missile&mach=1.3&altitude=3048&alpha=6.5&n=1")
    pg.page.wait_for_function("document.getElementById('error').textContent.length > 0")
    text = pg.page.inner_text("#error")
    assert "Cm_alpha" in text and "Cn_beta" in text and "Allow missing derivatives" in text
    assert pg.page.locator("#m-warnings").is_hidden()
    pg.page.check("#m-allow-missing")
    before = int(pg.page.evaluate("Number(document.body.dataset.modesDrawn || 0)"))
    pg.page.click("#m-run")
    pg.wait("modesDrawn", before + 1)
    box = pg.page.locator("#m-warnings")
    assert box.is_visible()
    assert "assumed zero on request: CL_alpha, Cm_alpha, CY_beta, Cn_beta, Cl_beta" in box.inner_text()
    # above the table, not below it
    assert pg.page.evaluate("document.getElementById('m-warnings').compareDocumentPosition("
                            "document.getElementById('m-table')) & Node.DOCUMENT_POSITION_FOLLOWING") > 0
    flagged = pg.page.locator("#m-table tbody tr.warn")
    assert flagged.count() >= 1 and "⚠" in flagged.first.inner_text()
    assert "allow" in pg.page.url  # the choice is kept in the URL
    pg.shot("modes-assumed-zero")
    pg.errors = [e for e in pg.errors if "422" not in e]
    pg.clean()
    pg.close()


def test_light_aircraft_class_asked_once_and_locus_range_from_the_server(live: str, browser: Any) -> None:
    """The Navion (a light airplane): no MIL-F-8785C class is assumed (the view asks, then remembers the answer
    for the configuration), and the root locus is requested without a range, so the server's rule sweeps Cm_q over
    the Navion's own scale, shown back as the inputs' placeholders."""
    pg = Page(browser)
    pg.page.goto(f"{live}/?view=modes&configuration=navion&mach=0.158&altitude=609.6&alpha=0.6&n=1&missing=allow")
    pg.wait("modesDrawn", 1)
    assert pg.page.input_value("#m-class") == ""
    assert "Choose the MIL-F-8785C class" in pg.page.inner_text("#m-warnings")
    mil = "[...document.querySelectorAll('#m-table .badge')].filter(b => b.title.startsWith('MIL-F-8785C')).length"
    assert pg.page.evaluate(mil) == 0  # no MIL-F-8785C verdict without a class (the class-free ones stay)
    pg.page.select_option("#m-class", "I")
    pg.wait("modesDrawn", 2)
    assert pg.page.evaluate(mil) > 0
    assert "Choose the MIL-F-8785C class" not in pg.page.inner_text("#m-warnings")
    pg.page.select_option("#m-derivative", "Cm_q")
    with pg.page.expect_request("**/api/v1/analysis/root-locus") as sent:
        pg.page.click("#m-locus")
    pg.wait("locusDrawn", 1)
    asked = json.loads(sent.value.post_data or "{}")
    assert "range" not in asked and asked["derivative"] == "Cm_q"
    body = {k: v for k, v in asked.items() if k != "format"}
    server = httpx.post(f"{live}/api/v1/analysis/root-locus", json={**body, "steps": 11}).json()["range"]
    assert abs(server[1] - server[0]) < 200  # the Navion's scale, not a missile's ±1000
    shown = [float(pg.page.get_attribute(f"#m-{k}", "placeholder") or "nan") for k in ("lo", "hi")]
    assert shown == pytest.approx(server, rel=1e-3)
    assert "Root locus, Cm_q" in pg.page.evaluate("document.getElementById('m-locus-plot').layout.title.text")
    pg.shot("modes-navion-locus")
    # the class is remembered for the configuration: a new page asks no more
    page2 = pg.context.new_page()
    page2.goto(f"{live}/?view=modes&configuration=navion&mach=0.158&altitude=609.6&alpha=0.6&n=1&missing=allow")
    page2.wait_for_function("Number(document.body.dataset.modesDrawn || 0) >= 1", timeout=15000)
    assert page2.input_value("#m-class") == "I"
    pg.clean()
    pg.close()


def test_a_switch_of_vehicle_leaves_nothing_of_the_previous_one(live: str, browser: Any) -> None:
    """The missile's locus, ζ plot and doublet response, then the Navion: only the Navion's modes remain, named in
    words (no code names in the table or the verdicts' tooltips)."""
    pg = Page(browser, 1400, 900)
    pg.page.goto(f"{live}/?view=modes&configuration=btt-missile&mach=0.8&altitude=3048&alpha=1.5&n=1")
    pg.wait("modesDrawn", 1)
    pg.page.click("#m-locus")
    pg.wait("locusDrawn", 1)
    pg.page.click("#m-response")
    pg.wait("responseDrawn", 1)
    assert pg.page.evaluate("document.getElementById('m-response-plot').data.length") > 0
    pg.page.select_option("#m-configuration", "navion")
    for k, v in (("mach", "0.158"), ("altitude", "609.6"), ("alpha", "0.6")):
        pg.page.fill(f"#m-{k}", v)
    pg.page.check("#m-allow-missing")
    pg.page.select_option("#m-class", "I")  # analyses
    pg.wait("modesDrawn", 2)
    gone = pg.page.evaluate("['m-damping-plot', 'm-response-plot'].map(id => (document.getElementById(id).data || []).length)")
    assert gone == [0, 0]
    locus = pg.page.evaluate("document.getElementById('m-locus-plot').data.map(t => t.name || '')")
    assert not any(n.endswith(" branch") for n in locus)  # the missile's locus is gone with it
    assert "Navion" in pg.page.evaluate("document.getElementById('m-locus-plot').layout.title.text")
    assert "destabilising" not in pg.page.inner_text("#m-notes")
    names = pg.page.locator("#m-table tbody tr td:first-child").all_inner_texts()
    assert any(n.startswith("short period") for n in names) and not any("_" in n for n in names), names
    titles = pg.page.evaluate("[...document.querySelectorAll('#m-table .badge')].map(b => b.title)")
    assert titles and not any(code in t for t in titles for code in ("cycles_to_half", "t_double", "short_period", "L1:"))
    header = pg.page.inner_text("#m-table thead")
    assert "cycles to half" in header and "longitudinal share" in header
    pg.clean()
    pg.close()


def test_data_outside_the_store_said_once_with_the_control_that_clamps(live: str, browser: Any) -> None:
    """The F-16 at α 50° (its tables end at 45°): the error once, no API option named, and the control next to it
    clamps to the nearest stored values and analyses."""
    pg = Page(browser, 1400, 900)
    # its static derivatives are slopes of its tables, which end at 45° too: allowed missing, so the clamp analyses
    pg.page.goto(f"{live}/?view=modes&configuration=f-16&mach=0.3&altitude=3048&alpha=50&n=1&class=IV&missing=allow")
    pg.page.wait_for_function("document.getElementById('error').textContent.length > 0")
    text = pg.page.inner_text("#error")
    assert text.count("is outside the stored data") == 1, text
    assert "extrapolate" not in text and "Outside the stored data" in text
    assert pg.page.is_visible("#m-clamp")
    pg.page.click("#m-clamp")
    pg.wait("modesDrawn", 1)
    assert not pg.page.inner_text("#error") and pg.page.input_value("#m-extrapolate") == "nearest"
    assert "extrapolate=nearest" in pg.page.url and pg.page.locator("#m-table tbody tr").count() >= 4
    pg.errors = [e for e in pg.errors if "422" not in e]
    pg.clean()
    pg.close()
