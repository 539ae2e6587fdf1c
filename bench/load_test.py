"""Load test: mixed traffic against `stabdb serve --workers 2` on PostgreSQL, with a 1M-row ingest running.

Run: ``make bench`` or ``.venv/bin/python bench/load_test.py [--duration 60] [--rows 1000000] [--users 8]
[--phases curves,modes,mixed]``. Bounded: 127.0.0.1 only, at most ``--max-requests`` requests and
``--duration`` seconds of load per phase.

1. A fresh PostgreSQL database is migrated and seeded; a writer key is made; two uvicorn workers serve it.
2. The ingest alone: a 1M-row CSV POSTed to /api/v1/ingest with nothing else running (the baseline).
3. Three phases of ``--duration`` s, each while another 1M-row file (its own source) is being ingested:
   ``curves`` (curve queries only: the issue's first figure), ``modes`` (inline modal analyses only: the
   second), ``mixed`` (curves 60 %, interpolations 15 %, inline modal analyses 20 %, 201-step stored root loci
   5 %). ``--users`` concurrent keep-alive connections, each sending its next request when the last one is
   answered. Reported per kind: requests/s, p50/p99 [ms], errors (non-2xx or transport errors); and the
   ingest's time under load over its time alone.
4. ``--phases reads`` (the server's result cache off): uncached curve queries alone for ``--duration`` s, then for
   as long as a 1M-row ingest runs; throughput and p99 during the ingest as ratios to alone (goal ≥ 0.8×, ≤ 1.5×).
   ``--ingest-nice N`` sets STABDB_INGEST_NICE for the server, to compare priorities (the other settings it
   prints, STABDB_REUSE_PORT, STABDB_INGEST_NICE_BACKEND, ..., are taken from this script's environment);
   ``--replica``: on a primary and a streaming replica started here, the reads sent to the replica. Each phase
   also prints how the clients' connections fell over the workers ("5 + 3"; a star on the worker that received
   the upload) and the load average: a client stays on the worker that accepted it, so a phase with every
   connection on one worker measures one worker.

``--matrix`` (``make loadtest``): the same mixed reads against 1 and 2 workers, each with and without a concurrent
ingest and with and without a streaming replica taking the reads, on a primary and a replica this script starts
itself (tests/helpers/replication.py: initdb, ``pg_basebackup -R``, two loopback ports), so nothing else is
needed. Each of the 8 runs is ``--duration`` s (8 by default) and ``--max-requests`` at most; one table at the
end: per run and route, requests/s, p50/p99 [ms], errors, requests/s as a ratio to the first row (one
worker, no ingest, no replica) and, for a run with an ingest, its requests/s and p99 as ratios to the same run
without one (the reads-during-an-ingest goal: ≥ 0.8×, ≤ 1.5×). About 2 minutes in all on an idle machine; no
run starts after ``--max-total`` s (240), so a busy machine prints fewer runs rather than running on.

The load generator runs on the same machine as the server and the database (2 cores here) and takes CPU
from them; it is a minimal HTTP/1.1 client for that reason (httpx cost more CPU per request than the server).
The curve queries repeat a small set (4 coefficients × 2 Mach), so after the first of each they are answered
from the workers' result caches until a write changes the store version; the ingest commits once, at its end.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import json
import os
import random
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from collections import Counter
from pathlib import Path
from typing import TYPE_CHECKING
from urllib.parse import urlencode

import httpx
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
os.environ.setdefault("STABDB_TEST_POSTGRES_URL", "postgresql+psycopg://postgres@127.0.0.1:5432/test")

from bench.modes_bench import INLINE  # noqa: E402
from tests.helpers.api import wait_ready  # noqa: E402
from tests.helpers.db import create_pg_database, drop_pg_database  # noqa: E402

if TYPE_CHECKING:
    from tests.helpers.replication import Cluster

COEFS = ["Cm_q", "Cm_alpha", "CL_alpha", "Cn_r", "Cl_p", "Cn_beta", "Cl_beta", "CY_beta", "Cm_alphadot", "CL_q",
         "Cn_p", "Cl_r", "CY_p", "CY_r", "Cl_q", "Cn_q", "Cm_p", "Cm_r", "CD_alpha", "Cm_de", "CL", "CD", "Cm", "Cl",
         "Cn", "CY", "Cl_da", "Cn_dr", "Cl_dr", "Cn_da"]
LOCUS = {"stored": {"configuration": "btt-missile", "condition": {"mach": 0.8, "altitude": 3048.0},
                    "motion": {"alpha_deg": 1.5}}, "derivative": "Cm_q", "steps": 201}


def write_csv(path: Path, source: str, n: int) -> int:
    i = 0
    with path.open("w") as f:
        f.write("configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n")
        for c in COEFS:
            for m in range(12):
                for b in (-5.0, 0.0, 5.0):
                    for a in range(926):
                        if i >= n:
                            return i
                        f.write(f"bench-cfg,{source},{c},{0.1 + 0.07 * m:.2f},{a / 10:.1f},{b},{-0.001 * a + m}\n")
                        i += 1
    return i


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def ingest(base: str, key: str, csv: Path) -> tuple[float, int]:
    t0 = time.perf_counter()
    with csv.open("rb") as fh:
        r = httpx.post(f"{base}/api/v1/ingest", files={"file": (csv.name, fh, "text/csv")},
                       headers={"Authorization": f"Bearer {key}"}, timeout=1800)
    return time.perf_counter() - t0, r.status_code


class Conn:
    """One keep-alive HTTP/1.1 connection with a minimal client (like wrk's): a Python HTTP library would spend
    more CPU per request than the server does, on the same two cores, and the figures would measure it instead."""

    def __init__(self, host: str, port: int) -> None:
        self.host, self.port = host, port
        self.reader: asyncio.StreamReader | None = None
        self.writer: asyncio.StreamWriter | None = None

    async def request(self, method: str, path: str, body: bytes = b"") -> int:
        if self.writer is None:
            self.reader, self.writer = await asyncio.open_connection(self.host, self.port)
        assert self.reader is not None
        head = f"{method} {path} HTTP/1.1\r\nHost: {self.host}\r\n"
        if body:
            head += f"Content-Type: application/json\r\nContent-Length: {len(body)}\r\n"
        self.writer.write(head.encode() + b"\r\n" + body)
        raw = await self.reader.readuntil(b"\r\n\r\n")
        lines = raw.decode("latin-1").split("\r\n")
        status = int(lines[0].split(" ", 2)[1])
        length = next((int(ln.split(":", 1)[1]) for ln in lines if ln.lower().startswith("content-length:")), 0)
        await self.reader.readexactly(length)
        return status


STATUSES: Counter[int] = Counter()  # every answer's status (0: no answer), for --matrix to say what failed
MIXES = {"curves": (1.0, 1.0, 1.0), "modes": (0.0, 0.0, 1.0), "mixed": (0.60, 0.75, 0.95)}


INLINE_BODY = json.dumps(INLINE).encode()
LOCUS_BODY = json.dumps(LOCUS).encode()


async def user(conn: Conn, stop: float, budget: list[int], stats: dict[str, list[float]],
               errors: dict[str, int], rng: random.Random, mix: tuple[float, float, float],
               done: threading.Event | None = None) -> None:
    machs = [0.8, 1.1]
    while time.perf_counter() < stop and budget[0] > 0 and not (done is not None and done.is_set()):
        budget[0] -= 1
        x = rng.random()  # cumulative shares: below mix[0] a curve, below mix[1] an interpolation, …
        if x < mix[0]:
            kind, method, body = "curves", "GET", b""
            path = "/api/v1/curves?" + urlencode({"configuration": "btt-missile", "mach": rng.choice(machs),
                                                  "coefficient": rng.choice(["Cm_q", "Cn_r", "Cl_p", "Cm_alpha"])})
        elif x < mix[1]:
            kind, method, body = "interpolate", "GET", b""
            path = "/api/v1/values/interpolate?" + urlencode({"configuration": "btt-missile", "coefficient": "Cm_q",
                                                              "mach": 0.9, "alpha_deg": round(rng.uniform(2, 9), 1)})
        elif x < mix[2]:
            kind, method, path, body = "modes", "POST", "/api/v1/analysis/modes", INLINE_BODY
        else:
            kind, method, path, body = "root-locus", "POST", "/api/v1/analysis/root-locus", LOCUS_BODY
        t0 = time.perf_counter()
        try:
            status = await conn.request(method, path, body)
        except (OSError, asyncio.IncompleteReadError, ValueError):
            status = 0
            conn.writer = None
        ok = status == 200
        STATUSES[status] += 1
        stats[kind].append((time.perf_counter() - t0) * 1e3)
        if not ok:
            errors[kind] += 1


async def load(base: str, users: int, duration: float, max_requests: int, mix: tuple[float, float, float],
               done: threading.Event | None = None, split: Split | None = None, conns: list[Conn] | None = None,
               ) -> tuple[dict[str, list[float]], dict[str, int], float]:
    """``users`` closed-loop clients for ``duration`` s (or until ``done`` is set); ``split``: filled with how
    many of their connections each web worker held at the end. ``conns``: the clients' connections, kept open
    for the caller's next phase (else new ones, closed at the end)."""
    stats: dict[str, list[float]] = {k: [] for k in ("curves", "interpolate", "modes", "root-locus")}
    errors = dict.fromkeys(stats, 0)
    budget = [max_requests]
    host, port = base.removeprefix("http://").split(":")
    keep = conns is not None
    conns = conns if conns is not None else [Conn(host, int(port)) for _ in range(users)]
    t0 = time.perf_counter()
    stop = t0 + duration
    await asyncio.gather(*(user(c, stop, budget, stats, errors, random.Random(i), mix, done)
                           for i, c in enumerate(conns)))
    elapsed = time.perf_counter() - t0
    if split is not None:
        split.count(conns)
    for c in conns if not keep else ():
        if c.writer is not None:
            c.writer.close()
    return stats, errors, elapsed


class Split:
    """How the clients' keep-alive connections fell over the server's web workers (read from /proc: the bench and
    the server share the host). A client stays on the worker that accepted it, so a phase whose connections all
    went to one worker measures one worker (docs/benchmarks.md, Session 21)."""

    def __init__(self, server_pid: int, port: int) -> None:
        self.server_pid, self.port = server_pid, port
        self.per_worker: dict[int, int] = {}

    def count(self, conns: list[Conn]) -> None:
        from tests.helpers.server import connection_owners, web_workers

        ports = [int(c.writer.get_extra_info("sockname")[1]) for c in conns if c.writer is not None]
        owners = connection_owners(self.server_pid, self.port, ports)
        self.per_worker = {w: list(owners.values()).count(w) for w in web_workers(self.server_pid)}

    def text(self, marked: frozenset[int] | set[int] = frozenset()) -> str:
        """E.g. "4 + 4" (a worker in ``marked``, the upload's, with a star)."""
        return " + ".join(f"{n}{'*' * (w in marked)}" for w, n in sorted(self.per_worker.items())) or "?"


def summary(stats: dict[str, list[float]], errors: dict[str, int], elapsed: float) -> dict[str, tuple[float, ...]]:
    """Per route (and "all"): (requests/s, p50 [ms], p99 [ms], errors)."""
    out = {}
    everything = [x for xs in stats.values() for x in xs]
    for kind, xs in [*stats.items(), ("all", everything)]:
        if xs:
            a = np.asarray(xs)
            err = sum(errors.values()) if kind == "all" else errors[kind]
            out[kind] = (len(xs) / elapsed, float(np.percentile(a, 50)), float(np.percentile(a, 99)), float(err))
    return out


def _ingest_into(out: dict[str, float], base: str, key: str, csv: Path) -> None:
    out["s"], out["code"] = ingest(base, key, csv)


def _one_run(args: argparse.Namespace, c: Cluster, keys: list[str], n: int, workers: int, with_ingest: bool,
             with_replica: bool, work: Path) -> tuple[dict[str, tuple[float, ...]], str]:
    """One run of --matrix: its servers started, warmed, loaded for --duration s (and an ingest), stopped."""
    from tests.helpers.server import launch

    auth = {"Authorization": f"Bearer {keys[0]}"}
    env = {"STABDB_READ_DATABASE_URL": c.replica.url} if with_replica else {}
    with launch(c.primary.url, work / "spool", keys, workers, **env) as (_proc, server):
        base = server.base
        made = httpx.post(f"{base}/api/v1/configurations", headers=auth, json={
            "slug": "bench-cfg", "name": "load test", "vehicle_kind": "missile", "s_ref": 0.1, "b_ref": 0.3,
            "c_ref": 0.3})
        assert made.status_code in (201, 409), made.text  # 409: an earlier run made it
        csv = work / f"run{n}.csv"
        if with_ingest:
            httpx.post(f"{base}/api/v1/sources", headers=auth, json={
                "slug": f"bench-run{n}", "kind": "cfd", "name": f"load test run {n}"}).raise_for_status()
            write_csv(csv, f"bench-run{n}", args.rows)
        c.wait_replayed()
        if with_replica:
            on_replica(base)
        asyncio.run(load(base, args.users, 1.0, 10_000, MIXES["mixed"]))  # warm: caches, connections
        ingest_out: dict[str, float] = {}
        t = None
        STATUSES.clear()
        if with_ingest:
            t = threading.Thread(target=_ingest_into, args=(ingest_out, base, keys[0], csv))
            t.start()
        split = Split(server.pid, int(base.rsplit(":", 1)[1]))
        stats, errors, elapsed = asyncio.run(load(base, args.users, args.duration, args.max_requests,
                                                  MIXES["mixed"], split=split))
        if t is not None:
            t.join()
        other = ", ".join(f"{code or 'no answer'}×{k}" for code, k in sorted(STATUSES.items()) if code != 200)
        note = "; ".join(x for x in (
            f"ingest of {args.rows:,} rows {ingest_out['s']:.1f} s, HTTP {int(ingest_out['code'])}"
            if with_ingest else "", f"answers other than 200: {other}" if other else "",
            f"connections per worker {split.text()}", load_average()) if x)
        return summary(stats, errors, elapsed), note


def matrix(args: argparse.Namespace) -> None:
    """The ``--matrix`` runs (module docstring): a table of 8 runs × the routes, ratios to the first run."""
    from tests.helpers.replication import cluster
    from tests.helpers.server import prepare_store

    work = Path(tempfile.mkdtemp(prefix="stabdb-loadtest-"))
    runs = [(w, ing, rep) for w in (1, 2) for ing in (False, True) for rep in (False, True)]
    rows: list[tuple[str, dict[str, tuple[float, ...]], str]] = []
    done_runs: list[tuple[int, bool, bool]] = []
    t_start = time.perf_counter()
    with cluster(durable=True) as c:
        keys = prepare_store(c.primary.url, ("writer", "admin"))
        for n, (workers, with_ingest, with_replica) in enumerate(runs):
            if n and time.perf_counter() - t_start > args.max_total:
                print(f"run {n + 1}/{len(runs)} and later: skipped, past --max-total {args.max_total:.0f} s",
                      flush=True)
                break
            name = f"{workers} worker{'s' * (workers > 1)}, {'ingest' if with_ingest else 'no ingest'}, " \
                   f"{'replica' if with_replica else 'primary only'}"
            try:
                rows.append((name, *_one_run(args, c, keys, n, workers, with_ingest, with_replica, work)))
                done_runs.append((workers, with_ingest, with_replica))
            except (RuntimeError, httpx.HTTPError) as exc:  # a server that did not start on a very busy machine
                print(f"run {n + 1}/{len(runs)}: {name} failed: {exc}", flush=True)
                continue
            print(f"run {n + 1}/{len(runs)}: {name} done", flush=True)
    if not rows:
        print("no run finished")
        return
    base_run = rows[0][1]
    print(f"\nload test: {args.users} clients, mixed reads (curves 60 %, interpolations 15 %, inline modes 20 %, "
          f"stored root loci 5 %), {args.duration:.0f} s a run, loopback; {time.perf_counter() - t_start:.0f} s in all")
    print("× row 1: requests/s over the first run's; during an ingest, requests/s and p99 over the same run "
          "without one (the same workers, the same replica or none): the goal is >= 0.8 and <= 1.5")
    print(f"{'run':38s} {'route':12s} {'req/s':>8s} {'p50 ms':>8s} {'p99 ms':>8s} {'errors':>6s} {'× row 1':>8s} "
          f"{'req/s × no ingest':>17s} {'p99 × no ingest':>15s}")
    by_run = {run: per_route for run, (_, per_route, _) in zip(done_runs, rows, strict=True)}
    for (workers, with_ingest, with_replica), (name, per_route, note) in zip(done_runs, rows, strict=True):
        quiet = by_run.get((workers, False, with_replica), {}) if with_ingest else {}
        for kind, (rps, p50, p99, err) in per_route.items():
            ratio = rps / base_run[kind][0] if kind in base_run else float("nan")
            vs = (f"{rps / quiet[kind][0]:17.2f} {p99 / quiet[kind][2]:15.2f}" if kind in quiet else "")
            print(f"{name:38s} {kind:12s} {rps:8.1f} {p50:8.1f} {p99:8.1f} {int(err):6d} {ratio:8.2f} {vs}")
            name = ""
        if note:
            print(f"{'':38s} {note}")
    shutil.rmtree(work, ignore_errors=True)


def _summary(stats: dict[str, list[float]], elapsed: float) -> tuple[float, float]:
    xs = np.asarray(stats["curves"])
    return len(xs) / elapsed, float(np.percentile(xs, 99))


SETTINGS = ("reuse_port", "ingest_nice", "ingest_nice_backend", "ingest_chunk_rows", "ingest_duty", "ingest_busy_cores",
            "ingest_processes")


def server_settings(env: dict[str, str]) -> str:
    """The settings the reads figure depends on, as the server sees them (its environment, else the default)."""
    from app.config import Settings

    return "  ".join(f"STABDB_{k.upper()}={env.get(f'STABDB_{k.upper()}', str(Settings.model_fields[k].default).lower())}"
                     for k in SETTINGS)


def load_average() -> str:
    return "load average " + " ".join(f"{x:.2f}" for x in os.getloadavg())


def _uploads(spool: Path, seen: set[int], done: threading.Event) -> None:
    """Until ``done``: the web workers (by pid) holding an upload in their spool directories (app/spool.py)."""
    while not done.wait(0.05):
        for f in spool.glob("stabdb-spool-*/upload-*"):
            with contextlib.suppress(ValueError):
                seen.add(int(f.parent.name.rsplit("-", 1)[1]))


def reads_during_ingest(base: str, key: str, csv: Path, args: argparse.Namespace, server_pid: int,
                        spool: Path) -> None:
    """Uncached curve queries for ``--duration`` s alone, then for as long as a ``--rows`` ingest runs (at most
    ``--duration`` s): throughput and p99 during the ingest as ratios to alone (goal ≥ 0.8× and ≤ 1.5×). Both phases
    run on the same keep-alive connections, so the clients fall over the workers alike in both (with a connection
    each, the kernel's SO_REUSEPORT hash puts 8 clients 6 + 2 or worse about a third of the time, and a phase on new
    connections compared a 4 + 4 split with a 6 + 2: docs/benchmarks_history.md, session 22); the split is printed."""
    mix = MIXES["curves"]
    host, port = base.removeprefix("http://").split(":")
    split0, split1 = Split(server_pid, int(port)), Split(server_pid, int(port))
    done, result, upload_on = threading.Event(), {}, set[int]()

    def background() -> None:
        result["s"], result["code"] = ingest(base, key, csv)
        done.set()

    async def phases() -> tuple[tuple[dict[str, list[float]], dict[str, int], float], ...]:
        conns = [Conn(host, int(port)) for _ in range(args.users)]
        alone = await load(base, args.users, args.duration, args.max_requests, mix, split=split0, conns=conns)
        print(f"phase reads, alone: {_phase_text(alone)}; connections per worker {split0.text()}; "
              f"{load_average()}", flush=True)
        threading.Thread(target=background).start()
        threading.Thread(target=_uploads, args=(spool, upload_on, done), daemon=True).start()
        await asyncio.sleep(0.5)  # the upload under way: the ingest's own work is what is measured against
        during = await load(base, args.users, args.duration, args.max_requests, mix, done, split1, conns)
        for c in conns:
            if c.writer is not None:
                c.writer.close()
        return alone, during

    load0 = load_average()
    alone, during = asyncio.run(phases())
    while not done.wait(0.1):
        pass
    rate0, p99_0 = _summary(alone[0], alone[2])
    rate1, p99_1 = _summary(during[0], during[2])
    print(f"phase reads, during the ingest ({during[2]:.1f} s of it; the ingest took {result['s']:.1f} s, "
          f"HTTP {int(result['code'])}): {_phase_text(during)}; connections per worker {split1.text(upload_on)} "
          f"(* the upload's worker); {load0} before the first phase")
    r, q = rate1 / rate0, p99_1 / p99_0
    print(f"  throughput {r:.2f}x alone (goal >= 0.8: {'met' if r >= 0.8 else 'NOT met'}), p99 {q:.2f}x alone "
          f"(goal <= 1.5: {'met' if q <= 1.5 else 'NOT met'}); {load_average()} at the end")


def _phase_text(phase: tuple[dict[str, list[float]], dict[str, int], float]) -> str:
    stats, errors, elapsed = phase
    rate, p99 = _summary(stats, elapsed)
    return (f"{rate:7.1f} uncached curves/s  p50 {np.percentile(stats['curves'], 50):6.1f} ms  p99 {p99:6.1f} ms  "
            f"errors {errors['curves']}")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--rows", type=int, default=1_000_000)
    ap.add_argument("--users", type=int, default=8)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--max-requests", type=int, default=200_000)
    ap.add_argument("--max-total", type=float, default=240.0, help="--matrix: start no run after this many s")
    ap.add_argument("--matrix", action="store_true", help="`make loadtest`: 1 and 2 workers, with and without an "
                    "ingest and a replica, on a primary and replica started here (defaults: 8 s, 200,000 rows)")
    ap.add_argument("--phases", default="curves,modes,mixed",
                    help="curves (figure 1), modes (figure 2), mixed; reads: uncached curves alone, then during an ingest")
    ap.add_argument("--ingest-nice", type=int, default=None, help="STABDB_INGEST_NICE for the server (default: its own)")
    ap.add_argument("--replica", action="store_true", help="on a primary and a streaming replica started here "
                    "(tests/helpers/replication.py), the reads sent to the replica (STABDB_READ_DATABASE_URL)")
    args = ap.parse_args()
    if args.matrix:
        if "--duration" not in sys.argv:
            args.duration = 8.0
        if "--rows" not in sys.argv:
            args.rows = 200_000
        matrix(args)
        return
    with contextlib.ExitStack() as stack:
        if args.replica:
            from tests.helpers.replication import cluster

            c = stack.enter_context(cluster(durable=True))
            phased(args, c.primary.url, c)
        else:
            url = create_pg_database("stabdb_load")
            stack.callback(drop_pg_database, url)
            phased(args, url, None)


def phased(args: argparse.Namespace, url: str, c: Cluster | None) -> None:
    """The ingest alone, then the ``--phases`` (module docstring), on the store at ``url`` (and ``c``'s replica)."""
    work = Path(tempfile.mkdtemp(prefix="stabdb-load-"))
    env = {**os.environ, "STABDB_DATABASE_URL": url, "STABDB_WRITE_AUTH": "required",
           "STABDB_SPOOL_DIR": str(work / "spool")}
    if "reads" in args.phases.split(","):
        env["STABDB_QUERY_CACHE_ENTRIES"] = "0"  # every curve computed: the reads-during-ingest figure is uncached
    if args.ingest_nice is not None:
        env["STABDB_INGEST_NICE"] = str(args.ingest_nice)
    if c is not None:
        env["STABDB_READ_DATABASE_URL"] = c.replica.url
    cli = [sys.executable, "-m", "app.cli_entry"]
    proc = None
    print(f"{args.workers} workers, {args.users} clients, {args.rows:,} rows, PostgreSQL"
          f"{' and a streaming replica taking the reads' if c is not None else ''}; {server_settings(env)}; "
          f"{load_average()}", flush=True)
    try:
        for a in (["db", "upgrade"], ["seed"]):
            subprocess.run([*cli, *a], env=env, check=True, capture_output=True, cwd=ROOT)
        key = subprocess.run([*cli, "keys", "create", "--role", "writer", "--name", "load test"], env=env, check=True,
                             capture_output=True, text=True, cwd=ROOT).stdout.strip().splitlines()[-1]
        phases = [p for p in args.phases.split(",") if p]
        alone_csv = work / "alone.csv"
        n = write_csv(alone_csv, "bench-alone", args.rows)
        for ph in phases:
            write_csv(work / f"{ph}.csv", f"bench-{ph}", args.rows)
        port = free_port()
        proc = subprocess.Popen([*cli, "serve", "--host", "127.0.0.1", "--port", str(port), "--workers",
                                 str(args.workers)], env=env, cwd=ROOT, stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL, start_new_session=True)
        base = f"http://127.0.0.1:{port}"
        auth = {"Authorization": f"Bearer {key}"}
        wait_ready(base)
        httpx.post(f"{base}/api/v1/configurations", headers=auth, json={
            "slug": "bench-cfg", "name": "load test", "vehicle_kind": "missile", "s_ref": 0.1, "b_ref": 0.3, "c_ref": 0.3})
        for s in ["bench-alone", *(f"bench-{ph}" for ph in phases)]:
            httpx.post(f"{base}/api/v1/sources", headers=auth, json={"slug": s, "kind": "cfd", "name": s})
        alone_s, code = ingest(base, key, alone_csv)
        print(f"ingest alone: {n:,} rows in {alone_s:.1f} s ({n / alone_s:,.0f} rows/s), HTTP {code}", flush=True)
        if c is not None:
            c.wait_replayed()
            print(f"reads from {'the replica' if on_replica(base) else 'the PRIMARY (the replica not seen in 10 s)'}",
                  flush=True)
        for ph in phases:
            if ph == "reads":
                reads_during_ingest(base, key, work / "reads.csv", args, proc.pid, work / "spool")
                continue
            result: dict[str, float] = {}

            def background(csv: Path = work / f"{ph}.csv", out: dict[str, float] = result) -> None:
                out["s"], out["code"] = ingest(base, key, csv)

            t = threading.Thread(target=background)
            t.start()
            stats, errors, elapsed = asyncio.run(load(base, args.users, args.duration, args.max_requests, MIXES[ph]))
            t.join()
            print(f"phase {ph}: {args.users} clients for {elapsed:.1f} s, {args.workers} workers, PostgreSQL, "
                  f"a {n:,}-row ingest running; {sum(len(v) for v in stats.values()):,} requests")
            for kind, xs in stats.items():
                if xs:
                    a = np.asarray(xs)
                    print(f"  {kind:12s} {len(xs) / elapsed:7.1f} req/s  p50 {np.percentile(a, 50):6.1f} ms  "
                          f"p99 {np.percentile(a, 99):6.1f} ms  errors {errors[kind]}")
            print(f"  ingest under load: {result['s']:.1f} s, HTTP {int(result['code'])}; "
                  f"{result['s'] / alone_s:.2f}x its time alone (target <= 2x)")
    finally:
        if proc is not None:
            os.killpg(proc.pid, signal.SIGTERM)
            proc.wait(30)
        shutil.rmtree(work, ignore_errors=True)


def on_replica(base: str) -> bool:
    """Until the workers' health checks have seen the replica (its reads' answers say where they read), 10 s at
    most: whether they have."""
    deadline = time.monotonic() + 10
    while httpx.get(f"{base}/api/v1/index?configuration=btt-missile").headers.get("StabDB-Read-From") != "replica":
        if time.monotonic() > deadline:
            return False
        time.sleep(0.1)
    return True


if __name__ == "__main__":
    main()
