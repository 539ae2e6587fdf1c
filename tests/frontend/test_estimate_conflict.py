"""The dashboard's Estimate actions when an estimate is already stored there (a real browser, both engines): the
conflict is not a failure; the view offers to replace the stored values or to store the estimate as a new source,
and either choice is then stored (docs/dashboard.md, Ingest and Curves); the Compare view then draws the
differences of two estimated sources of the one configuration."""

from __future__ import annotations

from functools import partial
from typing import Any

import httpx

from tests.helpers.browser import NEEDS_BROWSER, Page
from tests.helpers.browser import api_get as _api
from tests.helpers.decks import ex3

pytestmark = NEEDS_BROWSER
_post = partial(httpx.post, timeout=60)


def _check(pg: Page, deck: str, checks: int) -> None:
    pg.page.set_input_files("#i-file", files=[{"name": "ex3.dcm", "mimeType": "text/plain", "buffer": deck.encode()}])
    pg.page.click("#i-dry")
    pg.wait("ingestChecked", checks)


def test_an_estimate_stored_again_offers_replace_or_a_new_source(live: str, browser: Any) -> None:
    pg = Page(browser)
    pg.page.goto(f"{live}/?view=ingest")
    pg.page.wait_for_function("document.body.dataset.view === 'ingest'")
    pg.page.select_option("#i-format", "estimate")
    pg.page.fill("#i-configuration", "ex3-cf")
    pg.page.fill("#i-source", "ex3-cf-est")
    _check(pg, ex3(), 1)
    pg.page.click("#i-commit")
    pg.wait("ingestChecked", 2)
    assert "committed" in pg.page.inner_text("#i-status")
    # the same deck written otherwise (another file, the same values): every value is already stored there
    again = ex3(("RNNUB(1)=4.26E6", "RNNUB(1)=4.260E6"))
    _check(pg, again, 3)
    status = pg.page.inner_text("#i-status")
    # every value of the first estimate: its 14 derivatives, C_D, C_Dα, C_L and C_m at ex3's four α of the linear range
    assert "already stored as ex3-cf-est" in status and "72 values would be overwritten" in status, status
    assert pg.page.is_disabled("#i-commit")
    assert pg.page.input_value("#i-estimate-new-slug") == "ex3-cf-est-2"
    pg.errors = [e for e in pg.errors if "422" not in e]  # the conflict's answer, shown as a choice
    pg.page.click("#i-estimate-new-source")
    pg.wait("ingestChecked", 4)
    assert pg.page.input_value("#i-source") == "ex3-cf-est-2" and "dry_run" in pg.page.inner_text("#i-status")
    pg.page.click("#i-commit")
    pg.wait("ingestChecked", 5)
    assert "committed" in pg.page.inner_text("#i-status")
    # and replace: the stored source's values written again by this file
    pg.page.fill("#i-source", "ex3-cf-est")
    pg.page.click("#i-dry")
    pg.wait("ingestChecked", 6)
    pg.errors = [e for e in pg.errors if "422" not in e]
    pg.page.click("#i-estimate-replace")
    pg.wait("ingestChecked", 7)
    assert pg.page.input_value("#i-conflict") == "replace" and "dry_run" in pg.page.inner_text("#i-status")
    pg.page.click("#i-commit")
    pg.wait("ingestChecked", 8)
    assert "committed" in pg.page.inner_text("#i-status")
    index = _api(live, "/api/v1/index", configuration="ex3-cf", coefficient="CL_alpha")
    assert {"ex3-cf-est", "ex3-cf-est-2"} <= {s["slug"] for s in index["sources"]}

    # the Curves view's Estimate, where its source already holds a value at the same Mach and α
    version = _api(live, "/api/v1/configurations/ex3-cf")["geometry_version"]
    slug = f"estimate-ex3-cf-geometry-v{version}"
    assert _post(f"{live}/api/v1/sources", json={"slug": slug, "kind": "estimated", "name": "an earlier estimate"}
                 ).status_code == 201
    r = _post(f"{live}/api/v1/derivatives", json={"values": [{
        "configuration": "ex3-cf", "source": slug, "coefficient": "CL_alpha", "mach": 0.6, "alpha_deg": 0.0,
        "beta_deg": 0.0, "value": 1.0}]})
    assert r.status_code == 201, r.text
    pg.page.goto(f"{live}/?view=curves&configuration=ex3-cf&coefficient=CL_alpha&mach=0.6")
    pg.wait("curvesDrawn", 1)
    pg.page.click("#c-estimate")
    pg.wait("estimated", 1)
    status = pg.page.inner_text("#c-estimate-status")
    assert f"already stored as {slug}: 1 value would be overwritten" in status, status
    pg.errors = [e for e in pg.errors if "422" not in e]
    pg.page.click("#c-estimate-replace")
    pg.wait("estimated", 2)
    assert pg.page.inner_text("#c-estimate-status").startswith("committed: ")
    (series,) = [s for s in _api(live, "/api/v1/curves", configuration="ex3-cf", coefficient="CL_alpha", mach=0.6,
                                 source=slug)["series"]]
    assert next(p["value"] for p in series["points"] if p["alpha_deg"] == 0.0) != 1.0  # replaced by the estimate
    # the Compare view takes two estimated sources of the one configuration and draws their differences
    pg.page.goto(f"{live}/?view=compare&configuration=ex3-cf&coefficient=CL_alpha&mach=0.6&source=ex3-cf-est"
                 f"&source={slug}")
    pg.wait("compareDrawn", 1)
    # the differences are the last selected source minus the first, in the list's order (the view says which)
    order = pg.page.evaluate("[...document.getElementById('k-sources').selectedOptions].map(o => o.value)")
    assert sorted(order) == sorted(["ex3-cf-est", slug])
    cmp = _api(live, "/api/v1/compare", configuration="ex3-cf", coefficient="CL_alpha", mach=0.6, source=order)
    assert any(p["difference"] != 0.0 for p in cmp["points"])  # the two estimates differ (the deck has RNNUB)
    traces = pg.page.evaluate("document.getElementById('k-plot').data.map(t => ({src: (t.meta || {}).source || '', "
                              "diff: !!(t.meta || {}).difference, x: t.x, y: t.y}))")
    assert {"ex3-cf-est", slug} <= {t["src"] for t in traces}
    (diff,) = [t for t in traces if t["diff"]]
    assert diff["x"] == [p["x"] for p in cmp["points"]] == [-2.0, 0.0, 2.0, 4.0]
    assert diff["y"] == [p["difference"] for p in cmp["points"]]
    assert "largest |difference|" in pg.page.inner_text("#k-words")
    pg.clean()
    pg.close()
