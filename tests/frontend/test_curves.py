"""The curves view in a real browser (Chromium via Playwright, the real app on the seeded store, both engines):
what a person sees of each derivative curve: the title, the axis labels with units, one legend entry per
(coefficient, source) in the one visual language, formation and β-symmetry views, imports and estimates overlaid."""

from __future__ import annotations

import time
from functools import partial
from pathlib import Path
from typing import Any

import httpx
import pytest

from app.config import REPO_ROOT
from tests.helpers.browser import NEEDS_BROWSER, Page
from tests.helpers.browser import api_get as _api

pytestmark = NEEDS_BROWSER
_post = partial(httpx.post, timeout=60)  # writes on a loaded shared machine can pass httpx's 5 s default


def test_curves_view(live: str, browser: Any) -> None:
    pg = Page(browser)
    t0 = time.perf_counter()
    pg.page.goto(f"{live}/?view=curves&configuration=btt-missile&coefficient=Cm_q&mach=0.8")
    pg.wait("curvesDrawn", 1)
    first = time.perf_counter() - t0
    ref = _api(live, "/api/v1/curves", configuration="btt-missile", coefficient="Cm_q", mach=0.8)
    data = pg.page.evaluate("document.getElementById('c-plot').data.map(t => t.x.length)")
    assert data == [len(s["points"]) for s in ref["series"]] and len(data) == len(ref["series"]) >= 1
    ys = pg.page.evaluate("document.getElementById('c-plot').data[0].y")
    assert ys == [p["value"] for p in ref["series"][0]["points"]]
    # changing Mach redraws with the new data
    t1 = time.perf_counter()
    pg.page.select_option("#c-mach", "1.1")
    pg.wait("curvesDrawn", 2)
    redraw = time.perf_counter() - t1
    ref11 = _api(live, "/api/v1/curves", configuration="btt-missile", coefficient="Cm_q", mach=1.1)
    ys = pg.page.evaluate("document.getElementById('c-plot').data[0].y")
    assert ys == [p["value"] for p in ref11["series"][0]["points"]]
    assert "mach=1.1" in pg.page.url  # state lives in the URL
    # changing the coefficient redraws too; per-degree toggle divides by 57.3
    pg.page.select_option("#c-coefficient", ["Cn_r"])
    pg.wait("curvesDrawn", 3)
    pg.page.select_option("#c-units", "per_deg")
    pg.wait("curvesDrawn", 4)
    ref_cn = _api(live, "/api/v1/curves", configuration="btt-missile", coefficient="Cn_r", mach=1.1, units="per_deg")
    assert pg.page.evaluate("document.getElementById('c-plot').data[0].y") == [p["value"] for p in ref_cn["series"][0]["points"]]
    csv_href = pg.page.get_attribute("#c-csv", "href")
    assert csv_href and "format=csv" in csv_href
    with pg.page.expect_download() as dl:  # every plot's toolbar downloads its data as CSV
        pg.page.locator("#c-plot [data-title='Download the plotted data as CSV']").click()
    text = Path(dl.value.path()).read_text()
    assert text.splitlines()[0] == "trace,x,y" and len(text.splitlines()) == 1 + len(ref_cn["series"][0]["points"])
    pg.shot("curves")
    pg.clean()
    pg.close()
    # the same first screen in a new browser context (nothing cached in the browser) on the now warm server
    fresh = Page(browser)
    t2 = time.perf_counter()
    fresh.page.goto(f"{live}/")
    fresh.wait("curvesDrawn", 1)
    warm = time.perf_counter() - t2
    fresh.clean()
    fresh.close()
    print(f"\ncurves view: first render {first * 1e3:.0f} ms (the server's first page), {warm * 1e3:.0f} ms (a new "
          f"browser, warm server); redraw after a Mach change {redraw * 1e3:.0f} ms")


