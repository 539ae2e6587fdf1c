"""The compare view in a real browser (both engines): a first screen with data in every plot, each source with
its ±1σ band, the differences and the per-degree check in words, maps and carpets titled and labelled unclipped."""

from __future__ import annotations

import math
import time
from functools import partial
from typing import Any

import httpx
import pytest

from tests.helpers.browser import NEEDS_BROWSER, Page
from tests.helpers.browser import api_get as _api

pytestmark = NEEDS_BROWSER
_post = partial(httpx.post, timeout=60)  # writes on a loaded shared machine can pass httpx's 5 s default


def test_compare_view_overlays_sources_with_bands_differences_and_maps(live: str, browser: Any) -> None:
    """Two sources of the Seneca II's C_mα (the DATCOM estimate and a tunnel set with 1σ, stored per degree by
    mistake), then the compare view: each source with its band, the differences of /api/v1/compare with the
    flagged points marked, the per-degree suspicion in words, a carpet over Mach and maps over (α, β) and over
    the formation offsets."""

    ref = _api(live, "/api/v1/curves", configuration="seneca-ii", coefficient="Cm_alpha", mach=0.242)["series"][0]["points"]
    assert _post(f"{live}/api/v1/sources", json={"slug": "seneca-ui-tunnel", "kind": "measured",
                                                      "name": "Seneca II tunnel (test, per deg by mistake)"}).status_code == 201
    assert _post(f"{live}/api/v1/sources", json={"slug": "seneca-ui-cfd", "kind": "cfd",
                                                      "name": "Seneca II CFD (test)"}).status_code == 201
    values = [{"configuration": "seneca-ii", "source": "seneca-ui-tunnel", "coefficient": "Cm_alpha", "mach": 0.242,
               "alpha_deg": p["alpha_deg"], "beta_deg": 0.0, "value": p["value"] * 180 / math.pi, "uncertainty": 0.05}
              for p in ref[::2]]
    values += [{"configuration": "seneca-ii", "source": "seneca-ui-cfd", "coefficient": "Cm_alpha", "mach": 0.242,
                "alpha_deg": p["alpha_deg"], "beta_deg": 0.0, "value": p["value"] * 1.02, "uncertainty": 0.02} for p in ref]
    formation = [{"configuration": "saccon", "source": "seed001-saccon-fluent", "coefficient": "Cn_q", "mach": 0.147,
                  "alpha_deg": 0.0, "beta_deg": 0.0, "value": 0.01 * ox * oy, "offset_x": ox, "offset_y": oy, "offset_z": 0.0}
                 for ox in (2.0, 3.0, 4.0) for oy in (1.0, 1.5, 2.0)]
    r = _post(f"{live}/api/v1/derivatives", json={"values": values + formation, "on_conflict": "skip"})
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
                            "legend: g.layout.showlegend, traces: g.data.map(t => ({name: t.name || '', "
                            "src: (t.meta || {}).source || '', band: !!(t.meta || {}).band, x: t.x, y: t.y, "
                            "fill: t.fill || '', axis: t.yaxis || 'y'}))}; })()")
    names = [t["name"] for t in plot["traces"]]
    srcs = [t["src"] for t in plot["traces"]]
    assert "seneca-ui-cfd" in srcs and "seneca-ui-tunnel" in srcs
    assert "datcom-seneca-ii" not in srcs  # not selected in the link
    assert "C_mα · Seneca II CFD (CFD)" in names  # the legend's words: coefficient · source (kind)
    assert any(t["fill"] == "tonexty" and t["band"] and t["src"] == "seneca-ui-tunnel" and t["name"] == "Seneca II tunnel ±1σ"
               for t in plot["traces"])  # its band
    diff = next(t for t in plot["traces"] if t["name"] == f"{pair[1]} − {pair[0]}")
    assert diff["axis"] == "y2" and diff["y"] == [p["difference"] for p in cmp["points"]]
    flagged = next(t for t in plot["traces"] if t["name"] == "beyond the combined 1σ")
    assert len(flagged["x"]) == cmp["exceeding"] > 0
    assert "Seneca II" in plot["title"] and "C_mα" in plot["title"] and "Mach 0.242" in plot["title"] and plot["legend"]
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


def test_the_first_screen_shows_data_in_every_plot(live: str, browser: Any) -> None:
    """Opened with nothing in the link: a curve over α, a carpet over Mach and a map, each titled inside its plot,
    the y-axis titles clear of the tick labels."""
    from tests.helpers.browser import SEEN

    pg = Page(browser, 1400, 900)
    pg.page.goto(f"{live}/?view=compare")
    pg.wait("compareDrawn", 1)
    main = pg.page.evaluate(SEEN, "k-plot")
    ref = _api(live, "/api/v1/curves", configuration="btt-missile", coefficient="Cm_q", mach=0.8)["series"][0]["points"]
    assert pg.page.evaluate("document.getElementById('k-plot').data[0].x.length") == len(ref) >= 5
    assert "C_mq" in main["title"] and main["y"] == "C_mq [per rad]" and main["x"] == "α [deg]"
    assert main["legend"][0].startswith("C_mq · Digital DATCOM") and main["legend"][0].endswith("(estimated)")
    carpet = pg.page.evaluate(SEEN, "k-carpet-plot")
    assert len(carpet["legend"]) == 3 and all(n.startswith("Mach ") for n in carpet["legend"])
    heat = pg.page.evaluate(SEEN, "k-heat-plot")
    assert pg.page.evaluate("document.getElementById('k-heat-plot').data.length") == 1 and "no map" not in heat["title"]
    assert heat["x"] == "α [deg]" and heat["y"] == "Mach"
    for seen in (main, carpet, heat):
        assert seen["titleInside"] and seen["ytitleClear"], seen
    pg.clean()
    pg.close()
