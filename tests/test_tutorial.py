"""docs/tutorial.md, run: every `sh` block's commands in order, in a scratch folder, against a seeded store served by
a real `stabdb serve` (the CLI on its database, curl on its URL), on both engines. A command marked ``# exits N``
must exit N, every other one 0; what the tutorial says a command prints is checked where it matters."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from app.config import REPO_ROOT
from tests.helpers.db import PG_URL
from tests.helpers.server import serve

TUTORIAL = REPO_ROOT / "docs/tutorial.md"
# what a command's output must say (the tutorial's own words about it)
SAYS = {
    "stabdb curve navion CMA": "Cm_alpha",
    "stabdb ingest tunnel.csv --dry-run": "not a number",
    "stabdb ingest tunnel.csv\n": "1 suspect series",
    "stabdb suspects list": "Cn_beta",
    "curl -s \"$STABDB/api/v1/compare": "tunnel-2026",
    "stabdb curve navion Cn_beta --mach 0.16": "stores mach 0.158",
    "stabdb modes": "3.3.1.1 (Table VI)",
    "stabdb locus": "at Cm_alpha = 0",
}


def commands(text: str) -> list[str]:
    """The tutorial's shell commands in order: each line of an ``sh`` block, a heredoc with its body."""
    out: list[str] = []
    for block in re.findall(r"```sh\n(.*?)```", text, re.S):
        lines = block.splitlines()
        i = 0
        while i < len(lines):
            line = lines[i]
            i += 1
            if not line.strip():
                continue
            m = re.search(r"<<'(\w+)'", line)
            if m:
                body = []
                while lines[i] != m.group(1):
                    body.append(lines[i])
                    i += 1
                i += 1
                line = "\n".join([line, *body, m.group(1)])
            out.append(line + "\n")
    return out


def test_the_tutorial_has_the_steps_it_promises() -> None:
    cmds = commands(TUTORIAL.read_text())
    for start in SAYS:
        assert any(c.startswith(start) for c in cmds), start
    assert sum("# exits 1" in c for c in cmds) == 2


@pytest.mark.skipif(shutil.which("curl") is None, reason="the tutorial uses curl")
@pytest.mark.parametrize("backend", ["sqlite", "postgres"])
def test_every_command_of_the_tutorial_runs_as_it_says(backend: str, tmp_path: Path) -> None:
    if backend == "postgres" and not PG_URL:
        pytest.skip("STABDB_TEST_POSTGRES_URL not set")
    work = tmp_path / "work"
    work.mkdir()
    with serve(backend, tmp_path) as server:
        env = {**os.environ, "STABDB_DATABASE_URL": server.url, "STABDB": server.base, "COLUMNS": "200",
               "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}
        for cmd in commands(TUTORIAL.read_text()):
            m = re.search(r"# exits (\d+)", cmd)
            done = subprocess.run(["bash", "-c", cmd], cwd=work, env=env, capture_output=True, text=True, timeout=300)
            assert done.returncode == (int(m.group(1)) if m else 0), (cmd, done.stdout[-2000:], done.stderr[-2000:])
            for start, said in SAYS.items():
                if cmd.startswith(start):
                    assert said in done.stdout + done.stderr, (cmd, said, done.stdout[-2000:], done.stderr[-2000:])
    report = (work / "review.html").read_text()
    assert "North American Navion" in report and "3.2.1.2" in report