def test_first_screen_is_a_real_aircraft_curve(live: str, browser: Any) -> None:
    """Opened with no link state, the dashboard shows the Seneca II's DATCOM C_mα over 16 α (seed_data/real)."""
    pg = Page(browser)
    pg.page.goto(f"{live}/")
    pg.wait("curvesDrawn", 1)
    assert pg.page.input_value("#c-configuration") == "seneca-ii"
    traces = pg.page.evaluate("document.getElementById('c-plot').data"
                              ".map(t => ({n: t.x.length, name: t.name, src: t.meta.source}))")
    ref = _api(live, "/api/v1/curves", configuration="seneca-ii", coefficient="Cm_alpha", mach=0.242)
    assert [t["n"] for t in traces] == [len(s["points"]) for s in ref["series"]] and all(t["n"] > 10 for t in traces)
    # the legend's words: coefficient · source (kind); the slug rides with the trace
    assert traces[0]["src"] == "datcom-seneca-ii" and traces[0]["name"] == "C_mα · Digital DATCOM (estimated)"
    # the plot stands alone: title (configuration, coefficient, condition), legend even for one trace, units
    layout = pg.page.evaluate("(() => { const l = document.getElementById('c-plot').layout; return {title: l.title.text, "
                              "legend: l.showlegend, y: l.yaxis.title.text}; })()")
    assert "Seneca II" in layout["title"] and "C_mα" in layout["title"] and "Mach 0.242" in layout["title"]
    assert layout["legend"] is True and layout["y"] == "C_mα [per rad]"
    pg.page.select_option("#c-coefficient", ["CL"])  # an absolute coefficient has no angle unit
    pg.wait("curvesDrawn", 2)
    assert pg.page.evaluate("document.getElementById('c-plot').layout.yaxis.title.text") == "C_L [–]"
    pg.shot("first-screen")
    pg.clean()
    pg.close()


def test_formation_and_symmetry_views(live: str, browser: Any) -> None:
    rows = []
    for a in (0.0, 5.0, 10.0):
        for b in (-5.0, 5.0):
            rows.append({"coefficient": "Cl_q", "beta_deg": b, "alpha_deg": a, "value": 0.01 * b * (1 + a)})
        rows.append({"coefficient": "Cl_q", "beta_deg": 0.0, "alpha_deg": a, "value": 0.0})
        for ox, oy in ((3.0, 1.5), (4.0, 2.0)):
            rows.append({"coefficient": "Cl_q", "beta_deg": 0.0, "alpha_deg": a, "value": 0.02 * oy,
                         "offset_x": ox, "offset_y": oy, "offset_z": 0.0})
    values = [{"configuration": "saccon", "source": "seed001-saccon-fluent", "mach": 0.147, **r} for r in rows]
    r = _post(f"{live}/api/v1/derivatives", json={"values": values, "on_conflict": "skip"})
    assert r.status_code in (200, 201), r.text
    pg = Page(browser)
    pg.page.goto(f"{live}/?view=curves&configuration=saccon&coefficient=Cl_q&mach=0.147&beta_deg=5&mode=symmetry")
    pg.wait("curvesDrawn", 1)
    ys = pg.page.evaluate("document.getElementById('c-plot').data.map(t => t.y)")
    assert len(ys) == 2 and ys[0] == pytest.approx(ys[1])  # cross-coupling: −C(−β) drawn over C(+β), and they agree
    pg.page.goto(f"{live}/?view=curves&configuration=saccon&coefficient=Cl_q&mach=0.147&beta_deg=0&mode=formation")
    pg.wait("curvesDrawn", 1)
    names = pg.page.evaluate("document.getElementById('c-plot').data.map(t => t.name)")
    assert len(names) == 3 and any("single vehicle" in n for n in names)
    pg.shot("curves-formation")
    pg.clean()
    pg.close()


