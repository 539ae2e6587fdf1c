"""Ingest figures: a 1,000,000-row long CSV ingested end to end vs. the raw engine loaders.

Run: ``make bench`` (or ``.venv/bin/python bench/ingest_bench.py [--rows N] [--no-postgres]``).
Each engine gets a fresh, migrated database. The raw baselines load the same rows into the same
table (same indexes) with ``sqlite3.executemany`` and psycopg binary COPY, from tuples already in
memory, and again into a bare copy of the table (no index, no constraint: what the issue's 670k/450k rows/s
figures measure, and a gauge of the machine's speed in this run); StabDB's figure is from the file on disk,
fully validated, committed. Peak RSS is read from a child process running only the ingest (VmHWM). The
rejected-file check hashes the SQLite file before/after.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

PG_ADMIN = os.environ.get("STABDB_TEST_POSTGRES_URL", "postgresql+psycopg://postgres@127.0.0.1:5432/test")
COEFS = ["Cm_q", "Cm_alpha", "CL_alpha", "Cn_r", "Cl_p", "Cn_beta", "Cl_beta", "CY_beta", "Cm_alphadot", "CL_q",
         "Cn_p", "Cl_r", "CY_p", "CY_r", "Cl_q", "Cn_q", "Cm_p", "Cm_r", "CD_alpha", "Cm_de", "CL", "CD", "Cm", "Cl",
         "Cn", "CY", "Cl_da", "Cn_dr", "Cl_dr", "Cn_da"]


Row = tuple[str, str, str, float, float, float, float, float]


def grid(n: int) -> Iterator[Row]:
    """The first ``n`` rows of a 5,184,000-point grid (3 sources × 30 coefficients × 48 Mach × 3 β × 400 α)."""
    i = 0
    for src in ("bench-measured", "bench-cfd", "bench-estimated"):
        for c in COEFS:
            for m in range(48):
                for b in (-5.0, 0.0, 5.0):
                    for a in range(0, 400):
                        if i >= n:
                            return
                        yield ("bench-cfg", src, c, round(0.1 + 0.07 * m, 3), a * 0.1, b, -0.001 * a + m, 0.01)
                        i += 1
    if i < n:
        raise SystemExit(f"grid holds {i} rows; asked for {n}")


def rows(n: int) -> list[Row]:
    return list(grid(n))


def write_csv(path: Path, n: int, bad_last: bool) -> None:
    """Streamed to disk (a 5M-row file is never a list in memory); ``bad_last`` puts a text cell in the last row."""
    with path.open("w") as f:
        f.write("configuration,source,coefficient,mach,alpha_deg,beta_deg,value,uncertainty\n")
        for i, r in enumerate(grid(n)):
            value = "oops" if bad_last and i == n - 1 else repr(r[6])
            f.write(f"{r[0]},{r[1]},{r[2]},{r[3]!r},{r[4]!r},{r[5]!r},{value},{r[7]!r}\n")


def prepare(url: str) -> tuple[int, dict[str, int], int]:
    from alembic import command
    from sqlalchemy import insert

    from app.configurations.models import Configuration
    from app.db import make_engine
    from app.derivatives.models import IngestBatch
    from app.sources.models import Source
    from tests.helpers.db import alembic_config

    command.upgrade(alembic_config(url), "head")
    eng = make_engine(url)
    now = datetime.now(UTC)
    with eng.begin() as conn:
        cid = conn.execute(insert(Configuration).values(slug="bench-cfg", name="bench", vehicle_kind="aircraft",
                                                        description="", s_ref=1, b_ref=1, c_ref=1, mrp_datum="",
                                                        created_at=now, updated_at=now).returning(Configuration.id)).scalar_one()
        sids = {}
        for s, kind in (("bench-measured", "measured"), ("bench-cfd", "cfd"), ("bench-estimated", "estimated")):
            sids[s] = conn.execute(insert(Source).values(slug=s, kind=kind, name=s, facility="", method="", citation="",
                                                         date="", notes="", created_at=now).returning(Source.id)).scalar_one()
        bid = conn.execute(insert(IngestBatch).values(file_name="raw", sha256="0" * 64, kind="raw", status="committed",
                                                      on_conflict="reject", rows_total=0, rows_inserted=0, rows_replaced=0,
                                                      rows_skipped=0, created_by="", notes="", created_at=now)
                           .returning(IngestBatch.id)).scalar_one()
    eng.dispose()
    return cid, sids, bid


COLS = ("series_id, configuration_id, source_id, coefficient, mach, alpha_deg, beta_deg, value, uncertainty, axes, "
        "batch_id, updated_at")


def _series(data: list) -> list[int]:  # type: ignore[type-arg]
    """Each row's series number (one per source, coefficient, Mach and β: the α-sweep), numbered in file order.
    The raw loaders write derivative_value alone: the series table holds a few thousand rows."""
    ids: dict[tuple[str, str, float, float], int] = {}
    return [ids.setdefault((r[1], r[2], r[3], r[5]), len(ids) + 1) for r in data]


def raw_sqlite(path: Path, data: list, cid: int, sids: dict[str, int], bid: int,  # type: ignore[type-arg]
               bare: bool = False) -> float:
    """``bare``: into a copy of derivative_value without any index or constraint (the issue's own baseline)."""
    import sqlite3

    now = datetime.now(UTC).strftime("%Y-%m-%d %H:%M:%S.%f")
    tuples = [(k, cid, sids[r[1]], r[2], r[3], r[4], r[5], r[6], r[7], "body", bid, now)
              for k, r in zip(_series(data), data, strict=True)]
    con = sqlite3.connect(path, isolation_level=None)
    con.execute("PRAGMA journal_mode=WAL")
    con.execute("PRAGMA synchronous=NORMAL")
    table = "derivative_value"
    if bare:
        table = "bare_value"
        con.execute("CREATE TABLE bare_value AS SELECT * FROM derivative_value WHERE 0")
    t0 = time.perf_counter()
    con.execute("BEGIN")
    con.executemany(f"INSERT INTO {table} ({COLS}) VALUES (?,?,?,?,?,?,?,?,?,?,?,?)", tuples)
    con.execute("COMMIT")
    dt = time.perf_counter() - t0
    con.close()
    return dt


def pg_connect(url: str, autocommit: bool = False) -> Any:
    """A raw psycopg connection to the database of a SQLAlchemy URL."""
    import psycopg
    from sqlalchemy.engine import make_url

    u = make_url(url)
    return psycopg.connect(host=u.host, port=u.port, user=u.username, dbname=u.database, autocommit=autocommit)


def raw_postgres(url: str, data: list, cid: int, sids: dict[str, int], bid: int,  # type: ignore[type-arg]
                 bare: bool = False) -> float:
    """``bare``: into a copy of derivative_value without any index or constraint (the issue's own baseline)."""
    now = datetime.now(UTC)
    tuples = [(k, cid, sids[r[1]], r[2], r[3], r[4], r[5], r[6], r[7], "body", bid, now)
              for k, r in zip(_series(data), data, strict=True)]
    checkpoint(url)
    table = "derivative_value"
    if bare:
        table = "bare_value"
        with pg_connect(url, autocommit=True) as con:
            con.execute("CREATE TABLE bare_value (LIKE derivative_value INCLUDING DEFAULTS)")
    with pg_connect(url) as con:
        t0 = time.perf_counter()
        with con.cursor() as cur, cur.copy(f"COPY {table} ({COLS}) FROM STDIN (FORMAT BINARY)") as cp:
            cp.set_types(["int8", "int4", "int4", "varchar", "float8", "float8", "float8", "float8", "float8", "varchar", "int4",
                          "timestamptz"])
            for t in tuples:
                cp.write_row(t)
        con.commit()
        dt = time.perf_counter() - t0
    return dt


def checkpoint(url: str) -> None:
    """PostgreSQL: flush the dirty pages of earlier loads first, so that no load pays for another's checkpoint."""
    if not url.startswith("postgresql"):
        return
    with pg_connect(url, autocommit=True) as con:
        con.execute("CHECKPOINT")


def ingest_child(url: str, csv: Path) -> dict[str, float]:
    checkpoint(url)
    # peak RSS from VmHWM, which exec resets; ru_maxrss would carry the parent's peak (the in-memory rows) over
    code = ("import json,sys,time\n"
            "def hwm():\n"
            " return next(int(x.split()[1]) / 1024 for x in open('/proc/self/status') if x.startswith('VmHWM'))\n"
            "from app.ingest.service import ingest_file;"
            "from app.ingest.options import IngestOptions;t=time.perf_counter();"
            f"r=ingest_file(open({str(csv)!r},'rb'),'bench.csv',IngestOptions());"
            "print(json.dumps({'status':r.status,'inserted':r.inserted,'errors':r.error_count,"
            "'s':time.perf_counter()-t,'rss_mb':hwm()}))")
    env = {**os.environ, "STABDB_DATABASE_URL": url}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=ROOT, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])  # type: ignore[no-any-return]


