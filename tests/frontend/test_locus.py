"""The root locus as an engineer reads it, in a real browser (both engines): framed on the branches that move
(presets for the rest), equal aspect, labelled ζ rays and ω_n circles, branches coloured by mode with their
direction of travel, neutral points marked and listed, the legend outside the axes and never clipped."""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any

import httpx

from tests.helpers.browser import ARTIFACTS, NEEDS_BROWSER, Page

pytestmark = NEEDS_BROWSER


def test_modes_view_and_root_locus(live: str, browser: Any) -> None:
    pg = Page(browser)
    pg.page.goto(f"{live}/?view=modes&configuration=btt-missile&mach=0.8&altitude=3048&alpha=1.5&n=1")
    pg.wait("modesDrawn", 1)
    rows = pg.page.locator("#m-table tbody tr")
    modes = httpx.post(f"{live}/api/v1/analysis/modes", json={
        "stored": {"configuration": "btt-missile", "condition": {"mach": 0.8, "altitude": 3048}, "motion": {"alpha_deg": 1.5,
                                                                                                          "load_factor": 1}},
        "criteria": {"vehicle_class": "IV", "category": "B"}}).json()
    assert rows.count() == len(modes["modes"])
    zetas = pg.page.evaluate("[...document.querySelectorAll('#m-table tbody tr')].map(r => r.cells[3].textContent)")
    for m, z in zip(modes["modes"], zetas, strict=True):  # a real root shows no damping ratio, never ζ = ±1
        assert (z == "—") == (m["eigenvalue"]["im"] == 0 and not m["overdamped"]), (m["name"], z)  # a pair: its ζ
    pg.page.fill("#m-steps", "1000")
    t0 = time.perf_counter()
    pg.page.click("#m-locus")
    pg.wait("locusDrawn", 1)
    locus_time = time.perf_counter() - t0
    traces = pg.page.evaluate("document.getElementById('m-locus-plot').data.map(t => ({name: t.name, group: t.legendgroup, "
                              "n: t.x.length, x: t.x, y: t.y}))")
    branches = [t for t in traces if (t["name"] or "").endswith("branch")]
    assert len(branches) == 8 and all(t["n"] == 1000 for t in branches)
    assert {t["group"] for t in branches} == {m["name"] for m in modes["modes"]}  # one branch (pair) per mode
    nominal = next(t for t in traces if t["name"].startswith("nominal (Cm_q = "))  # its value in the legend
    for m in modes["modes"]:
        assert any(abs(x - m["eigenvalue"]["re"]) < 1e-9 and abs(y - m["eigenvalue"]["im"]) < 1e-9
                   for x, y in zip(nominal["x"], nominal["y"], strict=True))
    assert "destabilising" in pg.page.inner_text("#m-notes")
    grid = pg.page.evaluate("(() => { const g = document.getElementById('m-locus-plot'); "
                            "return {aspect: g.layout.yaxis.scaleanchor, names: g.data.map(t => t.name || ''), "
                            "legend: g._fullLayout.legend.x, plot: g._fullLayout.xaxis.domain[1]}; })()")
    assert grid["aspect"] == "x"  # equal aspect: ζ rays at their true angles
    assert grid["legend"] > grid["plot"]  # the legend right of the axes, clear of the σ title below them
    assert {"ζ = 0.1", "ζ = 0.5", "ζ = 0.9"} <= set(grid["names"]) and any(n.startswith("ω_n = ") for n in grid["names"])
    assert pg.page.evaluate("document.getElementById('m-damping-plot').data.length") > 0
    pg.page.click("#m-cloud")  # the Monte-Carlo clouds, drawn from the columnar answer
    pg.page.wait_for_function("document.getElementById('m-locus-plot').data.some(t => (t.name || '').endsWith(' cloud'))")
    clouds = pg.page.evaluate("document.getElementById('m-locus-plot').data.filter(t => (t.name || '').endsWith(' cloud'))"
                              ".map(t => ({n: t.x.length, ny: t.y.length, finite: t.x.every(Number.isFinite)}))")
    assert len(clouds) == len(modes["modes"]) and all(c["n"] == c["ny"] == 400 and c["finite"] for c in clouds), clouds
    assert "P(unstable)" in pg.page.inner_text("#m-notes")
    pg.page.click("#m-response")
    pg.page.wait_for_function("(document.getElementById('m-response-plot').data || []).length > 0")
    with pg.page.expect_download() as got:  # the HTML report: downloaded, and a page with its plots in it
        pg.page.click("#m-report")
    html = Path(got.value.path()).read_text()
    assert got.value.suggested_filename == "stabdb-modes-report.html" and html.lstrip().lower().startswith("<!doctype html")
    assert "Plotly.newPlot" in html or "plotly" in html.lower()
    saved = ARTIFACTS / "modes-report.html"  # under its own name: the download's temporary file has no extension
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    got.value.save_as(saved)
    report = pg.context.new_page()  # opened as a user would: offline (plotly.js is inside), its plots drawn
    report.goto(saved.as_uri())
    report.wait_for_selector(".js-plotly-plot .main-svg", timeout=15000)
    assert report.locator(".js-plotly-plot").count() >= 1
    report.close()
    assert not pg.page.inner_text("#error")
    pg.shot("modes")
    # an API error is shown in plain words, not as a blank plot
    pg.page.select_option("#m-source", "inline")
    pg.page.fill("#m-json", json.dumps({"units": "si", "mass": {"mass": -1, "Ix": 1, "Iy": 1, "Iz": 1}}))
    pg.page.click("#m-run")
    pg.page.wait_for_function("document.getElementById('error').textContent.length > 0")
    assert "Could not analyse" in pg.page.inner_text("#error")
    pg.errors = [e for e in pg.errors if "422" not in e]  # the browser logs the refused request itself
    pg.clean()
    pg.close()
    print(f"\n1,000-step root locus drawn {locus_time * 1e3:.0f} ms after the click")


