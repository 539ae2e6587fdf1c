"""`make screenshots`: every view of the seeded store, rendered by headless Chromium at 1400×900 into
docs/screenshots/ (docs/dashboard.md shows each with a sentence). Run as
``python -m tests.helpers.screenshots [DIR [NAME ...]]`` (only the named shots); it starts its own seeded SQLite
store and server on a free loopback port and leaves nothing running."""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from app.config import REPO_ROOT
from tests.helpers.api import wait_ready
from tests.helpers.server import free_port, prepare_store, stop_process

CHROMIUM = "/usr/bin/chromium"
WIDTH, HEIGHT = 1400, 900
OUT = REPO_ROOT / "docs" / "screenshots"
DRAWN = "Number(document.body.dataset.{} || 0) >= 1"
VIEW = "document.body.dataset.view === '{}'"


def _wait(key: str, at_least: int = 1) -> Callable[[Any], None]:
    return lambda page: page.wait_for_function(f"Number(document.body.dataset.{key} || 0) >= {at_least}", timeout=30000)


def _click(selector: str, key: str) -> Callable[[Any], None]:
    def act(page: Any) -> None:
        before = int(page.evaluate(f"Number(document.body.dataset.{key} || 0)"))
        page.click(selector)
        _wait(key, before + 1)(page)
    return act


def _upload(selector: str, name: str, data: bytes) -> Callable[[Any], None]:
    return lambda page: page.set_input_files(selector, files=[{"name": name, "mimeType": "text/csv", "buffer": data}])


def _bad_csv() -> bytes:
    return (b"configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n"
            b"saccon,seed001-saccon-fluent,Cm_q,0.2,3,0,-1.4\nsaccon,seed001-saccon-fluent,Cm_q,0.2,4,0,oops\n"
            b"saccon,seed001-saccon-fluent,Cm_q,abc,5,0,-1.2\n")


def _pitch_run() -> bytes:
    from tests.helpers.oscillation import run_csv

    return run_csv("pitch", 0.0)


@dataclass(frozen=True)
class Shot:
    """One view as a person opens it: the link, what they then do, and the PNG's name."""

    name: str
    query: str
    ready: str  # a JavaScript condition true once the view is drawn
    steps: tuple[Callable[[Any], None], ...] = field(default_factory=tuple)
    look_at: str = ""  # scrolled to the top of the window before the shot (else the page's top)


SHOTS = (
    Shot("curves", "", DRAWN.format("curvesDrawn")),
    Shot("curves-sources", "view=curves&configuration=btt-missile&coefficient=Cm_alpha&coefficient=Cm_q&mach=0.8",
         DRAWN.format("curvesDrawn")),
    Shot("compare", "view=compare", DRAWN.format("compareDrawn")),
    Shot("modes", "view=modes", DRAWN.format("modesDrawn")),
    Shot("modes-locus", "view=modes&configuration=navion&mach=0.158&altitude=609.6&alpha=0.6&class=I&missing=allow",
         DRAWN.format("modesDrawn"), (_click("#m-locus", "locusDrawn"),), "#m-locus-plot"),
    Shot("modes-response", "view=modes&configuration=btt-missile&mach=0.8&altitude=3048&alpha=1.5",
         DRAWN.format("modesDrawn"), (_click("#m-locus", "locusDrawn"), _click("#m-response", "responseDrawn")),
         "#m-damping-plot"),
    Shot("envelope", "view=envelope&configuration=navion&missing=allow&class=I&category=B", VIEW.format("envelope"),
         (_click("#e-run", "envelopeDrawn"),)),
    Shot("ingest", "view=ingest", VIEW.format("ingest"),
         (_upload("#i-file", "bad.csv", _bad_csv()), _click("#i-dry", "ingestChecked"))),
    Shot("reduce", "view=reduce", VIEW.format("reduce"),
         (_upload("#r-file", "pitch.csv", _pitch_run()), _click("#r-preview", "reduced"))),
)


@contextmanager
def seeded_server() -> Iterator[str]:
    """A seeded SQLite store in a temporary directory and uvicorn serving it; yields the base URL."""
    with tempfile.TemporaryDirectory(prefix="stabdb-shots-") as tmp:
        url = f"sqlite:///{Path(tmp) / 'shots.sqlite3'}"
        prepare_store(url)
        env = {**os.environ, "STABDB_DATABASE_URL": url, "STABDB_WRITE_AUTH": "open-local",
               "PYTHONPATH": str(REPO_ROOT)}
        port = free_port()
        proc = subprocess.Popen([sys.executable, "-m", "uvicorn", "app.main:create_app", "--factory", "--host", "127.0.0.1",
                                 "--port", str(port), "--log-level", "warning"], env=env, cwd=REPO_ROOT)
        try:
            base = f"http://127.0.0.1:{port}"
            wait_ready(base, "/healthz")
            yield base
        finally:
            stop_process(proc)


def render(base: str, browser: Any, out: Path, shots: tuple[Shot, ...] = SHOTS) -> list[Path]:
    """Each shot in a fresh browser context at 1400×900; the PNGs written (the visible window, not the full page)."""
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for shot in shots:
        context = browser.new_context(viewport={"width": WIDTH, "height": HEIGHT})
        page = context.new_page()
        errors: list[str] = []
        page.on("pageerror", lambda e, errors=errors: errors.append(str(e)))
        page.goto(f"{base}/?{shot.query}")
        page.wait_for_function(shot.ready, timeout=30000)
        for step in shot.steps:
            step(page)
        page.evaluate("(sel) => sel ? document.querySelector(sel).scrollIntoView() : window.scrollTo(0, 0)", shot.look_at)
        page.wait_for_timeout(300)  # Plotly's transitions settle
        path = out / f"{shot.name}.png"
        page.screenshot(path=str(path))
        context.close()
        if errors:
            raise RuntimeError(f"{shot.name}: {errors}")
        written.append(path)
    return written


def main(argv: list[str]) -> int:
    from playwright.sync_api import sync_playwright

    out = Path(argv[0]) if argv else OUT
    shots = tuple(s for s in SHOTS if s.name in argv[1:]) or SHOTS
    with seeded_server() as base, sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=["--headless", "--no-sandbox", "--disable-gpu"])
        try:
            for path in render(base, browser, out, shots):
                shown = path.relative_to(REPO_ROOT) if path.is_relative_to(REPO_ROOT) else path
                print(f"{shown}: {path.stat().st_size // 1024} KB")
        finally:
            browser.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
