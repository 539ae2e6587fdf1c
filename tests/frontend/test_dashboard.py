"""The dashboard in a real browser: Debian's Chromium driven by Playwright against the real app and seed data.

Each backend gets its own seeded database and a uvicorn server on 127.0.0.1; every request the page makes
is checked to stay on 127.0.0.1, console errors fail the test, and a screenshot of each view is saved in
``test-artifacts/`` (STABDB_TEST_ARTIFACTS overrides). Timings are printed, not asserted.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any
from urllib.parse import urlparse

import httpx
import pytest

from app.config import REPO_ROOT
from tests.helpers.api import wait_ready
from tests.helpers.db import PG_URL, create_pg_database, drop_pg_database
from tests.helpers.server import free_port, prepare_store

CHROMIUM = "/usr/bin/chromium"
ARTIFACTS = Path(os.environ.get("STABDB_TEST_ARTIFACTS", REPO_ROOT / "test-artifacts"))
# .ci/run installs chromium and sets STABDB_REQUIRE_BROWSER, so in CI a missing browser fails instead of skipping
pytestmark = pytest.mark.skipif(not Path(CHROMIUM).exists() and not os.environ.get("STABDB_REQUIRE_BROWSER"),
                                reason="Debian chromium is not installed (apt-get install chromium)")


@pytest.fixture(scope="module", params=["sqlite", "postgres"])
def live(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    """A seeded database on one backend and uvicorn serving it; yields the base URL."""
    if request.param == "postgres":
        if not PG_URL:
            pytest.skip("STABDB_TEST_POSTGRES_URL not set")
        url = create_pg_database("stabdb_ui")
    else:
        url = f"sqlite:///{tmp_path_factory.mktemp('ui') / 'ui.sqlite3'}"
    env = {**os.environ, "STABDB_DATABASE_URL": url, "STABDB_WRITE_AUTH": "open-local"}  # as `make run`
    prepare_store(url)
    port = free_port()
    proc = subprocess.Popen([sys.executable, "-m", "uvicorn", "app.main:create_app", "--factory", "--host", "127.0.0.1",
                             "--port", str(port), "--log-level", "warning"], env=env, cwd=REPO_ROOT)
    base = f"http://127.0.0.1:{port}"
    try:
        wait_ready(base, "/healthz")
        yield base
    finally:
        proc.terminate()
        proc.wait(10)
        if request.param == "postgres":
            drop_pg_database(url)


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM,
                              args=["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking"])
        yield b
        b.close()


class Page:
    """A page that records console errors and refuses (and records) any request leaving 127.0.0.1."""

    def __init__(self, browser: Any, width: int = 1280, height: int = 800) -> None:
        self.context = browser.new_context(viewport={"width": width, "height": height})
        self.page = self.context.new_page()
        self.errors: list[str] = []
        self.outside: list[str] = []
        self.page.on("console", lambda m: self.errors.append(m.text) if m.type == "error" else None)
        self.page.on("pageerror", lambda e: self.errors.append(str(e)))

        def route(r: Any) -> None:
            host = urlparse(r.request.url).hostname
            if host not in ("127.0.0.1", None) and not r.request.url.startswith(("data:", "blob:")):
                self.outside.append(r.request.url)
                r.abort()
            else:
                r.continue_()

        self.page.route("**/*", route)

    def wait(self, key: str, at_least: int, timeout: float = 15000) -> None:
        self.page.wait_for_function(f"Number(document.body.dataset.{key} || 0) >= {at_least}", timeout=timeout)

    def clean(self) -> None:
        assert not self.errors, self.errors
        assert not self.outside, self.outside

    def shot(self, name: str) -> None:
        ARTIFACTS.mkdir(parents=True, exist_ok=True)
        self.page.screenshot(path=str(ARTIFACTS / f"{name}.png"), full_page=True)

    def close(self) -> None:
        self.context.close()


def _api(base: str, path: str, **params: Any) -> Any:
    r = httpx.get(f"{base}{path}", params=params)
    assert r.status_code == 200, r.text
    return r.json()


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
    traces = pg.page.evaluate("document.getElementById('c-plot').data.map(t => ({n: t.x.length, name: t.name}))")
    ref = _api(live, "/api/v1/curves", configuration="seneca-ii", coefficient="Cm_alpha", mach=0.242)
    assert [t["n"] for t in traces] == [len(s["points"]) for s in ref["series"]] and all(t["n"] > 10 for t in traces)
    assert "datcom-seneca-ii" in traces[0]["name"]
    # the plot stands alone: title (configuration, coefficient, condition), legend even for one trace, units
    layout = pg.page.evaluate("(() => { const l = document.getElementById('c-plot').layout; return {title: l.title.text, "
                              "legend: l.showlegend, y: l.yaxis.title.text}; })()")
    assert "Seneca II" in layout["title"] and "Cm_alpha" in layout["title"] and "Mach 0.242" in layout["title"]
    assert layout["legend"] is True and layout["y"] == "Cm_alpha [per rad]"
    pg.page.select_option("#c-coefficient", ["CL"])  # an absolute coefficient has no angle unit
    pg.wait("curvesDrawn", 2)
    assert pg.page.evaluate("document.getElementById('c-plot').layout.yaxis.title.text") == "CL [–]"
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
    r = httpx.post(f"{live}/api/v1/derivatives", json={"values": values, "on_conflict": "skip"})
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
        assert (z == "—") == (m["eigenvalue"]["im"] == 0), (m["name"], z)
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
    nominal = next(t for t in traces if t["name"] == "nominal")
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


def test_ingest_view_shows_the_bad_cell(live: str, browser: Any) -> None:
    pg = Page(browser)
    pg.page.goto(f"{live}/?view=ingest")
    pg.page.wait_for_function("document.body.dataset.view === 'ingest'")
    bad = ("configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n"
           "saccon,seed001-saccon-fluent,Cm_q,0.2,3,0,-1.4\nsaccon,seed001-saccon-fluent,Cm_q,0.2,4,0,oops\n")
    pg.page.set_input_files("#i-file", files=[{"name": "bad.csv", "mimeType": "text/csv", "buffer": bad.encode()}])
    pg.page.click("#i-dry")
    pg.page.wait_for_function("document.querySelectorAll('#i-errors tbody tr').length > 0")
    cells = pg.page.locator("#i-errors tbody tr").first.locator("td").all_inner_texts()
    assert cells[:3] == ["3", "value", "oops"]
    assert pg.page.is_disabled("#i-commit")
    good = "configuration,source,coefficient,mach,alpha_deg,beta_deg,value\nsaccon,seed001-saccon-fluent,Cm_q,0.21,3,0,-1.4\n"
    pg.page.set_input_files("#i-file", files=[{"name": "good.csv", "mimeType": "text/csv", "buffer": good.encode()}])
    pg.page.click("#i-dry")
    pg.page.wait_for_function("!document.getElementById('i-commit').disabled")
    pg.page.click("#i-commit")
    pg.page.wait_for_function("[...document.querySelectorAll('#i-batches td')].some(td => td.textContent === 'good.csv')")
    pg.shot("ingest")
    row = pg.page.locator("#i-batches tbody tr", has_text="good.csv")
    asked: list[str] = []
    pg.page.once("dialog", lambda d: (asked.append(d.message), d.dismiss()))
    row.get_by_role("button", name="Roll back").click()  # first asked, and refused: nothing happens
    pg.page.wait_for_timeout(300)
    assert asked and "good.csv" in asked[0] and "rolled_back" not in row.inner_text()
    pg.page.once("dialog", lambda d: d.accept())
    row.get_by_role("button", name="Roll back").click()  # rollback from the batch list, confirmed
    pg.page.wait_for_function("[...document.querySelectorAll('#i-batches tr')].some(tr => tr.textContent.includes('good.csv')"
                              " && tr.textContent.includes('rolled_back'))")
    pg.errors = [e for e in pg.errors if "422" not in e]
    pg.clean()
    pg.close()


def test_datcom_import_in_the_browser_then_its_curve_beside_the_tunnel(live: str, browser: Any) -> None:
    ft = 0.3048
    cfg = {"slug": "navion-ui", "name": "Navion", "vehicle_kind": "aircraft", "s_ref": 184.0 * ft * ft,
           "b_ref": 33.4 * ft, "c_ref": 5.7 * ft}
    assert httpx.post(f"{live}/api/v1/configurations", json=cfg).status_code == 201
    assert httpx.post(f"{live}/api/v1/sources", json={"slug": "navion-ui-tunnel", "kind": "measured",
                                                      "name": "Navion tunnel (test)"}).status_code == 201
    csv = "configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n" + "".join(
        f"navion-ui,navion-ui-tunnel,Cm_q,0.158,{a},0,{-15.0 + a / 10}\n" for a in (0, 4, 8))
    assert httpx.post(f"{live}/api/v1/ingest", files={"file": ("t.csv", csv.encode())}).status_code == 201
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
    names = pg.page.evaluate("document.getElementById('c-plot').data.map(t => t.name)")
    assert any("navion-ui-datcom" in n for n in names) and any("navion-ui-tunnel" in n for n in names), names
    datcom_trace = pg.page.evaluate("document.getElementById('c-plot').data.find(t => t.name.includes('datcom')).y")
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
    assert httpx.post(f"{live}/api/v1/sources", json={"slug": "ex3-ui-tunnel", "kind": "measured",
                                                      "name": "ex3 tunnel (test)"}).status_code == 201
    assert httpx.post(f"{live}/api/v1/ingest", files={"file": ("t.csv", csv.encode())}).status_code == 201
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
    names = pg.page.evaluate("document.getElementById('c-plot').data.map(t => t.name)")
    assert any("ex3-ui-tunnel" in n for n in names) and any("(estimated)" in n for n in names), names
    est = pg.page.evaluate("document.getElementById('c-plot').data.find(t => t.name.includes('(estimated)')).x")
    assert est == [-4, -2, 0, 2, 4, 6, 8]
    pg.shot("curves-estimate")
    # the Seneca II's deck (kept with its DATCOM import) has propeller power: estimated without the longitudinal
    # statics power changes, and the view says why
    pg.page.goto(f"{live}/?view=curves&configuration=seneca-ii&coefficient=Cm_alpha")
    pg.wait("curvesDrawn", 1)
    assert pg.page.is_visible("#c-estimate")
    pg.page.click("#c-estimate")
    pg.wait("estimated", 1)
    status = pg.page.inner_text("#c-estimate-status")
    estimated = status.split(" at Mach")[0].removeprefix("committed: ").split(", ")
    assert status.startswith("committed: ") and "CY_beta" in estimated and "Cm_alpha" not in estimated, status
    assert "$PROPWR" in status and "propeller power effects (DATCOM 4.6) are not implemented" in status
    pg.wait("curvesDrawn", 2)  # the curves drawn again with the estimate
    # a configuration without geometry is not offered the action
    pg.page.select_option("#c-configuration", "btt-missile")
    pg.wait("curvesDrawn", 3)
    assert not pg.page.is_visible("#c-estimate")
    pg.clean()
    pg.close()


def test_phone_viewport_and_labels(live: str, browser: Any) -> None:
    pg = Page(browser, 390, 844)
    pg.page.goto(f"{live}/?view=curves&configuration=btt-missile&coefficient=Cm_q&mach=0.8")
    pg.wait("curvesDrawn", 1)
    assert pg.page.evaluate("document.documentElement.scrollWidth") <= 392
    top = pg.page.evaluate("document.getElementById('c-plot').getBoundingClientRect().top")
    assert top < 844 and top < pg.page.evaluate("document.getElementById('c-configuration').getBoundingClientRect().top")
    unlabelled = pg.page.evaluate("[...document.querySelectorAll('select, input, textarea')]"
                                  ".filter(c => c.type !== 'radio' && c.labels.length === 0).map(c => c.id)")
    assert unlabelled == []
    pg.page.keyboard.press("Tab")  # controls are reachable by keyboard
    assert pg.page.evaluate("document.activeElement.tagName") in ("BUTTON", "SELECT", "A", "INPUT")
    pg.shot("curves-phone")
    pg.page.click("#tab-modes")
    pg.wait("modesDrawn", 1)
    assert pg.page.evaluate("document.documentElement.scrollWidth") <= 392
    pg.shot("modes-phone")
    pg.clean()
    pg.close()


def test_reduce_view_draws_the_loop_and_stores(live: str, browser: Any) -> None:
    from tests.helpers.oscillation import run_csv

    pg = Page(browser)
    pg.page.goto(f"{live}/?view=reduce")
    pg.page.wait_for_function("document.getElementById('r-configuration').options.length > 0")
    # the source to store under defaults to one that holds values of the selected configuration (SACCON's)
    pg.page.wait_for_function("document.getElementById('r-source').value.startsWith('seed001-saccon')")
    pg.page.set_input_files("#r-file", files=[{"name": "pitch.csv", "mimeType": "text/csv", "buffer": run_csv("pitch", 0.0)}])
    pg.page.fill("#r-k", "0.06")
    pg.page.dispatch_event("#r-k", "change")
    assert "k=0.06" in pg.page.url  # the view's state lives in the URL
    pg.page.click("#r-preview")
    pg.wait("reduced", 1)
    names = pg.page.locator("#r-table tbody tr td:nth-child(3)").all_inner_texts()
    assert "Cm_q+Cm_alphadot" in names
    assert pg.page.evaluate("document.getElementById('r-plot').data.length") == 6  # Cm, Cl, Cn: measured and fit
    pg.page.select_option("#r-source", "seed001-saccon-fluent")
    pg.page.click("#r-store")
    pg.wait("reduced", 2)
    assert "Stored as batch" in pg.page.inner_text("#r-notes")
    pg.shot("reduce")
    pg.clean()
    pg.close()


def test_api_docs_page_works_offline(live: str, browser: Any) -> None:
    pg = Page(browser)
    pg.page.goto(f"{live}/docs")
    pg.page.wait_for_selector(".opblock-tag", timeout=15000)
    assert pg.page.locator(".opblock").count() > 20
    pg.shot("api-docs")
    pg.clean()
    pg.close()


def test_compare_view_overlays_sources_with_bands_differences_and_maps(live: str, browser: Any) -> None:
    """Two sources of the Seneca II's C_mα (the DATCOM estimate and a tunnel set with 1σ, stored per degree by
    mistake), then the compare view: each source with its band, the differences of /api/v1/compare with the
    flagged points marked, the per-degree suspicion in words, a carpet over Mach and maps over (α, β) and over
    the formation offsets."""
    import math

    ref = _api(live, "/api/v1/curves", configuration="seneca-ii", coefficient="Cm_alpha", mach=0.242)["series"][0]["points"]
    assert httpx.post(f"{live}/api/v1/sources", json={"slug": "seneca-ui-tunnel", "kind": "measured",
                                                      "name": "Seneca II tunnel (test, per deg by mistake)"}).status_code == 201
    assert httpx.post(f"{live}/api/v1/sources", json={"slug": "seneca-ui-cfd", "kind": "cfd",
                                                      "name": "Seneca II CFD (test)"}).status_code == 201
    values = [{"configuration": "seneca-ii", "source": "seneca-ui-tunnel", "coefficient": "Cm_alpha", "mach": 0.242,
               "alpha_deg": p["alpha_deg"], "beta_deg": 0.0, "value": p["value"] * 180 / math.pi, "uncertainty": 0.05}
              for p in ref[::2]]
    values += [{"configuration": "seneca-ii", "source": "seneca-ui-cfd", "coefficient": "Cm_alpha", "mach": 0.242,
                "alpha_deg": p["alpha_deg"], "beta_deg": 0.0, "value": p["value"] * 1.02, "uncertainty": 0.02} for p in ref]
    formation = [{"configuration": "saccon", "source": "seed001-saccon-fluent", "coefficient": "Cn_q", "mach": 0.147,
                  "alpha_deg": 0.0, "beta_deg": 0.0, "value": 0.01 * ox * oy, "offset_x": ox, "offset_y": oy, "offset_z": 0.0}
                 for ox in (2.0, 3.0, 4.0) for oy in (1.0, 1.5, 2.0)]
    r = httpx.post(f"{live}/api/v1/derivatives", json={"values": values + formation, "on_conflict": "skip"})
    assert r.status_code in (200, 201), r.text
    # the view lists sources in the store's order and takes the selected ones in that order (the first is the reference)
    order = [s["slug"] for s in _api(live, "/api/v1/index", configuration="seneca-ii", coefficient="Cm_alpha")["sources"]]
    pair = [s for s in order if s in ("seneca-ui-cfd", "seneca-ui-tunnel")]
    cmp = _api(live, "/api/v1/compare", configuration="seneca-ii", coefficient="Cm_alpha", mach=0.242, source=pair)
    pg = Page(browser)
    pg.page.goto(f"{live}/?view=compare&configuration=seneca-ii&coefficient=Cm_alpha&mach=0.242"
                 "&source=seneca-ui-tunnel&source=seneca-ui-cfd")
    pg.wait("compareDrawn", 1)
    first = int(pg.page.evaluate("document.body.dataset.compareMs"))
    plot = pg.page.evaluate("(() => { const g = document.getElementById('k-plot'); return {title: g.layout.title.text, "
                            "legend: g.layout.showlegend, traces: g.data.map(t => ({name: t.name || '', x: t.x, y: t.y, "
                            "fill: t.fill || '', axis: t.yaxis || 'y'}))}; })()")
    names = [t["name"] for t in plot["traces"]]
    assert any(n.startswith("seneca-ui-cfd") for n in names) and any(n.startswith("seneca-ui-tunnel") for n in names)
    assert not any(n.startswith("datcom-seneca-ii") for n in names)  # not selected in the link
    assert any(t["fill"] == "tonexty" and t["name"] == "seneca-ui-tunnel ±1σ" for t in plot["traces"])  # its band
    diff = next(t for t in plot["traces"] if t["name"] == f"{pair[1]} − {pair[0]}")
    assert diff["axis"] == "y2" and diff["y"] == [p["difference"] for p in cmp["points"]]
    flagged = next(t for t in plot["traces"] if t["name"] == "beyond the combined 1σ")
    assert len(flagged["x"]) == cmp["exceeding"] > 0
    assert "Seneca II" in plot["title"] and "Cm_alpha" in plot["title"] and "Mach 0.242" in plot["title"] and plot["legend"]
    words = pg.page.inner_text("#k-words")
    assert cmp["unit_suspect"] and "per degree" in words and f"{cmp['exceeding']} of" in words
    carpet = pg.page.evaluate("document.getElementById('k-carpet-plot').data.map(t => t.name)")
    assert carpet and all(n.startswith("Mach ") for n in carpet)
    pg.page.select_option("#k-sources", ["datcom-seneca-ii"])  # one source: said in words, no differences drawn
    pg.wait("compareDrawn", 2)
    assert "One source" in pg.page.inner_text("#k-words")
    # DATCOM printed one β: no (α, β) map is drawn from a single row, and the title says why
    assert pg.page.evaluate("document.getElementById('k-heat-plot').data.length") == 0
    assert "one β stored, no map" in pg.page.evaluate("document.getElementById('k-heat-plot').layout.title.text")
    pg.shot("compare")
    # the F-16's aileron derivative over α and β (NASA TP-1538 via the DAVE-ML model): a real (α, β) map
    pg.page.goto(f"{live}/?view=compare&configuration=f-16&coefficient=Cl_da&mach=0")
    pg.wait("compareDrawn", 1)
    heat = pg.page.evaluate("(() => { const t = document.getElementById('k-heat-plot')._fullData[0]; "
                            "return {type: t.type, x: t.x, y: t.y, z: t.z}; })()")
    rows = _api(live, "/api/v1/derivatives", configuration="f-16", coefficient="Cl_da", mach=0, limit=10000)["items"]
    assert heat["type"] == "heatmap" and len(heat["y"]) == len({r["beta_deg"] for r in rows}) >= 2
    some = rows[len(rows) // 2]
    assert heat["z"][heat["y"].index(some["beta_deg"])][heat["x"].index(some["alpha_deg"])] == some["value"]
    pg.shot("compare-f16-map")
    # the offsets map of a formation coefficient: one cell per stored (x, y) at the chosen α
    t1 = time.perf_counter()
    pg.page.goto(f"{live}/?view=compare&configuration=saccon&coefficient=Cn_q&mach=0.147&map=offsets&alpha=0")
    pg.wait("compareDrawn", 1)
    again = time.perf_counter() - t1
    z = pg.page.evaluate("document.getElementById('k-heat-plot').data[0].z")
    assert len(z) == 3 and all(len(row) == 3 for row in z) and z[2][2] == pytest.approx(0.01 * 4.0 * 2.0)
    assert "offsets" in pg.page.evaluate("document.getElementById('k-heat-plot').layout.title.text")
    pg.page.select_option("#k-carpet", "beta_deg")  # every control redraws
    pg.wait("compareDrawn", 2)
    assert pg.page.evaluate("document.getElementById('k-carpet-plot').data.every(t => t.name.startsWith('β '))")
    pg.shot("compare-offsets")
    pg.clean()
    pg.close()
    print(f"\ncompare view: drawn {first} ms after load (in the page), offsets map page {again * 1e3:.0f} ms")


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


def test_every_tab_link_and_toolbar_button(live: str, browser: Any) -> None:
    """The buttons no other test clicks: every view's tab, the toolbar's PNG (the figure it exports has its title
    and legend: checked on the figure, not on pixels), the CSV link, an export link and the API docs link."""
    pg = Page(browser)
    pg.page.goto(f"{live}/?view=curves&configuration=f-16&coefficient=Cm_q&mach=0")  # one source: one trace
    pg.wait("curvesDrawn", 1)
    for view in ("compare", "modes", "ingest", "reduce", "curves"):
        pg.page.click(f"#tab-{view}")
        pg.page.wait_for_function(f"document.body.dataset.view === '{view}'", timeout=15000)
        assert pg.page.locator(f"#view-{view}").is_visible() and f"view={view}" in pg.page.url
    pg.wait("compareDrawn", 1)
    fig = pg.page.evaluate("(() => { const g = document.getElementById('c-plot'); return {n: g.data.length, "
                           "title: g.layout.title.text, legend: g.layout.showlegend}; })()")
    assert fig["n"] == 1 and "F-16" in fig["title"] and "Cm_q" in fig["title"] and fig["legend"] is True  # titled, labelled
    buttons = pg.page.evaluate("[...document.querySelectorAll('#c-plot .modebar-btn')].map(b => b.dataset.title)")
    assert not any("Share" in b for b in buttons), buttons  # Plotly's upload to its cloud is not offered
    with pg.page.expect_download() as png:
        pg.page.locator("#c-plot [data-title='Download plot as a PNG']").click()
    assert png.value.suggested_filename.startswith("stabdb-") and png.value.suggested_filename.endswith(".png")
    assert Path(png.value.path()).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pg.page.expect_download() as csv:
        pg.page.click("#c-csv")
    assert Path(csv.value.path()).read_text().startswith("configuration,coefficient,source")
    with pg.page.expect_download() as dml:
        pg.page.locator("#c-exports a").first.click()
    assert "<DAVEfunc" in Path(dml.value.path()).read_text()
    for mode in ("formation", "symmetry", "sources"):  # the curves view's own radio buttons
        before = int(pg.page.evaluate("Number(document.body.dataset.curvesDrawn || 0)"))
        pg.page.check(f"input[name=c-view][value={mode}]")
        pg.wait("curvesDrawn", before + 1)
        assert f"mode={mode}" in pg.page.url
    pg.page.click("a.docs")
    pg.page.wait_for_selector(".opblock-tag", timeout=15000)
    pg.clean()
    pg.close()