def test_datcom_import_in_the_browser_then_its_curve_beside_the_tunnel(live: str, browser: Any) -> None:
    ft = 0.3048
    cfg = {"slug": "navion-ui", "name": "Navion", "vehicle_kind": "aircraft", "s_ref": 184.0 * ft * ft,
           "b_ref": 33.4 * ft, "c_ref": 5.7 * ft}
    assert _post(f"{live}/api/v1/configurations", json=cfg).status_code == 201
    assert _post(f"{live}/api/v1/sources", json={"slug": "navion-ui-tunnel", "kind": "measured",
                                                      "name": "Navion tunnel (test)"}).status_code == 201
    csv = "configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n" + "".join(
        f"navion-ui,navion-ui-tunnel,Cm_q,0.158,{a},0,{-15.0 + a / 10}\n" for a in (0, 4, 8))
    assert _post(f"{live}/api/v1/ingest", files={"file": ("t.csv", csv.encode())}).status_code == 201
    pg = Page(browser)
    pg.page.goto(f"{live}/?view=ingest")
    pg.page.wait_for_function("document.body.dataset.view === 'ingest'")
    pg.page.select_option("#i-format", "datcom")
    pg.page.fill("#i-configuration", "navion-ui")
    pg.page.fill("#i-source", "navion-ui-datcom")
    data = (REPO_ROOT / "tests/formats/data/Navion_excerpt.out").read_bytes()
    pg.page.set_input_files("#i-file", files=[{"name": "Navion.out", "mimeType": "text/plain", "buffer": data}])
    pg.page.click("#i-dry")
    pg.page.wait_for_function("!document.getElementById('i-commit').disabled")
    pg.page.click("#i-commit")
    pg.page.wait_for_function("document.getElementById('i-status').textContent.includes('committed')")
    assert "navion-ui-datcom" in pg.page.inner_text("#i-status")
    pg.page.goto(f"{live}/?view=curves&configuration=navion-ui&coefficient=Cm_q&mach=0.158")
    pg.wait("curvesDrawn", 1)
    names = pg.page.evaluate("document.getElementById('c-plot').data.map(t => t.meta.source)")
    assert "navion-ui-datcom" in names and "navion-ui-tunnel" in names, names
    datcom_trace = pg.page.evaluate("document.getElementById('c-plot').data.find(t => t.meta.source.includes('datcom')).y")
    assert datcom_trace == [-14.87] * 9
    href = pg.page.get_attribute("#c-exports a:has-text('navion-ui-datcom as DAVE-ML')", "href")
    assert href and httpx.get(f"{live}{href}").text.count("<function ") == 19  # every DATCOM coefficient
    pg.shot("curves-datcom")
    pg.clean()
    pg.close()


def test_estimate_a_deck_in_the_ingest_view_then_estimate_again_from_the_curves_view(live: str, browser: Any) -> None:
    """The Digital DATCOM deck format of the ingest view estimates and stores; the curves view offers "Estimate"
    on a configuration with geometry, estimates at the chosen Mach and overlays it on the measured data; a
    configuration the methods refuse says why; one without geometry is not offered the action."""
    from tests.helpers.decks import ex3

    pg = Page(browser)
    pg.page.goto(f"{live}/?view=ingest")
    pg.page.wait_for_function("document.body.dataset.view === 'ingest'")
    pg.page.select_option("#i-format", "estimate")
    pg.page.fill("#i-configuration", "ex3-ui")
    two = ex3() + "NEXT CASE\n" + ex3()  # a deck of two cases: the case to estimate is asked for
    pg.page.set_input_files("#i-file", files=[{"name": "ex3.dcm", "mimeType": "text/plain", "buffer": two.encode()}])
    pg.page.click("#i-dry")
    pg.page.wait_for_function("document.getElementById('error').textContent.includes('case')"
                              " || document.getElementById('i-status').textContent.includes('case')")
    pg.errors = [e for e in pg.errors if "422" not in e]
    pg.page.fill("#i-case", "2")
    pg.page.click("#i-dry")
    pg.page.wait_for_function("!document.getElementById('i-commit').disabled")
    pg.page.click("#i-commit")
    pg.page.wait_for_function("document.getElementById('i-status').textContent.includes('committed')")
    csv = "configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n" + "".join(
        f"ex3-ui,ex3-ui-tunnel,CL_alpha,0.3,{a},0,{3.5 + a / 50}\n" for a in (-4, 0, 4, 8))
    assert _post(f"{live}/api/v1/sources", json={"slug": "ex3-ui-tunnel", "kind": "measured",
                                                      "name": "ex3 tunnel (test)"}).status_code == 201
    assert _post(f"{live}/api/v1/ingest", files={"file": ("t.csv", csv.encode())}).status_code == 201
    pg.page.goto(f"{live}/?view=curves&configuration=ex3-ui&coefficient=CL_alpha&mach=0.3")
    pg.wait("curvesDrawn", 1)
    assert pg.page.is_visible("#c-estimate")
    before = pg.page.evaluate("document.getElementById('c-plot').data.map(t => t.name)")
    assert not any("estimate" in n for n in before), before  # the deck was estimated at Mach 0.6 only
    pg.page.click("#c-estimate")
    pg.wait("estimated", 1)
    pg.wait("curvesDrawn", 2)
    status = pg.page.inner_text("#c-estimate-status")
    assert status.startswith("committed: CL_alpha") and "Mach 0.3" in status and "q_H/q = 1 assumed" in status
    names = pg.page.evaluate("document.getElementById('c-plot').data.map(t => `${t.name} ${t.meta.source}`)")
    assert any("ex3-ui-tunnel" in n for n in names) and any("(estimated)" in n for n in names), names
    est = pg.page.evaluate("document.getElementById('c-plot').data.find(t => t.name.includes('(estimated)')).x")
    assert est == [-4, -2, 0, 2, 4, 6, 8]
    pg.shot("curves-estimate")
    # the Seneca II's deck (kept with its DATCOM import) has propeller power: its longitudinal statics estimated
    # with DATCOM's power increments (4.6), and the view says so
    pg.page.goto(f"{live}/?view=curves&configuration=seneca-ii&coefficient=Cm_alpha")
    pg.wait("curvesDrawn", 1)
    assert pg.page.is_visible("#c-estimate")
    pg.page.click("#c-estimate")
    pg.wait("estimated", 1)
    status = pg.page.inner_text("#c-estimate-status")
    estimated = status.split(" at Mach")[0].removeprefix("committed: ").split(", ")
    assert status.startswith("committed: ") and "CY_beta" in estimated and "Cm_alpha" in estimated, status
    assert "propeller power included in CL, Cm, CL_alpha, Cm_alpha" in status, status
    pg.wait("curvesDrawn", 2)  # the curves drawn again with the estimate
    # a configuration without geometry is not offered the action
    pg.page.select_option("#c-configuration", "btt-missile")
    pg.wait("curvesDrawn", 3)
    assert not pg.page.is_visible("#c-estimate")
    pg.clean()
    pg.close()


