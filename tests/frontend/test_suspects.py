"""Suspect values in the dashboard: a per-degree C_nβ uploaded without a units line is named
above the modes table, with its source and reason, until a writer reviews it. Real browser, real server, each
backend (the ``live`` and ``browser`` fixtures of tests/frontend/conftest.py)."""

from __future__ import annotations

from typing import Any

import httpx

from tests.helpers.browser import NEEDS_BROWSER, Page
from tests.helpers.suspects import MEASURED, per_degree_csv

pytestmark = NEEDS_BROWSER
NAVION_VIEW = "/?view=modes&configuration=navion&mach=0.158&altitude=609.6&alpha=0.6&n=1"


def _run(pg: Page, base: str) -> Any:
    pg.page.goto(f"{base}{NAVION_VIEW}")
    pg.wait("modesDrawn", 1)
    return pg.page.locator("#m-warnings")


def _suspect_lines(box: Any) -> list[str]:
    """The lines of the warnings box about suspect values (it may also ask for the airplane's class)."""
    return [t for t in box.locator("li").all_inner_texts() if "suspect value" in t]


def test_the_suspect_value_is_shown_above_the_modes_table_until_reviewed(live: str, browser: Any) -> None:
    pg = Page(browser)
    assert _suspect_lines(_run(pg, live)) == []  # the seeded Navion alone: nothing suspect
    assert httpx.post(f"{live}/api/v1/sources", json=MEASURED).status_code == 201
    up = httpx.post(f"{live}/api/v1/ingest", files={"file": ("cn_beta.csv", per_degree_csv(), "text/csv")}, timeout=60)
    assert up.status_code == 201, up.text
    [flag] = up.json()["suspects"]

    box = _run(pg, live)
    assert box.is_visible()
    [text] = _suspect_lines(box)
    assert "suspect value used: Cn_beta" in text and MEASURED["slug"] in text and flag["reason"] in text
    assert pg.page.evaluate("document.getElementById('m-warnings').compareDocumentPosition("
                            "document.getElementById('m-table')) & Node.DOCUMENT_POSITION_FOLLOWING") > 0
    pg.shot("modes-suspect-value")

    assert httpx.post(f"{live}/api/v1/derivatives/suspects/{flag['id']}/review").status_code == 200
    assert _suspect_lines(_run(pg, live)) == []
    pg.clean()
    pg.close()
