"""Production serving: `stabdb serve --workers 2` against PostgreSQL, keyed writes, concurrent reads."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import httpx
import pytest

from app.config import REPO_ROOT
from tests.helpers.api import wait_ready
from tests.helpers.db import PG_URL, create_pg_database, drop_pg_database
from tests.helpers.server import children, free_port, prepare_store

pytestmark = pytest.mark.skipif(not PG_URL, reason="STABDB_TEST_POSTGRES_URL not set")


def test_two_workers_on_postgres_keyed_writes_and_concurrent_reads() -> None:
    url = create_pg_database("stabdb_srv")
    env = {**os.environ, "STABDB_DATABASE_URL": url, "STABDB_WRITE_AUTH": "required"}
    cli = [sys.executable, "-m", "app.cli_entry"]
    try:
        [key] = prepare_store(url, ["writer"])
        port = free_port()
        proc = subprocess.Popen([*cli, "serve", "--host", "127.0.0.1", "--port", str(port), "--workers", "2"], env=env,
                                cwd=REPO_ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                start_new_session=True)
        base = f"http://127.0.0.1:{port}"
        try:
            wait_ready(base)
            assert httpx.get(f"{base}/readyz").json()["status"] == "ready"
            time.sleep(0.5)
            assert len(children(proc.pid)) >= 2  # the supervisor and its two workers

            def curve(_: int) -> int:
                return httpx.get(f"{base}/api/v1/curves", params={"configuration": "btt-missile", "coefficient": "Cm_q",
                                                                   "mach": 0.8}, timeout=30).status_code

            with ThreadPoolExecutor(8) as pool:
                codes = list(pool.map(curve, range(80)))
            assert codes == [200] * 80
            cfg = {"slug": "srv", "name": "s", "vehicle_kind": "aircraft", "s_ref": 1.0, "b_ref": 1.0, "c_ref": 1.0}
            assert httpx.post(f"{base}/api/v1/configurations", json=cfg).status_code == 401
            ok = httpx.post(f"{base}/api/v1/configurations", json=cfg, headers={"Authorization": f"Bearer {key}"})
            assert ok.status_code == 201 and ok.headers["x-request-id"]
        finally:
            os.killpg(proc.pid, signal.SIGTERM)
            _, stderr = proc.communicate(timeout=30)
        lines = [ln for ln in stderr.splitlines() if b"GET /api/v1/curves 200 " in ln]  # one access line a request
        assert len(lines) == 80 and all(ln.rstrip().endswith(b"]") for ln in lines), lines[:3]  # ...with its request id
    finally:
        drop_pg_database(url)
