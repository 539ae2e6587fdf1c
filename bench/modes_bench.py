"""Modal-analysis latency: the bare eigen-solves, in-process and over HTTP, stored and inline.

Prints p50/p99 of: batched numpy.linalg.eigvals on 8×8 matrices (per matrix), one scipy.linalg.eig with left
and right vectors, one stored analysis in-process (fetch + interpolate ~30 derivatives, build, solve, classify) at a new α
each call, and at one repeated condition (the lookup then comes from the result cache),
the same over HTTP (uvicorn on 127.0.0.1, SQLite seed database), and an inline analysis over HTTP; with the
ratio of each end-to-end time to the bare single eigen-solve measured in the same run.
"""

from __future__ import annotations

import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from scipy import linalg

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from bench.common import RawHttp, new_conditions, pct, seeded_sqlite, server, timeit

STORED = {"stored": {"configuration": "btt-missile", "condition": {"mach": 0.8, "altitude": 3048.0},
                     "motion": {"alpha_deg": 3.0}}}
INLINE = {"inline": {"units": "si", "mass": {"mass": 1247.0, "Ix": 1421.0, "Iy": 4067.0, "Iz": 4786.0, "Ixz": 0.0},
                     "reference": {"S": 17.09, "b": 10.18, "c": 1.737}, "condition": {"V": 53.6, "rho": 1.225},
                     "motion": {"alpha_deg": 0.6}, "axes": "stability", "coefficients": {"CL": 0.41, "CD": 0.05},
                     "derivatives": {"CL_alpha": 4.44, "CD_alpha": 0.33, "Cm_alpha": -0.683, "Cm_alphadot": -4.36,
                                     "CL_q": 3.8, "Cm_q": -9.96, "CY_beta": -0.564, "Cl_beta": -0.074, "Cn_beta": 0.071,
                                     "Cl_p": -0.41, "Cn_p": -0.0575, "Cl_r": 0.107, "Cn_r": -0.125}}}


def main() -> None:
    url = seeded_sqlite("stabdb-bench-modes-")
    from app.analysis.service import modes

    rng = np.random.default_rng(1)
    mats = rng.normal(size=(1000, 8, 8))
    t0 = time.perf_counter()
    for _ in range(10):
        np.linalg.eigvals(mats)
    batched_us = (time.perf_counter() - t0) / 10 / 1000 * 1e6
    single = timeit(lambda: linalg.eig(mats[0], left=True, right=True), 2000)
    in_proc_repeat = timeit(lambda: modes(STORED), 300)
    fresh = new_conditions(STORED["stored"])
    in_proc = timeit(lambda: modes(next(fresh)), 300)
    in_proc_inline = timeit(lambda: modes(INLINE), 300)

    with server(url, 8765) as client:
        assert client.post("/api/v1/analysis/modes", json=STORED).status_code == 200
        httpx_inline = timeit(lambda: client.post("/api/v1/analysis/modes", json=INLINE), 300)
        floor_httpx = timeit(lambda: client.get("/healthz"), 300)
        raw = RawHttp(8765)
        stored_body, inline_body = json.dumps(STORED).encode(), json.dumps(INLINE).encode()
        assert raw.request("POST", "/api/v1/analysis/modes", stored_body)[0] == 200
        http_stored_repeat = timeit(lambda: raw.request("POST", "/api/v1/analysis/modes", stored_body), 300)
        http_stored = timeit(lambda: raw.request("POST", "/api/v1/analysis/modes", json.dumps(next(fresh)).encode()), 300)
        http_inline = timeit(lambda: raw.request("POST", "/api/v1/analysis/modes", inline_body), 300)
        floor_raw = timeit(lambda: raw.request("GET", "/healthz"), 300)
        raw.close()
    base = statistics.median(single)
    print(f"batched numpy eigvals, 8x8:        {batched_us:8.1f} µs per matrix")
    print(f"scipy.linalg.eig left+right, 8x8:   p50 {base * 1e3:8.1f} µs")
    rows = (("stored analysis, in-process", in_proc, 5.0), ("  same condition repeated", in_proc_repeat, None),
            ("inline analysis, in-process", in_proc_inline, None),
            ("stored analysis, HTTP (SQLite)", http_stored, 15.0), ("  same condition repeated", http_stored_repeat, None),
            ("inline analysis, HTTP", http_inline, 3.0))
    for label, xs, target in rows:
        goal = f"  (target p50 <= {target} ms)" if target else ""
        print(f"{label:34s} p50 {pct(xs, 50):7.2f} ms  p99 {pct(xs, 99):7.2f} ms  "
              f"ratio to one eig {pct(xs, 50) / base:6.0f}x{goal}")
    print(f"HTTP floor (/healthz), minimal client: p50 {pct(floor_raw, 50):.2f} ms; with httpx: {pct(floor_httpx, 50):.2f} ms; "
          f"inline analysis with httpx: p50 {pct(httpx_inline, 50):.2f} ms")


if __name__ == "__main__":
    main()
