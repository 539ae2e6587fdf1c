"""Lookups on a formation-flight grid of 1,004,500 values, SQLite and PostgreSQL.

Grid (the shape of the SACCON formation studies, denser): one flying-wing configuration, one CFD source,
10 coefficients × 49 lateral offsets (7 offset_x × 7 offset_y, offset_z 0) × 10 Mach × 5 β × 41 α, loaded with
`stabdb ingest`. Measured over HTTP (uvicorn, 127.0.0.1, a minimal keep-alive client), each call at a new
condition so no answer comes from the result cache:

- one interpolated value, off-grid in Mach, β, offset_x, offset_y and α (offset_z has one breakpoint): p50/p99;
- one stored modal analysis at an off-grid formation offset (the ten coefficients at one condition): p50/p99;
- the raw baseline: the same 64 bracketing values read by one SQLAlchemy Core query that is given the
  breakpoints (what a hand-written lookup that already knew the grid would do), and the ratio to it.

PostgreSQL runs when STABDB_BENCH_POSTGRES_URL (a server URL; a scratch database is created) is set.
"""

from __future__ import annotations

import bisect
import json
import os
import random
import sys
import tempfile
import time
from pathlib import Path
from urllib.parse import urlencode

from sqlalchemy import create_engine, select

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from bench.common import RawHttp, cli, pct, scratch_postgres, server  # noqa: E402

COEFS = ["CL_alpha", "CD_alpha", "Cm_alpha", "CY_beta", "Cl_beta", "Cn_beta", "Cm_q", "Cl_p", "Cn_r", "Cl_r"]
OFFSET_X = [-3.0, -2.0, -1.0, 0.0, 1.0, 2.0, 3.0]  # [spans]
OFFSET_Y = [0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5]
MACHS = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]
BETAS = [-8.0, -4.0, 0.0, 4.0, 8.0]
ALPHAS = [float(a) for a in range(-10, 31)]
CONFIG, SOURCE = "bench-formation", "bench-formation-cfd"
BASE = {"CL_alpha": 3.1, "CD_alpha": 0.2, "Cm_alpha": -0.4, "CY_beta": -0.3, "Cl_beta": -0.08, "Cn_beta": 0.06,
        "Cm_q": -1.9, "Cl_p": -0.35, "Cn_r": -0.1, "Cl_r": 0.05}


def write_csv(path: Path) -> int:
    n = 0
    with path.open("w") as f:
        f.write("configuration,source,coefficient,mach,alpha_deg,beta_deg,offset_x,offset_y,offset_z,value,uncertainty\n")
        for coef in COEFS:
            for ox in OFFSET_X:
                for oy in OFFSET_Y:
                    for m in MACHS:
                        for b in BETAS:
                            head = f"{CONFIG},{SOURCE},{coef},{m:g}"
                            base = BASE[coef] * (1 + 0.1 * m) * (1 - 0.05 / (1 + ox * ox + oy * oy))
                            f.writelines(f"{head},{a:g},{b:g},{ox:g},{oy:g},0,{base * (1 + 0.002 * a):.6g},0.01\n"
                                         for a in ALPHAS)
                            n += len(ALPHAS)
    return n


def setup(url: str, csv_path: Path) -> None:
    setup_store(url)
    t0 = time.perf_counter()
    cli(url, "ingest", str(csv_path))
    print(f"  loaded in {time.perf_counter() - t0:.1f} s")


def setup_store(url: str) -> None:
    """A migrated store with the formation configuration (and its mass case) and source, no values yet."""
    cli(url, "db", "upgrade")
    os.environ["STABDB_DATABASE_URL"] = url
    from app.config import get_settings

    get_settings.cache_clear()
    from app.configurations.schemas import ConfigurationIn, MassCaseIn
    from app.configurations.service import create_configuration
    from app.db import make_engine, session_scope, set_engine
    from app.sources.schemas import SourceIn
    from app.sources.service import create_source

    set_engine(make_engine(url))
    with session_scope() as db:
        create_configuration(db, ConfigurationIn(
            slug=CONFIG, name="wingman of a flying-wing pair", vehicle_kind="flying_wing", s_ref=0.77, b_ref=1.53,
            c_ref=0.48, mass_cases=[MassCaseIn(name="nominal", mass=20.0, ix=1.1, iy=1.4, iz=2.4, ixz=0.0)]))
        create_source(db, SourceIn(slug=SOURCE, kind="cfd", name="formation CFD (synthetic)"))


