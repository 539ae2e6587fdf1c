"""Parquet against CSV ingest: the same 1,004,500 rows (the formation grid of bench/lookup_bench.py, long shape) as a
CSV file and as a Parquet file (row groups of 131,072 rows, snappy), each through `stabdb ingest` into a new store,
SQLite and (with STABDB_BENCH_POSTGRES_URL) PostgreSQL, alternating, best of two each. Prints rows/s of each and
the ratio Parquet / CSV (the issue asks for ≥ 1)."""

from __future__ import annotations

import os
import sys
import tempfile
import time
from pathlib import Path

import pyarrow as pa
import pyarrow.csv as pacsv
import pyarrow.parquet as pq

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from bench import lookup_bench  # noqa: E402
from bench.common import cli, scratch_postgres  # noqa: E402


def _load(url: str, path: Path) -> float:
    lookup_bench.setup_store(url)
    t0 = time.perf_counter()
    cli(url, "ingest", str(path))
    return time.perf_counter() - t0


def main() -> None:
    work = Path(tempfile.mkdtemp(prefix="stabdb-bench-parquet-"))
    csv_path, pq_path = work / "grid.csv", work / "grid.parquet"
    n = lookup_bench.write_csv(csv_path)
    table = pacsv.read_csv(csv_path, convert_options=pacsv.ConvertOptions(
        column_types={"configuration": pa.string(), "source": pa.string(), "coefficient": pa.string()}))
    pq.write_table(table, pq_path, row_group_size=131_072, compression="snappy")
    print(f"{n:,} rows: CSV {csv_path.stat().st_size / 1e6:.1f} MB, Parquet {pq_path.stat().st_size / 1e6:.1f} MB")
    engines = [("SQLite", None)]
    pg = os.environ.get("STABDB_BENCH_POSTGRES_URL")
    if pg:
        engines.append(("PostgreSQL", pg))
    for label, server_url in engines:
        times: dict[str, float] = {}
        # alternating, best of two each: the server's state after one load (checkpoints, caches) must not favour
        # whichever format happens to go second
        for rnd, (fmt, path) in enumerate([("CSV", csv_path), ("Parquet", pq_path), ("Parquet", pq_path),
                                           ("CSV", csv_path)]):
            if server_url is None:
                took = _load(f"sqlite:///{work / f'{fmt.lower()}{rnd}.sqlite3'}", path)
            else:
                with scratch_postgres(server_url) as url:
                    took = _load(url, path)
            times[fmt] = min(times.get(fmt, float("inf")), took)
        print(f"{label}: CSV {n / times['CSV']:,.0f} rows/s ({times['CSV']:.2f} s), Parquet "
              f"{n / times['Parquet']:,.0f} rows/s ({times['Parquet']:.2f} s), ratio Parquet/CSV "
              f"{times['CSV'] / times['Parquet']:.2f} (target >= 1)")


if __name__ == "__main__":
    main()
