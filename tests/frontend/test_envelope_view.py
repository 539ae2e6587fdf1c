"""The Envelope view in a real browser (both engines): the map of one mode and criterion with its title, axis labels
with units and the colour legend, each cell coloured by the level the API gives there, and a click on a cell opening
the Modes view at that condition."""

from __future__ import annotations

from typing import Any

import httpx

from app.plot_style import MODE_WORDS
from tests.helpers.browser import NEEDS_BROWSER, Page

pytestmark = NEEDS_BROWSER

LEVELS = ["no verdict", "Level 1", "Level 2", "Level 3", "no level met"]
ENVELOPE = {"configuration": "navion", "altitude": 609.6, "criteria": {"vehicle_class": "I", "category": "B"}}


def test_the_map_and_a_click_to_the_modes(live: str, browser: Any) -> None:
    env = httpx.post(f"{live}/api/v1/analysis/envelope", json=ENVELOPE, timeout=60).json()
    pg = Page(browser)
    pg.page.goto(f"{live}/?view=envelope&configuration=navion&altitude=609.6&class=I&category=B"
                 "&map=MIL-F-8785C short_period zeta|short_period|zeta")
    pg.wait("envelopeDrawn", 1)
    plot = pg.page.evaluate("""(() => { const gd = document.getElementById('e-plot'); const t = gd.data[0];
        return {title: gd.layout.title.text, x: gd.layout.xaxis.title.text, y: gd.layout.yaxis.title.text,
                ticks: t.colorbar.ticktext, z: t.z, xs: t.x, ys: t.y,
                svg: [...gd.querySelectorAll('.gtitle, .xtitle, .ytitle, .colorbar text')].map(e => e.textContent)}; })()""")
    assert plot["title"] == (f"Envelope of {env['name']}: short period damping ratio ζ, 3.2.2.1.2 (Table IV), class I, "
                             "category B")
    assert (plot["x"], plot["y"]) == ("Mach", "α [deg]")
    assert plot["ticks"] == LEVELS
    drawn = " ".join(plot["svg"])
    assert all(name in drawn for name in LEVELS) and "α [deg]" in drawn and "Mach" in drawn  # rendered, not only set
    assert plot["xs"] == env["mach"] and plot["ys"] == env["alpha_deg"]
    for k, c in enumerate(env["conditions"]):  # the colour of each cell is the API's level there
        v = next((v for v in c["verdicts"] if v["criterion"] == "MIL-F-8785C short_period zeta"), None)
        assert plot["z"][k % len(env["alpha_deg"])][k // len(env["alpha_deg"])] == (
            0 if v is None else v["level"] or 4)
    pg.shot("envelope-view")

    target = next(c for c in env["conditions"] if c["analysed"] and c["alpha_deg"] == 4.0)
    j, i = env["mach"].index(target["mach"]), env["alpha_deg"].index(target["alpha_deg"])
    box = pg.page.evaluate("""(([j, i]) => { const gd = document.getElementById('e-plot'); const L = gd._fullLayout;
        const r = gd.querySelector('.nsewdrag').getBoundingClientRect();  // category axes: a cell's index
        return [r.left + L.xaxis.l2p(j), r.top + L.yaxis.l2p(i)]; })""", [j, i])
    pg.page.mouse.move(box[0], box[1])
    pg.page.mouse.click(box[0], box[1])
    pg.page.wait_for_url("**view=modes**")
    pg.wait("modesDrawn", 1)
    assert pg.page.input_value("#m-mach") == "0.158" and float(pg.page.input_value("#m-alpha")) == 4.0
    assert float(pg.page.input_value("#m-altitude")) == 609.6 and pg.page.input_value("#m-class") == "I"
    shown = pg.page.evaluate("[...document.querySelectorAll('#m-table tbody tr td:first-child')].map(td => td.textContent)")
    words = [MODE_WORDS.get(m["name"], m["name"]) for m in target["modes"]]  # the table names modes in words
    assert len(shown) == len(words) and all(s.lstrip("⚠ ").startswith(w) for s, w in zip(shown, words, strict=True))
    pg.clean()
    pg.close()
