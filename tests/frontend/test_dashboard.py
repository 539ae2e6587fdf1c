"""The dashboard in a real browser: Debian's Chromium driven by Playwright against the real app and seed data.

Each backend gets its own seeded database and a uvicorn server on 127.0.0.1; every request the page makes
is checked to stay on 127.0.0.1, console errors fail the test, and a screenshot of each view is saved in
``test-artifacts/`` (STABDB_TEST_ARTIFACTS overrides). Timings are printed, not asserted.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from app.config import REPO_ROOT
from tests.helpers.browser import NEEDS_BROWSER, Page

pytestmark = NEEDS_BROWSER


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
    assert fig["n"] == 1 and "F-16" in fig["title"] and "C_mq" in fig["title"] and fig["legend"] is True  # titled, labelled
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


def test_the_screenshot_script_renders_every_view(live: str, browser: Any, tmp_path: Path,
                                                  request: pytest.FixtureRequest) -> None:
    """`make screenshots` (tests/helpers/screenshots.py): its shots render at 1400×900 without a page error (three
    of them here, a link alone, a click and an upload, to stay cheap), each view of the dashboard has one,
    docs/dashboard.md shows each PNG it makes, and the committed PNGs are its own."""
    import re
    import struct

    from tests.helpers.screenshots import OUT, SHOTS, render

    if request.node.callspec.params.get("live") == "postgres":
        pytest.skip("the pictures are of the SQLite store `make screenshots` seeds; every view is tested on both engines")
    some = tuple(s for s in SHOTS if s.name in ("curves", "modes-locus", "ingest"))
    written = render(live, browser, tmp_path, some)
    assert [p.name for p in written] == ["curves.png", "modes-locus.png", "ingest.png"]
    for p in written:
        head = p.read_bytes()[:24]
        assert head[:8] == b"\x89PNG\r\n\x1a\n" and struct.unpack(">II", head[16:24]) == (1400, 900)
    views = {s.query.split("view=")[1].split("&")[0] if "view=" in s.query else "curves" for s in SHOTS}
    assert views == set(re.findall(r'data-view="(\w+)"', (REPO_ROOT / "frontend/index.html").read_text(encoding="utf-8")))
    page = (REPO_ROOT / "docs/dashboard.md").read_text(encoding="utf-8")
    names = {f"{s.name}.png" for s in SHOTS}
    assert set(re.findall(r"\(screenshots/([\w-]+\.png)\)", page)) == names
    assert {p.name for p in OUT.glob("*.png")} == names
    assert all(p.stat().st_size < 400_000 for p in OUT.glob("*.png"))
    assert "python -m tests.helpers.screenshots" in (REPO_ROOT / "Makefile").read_text(encoding="utf-8")
