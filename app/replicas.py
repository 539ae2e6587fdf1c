"""Read replicas: which database a request's reads use (PostgreSQL streaming replication, docs/deployment.md).

With ``STABDB_READ_DATABASE_URL`` set, a read session (app/db.py, ``read_session_factory``: curves, lookups,
interpolations, stored analyses) picks its database at its first statement, once per request:

- the primary, outside an HTTP request (CLI, start-up), inside a request that authorised as a writer or admin
  (``mark_write``: writes and any read inside a write), and when no replica qualifies;
- else a replica, in turn, that answered the last health check, is at most ``STABDB_REPLICA_MAX_LAG_S`` behind,
  and has replayed the store version the client sent in the ``StabDB-Version`` header (read your own writes:
  every write answer carries that header, app/store_version.py).

A poller thread per process checks each replica every ``CHECK_S``: its replayed store version and, when that is
behind the primary's, the time since its last replayed commit (``pg_last_xact_replay_timestamp()``, PostgreSQL
docs, "System Administration Functions", Table 9.89). A database error while reading from a replica marks it down
and the request is run once more on the primary (app/read_routing.py), so a replica that dies costs no 5xx unless the
answer had already started. Cached answers stay keyed by the store version alone (app/read_cache.py): the same
version is the same data on the primary and on every replica.
"""

from __future__ import annotations

import itertools
import logging
import threading
import time
from contextvars import ContextVar
from dataclasses import dataclass, field, replace
from typing import Any

from sqlalchemy import Engine, create_engine, text
from sqlalchemy.engine import make_url
from sqlalchemy.exc import DBAPIError
from sqlalchemy.orm import Session

from app.config import get_settings

log = logging.getLogger("stabdb.replicas")

CHECK_S = 0.5  # between two health checks of the replicas [s]
STALE_S = 5.0  # a health check older than this (the poller stuck on a hung host) counts as down [s]
CONNECT_TIMEOUT_S = 2  # a replica that does not accept a connection within this is down [s]

VERSION = text("SELECT version FROM store_version WHERE id = 1")
_REPLICA = text("SELECT (SELECT version FROM store_version WHERE id = 1), "
                "EXTRACT(EPOCH FROM now() - pg_last_xact_replay_timestamp())")


@dataclass
class Routing:
    """One HTTP request's routing, in a context variable (shared by the threads its endpoint runs on)."""

    wanted: int | None  # the store version the client sent back, or None
    write: bool = False  # the request authorised as a writer or admin: every read in it goes to the primary
    primary_only: bool = False  # a replica failed under this request: its second run reads the primary
    engine: Engine | None = None  # what its read sessions use, chosen at the first read statement
    replica: Replica | None = None  # the replica chosen, if one was


ROUTING: ContextVar[Routing | None] = ContextVar("stabdb_routing", default=None)  # set by app/read_routing.py


def mark_write() -> None:
    """The current request writes (it authorised as a writer or admin): its reads go to the primary, and its
    answer carries the store version."""
    routing = ROUTING.get()
    if routing is not None:
        routing.write = True


@dataclass(frozen=True)
class Health:
    ok: bool = False
    version: int = -1  # the store version the replica has replayed
    lag_s: float = float("inf")  # 0 when it has every version the primary has [s]
    at: float = 0.0  # time.monotonic() of the check


@dataclass
class Replica:
    name: str  # host:port/database (no password), for the logs
    engine: Engine
    health: Health = field(default_factory=Health)

    def usable(self, wanted: int | None, max_lag_s: float, now: float) -> bool:
        h = self.health
        return (h.ok and h.lag_s <= max_lag_s and now - h.at < STALE_S
                and (wanted is None or h.version >= wanted))

    def failed(self, exc: BaseException) -> None:
        """Down until the next health check says otherwise."""
        if self.health.ok:
            log.warning("replica %s failed a read, down until it answers a check: %s", self.name,
                        str(exc).splitlines()[0][:200])
        self.health = replace(self.health, ok=False, at=time.monotonic())


