"""Names a writer could plant markup in, on every view of the dashboard and in the HTML report, in a real browser
on both engines: a configuration renamed to hostile markup, a source and upload file names likewise.
Plotly reads labels as a subset of HTML, so each plot is checked for what that markup would create in its SVG
(`a` elements, bold tspans, images), the literal text must be visible, no dialog may open (the `onerror` of the
name's <img>) and no request may leave 127.0.0.1 (the name's link)."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import httpx
import pytest

from tests.helpers.browser import NEEDS_BROWSER, Page, live_server
from tests.helpers.oscillation import run_csv

pytestmark = NEEDS_BROWSER

HOSTILE = '<b>Bold</b> <a href="https://example.invalid/x">link</a> <img src=x onerror=alert(1)> 50%{x} &amp;'
FILE = '<b>run</b><img src=x onerror=alert(2)>.csv'
SOURCE = "hostile-src"

# per plot div: its SVG's links, bold spans and images, and its text (hover labels included when shown)
MARKUP = """(ids) => ids.map((id) => {
  const g = document.getElementById(id);
  const spans = [...g.querySelectorAll("svg tspan, svg text")];
  return { id, drawn: g.querySelectorAll("svg").length > 0, links: g.querySelectorAll("svg a").length,
    bold: spans.filter((t) => /bold|700/.test(t.getAttribute("style") || "") || t.getAttribute("font-weight")).length,
    images: g.querySelectorAll("img, svg image").length,
    text: [...g.querySelectorAll("svg")].map((s) => s.textContent).join(" ") };
})"""


@pytest.fixture(scope="module", params=["sqlite", "postgres"])
def live(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    """The seeded store with two configurations renamed to HOSTILE, and a source named with it (the plots show
    its slug) holding Cm_q of the first."""
    for base in live_server(request.param, tmp_path_factory):
        for slug, suffix in (("btt-missile", ""), ("saccon", " SACCON")):
            r = httpx.patch(f"{base}/api/v1/configurations/{slug}", json={"name": HOSTILE + suffix})
            assert r.status_code == 200, r.text
        r = httpx.post(f"{base}/api/v1/sources", json={"slug": SOURCE, "kind": "cfd", "name": HOSTILE, "facility": HOSTILE})
        assert r.status_code == 201, r.text
        values = [{"configuration": "btt-missile", "source": SOURCE, "coefficient": "Cm_q", "mach": 0.8, "alpha_deg": a,
                   "beta_deg": 0.0, "value": -30.0 - a} for a in (0.0, 5.0, 10.0)]
        r = httpx.post(f"{base}/api/v1/derivatives", json={"values": values})
        assert r.status_code in (200, 201), r.text
        yield base


class Watched(Page):
    """A Page that also records every dialog (and dismisses it)."""

    def __init__(self, browser: Any) -> None:
        super().__init__(browser)
        self.dialogs: list[str] = []
        self.page.on("dialog", lambda d: (self.dialogs.append(d.message), d.dismiss()))

    def no_markup(self, *ids: str) -> list[dict[str, Any]]:
        """Every plot drawn and none with markup from a name in it; their states."""
        got: list[dict[str, Any]] = self.page.evaluate(MARKUP, list(ids))
        for g in got:
            assert g["drawn"] and g["links"] == 0 and g["bold"] == 0 and g["images"] == 0, g
        return got

    def hover(self, plot: str, curve: int) -> str:
        """Hover the first point of one trace; the hover label's text (a hover label is SVG text too)."""
        self.page.evaluate("([id, c]) => Plotly.Fx.hover(document.getElementById(id), [{ curveNumber: c, pointNumber: 0 }])",
                           [plot, curve])
        self.page.wait_for_function(f"document.querySelector('#{plot} .hoverlayer').textContent.length > 0")
        return str(self.page.evaluate(f"document.querySelector('#{plot} .hoverlayer').textContent"))

    def done(self) -> None:
        assert not self.dialogs, self.dialogs
        self.clean()
        self.close()


def _trace(pg: Page, plot: str, needle: str) -> int:
    names: list[str] = pg.page.evaluate(f"document.getElementById('{plot}').data"
                                        ".map((t) => `${t.name || ''} ${(t.meta || {}).source || ''}`)")
    return next(i for i, n in enumerate(names) if needle in n)


def test_curves_view_draws_hostile_names_as_text(live: str, browser: Any) -> None:
    pg = Watched(browser)
    pg.page.goto(f"{live}/?view=curves&configuration=btt-missile&coefficient=Cm_q&mach=0.8")
    pg.wait("curvesDrawn", 1)
    (plot,) = pg.no_markup("c-plot")
    assert HOSTILE in plot["text"]  # the title, as typed
    hover = pg.hover("c-plot", _trace(pg, "c-plot", SOURCE))
    assert SOURCE in hover and "alpha_deg 0" in hover  # the source (a slug) and the point in the hover label
    pg.no_markup("c-plot")
    assert pg.page.locator("#c-configuration option:checked").inner_text() == HOSTILE
    pg.done()


