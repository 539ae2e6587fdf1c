"""/healthz while uncertainty requests arrive at the rate limit's edge.

    python bench/health_under_load.py [--postgres] [--count 2000] [--seconds 20] [--workers 1] [--analysis-processes N]

One real server on loopback (`stabdb serve`, a seeded SQLite or PostgreSQL store), with the rate limit on for
loopback clients and set to exactly the load's rate (``count / seconds`` a second, STABDB_RATE_LIMIT_PER_MINUTE),
so every request is one the limiter lets through. A load process sends ``count`` 2,000-sample Monte-Carlo
requests (`/api/v1/analysis/uncertainty`, an inline Navion) paced evenly over ``seconds`` from 48 threads (open
loop: a request is sent on schedule whatever the earlier ones got; those beyond the pool's queue get 503s); a probe
process (another interpreter: it shares no lock with the load, and runs at normal priority where the load runs at
nice 10, as clients elsewhere would) GETs `/healthz` every 100 ms, first for 5 s against
the idle server (the raw baseline, same client, same run), then for the whole load. Prints p50/p99/max of both, the
ratio of the p99s and the analysis status counts. Bounded: at most ``count`` requests, ``seconds`` + 60 s in all.
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

import httpx

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bench.common import pct  # noqa: E402
from tests.helpers.models import navion_inline_nd  # noqa: E402
from tests.helpers.server import serve  # noqa: E402

LOAD_THREADS = 48  # enough that the schedule holds while queued requests wait (up to 2 s) for a place
LOAD_NICE = 10
PROBE_EVERY = 0.1  # [s]
IDLE_SECONDS = 5.0
SIGMA = {"Cm_q": 30.0, "Cm_alpha": 1.0, "Cn_r": 6.0, "Cl_p": 6.0, "Cn_beta": 1.0, "CL_q": 15.0, "Cn_p": 2.0, "Cl_r": 2.0}


def probe(base: str, seconds: float, out: Any) -> None:
    """In its own process: /healthz every PROBE_EVERY for ``seconds``; the times [s] (and any non-200) to ``out``."""
    times: list[float] = []
    bad = 0
    with httpx.Client(timeout=30) as c:
        c.get(base + "/healthz")  # the connection, opened before timing
        end = time.perf_counter() + seconds
        while time.perf_counter() < end:
            t0 = time.perf_counter()
            ok = c.get(base + "/healthz").status_code == 200
            times.append(time.perf_counter() - t0)
            bad += not ok
            time.sleep(max(0.0, PROBE_EVERY - (time.perf_counter() - t0)))
    out.put((times, bad))


def load(base: str, count: int, seconds: float, out: Any) -> None:
    """In its own process: ``count`` uncertainty requests, the k-th sent at k·seconds/count from the start (or as
    soon as a thread is free), over LOAD_THREADS threads; the status counts to ``out``. At nice LOAD_NICE: it stands
    in for clients on other machines, so its own CPU (48 threads of httpx) should not be what the server waits for."""
    os.nice(LOAD_NICE)
    body = {**navion_inline_nd(), "samples": 2000, "uncertainties": SIGMA}
    codes: dict[int, int] = {}
    lock = threading.Lock()
    start = time.perf_counter() + 0.2
    nxt = iter(range(count))

    def run() -> None:
        with httpx.Client(timeout=60) as c:
            while True:
                with lock:
                    k = next(nxt, None)
                if k is None or time.perf_counter() > start + seconds + 5.0:
                    return
                time.sleep(max(0.0, start + k * seconds / count - time.perf_counter()))
                code = c.post(base + "/api/v1/analysis/uncertainty", json=body).status_code
                with lock:
                    codes[code] = codes.get(code, 0) + 1

    threads = [threading.Thread(target=run) for _ in range(LOAD_THREADS)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(seconds + 60)
    out.put(codes)


def _probe(base: str, seconds: float) -> tuple[list[float], int]:
    q: Any = mp.Queue()
    p = mp.Process(target=probe, args=(base, seconds, q))
    p.start()
    got = q.get(timeout=seconds + 60)
    p.join(10)
    return got  # type: ignore[no-any-return]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--postgres", action="store_true", help="PostgreSQL (STABDB_TEST_POSTGRES_URL) instead of SQLite")
    ap.add_argument("--count", type=int, default=2000, help="uncertainty requests in all")
    ap.add_argument("--seconds", type=float, default=20.0, help="over this many seconds")
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--analysis-processes", type=int, default=None,
                    help="STABDB_ANALYSIS_PROCESSES (default: the server's; 0 computes on the worker's threads)")
    args = ap.parse_args()
    backend = "postgres" if args.postgres else "sqlite"
    rate = args.count / args.seconds * 60.0  # per minute: the limit equals the load's rate
    tmp = Path(tempfile.mkdtemp(prefix="stabdb-health-"))
    env = {"STABDB_RATE_LIMIT_PER_MINUTE": f"{rate:g}", "STABDB_RATE_LIMIT_LOOPBACK": "true"}
    if args.analysis_processes is not None:
        env["STABDB_ANALYSIS_PROCESSES"] = str(args.analysis_processes)
    with serve(backend, tmp, workers=args.workers, **env) as s:
        # the analysis processes are started with the worker: one answer each before timing anything
        for _ in range(args.workers):
            httpx.post(s.base + "/api/v1/analysis/modes", json=navion_inline_nd(), timeout=120).raise_for_status()
        idle, idle_bad = _probe(s.base, IDLE_SECONDS)
        q: Any = mp.Queue()
        loader = mp.Process(target=load, args=(s.base, args.count, args.seconds, q))
        loader.start()
        loaded, loaded_bad = _probe(s.base, args.seconds)
        codes = q.get(timeout=args.seconds + 90)
        loader.join(30)
    ms = 1e3
    print(f"/healthz under {args.count} uncertainty requests (2,000 samples) in {args.seconds:g} s, rate limit "
          f"{rate:g}/min on loopback, {args.workers} worker(s), {backend}, analysis processes "
          f"{'default' if args.analysis_processes is None else args.analysis_processes}:")
    for label, xs, bad in (("idle  ", idle, idle_bad), ("loaded", loaded, loaded_bad)):
        print(f"  {label}: p50 {pct(xs, 50) * ms:6.2f} ms  p99 {pct(xs, 99) * ms:6.2f} ms  max {max(xs) * ms:6.2f} ms  "
              f"over {len(xs)} probes, {sum(x > 0.1 for x in xs)} over 100 ms, {bad} not 200")
    print(f"  ratio of p99s {pct(loaded, 99) / pct(idle, 99):.1f}x (target: loaded p99 < 100 ms); "
          f"analysis answers {dict(sorted(codes.items()))}")


if __name__ == "__main__":
    main()