class ReplicaSet:
    """The replicas of one primary, with a poller thread keeping each one's health."""

    def __init__(self, primary: Engine, urls: list[str], max_lag_s: float) -> None:
        self.primary, self.max_lag_s = primary, max_lag_s
        self.replicas = [Replica(make_url(u).render_as_string(hide_password=True).split("@")[-1],
                                 create_engine(u, pool_pre_ping=True, isolation_level="AUTOCOMMIT",
                                               connect_args={"connect_timeout": CONNECT_TIMEOUT_S}))
                         for u in urls]
        self._turn = itertools.count()
        self._stop = threading.Event()
        self._primary_version = -1
        self._thread = threading.Thread(target=self._poll, name="stabdb-replica-health", daemon=True)
        self._thread.start()

    def pick(self, wanted: int | None) -> Replica | None:
        """A usable replica, taking them in turn; None when none is."""
        n, now = len(self.replicas), time.monotonic()
        start = next(self._turn)
        for i in range(n):
            r = self.replicas[(start + i) % n]
            if r.usable(wanted, self.max_lag_s, now):
                return r
        return None

    def check(self) -> None:
        """One round of health checks: the primary's version first, so a replica is never judged ahead of it."""
        try:
            with self.primary.connect() as conn:
                self._primary_version = int(conn.execute(VERSION).scalar() or 0)
        except DBAPIError:
            pass  # the primary down: judge the replicas against the last version it had
        for r in self.replicas:
            try:
                with r.engine.connect() as conn:
                    version, since = conn.execute(_REPLICA).one()
            except DBAPIError as exc:
                if r.health.ok:
                    log.warning("replica %s is down: %s", r.name, str(exc).splitlines()[0][:200])
                r.health = Health(at=time.monotonic())
                continue
            version = int(version or 0)
            lag = 0.0 if version >= self._primary_version else float("inf") if since is None else float(since)
            if not r.health.ok:
                log.info("replica %s answers (store version %d, %.1f s behind)", r.name, version, lag)
            r.health = Health(True, version, lag, time.monotonic())

    def _poll(self) -> None:
        while not self._stop.is_set():
            self.check()
            self._stop.wait(CHECK_S)

    def close(self) -> None:
        self._stop.set()
        self._thread.join(CONNECT_TIMEOUT_S + 1)
        for r in self.replicas:
            r.engine.dispose()


_set: ReplicaSet | None = None
_set_lock = threading.Lock()


def replica_set(primary: Engine) -> ReplicaSet | None:
    """This process's replicas of ``primary`` (STABDB_READ_DATABASE_URL), made on first use; None without any."""
    global _set
    settings = get_settings()
    if not settings.read_urls:
        return None
    with _set_lock:
        if _set is None or _set.primary is not primary:
            if _set is not None:
                _set.close()
            _set = ReplicaSet(primary, settings.read_urls, settings.replica_max_lag_s)
        return _set


def close_replicas() -> None:
    global _set
    with _set_lock:
        if _set is not None:
            _set.close()
        _set = None


def read_engine(primary: Engine) -> Engine:
    """The engine the current request reads from (the module docstring's rules); ``primary`` is the primary's
    read engine."""
    routing = ROUTING.get()
    if routing is None or routing.write or routing.primary_only:
        return primary
    if routing.engine is None:
        replicas = replica_set(primary)
        routing.replica = replicas.pick(routing.wanted) if replicas is not None else None
        routing.engine = routing.replica.engine if routing.replica is not None else primary
    return routing.engine


class ReadSession(Session):
    """A read session whose database is chosen at its first statement, so that the request's dependencies
    (a writer key among them) have all run by then; every later statement uses the same one."""

    def get_bind(self, mapper: Any = None, **kw: Any) -> Any:
        chosen = self.info.get("routed_bind")
        if chosen is None:
            primary = super().get_bind(mapper, **kw)
            chosen = self.info["routed_bind"] = read_engine(primary) if isinstance(primary, Engine) else primary
        return chosen