STABDB = Path(sys.executable).with_name("stabdb")


def _timed_ingest(csv: Path, env: dict[str, str], *options: str) -> dict[str, float]:
    """``stabdb ingest FILE --json [options]`` timed from process start to exit: its status, rows and seconds."""
    t = time.perf_counter()
    out = subprocess.run([str(STABDB), "ingest", str(csv), "--json", *options], capture_output=True, text=True,
                         env=env, cwd=ROOT)
    dt = time.perf_counter() - t
    rep = json.loads(out.stdout.strip().splitlines()[-1])
    return {"status": rep["status"], "inserted": rep["inserted"], "s": dt}


def cli_child(url: str, csv: Path) -> dict[str, float]:
    """The CLI figure of docs/benchmarks.md: ``stabdb ingest FILE --json`` itself, from process start to exit."""
    checkpoint(url)
    return _timed_ingest(csv, {**os.environ, "STABDB_DATABASE_URL": url})


def cli_server_child(url: str, csv: Path, warm: Path) -> dict[str, float]:
    """``stabdb ingest FILE --server URL --json``, from process start to exit, against a ``stabdb serve`` of the
    same store started beforehand (writes open to loopback) whose ingest process has served one dry run already,
    as a running server's has: the resident process that takes the imports out of the command's path."""
    from tests.helpers.api import wait_ready
    from tests.helpers.server import free_port

    checkpoint(url)
    port = free_port()
    base = f"http://127.0.0.1:{port}"
    env = {**os.environ, "STABDB_DATABASE_URL": url, "STABDB_WRITE_AUTH": "open-local"}
    server = subprocess.Popen([str(STABDB), "serve", "--port", str(port)], env=env, cwd=ROOT,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        wait_ready(base)
        subprocess.run([str(STABDB), "ingest", str(warm), "--server", base, "--dry-run", "--json"], env=env,
                       capture_output=True, check=True)
        return _timed_ingest(csv, env, "--server", base)
    finally:
        server.terminate()
        server.wait(timeout=60)


def sha_file(p: Path) -> str:
    import sqlite3

    con = sqlite3.connect(p)
    con.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    con.close()
    return hashlib.sha256(p.read_bytes()).hexdigest()


def pg_digest(url: str) -> str:
    """Every table's rows, hashed in a fixed order: the logical content of the PostgreSQL database (its files
    also hold dead tuples and sequence counters, which PostgreSQL never rolls back)."""
    h = hashlib.sha256()
    with pg_connect(url) as con:
        tables = [r[0] for r in con.execute("SELECT tablename FROM pg_tables WHERE schemaname = 'public' ORDER BY 1")]
        for t in tables:
            h.update(t.encode())
            for (chunk,) in con.execute(f"SELECT md5(string_agg(x::text, '|' ORDER BY x::text)) FROM {t} x"):
                h.update((chunk or "").encode())
    return h.hexdigest()


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--rows", type=int, default=1_000_000)
    ap.add_argument("--big-rows", type=int, default=5_000_000, help="file for the flat-memory check (0: skip)")
    ap.add_argument("--no-postgres", action="store_true")
    ap.add_argument("--cli-runs", type=int, default=3, help="alternating raw loader / `stabdb ingest` pairs")
    args = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="stabdb-bench-"))
    try:
        run(args, tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)  # a 5M-row run leaves ~1 GB of files behind otherwise