def _around(xs: list[float], x: float) -> list[float]:
    i = bisect.bisect_left(xs, x)
    return [xs[i - 1], xs[i]]


def cases(n: int) -> list[tuple[float, float, float, float, float]]:
    """Conditions off-grid in Mach, β, offset_x, offset_y and α, none twice."""
    rnd = random.Random(11)

    def off(xs: list[float]) -> float:
        i = rnd.randrange(len(xs) - 1)
        return xs[i] + (xs[i + 1] - xs[i]) * rnd.uniform(0.1, 0.9)

    return [(off(MACHS), off(BETAS), off(OFFSET_X), off(OFFSET_Y), off(ALPHAS)) for _ in range(n)]


def measure(url: str, label: str, port: int) -> None:
    n = int(os.environ.get("STABDB_BENCH_CALLS", "400"))  # calls per figure (the first 20 are warm-up)
    engine = create_engine(url)
    from app.derivatives.models import DerivativeValue as dv
    from app.derivatives.models import ValueSeries as vs

    conds = cases(n)
    raw = []
    with engine.connect() as conn:
        for m, b, ox, oy, a in conds:
            t0 = time.perf_counter()
            rows = conn.execute(select(dv.value).join_from(vs, dv, dv.series_id == vs.id).where(
                vs.coefficient == "Cm_q", vs.mach.in_(_around(MACHS, m)), vs.beta_deg.in_(_around(BETAS, b)),
                vs.offset_x.in_(_around(OFFSET_X, ox)), vs.offset_y.in_(_around(OFFSET_Y, oy)), vs.offset_z == 0.0,
                dv.alpha_deg.in_(_around(ALPHAS, a)))).all()
            raw.append((time.perf_counter() - t0) * 1e3)
            assert len(rows) == 32, len(rows)
    with server(url, port):
        client = RawHttp(port)
        interp, modes = [], []
        for i, (m, b, ox, oy, a) in enumerate(conds):
            q = {"configuration": CONFIG, "coefficient": "Cm_q", "mach": m, "alpha_deg": a, "beta_deg": b,
                 "offset_x": ox, "offset_y": oy, "offset_z": 0.0}
            t0 = time.perf_counter()
            status, data = client.request("GET", "/api/v1/values/interpolate?" + urlencode(q))
            dt = (time.perf_counter() - t0) * 1e3
            assert status == 200, data[:300]
            assert len(json.loads(data)["points_used"]) == 32, data[:300]
            if i >= 20:
                interp.append(dt)
            body = json.dumps({"stored": {
                "configuration": CONFIG, "condition": {"mach": m, "altitude": 1000.0}, "motion": {"alpha_deg": a},
                "beta_deg": 0.0, "offset": [ox, oy, 0.0], "allow_missing": True}}).encode()
            t0 = time.perf_counter()
            status, data = client.request("POST", "/api/v1/analysis/modes", body)
            dt = (time.perf_counter() - t0) * 1e3
            assert status == 200, data[:500]
            if i >= 20:
                modes.append(dt)
    base = pct(raw[20:], 50)
    print(f"{label}: raw read of the 32 bracketing values of one coefficient (Core, breakpoints given) "
          f"p50 {base:.3f} ms")
    print(f"{label}: interpolated value over HTTP, off-grid everywhere  p50 {pct(interp, 50):.2f} ms  "
          f"p99 {pct(interp, 99):.2f} ms  ratio {pct(interp, 50) / base:.1f}x  (target p50 <= 3 ms SQLite, 5 ms PG)")
    print(f"{label}: stored modal analysis at a formation offset     p50 {pct(modes, 50):.2f} ms  "
          f"p99 {pct(modes, 99):.2f} ms  (target p50 <= 10 ms)")


def main() -> None:
    work = Path(tempfile.mkdtemp(prefix="stabdb-bench-lookup-"))
    csv_path = work / "formation.csv"
    n = write_csv(csv_path)
    print(f"{n:,} values generated")
    url = f"sqlite:///{work / 'f.sqlite3'}"
    setup(url, csv_path)
    measure(url, "SQLite", 8776)
    pg = os.environ.get("STABDB_BENCH_POSTGRES_URL")
    if pg:
        with scratch_postgres(pg) as url_pg:
            setup(url_pg, csv_path)
            measure(url_pg, "PostgreSQL", 8777)


if __name__ == "__main__":
    main()