def _plane(pg: Page) -> Any:
    return pg.page.evaluate("(() => { const g = document.getElementById('m-locus-plot'); const L = g._fullLayout; "
                            "return {x: L.xaxis.range, y: L.yaxis.range, aspect: L.yaxis.scaleanchor, legend: L.legend.x, "
                            "text: g.data.flatMap(t => t.text && Array.isArray(t.text) ? t.text.filter(Boolean) : []), "
                            "branches: g.data.filter(t => (t.name || '').endsWith(' branch')).map(t => ({group: t.legendgroup, "
                            "colour: t.line.color, arrow: g.data.find(a => a.name === t.name.replace(/ branch$/, ' direction') "
                            "&& a.legendgroup === t.legendgroup)})).map(b => ({...b, "
                            "arrows: b.arrow.marker.size.filter(s => s > 0).length, angleref: b.arrow.marker.angleref, "
                            "arrowColour: b.arrow.marker.color})), "
                            "neutral: g.data.find(t => t.name === 'neutral stability').x.length}; })()")


def test_the_locus_frames_the_moving_branches_with_presets(live: str, browser: Any) -> None:
    """The missile's C_mq sweep: the roll root at −18 1/s does not move, so the default frame leaves it out and
    shows the short period and phugoid; "all" takes it in, "lateral" frames the lateral roots. The grid is labelled,
    each branch has its mode's colour and arrows along its travel, the legend sits outside and does not scroll."""
    from tests.helpers.browser import SEEN

    pg = Page(browser, 1400, 900)
    pg.page.goto(f"{live}/?view=modes&configuration=btt-missile&mach=0.8&altitude=3048&alpha=1.5&n=1")
    pg.wait("modesDrawn", 1)
    stored = {"configuration": "btt-missile", "condition": {"mach": 0.8, "altitude": 3048}, "motion": {"alpha_deg": 1.5}}
    modes = {m["name"]: m for m in httpx.post(f"{live}/api/v1/analysis/modes", json={"stored": stored}).json()["modes"]}
    pg.page.click("#m-locus")
    pg.wait("locusDrawn", 1)
    plane = _plane(pg)
    roll = modes["roll"]["eigenvalue"]["re"]
    sp = modes["short_period"]["eigenvalue"]
    assert roll < -15 and plane["x"][0] > roll  # the root that stays put far away is not what the axes frame
    assert plane["x"][0] < sp["re"] < plane["x"][1] and plane["y"][1] > sp["im"]  # the short period inside
    assert plane["x"][0] < 0 < plane["x"][1]  # the imaginary axis, where stability changes, always in the frame
    assert plane["aspect"] == "x"
    assert any(t.startswith("ζ 0.") for t in plane["text"]) and any(t.startswith("ω_n ") for t in plane["text"])
    colours = {b["group"]: b["colour"] for b in plane["branches"]}
    assert len(set(colours.values())) == len(colours)  # one colour per mode
    assert all(b["arrows"] >= 3 and b["angleref"] == "previous" and b["arrowColour"] == b["colour"]
               for b in plane["branches"])  # the direction of travel, in the branch's colour
    seen = pg.page.evaluate(SEEN, "m-locus-plot")
    assert "Root locus, Cm_q" in seen["title"] and seen["titleInside"]
    assert seen["x"] == "σ = Re λ [1/s]" and seen["y"] == "ω = Im λ [rad/s]"
    assert "short period branch" in seen["legend"] and "neutral stability" in seen["legend"]
    assert not seen["legendScrolls"] and plane["legend"] > 1  # right of the axes, whole
    pg.page.select_option("#m-frame", "all")
    pg.wait("framed", 1)
    assert _plane(pg)["x"][0] < roll
    pg.page.select_option("#m-frame", "lateral")
    pg.wait("framed", 2)
    lateral = _plane(pg)
    assert lateral["x"][0] < roll and lateral["y"][1] >= modes["dutch_roll"]["eigenvalue"]["im"]
    pg.page.select_option("#m-frame", "longitudinal")
    pg.wait("framed", 3)
    assert _plane(pg)["x"][0] > roll and "frame=longitudinal" in pg.page.url
    pg.shot("locus-frames")
    pg.clean()
    pg.close()


def test_neutral_points_are_marked_and_listed(live: str, browser: Any) -> None:
    pg = Page(browser, 1400, 900)
    pg.page.goto(f"{live}/?view=modes&configuration=navion&mach=0.158&altitude=609.6&alpha=0.6&n=1&missing=allow&class=I")
    pg.wait("modesDrawn", 1)
    pg.page.click("#m-locus")
    pg.wait("locusDrawn", 1)
    items = pg.page.locator("#m-neutral li").all_inner_texts()
    marks = _plane(pg)["neutral"]
    assert items and len(items) == marks, (items, marks)
    assert all(" at Cm_q = " in i and i.endswith("per rad.") for i in items)
    assert "phugoid destabilising" in items[0]
    pg.clean()
    pg.close()