def run(args: argparse.Namespace, tmp: Path) -> None:
    n = args.rows
    good, bad, big = tmp / "good.csv", tmp / "bad.csv", tmp / "big.csv"
    write_csv(good, n, bad_last=False)
    write_csv(bad, n, bad_last=True)
    warm = tmp / "warm.csv"
    write_csv(warm, 100, bad_last=False)
    if args.big_rows:
        write_csv(big, args.big_rows, bad_last=False)
    print(f"{n:,} rows, {good.stat().st_size / 1e6:.1f} MB CSV"
          + (f"; {args.big_rows:,} rows, {big.stat().st_size / 1e6:.0f} MB" if args.big_rows else ""))
    data = rows(n)
    results = {}

    # the raw loader gets its own database: its rows deleted afterwards would leave dead index entries behind
    raw_db, db = tmp / "raw.sqlite3", tmp / "bench.sqlite3"
    ids = prepare(f"sqlite:///{raw_db}")
    raw = raw_sqlite(raw_db, data, *ids)
    bare = raw_sqlite(raw_db, data, *ids, bare=True)
    url = f"sqlite:///{db}"
    prepare(url)
    res = ingest_child(url, good)
    assert res["status"] == "committed" and res["inserted"] == n, res
    before = sha_file(db)
    rej = ingest_child(url, bad)
    unchanged = sha_file(db) == before
    big_res = _big(f"sqlite:///{tmp / 'big.sqlite3'}", big, args.big_rows)

    def sqlite_pair(k: int) -> tuple[float, float, float]:
        raw_k = tmp / f"raw{k}.sqlite3"
        raw_t = raw_sqlite(raw_k, data, *prepare(f"sqlite:///{raw_k}"))
        prepare(cli_url := f"sqlite:///{tmp / f'cli{k}.sqlite3'}")
        cli_t = _cli_ok(cli_child(cli_url, good), n)
        prepare(srv_url := f"sqlite:///{tmp / f'srv{k}.sqlite3'}")
        return raw_t, cli_t, _cli_ok(cli_server_child(srv_url, good, warm), n)

    results["sqlite"] = (raw, bare, res, rej, unchanged, big_res, _best(sqlite_pair, args.cli_runs))

    if not args.no_postgres:
        from tests.helpers.db import create_pg_database, drop_pg_database

        os.environ.setdefault("STABDB_TEST_POSTGRES_URL", PG_ADMIN)
        import tests.helpers.db as tc

        tc.PG_URL = os.environ["STABDB_TEST_POSTGRES_URL"]
        made = []
        try:
            pg_raw = create_pg_database("stabdb_bench_raw")
            try:
                ids = prepare(pg_raw)
                raw = raw_postgres(pg_raw, data, *ids)
                bare = raw_postgres(pg_raw, data, *ids, bare=True)
            finally:  # dropped at once: autovacuum would otherwise work on its 1M new rows during the next load
                drop_pg_database(pg_raw)
            made.append(pg := create_pg_database("stabdb_bench"))
            prepare(pg)
            res = ingest_child(pg, good)
            assert res["status"] == "committed" and res["inserted"] == n, res
            before_pg = pg_digest(pg)
            rej = ingest_child(pg, bad)
            pg_unchanged = pg_digest(pg) == before_pg

            def pg_pair(k: int) -> tuple[float, float]:
                made.append(pg_raw_k := create_pg_database(f"stabdb_bench_raw{k}"))
                raw_t = raw_postgres(pg_raw_k, data, *prepare(pg_raw_k))
                drop_pg_database(made.pop())
                made.append(pg_cli := create_pg_database(f"stabdb_bench_cli{k}"))
                prepare(pg_cli)
                cli_t = _cli_ok(cli_child(pg_cli, good), n)
                drop_pg_database(made.pop())
                made.append(pg_srv := create_pg_database(f"stabdb_bench_srv{k}"))
                prepare(pg_srv)
                srv_t = _cli_ok(cli_server_child(pg_srv, good, warm), n)
                drop_pg_database(made.pop())
                return raw_t, cli_t, srv_t

            cli = _best(pg_pair, args.cli_runs)
            big_res = None
            if args.big_rows:
                made.append(pg_big := create_pg_database("stabdb_bench_big"))
                big_res = _big(pg_big, big, args.big_rows)
            results["postgres"] = (raw, bare, res, rej, pg_unchanged, big_res, cli)
        finally:
            for u in made:
                drop_pg_database(u)

    for engine, (raw, bare, res, rej, unchanged, big_res, cli) in results.items():
        ours = n / res["s"]
        print(f"{engine:9s} raw loader {n / raw:10,.0f} rows/s (bare table {n / bare:,.0f}) | StabDB end-to-end "
              f"{ours:10,.0f} rows/s ({res['s']:.2f} s, ratio to raw {ours / (n / raw):.2f}, to bare "
              f"{ours / (n / bare):.2f}) | peak RSS {res['rss_mb']:.0f} MB | "
              f"rejected file: {rej['status']} in {rej['s']:.2f} s"
              + (f", database file unchanged: {unchanged}" if engine == "sqlite" else
                 f", every table's rows unchanged: {unchanged}"))
        raw_best, cli_best, *server_best = cli
        print(f"{engine:9s} `stabdb ingest` (process start to exit, best of {args.cli_runs} alternating with the raw "
              f"loader) {n / cli_best:,.0f} rows/s ({cli_best:.2f} s) | raw loader best {n / raw_best:,.0f} rows/s "
              f"({raw_best:.2f} s) | ratio {raw_best / cli_best:.2f} (target >= 0.8)")
        for t in server_best:
            print(f"{engine:9s} `stabdb ingest --server` (process start to exit, the file streamed to a running "
                  f"server's ingest process, best of {args.cli_runs}) {n / t:,.0f} rows/s ({t:.2f} s) | ratio to the "
                  f"raw loader's best {raw_best / t:.2f} (target >= 0.8)")
        if big_res is not None:
            print(f"{engine:9s} {args.big_rows:,} rows: {args.big_rows / big_res['s']:,.0f} rows/s, peak RSS "
                  f"{big_res['rss_mb']:.0f} MB ({big_res['rss_mb'] - res['rss_mb']:+.0f} MB against {n:,} rows)")


def _cli_ok(res: dict[str, float], n: int) -> float:
    assert res["status"] == "committed" and res["inserted"] == n, res
    return res["s"]


def _best(pair: Any, runs: int) -> tuple[float, ...]:
    """Best of ``runs`` (raw loader, ``stabdb ingest``[, ``--server``]) rounds, alternating, each on a new
    database: the machine's speed drifts by 10-20 % within minutes, and the minimum of each is the least disturbed
    run of it."""
    times = [pair(k) for k in range(runs)]
    return tuple(min(column) for column in zip(*times, strict=True))


def _big(url: str, path: Path, n: int) -> dict[str, float] | None:
    if not n:
        return None
    prepare(url)
    res = ingest_child(url, path)
    assert res["status"] == "committed" and res["inserted"] == n, res
    return res


if __name__ == "__main__":
    main()
