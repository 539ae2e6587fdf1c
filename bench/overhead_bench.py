"""Per-request overhead in process, each figure a ratio to its raw baseline timed in the same process.

- A new curve: `curves_cached` for a (configuration, coefficient, Mach, β) never asked before, all three sources
  (123 points), on a fresh read session as the server opens one, against the same 123 values read by one
  SQLAlchemy Core query given the series key (the raw SQL lookup). SQLite, and PostgreSQL when
  STABDB_BENCH_POSTGRES_URL (a server URL; a scratch database is created) is set. Goal: ≤ 8×.
- A stored modal analysis (`app.analysis.service.modes`, a new α each call, seeded bank-to-turn missile) against
  the eigen-decomposition of its own state matrix (`scipy.linalg.eig` with left and right vectors). Goal: ≤ 6×.
- The 1,000-step root locus as Arrow (`studies.root_locus_arrow`, a new α each call) against the batched
  `numpy.linalg.eigvals` of its 1,000 matrices. Goal: ≤ 3×.

The machine is shared: each figure alternates the measured call with its baseline in rounds and reports the
median of the per-round ratios (and the minimum). ``--profile`` prints a cProfile of each instead.
Run: ``python bench/overhead_bench.py [--rounds 7] [--profile] [--only curve,modes,locus]``.
"""

from __future__ import annotations

import argparse
import cProfile
import itertools
import os
import pstats
import statistics
import sys
import tempfile
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from bench.common import new_conditions, scratch_postgres, seeded_sqlite  # noqa: E402
from bench.query_bench import ALPHAS, BETAS, COEFS, MACHS, SOURCES, setup, write_csv  # noqa: E402

CURVE_GOAL, MODES_GOAL, LOCUS_GOAL = 8.0, 6.0, 3.0


# the clock every figure is timed on: wall-clock (perf_counter), or with --clock cpu this process's CPU time
# (process_time), which a machine shared with other jobs inflates far less
CLOCK = [time.perf_counter]


def _median_ms(fn: Callable[[], object], n: int) -> float:
    out = []
    for _ in range(n):
        t0 = CLOCK[0]()
        fn()
        out.append(CLOCK[0]() - t0)
    return statistics.median(out) * 1e3


def rounds(label: str, measured: Callable[[], object], raw: Callable[[], object], n: int, k: int, goal: float,
           profile: bool) -> None:
    """``k`` rounds of ``n`` calls each of ``measured`` and ``raw`` alternated; prints the ratio of the medians."""
    for _ in range(5):
        measured(), raw()
    if profile:
        pr = cProfile.Profile()
        pr.enable()
        for _ in range(n):
            measured()
        pr.disable()
        print(f"--- {label}")
        pstats.Stats(pr).sort_stats(os.environ.get("STABDB_BENCH_SORT", "cumulative")).print_stats(45)
        return
    ratios, ms, base = [], [], []
    for _ in range(k):
        b = _median_ms(raw, n)
        m = _median_ms(measured, n)
        ratios.append(m / b)
        ms.append(m)
        base.append(b)
    r = statistics.median(ratios)
    print(f"{label}: {statistics.median(ms):.3f} ms against {statistics.median(base):.3f} ms raw; ratio median "
          f"{r:.1f}x, min {min(ratios):.1f}x over {k} rounds; goal <= {goal:g}x: {'met' if r <= goal else 'NOT met'}")


def curve_cases(url: str) -> tuple[Iterator[object], Callable[[], object]]:
    """(new curve queries, one call each) and the raw lookup of a curve's 123 values."""
    from sqlalchemy import create_engine, select

    from app.configurations.models import Configuration
    from app.db import make_engine, read_session_scope, set_engine
    from app.derivatives.models import DerivativeValue as dv
    from app.derivatives.models import ValueSeries as vs
    from app.query.curves import CurveQuery, curves_cached

    set_engine(make_engine(url))
    grid = list(itertools.product(COEFS, MACHS, BETAS))
    order = iter(grid)

    def new_curve() -> None:
        coef, m, b = next(order)
        q = CurveQuery(configuration="bench-0", coefficients=(coef,), mach=m, beta_deg=b, alpha_deg=None,
                       offset=(None, None, None), sources=None)
        with read_session_scope() as db:
            out = curves_cached(db, q, "json")
        assert len(out) > 3000, out[:300]

    engine = create_engine(url)
    with engine.connect() as conn:
        cid = conn.execute(select(Configuration.id).where(Configuration.slug == "bench-0")).scalar_one()
    raw_cases = itertools.cycle(grid)
    conn = engine.connect()

    def raw() -> None:
        coef, m, b = next(raw_cases)
        rows = conn.execute(select(dv.source_id, dv.alpha_deg, dv.value).join_from(vs, dv, dv.series_id == vs.id).where(
            vs.configuration_id == cid, vs.coefficient == coef, vs.mach == m, vs.beta_deg == b, vs.offset_x.is_(None),
            vs.offset_y.is_(None), vs.offset_z.is_(None), vs.delta_deg.is_(None)
        ).order_by(dv.source_id, dv.alpha_deg)).all()
        assert len(rows) == len(SOURCES) * len(ALPHAS)

    return new_curve, raw  # type: ignore[return-value]