def test_sources_and_coefficients_look_apart(live: str, browser: Any) -> None:
    """C_mq and C_mα̇ from two estimated sources: four lines, colour by coefficient, dash by kind (both dotted),
    marker by source, and legends in words."""
    for slug, name in (("ui-est-a", "Digital DATCOM"), ("ui-est-b", "Missile DATCOM (test)")):
        assert _post(f"{live}/api/v1/sources", json={"slug": slug, "kind": "estimated", "name": name}).status_code == 201
    pairs = (("Cm_q", -200.0), ("Cm_alphadot", -60.0))
    values = [{"configuration": "btt-missile", "source": slug, "coefficient": c, "mach": 0.8, "alpha_deg": a, "beta_deg": 0.0,
               "value": v * (1 + a / 20)} for slug in ("ui-est-a", "ui-est-b") for c, v in pairs for a in (0.0, 4.0, 8.0)]
    r = _post(f"{live}/api/v1/derivatives", json={"values": values})
    assert r.status_code in (200, 201), r.text
    pg = Page(browser, 1400, 900)
    pg.page.goto(f"{live}/?view=curves&configuration=btt-missile&coefficient=Cm_q&coefficient=Cm_alphadot&mach=0.8")
    pg.wait("curvesDrawn", 1)
    traces = pg.page.evaluate("document.getElementById('c-plot').data.filter(t => t.meta.source.startsWith('ui-est-'))"
                              ".map(t => ({name: t.name, src: t.meta.source, coef: t.meta.coefficient, colour: t.line.color, "
                              "dash: t.line.dash, symbol: t.marker.symbol}))")
    assert len(traces) == 4
    assert len({(t["colour"], t["dash"], t["symbol"]) for t in traces}) == 4  # four lines that look different
    by = {(t["coef"], t["src"]): t for t in traces}
    assert by["Cm_q", "ui-est-a"]["colour"] == by["Cm_q", "ui-est-b"]["colour"] != by["Cm_alphadot", "ui-est-a"]["colour"]
    assert by["Cm_q", "ui-est-a"]["symbol"] == by["Cm_alphadot", "ui-est-a"]["symbol"] != by["Cm_q", "ui-est-b"]["symbol"]
    assert {t["dash"] for t in traces} == {"dot"}  # the kind's dash
    assert by["Cm_q", "ui-est-a"]["name"] == "C_mq · Digital DATCOM (estimated)"
    assert by["Cm_alphadot", "ui-est-b"]["name"] == "C_mα̇ · Missile DATCOM (estimated)"
    from tests.helpers.browser import SEEN

    seen = pg.page.evaluate(SEEN, "c-plot")
    assert set(seen["y"].split(", ")) == {"C_mq [per rad]", "C_mα̇ [per rad]"} and seen["x"] == "α [deg]"
    assert seen["titleInside"] and seen["ytitleClear"]
    pg.clean()
    pg.close()
