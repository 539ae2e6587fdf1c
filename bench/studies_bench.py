"""Root locus, sensitivity and Monte-Carlo latency over HTTP against the bare eigen-solves.

Model: AEDC missile sensitivity's bank-to-turn missile from the seeded SQLite store (M 0.8, 10,000 ft, 5-g turn, so the 8×8
model is fully coupled). Baselines measured in the same run: numpy.linalg.eigvals on the same batch of
matrices (1,000 for the locus, 2,000 for the Monte-Carlo) and one scipy.linalg.eig with left/right vectors
per derivative for the sensitivity table.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from scipy import linalg

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from bench.common import RawHttp, new_conditions, pct, seeded_sqlite, server, timeit

STORED = {"configuration": "btt-missile", "condition": {"mach": 0.8, "altitude": 3048.0},
          "motion": {"alpha_deg": 5.8, "load_factor": 5.0}}
SIGMA = {"Cm_q": 30.0, "Cm_alpha": 1.0, "Cn_r": 6.0, "Cl_p": 6.0, "Cn_beta": 1.0, "CL_q": 15.0, "Cn_p": 2.0, "Cl_r": 2.0}


def main() -> None:
    url = seeded_sqlite("stabdb-bench-studies-")
    from app.analysis.schemas import ModesRequest
    from app.analysis.service import prepare
    from app.dynamics.family import affine_family

    prep = prepare(None, ModesRequest.model_validate({"stored": STORED}))
    assert prep.rebuild is not None
    fam = affine_family(prep.rebuild, prep.nominal, list(SIGMA))
    sweep = fam.sweep("Cm_q", np.linspace(-1000, 1000, 1000))
    bare_locus = timeit(lambda: np.linalg.eigvals(sweep), 50, 5)
    rng = np.random.default_rng(0)
    deltas = rng.standard_normal((2000, len(SIGMA))) * np.array(list(SIGMA.values()))
    mats = fam.matrices(deltas)[0]
    bare_mc = timeit(lambda: np.linalg.eigvals(mats), 50, 5)
    n_sens = len(prep.default_set)
    bare_sens = timeit(lambda: [linalg.eig(prep.model.A, left=True, right=True) for _ in range(1)], 200, 10)
    with server(url, 8768):
        raw = RawHttp(8768)  # a minimal client: httpx's own CPU per request would be timed too

        def post(path: str, body: dict[str, object]) -> None:
            status, data = raw.post_json(path, body)
            assert status == 200, data[:300]

        locus_body = {"stored": STORED, "derivative": "Cm_q", "steps": 1000}
        locus_repeat = timeit(lambda: post("/api/v1/analysis/root-locus", locus_body), 40, 3)
        fresh = new_conditions(STORED)  # a new flight condition each call: the stored lookup is never a cache hit
        locus = timeit(lambda: post("/api/v1/analysis/root-locus", {**locus_body, **next(fresh)}), 40, 3)
        # timed to arrays in the client (numpy per branch), as a notebook would use them
        import json

        import pyarrow as pa

        def parsed_points() -> None:
            status, data = raw.post_json("/api/v1/analysis/root-locus", {**locus_body, **next(fresh)})
            assert status == 200
            for b in json.loads(data)["branches"]:
                np.array([[p["re"], p["im"]] for p in b["points"]])

        def parsed_columnar() -> None:
            status, data = raw.post_json("/api/v1/analysis/root-locus", {**locus_body, **next(fresh), "format": "columnar"})
            assert status == 200
            for b in json.loads(data)["branches"]:
                np.asarray(b["re"]), np.asarray(b["im"])

        def parsed_arrow() -> None:
            status, data = raw.post_json("/api/v1/analysis/root-locus", {**locus_body, **next(fresh)},
                                         accept="application/vnd.apache.arrow.stream")
            assert status == 200
            t = pa.ipc.open_stream(data).read_all()
            t["re"].to_numpy(), t["im"].to_numpy()

        to_points = timeit(parsed_points, 30, 3)
        to_columnar = timeit(parsed_columnar, 30, 3)
        to_arrow = timeit(parsed_arrow, 30, 3)
        sizes = [len(raw.post_json("/api/v1/analysis/root-locus", {**locus_body, **extra}, accept=acc)[1])
                 for extra, acc in (({}, None), ({"format": "columnar"}, None),
                                    ({}, "application/vnd.apache.arrow.stream"))]
        sens = timeit(lambda: post("/api/v1/analysis/sensitivity", next(fresh)), 60, 5)
        mc = timeit(lambda: post("/api/v1/analysis/uncertainty", {**next(fresh), "samples": 2000, "uncertainties": SIGMA}),
                    40, 3)
    print(f"bare batched eigvals, 1,000 8x8:      p50 {pct(bare_locus, 50):7.2f} ms")
    print(f"root locus 1,000 steps, HTTP:          p50 {pct(locus, 50):7.2f} ms  p99 {pct(locus, 99):7.2f} ms  "
          f"ratio {pct(locus, 50) / pct(bare_locus, 50):5.1f}x  (target p50 <= 40 ms; a new condition each call)")
    print(f"  the same request repeated:           p50 {pct(locus_repeat, 50):7.2f} ms  (stored lookup from the result cache)")
    for label, times, size, target in (("points JSON", to_points, sizes[0], 40), ("columnar JSON", to_columnar, sizes[1], 40),
                                       ("Arrow IPC", to_arrow, sizes[2], 25)):
        ratio = pct(times, 50) / pct(bare_locus, 50)
        print(f"  to parsed arrays, {label:13s}:    p50 {pct(times, 50):7.2f} ms  ratio {ratio:5.1f}x  "
              f"{size / 1e6:5.2f} MB  (target <= {target} ms)")
    print(f"one eig with left+right vectors:       p50 {pct(bare_sens, 50) * 1e3:7.1f} µs")
    print(f"sensitivity table ({n_sens} derivatives), HTTP: p50 {pct(sens, 50):7.2f} ms  p99 {pct(sens, 99):7.2f} ms  "
          f"ratio {pct(sens, 50) / pct(bare_sens, 50):5.0f}x  (target <= 20 ms)")
    print(f"bare batched eigvals, 2,000 8x8:      p50 {pct(bare_mc, 50):7.2f} ms")
    print(f"uncertainty 2,000 samples, HTTP:       p50 {pct(mc, 50):7.2f} ms  p99 {pct(mc, 99):7.2f} ms  "
          f"ratio {pct(mc, 50) / pct(bare_mc, 50):5.1f}x  (target <= 150 ms)")


if __name__ == "__main__":
    main()
