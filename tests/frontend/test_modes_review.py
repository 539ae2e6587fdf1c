"""Review answers in a real browser (both engines): the Navion's C_mα sweep lists its neutral point at C_mα = 0 at the
dashboard's default 201 steps, and the verdicts read as sentences, never as code names like "t_double L3"."""

from __future__ import annotations

import re
from typing import Any

from tests.helpers.browser import NEEDS_BROWSER, Page

pytestmark = NEEDS_BROWSER

NAVION = "configuration=navion&mach=0.158&altitude=0&alpha=0.6&n=1&missing=allow&class=I&category=B"


def test_the_neutral_point_and_the_verdict_sentences(live: str, browser: Any) -> None:
    pg = Page(browser)
    pg.page.goto(f"{live}/?view=modes&{NAVION}&derivative=Cm_alpha&lo=-2&hi=0.5&steps=201")
    pg.wait("modesDrawn", 1)
    badges = pg.page.evaluate("[...document.querySelectorAll('#m-table .badge')].map(b => b.textContent)")
    assert any(re.fullmatch(r"Level 1: ζ 0\.\d+ ≥ 0\.04, 3\.2\.1\.2", b) for b in badges), badges  # the phugoid
    assert all(b.startswith(("Level ", "No level: ", "Passes: ", "Fails: ")) for b in badges), badges
    text = pg.page.inner_text("#m-table")
    assert "t_double" not in text and "cycles_to_half" not in text and not re.search(r"\bL3\b", text)
    pg.page.click("#m-locus")
    pg.wait("locusDrawn", 1)
    notes = pg.page.inner_text("#m-notes")
    assert "destabilising at Cm_alpha = " in notes and "No mode changes stability" not in notes, notes
    marks = pg.page.evaluate("document.getElementById('m-locus-plot').data.filter(t => t.name === 'neutral stability')"
                             ".map(t => t.customdata.map(c => c[0]))")
    (values,) = marks
    assert sum(abs(v) <= 1e-9 * 2.0 for v in values) == 1, values
    pg.shot("modes-review")
    pg.clean()
    pg.close()
