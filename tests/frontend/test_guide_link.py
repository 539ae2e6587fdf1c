"""The dashboard's header links the tutorial (docs/tutorial.md, served at /guide/), beside the API docs."""

from __future__ import annotations

from typing import Any

from tests.helpers.browser import NEEDS_BROWSER, Page

pytestmark = NEEDS_BROWSER


def test_the_header_opens_the_tutorial(live: str, browser: Any) -> None:
    pg = Page(browser)
    pg.page.goto(f"{live}/")
    link = pg.page.locator("#guide-link")
    assert link.inner_text() == "Tutorial"
    link.click()
    pg.page.wait_for_url("**/guide/tutorial.md")
    assert "stabdb ingest tunnel.csv" in pg.page.inner_text("body")
    pg.clean()
    pg.close()
