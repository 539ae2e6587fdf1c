"""The README's quick start: `make run PORT=… HOST=…` serves where it is told."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess

import httpx
import pytest

from app.config import REPO_ROOT
from tests.helpers.api import wait_ready
from tests.helpers.server import free_port

pytestmark = pytest.mark.skipif(shutil.which("make") is None or not (REPO_ROOT / ".venv/bin/stabdb").exists(),
                                reason="needs make and the .venv that `make test` builds")


@pytest.fixture(scope="module")
def env(tmp_path_factory: pytest.TempPathFactory) -> dict[str, str]:
    """One store for the module: the first `make run` migrates and seeds it, the second finds it seeded."""
    return {**os.environ, "STABDB_DATABASE_URL": f"sqlite:///{tmp_path_factory.mktemp('run')}/run.sqlite3"}


def test_make_run_serves_on_the_port_and_host_given(env: dict[str, str]) -> None:
    port, host = free_port(), "127.0.0.2"  # not the defaults 8000 and 127.0.0.1
    proc = subprocess.Popen(["make", "--no-print-directory", "run", f"PORT={port}", f"HOST={host}"], cwd=REPO_ROOT,
                            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True)
    try:
        wait_ready(f"http://{host}:{port}")
        configs = httpx.get(f"http://{host}:{port}/api/v1/configurations").json()
        assert any(c["slug"] == "navion" for c in configs)  # migrated and seeded, as the quick start says
    finally:
        os.killpg(proc.pid, signal.SIGTERM)
        proc.communicate(timeout=30)


def test_make_run_refuses_a_non_loopback_host(env: dict[str, str]) -> None:
    done = subprocess.run(["make", "--no-print-directory", "run", f"PORT={free_port()}", "HOST=0.0.0.0"],
                          cwd=REPO_ROOT, env=env, capture_output=True, text=True, timeout=300)
    assert done.returncode != 0
    assert "open-local" in done.stderr
