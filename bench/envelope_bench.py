"""Flight-envelope latency: POST /api/v1/analysis/envelope over 200 conditions, in-process and over HTTP, as a ratio
to the bare eigen-solves (numpy.linalg.eig of the same 200 state matrices, one call each, and batched) timed in the
same process. Target: 200 conditions answer within 2 s. Each timed request is a new one: in process the result
cache is emptied before it, over HTTP its Mach numbers move by 1e-9 (``--runs`` requests, the median).

Two stores of the seed: the Navion's stored derivatives (10 Mach × 20 α, Mach clamped to its one stored Mach), and
the F-16's coefficient tables (10 Mach × 20 α), whose every derivative is a slope derived from the tables.
"""

from __future__ import annotations

import argparse
import contextlib
import itertools
import json
import statistics
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from bench.common import RawHttp, seeded_sqlite, server
from tests.helpers.server import free_port

ALPHAS = [round(-2.0 + 14.0 * i / 19, 4) for i in range(20)]  # -2 … 12 deg
CASES: dict[str, dict[str, Any]] = {
    "Navion, stored derivatives": {"configuration": "navion", "altitude": 609.6, "extrapolate": "nearest",
                                   "mach": [round(0.10 + 0.015 * i, 4) for i in range(10)], "alpha_deg": ALPHAS,
                                   "criteria": {"vehicle_class": "I", "category": "B"}},
    "F-16, slopes from tables": {"configuration": "f-16", "altitude": 3048.0,
                                 "mach": [round(0.2 + 0.05 * i, 4) for i in range(10)], "alpha_deg": ALPHAS,
                                 "criteria": {"vehicle_class": "IV", "category": "A"}},
}


def _matrices(body: dict[str, Any]) -> np.ndarray:
    """The 200 state matrices the envelope solves, built by the same preparation."""
    from app.analysis.envelope import condition_request
    from app.analysis.envelope_schemas import EnvelopeRequest
    from app.analysis.prepare import prepare

    req = EnvelopeRequest.model_validate(body)
    assert req.mach is not None and req.alpha_deg is not None and req.altitude is not None
    mats = [np.asarray(prepare(None, condition_request(req, m, req.altitude, a)).model.A)
            for m in req.mach for a in req.alpha_deg]
    return np.stack(mats)


# the clock every figure is timed on: wall-clock (perf_counter), or with --clock cpu this process's CPU time
# (process_time), which a machine shared with other jobs inflates far less
CLOCK = [time.perf_counter]


def _median_s(fn: Any, n: int, clock: Any = None) -> float:
    clock = clock or CLOCK[0]
    out = []
    for _ in range(n):
        t0 = clock()
        fn()
        out.append(clock() - t0)
    return statistics.median(out)


def _rounds(fn: Any, base: Any, n: int, clock: Any = None) -> tuple[list[float], list[float]]:
    """``n`` rounds of one call of ``fn`` between two medians of 5 calls of ``base``: each call's time [s] and its
    ratio to the round's baseline."""
    times, ratios = [], []
    for _ in range(n):
        b0 = _median_s(base, 5, clock)
        t = _median_s(fn, 1, clock)
        b = statistics.median([b0, _median_s(base, 5, clock)])
        times.append(t)
        ratios.append(t / b)
    return times, ratios


def _spread(times: list[float], ratios: list[float]) -> str:
    return (f"{statistics.median(times) * 1e3:7.0f} ms ({min(times) * 1e3:.0f}-{max(times) * 1e3:.0f}), "
            f"{statistics.median(ratios):4.0f}x ({min(ratios):.0f}-{max(ratios):.0f}x)")


def _moved(body: dict[str, Any]) -> Iterator[bytes]:
    """The request with its Mach numbers moved by 1e-9 more on each call: no condition is one the server's result
    cache answered before (what a new envelope costs, not a repeated one)."""
    for i in itertools.count(1):
        yield json.dumps({**body, "mach": [m + 1e-9 * i for m in body["mach"]]}).encode()


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--runs", type=int, default=3, help="timed requests per case (median)")
    p.add_argument("--no-http", action="store_true", help="in-process only")
    p.add_argument("--clock", choices=("wall", "cpu"), default="wall", help="cpu: in-process figures in CPU time")
    args = p.parse_args()
    if args.clock == "cpu":
        CLOCK[0] = time.process_time
    url = seeded_sqlite("stabdb-bench-envelope-")
    from app.analysis.envelope import envelope
    from app.read_cache import result_cache

    def cold(body: dict[str, Any]) -> None:
        result_cache().clear()  # every request starts from an empty process cache: nothing from the one before
        envelope(body)

    port = free_port()
    rows = []
    with server(url, port) if not args.no_http else contextlib.nullcontext() as client:
        for label, body in CASES.items():
            answer = envelope(body)
            analysed = sum(c.analysed for c in answer.conditions)
            assert len(answer.conditions) == 200, len(answer.conditions)
            mats = _matrices(body)
            eig200 = lambda mats=mats: [np.linalg.eig(a) for a in mats]  # noqa: E731
            single = _median_s(eig200, 20)
            batched = _median_s(lambda mats=mats: np.linalg.eig(mats), 20)
            in_proc = _rounds(lambda body=body: cold(body), eig200, args.runs)
            http: tuple[list[float], list[float]] | None = None
            if client is not None:
                assert client.post("/api/v1/analysis/envelope", json=body).status_code == 200
                raw = RawHttp(port)  # a new connection: the server closes one left idle past its keep-alive
                moved = _moved(body)
                http = _rounds(lambda raw=raw, moved=moved: raw.request("POST", "/api/v1/analysis/envelope",
                                                                        next(moved)), eig200, args.runs,
                               time.perf_counter)  # over HTTP the time is the server's: wall-clock
                raw.close()
            rows.append((label, analysed, single, batched, in_proc, http))
            print(f"{label}: done", flush=True)
    clock = "CPU time" if CLOCK[0] is time.process_time else "wall-clock"
    print(f"200 conditions per request; bare eigen-solves of the same 200 state matrices in this process; in-process "
          f"in {clock}, HTTP in wall-clock; median (min-max) of {args.runs} requests, each a ratio to the 200 single "
          "eig calls timed around it")
    for label, analysed, single, batched, in_proc, http in rows:
        print(f"{label:28s} analysed {analysed:3d}/200  eig x200 {single * 1e3:6.2f} ms  batched eig {batched * 1e3:6.2f} ms"
              f"  in-process {_spread(*in_proc)}" + (f"  HTTP {_spread(*http)}" if http else "")
              + "  (target <= 2000 ms)")


if __name__ == "__main__":
    main()
