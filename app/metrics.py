"""The service's Prometheus metrics, served at ``/metrics`` in the text exposition format (prometheus-client).

With several web workers (`stabdb serve --workers N`) a scrape reaches whichever worker the kernel hands the
connection to, so per-worker numbers would jump between scrapes. The workers therefore run in prometheus-client's
multiprocess mode: `stabdb serve` gives them one directory (PROMETHEUS_MULTIPROC_DIR, emptied before the workers
start, removed after them when it made it), each worker writes its values to files of its own there, and a
scrape sums them (counters and histograms over every worker that ever ran; gauges over the living ones). A
worker removes the gauge files of workers that are gone as it starts, and its own as it stops
(prometheus-client docs, "Multiprocess Mode"). One worker keeps its metrics in memory. The ingest processes count
nothing: the worker that answers an ingest counts its report.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from prometheus_client import (
    CONTENT_TYPE_LATEST,
    REGISTRY,
    CollectorRegistry,
    Counter,
    Gauge,
    Histogram,
    disable_created_metrics,
    generate_latest,
)

from app import read_cache

MULTIPROC_ENV = "PROMETHEUS_MULTIPROC_DIR"
disable_created_metrics()  # type: ignore[no-untyped-call]  # no *_created series beside each counter: nobody here reads them

REQUESTS = Counter("stabdb_http_requests", "HTTP requests answered, by route template, method and status",
                   ["route", "method", "status"])
LATENCY = Histogram("stabdb_http_request_duration_seconds", "Time from a request's arrival to the end of its "
                    "response, by route template [s]", ["route", "method"],
                    buckets=(0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10, 30))
INGEST_BATCHES = Counter("stabdb_ingest_batches", "Ingests and imports answered, by report status "
                         "(committed, dry_run, already_ingested, rejected)", ["status"])
INGEST_ROWS = Counter("stabdb_ingest_rows", "Rows of committed ingests and imports, by outcome", ["outcome"])
CACHE = Counter("stabdb_query_cache_lookups", "Read-cache lookups (curves, interpolations), by result", ["result"])
ANALYSIS = Gauge("stabdb_analysis_requests", "Heavy requests (analysis, reduction) computing or queued for a place",
                 ["state"], multiprocess_mode="livesum")
REFUSALS = Counter("stabdb_heavy_refusals", "Heavy requests refused: rate_limit (429), busy (503)", ["reason"])
DB_CONNECTIONS = Gauge("stabdb_db_connections", "Database connections of the workers' pools: open, and in use "
                       "(checked out)", ["state"], multiprocess_mode="livesum")
WORKERS = Gauge("stabdb_worker_processes", "Web worker processes serving", multiprocess_mode="livesum")
_CACHE_RESULTS = {r: CACHE.labels(r) for r in ("hit", "miss")}
read_cache.LOOKUP_HOOKS.append(lambda result: _CACHE_RESULTS[result].inc())


_children: dict[tuple[str, str, int], tuple[Any, Any]] = {}  # labels() costs more than the count itself


def request_done(route: str, method: str, status: int, elapsed: float) -> None:
    """One answered request (app/observability.py): its count and its time [s]."""
    key = (route, method, status)
    found = _children.get(key)
    if found is None:
        found = _children[key] = (REQUESTS.labels(route, method, str(status)), LATENCY.labels(route, method))
    found[0].inc()
    found[1].observe(elapsed)


def multiprocess_dir() -> Path | None:
    value = os.environ.get(MULTIPROC_ENV)
    return Path(value) if value else None


def render() -> tuple[bytes, str]:
    """The exposition of every metric (summed over the workers in multiprocess mode) and its content type."""
    if multiprocess_dir() is None:
        return generate_latest(REGISTRY), CONTENT_TYPE_LATEST
    from prometheus_client import multiprocess

    registry = CollectorRegistry()
    multiprocess.MultiProcessCollector(registry)  # type: ignore[no-untyped-call]
    return generate_latest(registry), CONTENT_TYPE_LATEST


def worker_started() -> None:
    """In a web worker as it starts: count it, and drop the gauge files of workers that are gone."""
    where = multiprocess_dir()
    if where is not None:
        from prometheus_client import multiprocess

        for f in where.glob("gauge_live*_*.db"):
            pid = f.stem.rpartition("_")[2]
            if pid.isdigit() and not Path(f"/proc/{pid}").exists() and int(pid) != os.getpid():
                multiprocess.mark_process_dead(int(pid))  # type: ignore[no-untyped-call]
    WORKERS.set(1)


def worker_stopping() -> None:
    WORKERS.set(0)
    if multiprocess_dir() is not None:
        from prometheus_client import multiprocess

        multiprocess.mark_process_dead(os.getpid())  # type: ignore[no-untyped-call]


_watching = False


def watch_pools() -> None:
    """Count the connections of every SQLAlchemy pool in this process (the write and read engines, whichever the
    worker makes), once per process."""
    global _watching
    if _watching:
        return
    _watching = True
    from sqlalchemy import event
    from sqlalchemy.pool import Pool

    opened, in_use = DB_CONNECTIONS.labels("open"), DB_CONNECTIONS.labels("in_use")

    def on(name: str, fn: Any) -> None:
        event.listen(Pool, name, fn)

    on("connect", lambda *_a: opened.inc())
    on("close", lambda *_a: opened.dec())
    on("close_detached", lambda *_a: opened.dec())
    on("checkout", lambda *_a: in_use.inc())
    on("checkin", lambda *_a: in_use.dec())


def count_report(status: str, inserted: int, replaced: int, skipped: int) -> None:
    """An ingest or import report the API answers with (app/responses.py)."""
    INGEST_BATCHES.labels(status).inc()
    if status == "committed":
        for outcome, n in (("inserted", inserted), ("replaced", replaced), ("skipped", skipped)):
            if n:
                INGEST_ROWS.labels(outcome).inc(n)


def prepare_multiprocess(workers: int) -> tuple[Path | None, bool]:
    """In `stabdb serve`, before the workers start: with more than one worker (or PROMETHEUS_MULTIPROC_DIR set by
    the operator) the directory the workers share, emptied of another run's files, and whether it was made here
    (then ``finish_multiprocess`` removes it)."""
    where = multiprocess_dir()
    made = False
    if where is None:
        if workers <= 1:
            return None, False
        import tempfile

        where, made = Path(tempfile.mkdtemp(prefix="stabdb-metrics-")), True
        os.environ[MULTIPROC_ENV] = str(where)
    where.mkdir(parents=True, exist_ok=True)
    for f in where.glob("*.db"):
        f.unlink()
    return where, made


def finish_multiprocess(where: Path | None, made: bool) -> None:
    if where is not None and made:
        import shutil

        shutil.rmtree(where, ignore_errors=True)
