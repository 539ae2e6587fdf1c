"""Read replicas (app/replicas.py): a real primary and streaming replica (tests/helpers/replication.py), two
`stabdb serve` workers reading the replica; the replica paused, killed under load and brought back."""

from __future__ import annotations

import os
import subprocess
import sys
import threading
import time
from collections import Counter
from collections.abc import Iterator
from dataclasses import dataclass, field

import httpx
import pytest
from pydantic import ValidationError

from app.config import REPO_ROOT, Settings
from tests.helpers.api import assert_envelope
from tests.helpers.replication import Cluster, available, cluster
from tests.helpers.server import Server, launch, prepare_store

CFG, SRC = "repl-cfg", "repl-src"
MAX_LAG_S = 2.0


@dataclass
class Stack:
    cluster: Cluster
    server: Server
    http: httpx.Client
    written: list[int] = field(default_factory=list)  # the α of every value written [deg tenths]

    def write(self) -> int:
        """One more value (a new α); the store version its answer carries."""
        i = len(self.written)
        r = self.http.post("/api/v1/derivatives", json={"values": [{
            "configuration": CFG, "source": SRC, "coefficient": "Cm_q", "mach": 0.5, "alpha_deg": i / 10,
            "beta_deg": 0.0, "value": -float(i)}]})
        assert r.status_code == 201, r.text
        self.written.append(i)
        return int(r.headers["StabDB-Version"])

    def count(self, version: int | None = None) -> tuple[int, str]:
        """(values stored, where the answer was read: replica or primary), sending ``version`` back if given."""
        headers = {"StabDB-Version": str(version)} if version is not None else {}
        r = self.http.get("/api/v1/derivatives", params={"configuration": CFG, "source": SRC, "limit": 1},
                          headers=headers)
        assert r.status_code == 200, r.text
        return int(r.json()["total"]), r.headers["StabDB-Read-From"]

    def until_read_from(self, where: str, version: int | None = None, timeout: float = 15.0) -> int:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            total, got = self.count(version)
            if got == where:
                return total
            time.sleep(0.05)
        raise AssertionError(f"no read answered from the {where} within {timeout} s")


@pytest.fixture(scope="module")
def stack(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Stack]:
    if not available():
        if os.environ.get("STABDB_TEST_POSTGRES_URL"):
            pytest.fail("PostgreSQL's server binaries (initdb, pg_ctl, pg_basebackup) are needed for the replica tests")
        pytest.skip("no PostgreSQL server binaries here")
    with cluster() as c:
        keys = prepare_store(c.primary.url, ("writer",), seed=False)
        env = {"STABDB_READ_DATABASE_URL": c.replica.url, "STABDB_REPLICA_MAX_LAG_S": str(MAX_LAG_S),
               "STABDB_INGEST_PROCESSES": "0"}
        spool, auth = tmp_path_factory.mktemp("replicas") / "spool", {"Authorization": f"Bearer {keys[0]}"}
        with launch(c.primary.url, spool, keys * 2, 2, **env) as (_p, server), \
                httpx.Client(base_url=server.base, timeout=30, headers=auth) as http:
            assert http.post("/api/v1/configurations", json={
                "slug": CFG, "name": "replica test", "vehicle_kind": "missile", "s_ref": 0.1, "b_ref": 0.3,
                "c_ref": 0.3}).status_code == 201
            assert http.post("/api/v1/sources", json={"slug": SRC, "kind": "cfd", "name": "replica test"}
                             ).status_code == 201
            s = Stack(c, server, http)
            s.until_read_from("replica", s.write())
            yield s


def test_a_paused_replica_answers_no_read_that_sent_a_newer_version(stack: Stack) -> None:
    """Replay paused: the client that wrote reads its write from the primary; once the replica is more than
    STABDB_REPLICA_MAX_LAG_S behind, reads without a version skip it too; resumed, it answers again."""
    before = stack.until_read_from("replica", stack.write())
    stack.cluster.replica_sql("SELECT pg_wal_replay_pause()")
    try:
        version = stack.write()
        for _ in range(20):
            assert stack.count(version) == (before + 1, "primary")  # never the replica's older answer
        seen = Counter(stack.count() for _ in range(5))
        assert set(seen) <= {(before, "replica"), (before + 1, "primary")}, seen  # the replica's answer is its own
        assert stack.until_read_from("primary", timeout=MAX_LAG_S + 5) == before + 1
    finally:
        stack.cluster.replica_sql("SELECT pg_wal_replay_resume()")
    assert stack.until_read_from("replica", version) == before + 1


