"""Production serving: `stabdb serve --workers 2` against PostgreSQL, keyed writes, concurrent reads, reads while
an ingest runs."""

from __future__ import annotations

import io
import os
import signal
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import httpx
import pytest

from app.config import REPO_ROOT
from tests.helpers.api import wait_ready
from tests.helpers.db import PG_URL, create_pg_database, drop_pg_database
from tests.helpers.server import children, free_port, prepare_store, serve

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


class _Sent(io.RawIOBase):
    """A file read by the upload, noting when its last byte was read (the whole body handed to the socket)."""

    def __init__(self, data: bytes) -> None:
        self._data, self._at, self.done = data, 0, threading.Event()
        self.sent_at = 0.0

    def readable(self) -> bool:
        return True

    def readinto(self, buffer: Any) -> int:
        n = min(len(buffer), len(self._data) - self._at)
        buffer[:n] = self._data[self._at:self._at + n]
        self._at += n
        if n == 0 and not self.done.is_set():
            self.sent_at = time.monotonic()
            self.done.set()
        return n


def test_reads_on_the_worker_running_an_ingest_go_on_while_it_runs(tmp_path: Path) -> None:
    """One worker, its result cache off: 8 clients reading curves on keep-alive connections while a 200,000-row
    upload is ingested. Between the upload's last byte and the ingest's answer (the worker spooling the file and
    its ingest process parsing and writing it), every client has more answers: nothing of the ingest holds the
    worker's event loop or its threads."""
    with serve("postgres", tmp_path, workers=1, STABDB_QUERY_CACHE_ENTRIES="0") as s:
        auth = {"Authorization": f"Bearer {s.key}"}
        assert httpx.post(f"{s.base}/api/v1/configurations", headers=auth, json={
            "slug": "ingest-cfg", "name": "x", "vehicle_kind": "missile", "s_ref": 0.1, "b_ref": 0.3,
            "c_ref": 0.3}).status_code == 201
        assert httpx.post(f"{s.base}/api/v1/sources", headers=auth, json={
            "slug": "ingest-src", "kind": "cfd", "name": "x"}).status_code == 201
        lines = ["configuration,source,coefficient,mach,alpha_deg,beta_deg,value"]
        lines += [f"ingest-cfg,ingest-src,{c},{0.1 + 0.01 * m:.2f},{a / 20:.2f},0,{a * 1e-4}"
                  for c in ("Cm_q", "Cl_p", "Cn_r", "CL_alpha") for m in range(50) for a in range(1000)]
        body = _Sent(("\n".join(lines) + "\n").encode())
        answered: list[tuple[int, float]] = []  # (client, when)
        stop = threading.Event()

        def reader(client: int) -> None:
            with httpx.Client(base_url=s.base, timeout=60) as http:
                while not stop.is_set():
                    r = http.get("/api/v1/curves", params={"configuration": "btt-missile", "coefficient": "Cm_q",
                                                           "mach": 0.8})
                    assert r.status_code == 200
                    answered.append((client, time.monotonic()))

        with ThreadPoolExecutor(8) as pool:
            readers = [pool.submit(reader, i) for i in range(8)]
            try:
                r = httpx.post(f"{s.base}/api/v1/ingest", headers=auth, timeout=600,
                               files={"file": ("big.csv", io.BufferedReader(body), "text/csv")})
                end = time.monotonic()
            finally:
                stop.set()
            for f in readers:
                f.result()
        assert r.status_code == 201, r.text
        assert body.done.is_set()
        sent = body.sent_at
        during = {c for c, t in answered if sent < t < end}
        assert during == set(range(8)), f"clients answered while the ingest ran: {sorted(during)}"
