"""The browser tests' shared machinery: a seeded database on one backend with uvicorn serving it, Debian's Chromium
through Playwright, and a page that fails on console errors and refuses requests leaving 127.0.0.1."""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any
from urllib.parse import urlparse

import pytest

from app.config import REPO_ROOT
from tests.helpers.api import wait_ready
from tests.helpers.db import PG_URL, create_pg_database, drop_pg_database
from tests.helpers.server import free_port, prepare_store, server_environ, stop_process

CHROMIUM = "/usr/bin/chromium"
ARTIFACTS = Path(os.environ.get("STABDB_TEST_ARTIFACTS", REPO_ROOT / "test-artifacts"))
# .ci/run installs chromium and sets STABDB_REQUIRE_BROWSER, so in CI a missing browser fails instead of skipping
NEEDS_BROWSER = pytest.mark.skipif(not Path(CHROMIUM).exists() and not os.environ.get("STABDB_REQUIRE_BROWSER"),
                                   reason="Debian chromium is not installed (apt-get install chromium)")


def live_server(backend: str, tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    """A seeded database on one backend and uvicorn serving it; yields the base URL."""
    if backend == "postgres":
        if not PG_URL:
            pytest.skip("STABDB_TEST_POSTGRES_URL not set")
        url = create_pg_database("stabdb_ui")
    else:
        url = f"sqlite:///{tmp_path_factory.mktemp('ui') / 'ui.sqlite3'}"
    env = {**server_environ(), "STABDB_DATABASE_URL": url, "STABDB_WRITE_AUTH": "open-local"}  # as `make run`
    prepare_store(url)
    port = free_port()
    proc = subprocess.Popen([sys.executable, "-m", "uvicorn", "app.main:create_app", "--factory", "--host", "127.0.0.1",
                             "--port", str(port), "--log-level", "warning"], env=env, cwd=REPO_ROOT)
    base = f"http://127.0.0.1:{port}"
    try:
        wait_ready(base, "/healthz")
        yield base
    finally:
        stop_process(proc)
        if backend == "postgres":
            drop_pg_database(url)


def api_get(base: str, path: str, **params: Any) -> Any:
    """A GET the page would make, answered 200; its JSON (what a view's plot is checked against)."""
    import httpx

    r = httpx.get(f"{base}{path}", params=params, timeout=60)  # a shared machine's first request can be slow
    assert r.status_code == 200, r.text
    return r.json()


def launch_browser() -> Iterator[Any]:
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


# What a person sees of one plot: its title and axis titles, legend entries, whether the legend scrolls, and whether
# the title or an axis title is cut by the plot's edge or lies over the tick labels.
SEEN = """(id) => {
  const g = document.getElementById(id);
  const L = g._fullLayout;
  const box = g.getBoundingClientRect();
  const rect = (el) => (el ? el.getBoundingClientRect() : null);
  const inside = (r) => !r || (r.left >= box.left - 1 && r.right <= box.right + 1 && r.top >= box.top - 1);
  const title = rect(g.querySelector('.gtitle'));
  const ytitle = rect(g.querySelector('.ytitle'));
  const yticks = [...g.querySelectorAll('.yaxislayer-above .ytick text')].map(rect);
  const sb = g.querySelector('.legend .scrollbar');
  return { title: L.title.text || '', x: (L.xaxis.title || {}).text || '', y: (L.yaxis.title || {}).text || '',
    legend: g.data.filter((t) => t.showlegend !== false && t.name).map((t) => t.name),
    legendScrolls: !!sb && sb.getBBox().height > 0, titleInside: inside(title),
    ytitleClear: !ytitle || yticks.every((t) => t.left >= ytitle.right - 1) };
}"""
