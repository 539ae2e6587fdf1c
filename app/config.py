"""One settings object for the whole service (pydantic-settings, env prefix ``STABDB_``)."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import Field, IPvAnyNetwork, ValidationInfo, field_validator
from pydantic_settings import BaseSettings, NoDecode, SettingsConfigDict

REPO_ROOT = Path(__file__).resolve().parent.parent


def _split_urls(value: str) -> list[str]:
    return [u.strip() for u in value.split(",") if u.strip()]


class Settings(BaseSettings):
    model_config = SettingsConfigDict(env_prefix="STABDB_", extra="ignore")

    database_url: str = Field(
        default="sqlite:///./stabdb.sqlite3",
        description="SQLAlchemy URL: sqlite:///path or postgresql+psycopg://user@host:port/db",
    )
    max_upload_mb: float = Field(default=512.0, gt=0, description="Largest accepted upload [MiB]")
    seed_dir: Path = Field(default=REPO_ROOT / "seed_data")
    frontend_dir: Path = Field(default=REPO_ROOT / "frontend")
    error_list_cap: int = Field(default=1000, ge=1, description="Errors returned per report")
    ingest_chunk_rows: int = Field(default=4096, ge=1024, description=(
        "Rows per ingest chunk; about four chunks are in memory at once (reading, queued, writing), so this "
        "bounds the ingest's memory"))
    spool_dir: Path | None = Field(default=None, description="Where uploads are spooled (tmp dir)")
    parquet_max_row_group_mb: float = Field(default=512.0, gt=0, description=(
        "Largest Parquet row group an ingest reads [MiB, uncompressed as the file's footer states]; larger is "
        "refused before any data is read (a small file can hold a huge row group)"))
    bootstrap_admin_key_file: Path | None = Field(default=None, description=(
        "A file holding the first admin key (a container secret): `stabdb keys bootstrap` registers it while the "
        "store has no admin key; without it a new key is printed once"))
    ingest_processes: int = Field(default=2, ge=0, description=(
        "Processes per web worker that ingest uploaded files (each has its own interpreter lock, so a large "
        "ingest neither stalls the worker's other requests nor waits for them); 0 ingests in the worker itself"))
    ingest_nice: int = Field(default=10, ge=0, le=19, description=(
        "CPU niceness the ingest processes add to their own (nice(2)): requests served during a large ingest "
        "keep the cores first; 0 leaves them at the web worker's priority"))
    ingest_duty: float = Field(default=0.33, gt=0.0, le=1.0, description=(
        "Share of the time an ingest spends writing while other work keeps the host's cores busy "
        "(STABDB_INGEST_BUSY_CORES): after each COPY batch (STABDB_INGEST_CHUNK_ROWS rows) it pauses for "
        "(1/duty - 1) times the batch's write, so reads served from the same cores keep more of them "
        "(app/ingest/pacing.py; docs/benchmarks.md, reads during an ingest); 1 writes without pausing"))
    ingest_busy_cores: float = Field(default=0.5, ge=0.0, description=(
        "Cores [count] the rest of the host must keep busy (/proc/stat less the ingest's own process and database "
        "backend, over 0.2 s) for a paced ingest (STABDB_INGEST_DUTY < 1) to pause after a batch; below it the "
        "ingest writes at full speed; 0 pauses after every batch"))
    ingest_nice_backend: bool = Field(default=False, description=(
        "Also lower the priority of the PostgreSQL backend process that runs an ingest's COPY (by its pid, "
        "setpriority(2)); only the process of this host that holds the server end of the ingest's own "
        "connection, and only when this user may renice it (root, or the server's own user); otherwise skipped "
        "(logged)"))
    reuse_port: bool = Field(default=True, description=(
        "`stabdb serve --workers N` on Linux: a listening socket per worker (SO_REUSEPORT), the kernel spreading "
        "new connections over the workers; false: one socket every worker shares, where the first worker to "
        "accept takes every waiting connection (app/listening.py)"))
    write_auth: Literal["required", "open-local"] = Field(
        default="required",
        description="required: every write needs a writer key (production); open-local: writes from 127.0.0.1/::1 "
                    "need no key (development; never behind a reverse proxy on the same host)")
    query_cache_entries: int = Field(default=1024, ge=0, description="curve and interpolation answers kept per process "
                                     "(invalidated by any write through the store version); 0 turns the cache off")
    read_auth: Literal["open", "required"] = Field(default="open", description="required: reads need any valid key")
    max_json_mb: float = Field(default=2.0, gt=0, description="Largest JSON (or other non-upload) request body [MiB]")
    max_unzipped_mb: float = Field(default=64.0, gt=0, description=(
        "Largest total a zip of runs may unpack to [MiB]; each member is also capped at this, read as a stream"))
    analysis_concurrency: int = Field(default=1, ge=1, description=(
        "Analysis and reduction requests computed at once per worker (one per core with one worker per core keeps "
        "/healthz and reads answering); more wait in the queue"))
    analysis_processes: int = Field(default=1, ge=0, description=(
        "Processes per web worker that compute the analysis and reduction requests (started with the worker), so "
        "a computation never holds the interpreter lock the worker's event loop needs; 0 computes on the worker's "
        "threads"))
    analysis_queue: int = Field(default=8, ge=0, description=(
        "Heavy requests per worker that may wait (up to 2 s) for a place; beyond it a 503 with Retry-After"))
    analysis_max_points: int = Field(default=20_000, ge=100, description=(
        "Budget of one analysis request: locus derivatives × steps (and 5× this in response samples; 50 per "
        "envelope condition)"))
    rate_limit_per_minute: float = Field(default=120.0, ge=0, description=(
        "Heavy requests (analysis, reduction) a minute per key, or per address without one; 0 turns it off"))
    rate_limit_loopback: bool = Field(default=False, description="also rate-limit clients on 127.0.0.1/::1")
    trusted_proxies: Annotated[tuple[IPvAnyNetwork, ...], NoDecode] = Field(default=(), description=(
        "Reverse proxies (addresses or networks, comma-separated) whose X-Forwarded-For / Forwarded headers name "
        "the client (app/proxy.py); empty: no header is believed"))
    log_format: Literal["text", "json"] = Field(default="text", description=(
        "text: log lines for people; json: one JSON object a line, each with the request id of its request"))
    metrics_auth: Literal["open", "required"] = Field(default="open", description=(
        "who may read /metrics: open, or required (any valid key, e.g. a reader key for the scraper)"))
    datcom: Path | None = Field(default=None, description=(
        "The Digital DATCOM executable an estimate may run as its engine (`stabdb estimate --engine "
        "digital-datcom`, the estimate route's engine field); unset: that engine is refused. Only this setting (or "
        "the CLI's --datcom) names it, never an API client"))
    datcom_timeout_s: float = Field(default=30.0, gt=0, le=600, description=(
        "Longest a Digital DATCOM run may take [s]; then it is killed and the estimate answers 504"))

    @field_validator("trusted_proxies", mode="before")
    @classmethod
    def _comma_separated(cls, value: Any) -> Any:
        return [p.strip() for p in value.split(",") if p.strip()] if isinstance(value, str) else value

    read_database_url: str = Field(default="", description=(
        "PostgreSQL streaming replicas of STABDB_DATABASE_URL, comma separated: reads go to one of them, writes and "
        "any read inside a write to the primary (app/replicas.py); empty: every request uses the primary"))
    replica_max_lag_s: float = Field(default=5.0, gt=0, description=(
        "A replica further behind the primary than this [s] is skipped (reads go to another one, or the primary)"))

    @field_validator("read_database_url")
    @classmethod
    def _replicas_on_postgres(cls, value: str, info: ValidationInfo) -> str:
        """Replicas are PostgreSQL's streaming standbys of a PostgreSQL primary: SQLite has none, refused here."""
        urls = _split_urls(value)
        for name, url in (("STABDB_DATABASE_URL", str(info.data.get("database_url", ""))),
                          *(("STABDB_READ_DATABASE_URL", u) for u in urls)):
            if urls and not url.startswith("postgresql"):
                raise ValueError(f"STABDB_READ_DATABASE_URL needs PostgreSQL (streaming replicas of a PostgreSQL "
                                 f"primary), and {name} is {url.split(':', 1)[0]!r}: unset STABDB_READ_DATABASE_URL")
        return value

    @property
    def read_urls(self) -> list[str]:
        """STABDB_READ_DATABASE_URL as a list (empty entries dropped)."""
        return _split_urls(self.read_database_url)

    @property
    def max_upload_bytes(self) -> int:
        return int(self.max_upload_mb * 1024 * 1024)

    @property
    def max_json_bytes(self) -> int:
        return int(self.max_json_mb * 1024 * 1024)

    @property
    def max_unzipped_bytes(self) -> int:
        return int(self.max_unzipped_mb * 1024 * 1024)


@lru_cache(maxsize=1)
def get_settings() -> Settings:
    return Settings()