def test_compare_view_draws_hostile_names_as_text(live: str, browser: Any) -> None:
    index = httpx.get(f"{live}/api/v1/index", params={"configuration": "btt-missile", "coefficient": "Cm_q"}).json()
    other = next(s["slug"] for s in index["sources"] if s["slug"] != SOURCE)
    pg = Watched(browser)
    pg.page.goto(f"{live}/?view=compare&configuration=btt-missile&coefficient=Cm_q&mach=0.8&source={other}&source={SOURCE}")
    pg.wait("compareDrawn", 1)
    plot, *_ = pg.no_markup("k-plot", "k-carpet-plot", "k-heat-plot")
    assert HOSTILE in plot["text"]
    assert SOURCE in pg.hover("k-plot", _trace(pg, "k-plot", SOURCE))
    pg.no_markup("k-plot")
    pg.done()


def test_modes_and_locus_views_with_a_hostile_configuration_name(live: str, browser: Any) -> None:
    pg = Watched(browser)
    pg.page.goto(f"{live}/?view=modes&configuration=btt-missile&mach=0.8&altitude=3048&alpha=1.5&n=1")
    pg.wait("modesDrawn", 1)
    assert pg.page.locator("#m-configuration option:checked").inner_text() == HOSTILE
    pg.page.fill("#m-steps", "200")
    pg.page.click("#m-locus")
    pg.wait("locusDrawn", 1)
    pg.page.click("#m-response")
    pg.page.wait_for_function("document.querySelector('#m-response-plot svg') !== null")
    locus, *_ = pg.no_markup("m-locus-plot", "m-damping-plot", "m-response-plot")
    assert "Root locus" in locus["text"]
    pg.done()


def test_reduce_view_draws_a_hostile_file_name_as_text(live: str, browser: Any) -> None:
    pg = Watched(browser)
    pg.page.goto(f"{live}/?view=reduce&configuration=saccon")
    pg.page.wait_for_function("document.getElementById('r-configuration').options.length > 0")
    assert pg.page.locator("#r-configuration option:checked").inner_text() == HOSTILE + " SACCON"
    pg.page.set_input_files("#r-file", files=[{"name": FILE, "mimeType": "text/csv", "buffer": run_csv("pitch", 0.0)}])
    pg.page.click("#r-preview")
    pg.wait("reduced", 1)
    (plot,) = pg.no_markup("r-plot")
    assert FILE in plot["text"]
    assert FILE in pg.page.locator("#r-table tbody").inner_text()
    pg.done()


def test_ingest_view_shows_a_hostile_file_name_as_text(live: str, browser: Any) -> None:
    pg = Watched(browser)
    pg.page.goto(f"{live}/?view=ingest")
    pg.page.wait_for_function("document.body.dataset.view === 'ingest'")
    csv = f"configuration,source,coefficient,mach,alpha_deg,beta_deg,value\nbtt-missile,{SOURCE},Cm_q,0.9,0,0,-31\n"
    pg.page.set_input_files("#i-file", files=[{"name": FILE, "mimeType": "text/csv", "buffer": csv.encode()}])
    pg.page.click("#i-dry")
    pg.page.wait_for_function("!document.getElementById('i-commit').disabled")
    assert FILE in pg.page.inner_text("#i-status")
    pg.page.click("#i-commit")
    pg.page.wait_for_function(f"[...document.querySelectorAll('#i-batches td')].some(td => td.textContent === {FILE!r})")
    made = pg.page.evaluate("document.querySelectorAll('#ingest b, #ingest img, main img, #i-batches a, #i-status a').length"
                            " + document.querySelectorAll('img').length")
    assert made == 0
    pg.done()


def test_html_report_draws_no_markup(live: str, browser: Any) -> None:
    """The standalone report (plotly.js inlined) of the renamed configuration, opened in the browser."""
    body = {"stored": {"configuration": "btt-missile", "condition": {"mach": 0.8, "altitude": 3048},
                       "motion": {"alpha_deg": 1.5, "load_factor": 1}}, "derivative": "Cm_q", "steps": 101}
    r = httpx.post(f"{live}/api/v1/analysis/report", json=body, timeout=60)
    assert r.status_code == 200, r.text
    pg = Watched(browser)
    pg.page.goto(f"{live}/healthz")  # an origin on 127.0.0.1 for the page, then the report's own HTML
    pg.page.set_content(r.text)
    pg.page.wait_for_function("document.querySelector('.js-plotly-plot svg') !== null")
    plot_id = pg.page.evaluate("document.querySelector('.js-plotly-plot').id")
    (plot,) = pg.no_markup(plot_id)
    assert "Root locus: Cm_q" in plot["text"] and HOSTILE in plot["text"]  # the figure's title, as typed
    assert HOSTILE in pg.page.inner_text("h1") and HOSTILE in pg.page.title()
    assert pg.page.evaluate("document.querySelectorAll('h1 *, table a, table b, table img, p a, p b, img').length") == 0
    pg.done()
