"""The container's start script, run as the image runs it but without Docker: docker/entrypoint.sh against a scratch
store migrates, seeds once, makes the first admin key (from a secret file, or printed once), and then *is* the
server (exec), which stops on SIGTERM as `docker stop` sends it."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import httpx
from sqlalchemy import create_engine, text

from app.config import REPO_ROOT
from tests.helpers.api import wait_ready
from tests.helpers.server import free_port

SCRIPT = REPO_ROOT / "docker" / "entrypoint.sh"
SECRET = "sdb_" + "k" * 40


def _start(url: str, port: int, **env: str) -> subprocess.Popen[str]:
    full = {**os.environ, "PATH": f"{Path(sys.executable).parent}:{os.environ.get('PATH', '')}",
            "STABDB_DATABASE_URL": url, "STABDB_HOST": "127.0.0.1", "STABDB_PORT": str(port),
            "STABDB_WRITE_AUTH": "required", **env}
    return subprocess.Popen(["sh", str(SCRIPT)], env=full, cwd=REPO_ROOT, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def _stop(proc: subprocess.Popen[str]) -> tuple[float, str, str]:
    """SIGTERM, as `docker stop` sends it; the seconds until the process ended, and its stdout and stderr."""
    t0 = time.perf_counter()
    proc.send_signal(signal.SIGTERM)
    out, log = proc.communicate(timeout=30)
    return time.perf_counter() - t0, out, log


def _batches(url: str) -> int:
    eng = create_engine(url)
    try:
        with eng.connect() as c:
            return int(c.execute(text("SELECT count(*) FROM ingest_batch")).scalar_one())
    finally:
        eng.dispose()


def test_the_entrypoint_migrates_seeds_once_keys_and_becomes_the_server(tmp_path: Path) -> None:
    url = f"sqlite:///{tmp_path / 'container.sqlite3'}"
    secret = tmp_path / "admin_key"
    secret.write_text(SECRET + "\n")
    port = free_port()
    proc = _start(url, port, STABDB_BOOTSTRAP_ADMIN_KEY_FILE=str(secret))
    try:
        wait_ready(f"http://127.0.0.1:{port}")
        cmdline = Path(f"/proc/{proc.pid}/cmdline").read_bytes().split(b"\0")
        assert b"serve" in cmdline and not any(b"entrypoint" in part for part in cmdline), cmdline  # exec'd
        keys = httpx.get(f"http://127.0.0.1:{port}/api/v1/keys", headers={"Authorization": f"Bearer {SECRET}"})
        assert keys.status_code == 200 and [k["role"] for k in keys.json()] == ["admin"]
        assert httpx.head(f"http://127.0.0.1:{port}/healthz").status_code == 200  # what HEALTHCHECK may send
        seeded = _batches(url)
        assert seeded > 0
    finally:
        took, out, log = _stop(proc)
    # a graceful stop well before docker's SIGKILL at 10 s (uvicorn re-raises the signal once shut down)
    assert proc.returncode in (0, -signal.SIGTERM) and "Finished server process" in log and took < 8, (took, log[-500:])
    assert "registered from STABDB_BOOTSTRAP_ADMIN_KEY_FILE" in out and SECRET not in out

    proc = _start(url, port, STABDB_BOOTSTRAP_ADMIN_KEY_FILE=str(secret))  # a restart: nothing twice
    try:
        wait_ready(f"http://127.0.0.1:{port}")
        assert _batches(url) == seeded
    finally:
        out = _stop(proc)[1]
    assert "an admin key exists" in out


def test_without_a_secret_the_first_admin_key_is_printed_once(tmp_path: Path) -> None:
    url = f"sqlite:///{tmp_path / 'container.sqlite3'}"
    port = free_port()
    proc = _start(url, port, STABDB_SEED="false")
    try:
        wait_ready(f"http://127.0.0.1:{port}")
    finally:
        first = _stop(proc)[1]
    key = first.strip().splitlines()[-1]
    assert key.startswith("sdb_") and _batches(url) == 0  # STABDB_SEED=false: no seed
    proc = _start(url, port, STABDB_SEED="false")
    try:
        wait_ready(f"http://127.0.0.1:{port}")
        r = httpx.get(f"http://127.0.0.1:{port}/api/v1/keys", headers={"Authorization": f"Bearer {key}"})
        assert r.status_code == 200
    finally:
        second = _stop(proc)[1]
    assert key not in second and "an admin key exists" in second


def test_a_malformed_secret_stops_the_start_with_a_message(tmp_path: Path) -> None:
    secret = tmp_path / "admin_key"
    secret.write_text("hunter2")
    proc = _start(f"sqlite:///{tmp_path / 'c.sqlite3'}", free_port(), STABDB_BOOTSTRAP_ADMIN_KEY_FILE=str(secret),
                  STABDB_SEED="false")
    _, log = proc.communicate(timeout=60)
    assert proc.returncode == 2 and "sdb_ followed by" in log  # set -e: no server starts with a key nobody can use