def test_replica_killed_under_load_costs_no_error_and_no_stale_read(stack: Stack) -> None:
    """Three readers and a writer that reads back each write with its version; the replica is killed
    (immediate shutdown) a second in and started again two seconds later. Every answer is a 200, every read-back
    holds its write, the readers were answered by the primary meanwhile and by the replica again after, and the
    replica ends with every write."""
    stop = threading.Event()
    statuses: Counter[int] = Counter()
    sources: Counter[str] = Counter()
    stale: list[tuple[int, int]] = []
    failures: list[str] = []
    lock = threading.Lock()

    def reader(n: int) -> None:
        with httpx.Client(base_url=stack.server.base, timeout=30) as http:
            params = [{"configuration": CFG, "source": SRC, "limit": 1},
                      {"configuration": CFG, "coefficient": "Cm_q", "mach": 0.5}]
            path = ["/api/v1/derivatives", "/api/v1/curves"]
            i = n
            while not stop.is_set():
                try:
                    r = http.get(path[i % 2], params=params[i % 2])
                except httpx.HTTPError as exc:
                    with lock:
                        failures.append(repr(exc))
                    continue
                with lock:
                    statuses[r.status_code] += 1
                    sources[r.headers.get("StabDB-Read-From", "-")] += 1
                i += 1

    def writer() -> None:
        while not stop.is_set():
            try:
                version = stack.write()
                total, _where = stack.count(version)
            except (httpx.HTTPError, AssertionError) as exc:
                with lock:
                    failures.append(repr(exc))
                continue
            if total < len(stack.written):
                stale.append((total, len(stack.written)))
            time.sleep(0.02)

    threads = [threading.Thread(target=reader, args=(n,)) for n in range(3)] + [threading.Thread(target=writer)]
    for t in threads:
        t.start()
    try:
        time.sleep(1.0)
        stack.cluster.stop_replica()
        time.sleep(2.0)
        with lock:
            during = Counter(sources)
        stack.cluster.start_replica()
        deadline = time.monotonic() + 15
        while time.monotonic() < deadline:  # until the readers are answered by the replica again
            time.sleep(0.25)
            with lock:
                if sources["replica"] > during["replica"] + 10:
                    break
        time.sleep(0.5)
    finally:
        stop.set()
        for t in threads:
            t.join(120)
    # a request still in flight after the stop would be counted below before it is written (seen under load)
    assert not [t.name for t in threads if t.is_alive()]
    assert not failures, failures[:5]
    assert all(code < 500 for code in statuses), statuses
    assert set(statuses) == {200}, statuses
    assert not stale, stale
    assert during["primary"] > 0 and sources["replica"] > during["replica"], (during, sources)
    stack.cluster.wait_replayed()
    # nothing lost, on the replica too: the replica's count reaches every write (the first replica answer after
    # wait_replayed was once one short, 27 of 28, under load; a lost write would never appear)
    deadline, total = time.monotonic() + 30, -1
    while time.monotonic() < deadline and total != len(stack.written):
        total = stack.until_read_from("replica", timeout=15)
        time.sleep(0.2)
    assert total == len(stack.written)


def test_write_answers_carry_the_store_version(client: object) -> None:
    """On both engines, without replicas: every write's answer names the version it made, one more each time; a
    read that sends a version back is answered; a malformed one is a 422 naming the header."""
    from fastapi.testclient import TestClient

    assert isinstance(client, TestClient)
    versions = []
    for slug in ("v-one", "v-two"):
        r = client.post("/api/v1/sources", json={"slug": slug, "kind": "cfd", "name": slug})
        assert r.status_code == 201, r.text
        versions.append(int(r.headers["StabDB-Version"]))
    assert versions[1] == versions[0] + 1
    assert "StabDB-Version" not in client.get("/api/v1/derivatives").headers
    assert client.get("/api/v1/derivatives", headers={"StabDB-Version": str(versions[1])}).status_code == 200
    for bad in ("-1", "seven", "1.5", "9" * 30):
        err = assert_envelope(client.get("/api/v1/derivatives", headers={"StabDB-Version": bad}), 422)
        assert err["details"][0]["field"] == "StabDB-Version" and err["details"][0]["value"] == bad


def test_sqlite_refuses_replicas(tmp_path: object) -> None:
    """Replicas of SQLite do not exist: the setting is refused with a message naming both settings, and
    `stabdb serve` exits 2 with it instead of starting."""
    with pytest.raises(ValidationError, match=r"STABDB_READ_DATABASE_URL needs PostgreSQL.*STABDB_DATABASE_URL"):
        Settings(database_url="sqlite:///x.sqlite3", read_database_url="postgresql+psycopg://r@127.0.0.1:1/db")
    with pytest.raises(ValidationError, match="STABDB_READ_DATABASE_URL is 'sqlite'"):
        Settings(database_url="postgresql+psycopg://p@127.0.0.1:1/db", read_database_url="sqlite:///r.sqlite3")
    assert Settings(database_url="sqlite:///x.sqlite3", read_database_url=" , ").read_urls == []
    env = {**os.environ, "STABDB_DATABASE_URL": "sqlite:///x.sqlite3",
           "STABDB_READ_DATABASE_URL": "postgresql+psycopg://r@127.0.0.1:1/db", "PYTHONPATH": str(REPO_ROOT)}
    done = subprocess.run([sys.executable, "-m", "app.cli_entry", "serve", "--port", "1"], env=env, cwd=REPO_ROOT,
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 2, done.stderr
    assert "STABDB_READ_DATABASE_URL needs PostgreSQL" in " ".join(done.stderr.split())


def test_a_replica_is_usable_only_up_fresh_within_the_lag_and_at_the_version_sent() -> None:
    """The rules of the module docstring, on health states as the checks set them; usable ones in turn."""
    from sqlalchemy import create_engine

    from app.replicas import STALE_S, Health, Replica

    engine = create_engine("postgresql+psycopg://r@127.0.0.1:1/db")  # never connected
    now = time.monotonic()
    up = Replica("up", engine, Health(True, 10, 0.0, now))
    assert up.usable(None, 5.0, now) and up.usable(10, 5.0, now)
    assert not up.usable(11, 5.0, now)  # has not replayed the client's write
    assert not Replica("down", engine, Health(False, 10, 0.0, now)).usable(None, 5.0, now)
    assert not Replica("lagging", engine, Health(True, 10, 5.5, now)).usable(None, 5.0, now)
    assert Replica("behind", engine, Health(True, 9, 4.0, now)).usable(9, 5.0, now)
    assert not Replica("unchecked", engine, Health(True, 10, 0.0, now - STALE_S - 1)).usable(None, 5.0, now)
    up.failed(RuntimeError("server closed the connection unexpectedly"))
    assert not up.usable(None, 5.0, time.monotonic())
    engine.dispose()