def curve_store(work: Path, pg: str | None) -> Iterator[tuple[str, str]]:
    csv = work / "grid.csv"
    write_csv(csv, configs=1)
    url = f"sqlite:///{work / 'c.sqlite3'}"
    setup(url, csv, configs=1)
    yield "SQLite", url
    if pg:
        with scratch_postgres(pg) as url_pg:
            setup(url_pg, csv, configs=1)
            yield "PostgreSQL", url_pg


def bench_curves(args: argparse.Namespace) -> None:
    work = Path(tempfile.mkdtemp(prefix="stabdb-bench-overhead-"))
    for label, url in curve_store(work, os.environ.get("STABDB_BENCH_POSTGRES_URL")):
        measured, raw = curve_cases(url)
        # 810 distinct curves: rounds × calls must stay under that so that none is a cache hit
        n = min(args.calls, 810 // (args.rounds + 2) - 5)
        rounds(f"{label}: a new 123-point curve", measured, raw, n, args.rounds, CURVE_GOAL, args.profile)


def bench_modes(args: argparse.Namespace) -> None:
    from scipy import linalg

    from app.analysis.schemas import ModesRequest
    from app.analysis.service import modes, prepare
    from app.dynamics import analyse
    from bench.modes_bench import STORED

    prep = prepare(None, ModesRequest.model_validate(STORED))
    A = np.asarray(prep.model.A)
    fresh = new_conditions(STORED["stored"])
    eig = lambda: linalg.eig(A, left=True, right=True)  # noqa: E731
    core = lambda: analyse(prep.model)  # noqa: E731
    print(f"one scipy.linalg.eig with both vectors {_median_ms(eig, 2000) * 1e3:.1f} µs, the core's whole analysis "
          f"(app.dynamics.analyse: eigen-decomposition, mode figures and names, quartics) "
          f"{_median_ms(core, 500) * 1e3:.1f} µs")
    rounds("stored modal analysis against the core's analysis of its model", lambda: modes(next(fresh)), core,
           args.calls, args.rounds, MODES_GOAL, args.profile)
    rounds("stored modal analysis against one eig with both vectors", lambda: modes(next(fresh)), eig,
           args.calls, args.rounds, MODES_GOAL, args.profile)


def bench_locus(args: argparse.Namespace) -> None:
    from app.analysis import studies
    from app.analysis.schemas import ModesRequest
    from app.analysis.service import prepare
    from app.dynamics.family import affine_family
    from bench.studies_bench import SIGMA, STORED

    prep = prepare(None, ModesRequest.model_validate({"stored": STORED}))
    assert prep.rebuild is not None
    sweep = affine_family(prep.rebuild, prep.nominal, list(SIGMA)).sweep("Cm_q", np.linspace(-1000, 1000, 1000))
    fresh = new_conditions(STORED)
    body = {"stored": STORED, "derivative": "Cm_q", "steps": 1000}
    rounds("1,000-step root locus as Arrow against the batched eigvals of its matrices",
           lambda: studies.root_locus_arrow({**body, **next(fresh)}), lambda: np.linalg.eigvals(sweep),
           max(5, args.calls // 4), args.rounds, LOCUS_GOAL, args.profile)


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--rounds", type=int, default=7)
    p.add_argument("--calls", type=int, default=60)
    p.add_argument("--profile", action="store_true")
    p.add_argument("--only", default="curve,modes,locus")
    p.add_argument("--clock", choices=("wall", "cpu"), default="wall")
    args = p.parse_args()
    if args.clock == "cpu":
        CLOCK[0] = time.process_time
    only = set(args.only.split(","))
    if "modes" in only or "locus" in only:
        url = seeded_sqlite("stabdb-bench-overhead-")
        from app.db import make_engine, set_engine

        set_engine(make_engine(url))
    if "modes" in only:
        bench_modes(args)
    if "locus" in only:
        bench_locus(args)
    if "curve" in only:
        bench_curves(args)


if __name__ == "__main__":
    main()
