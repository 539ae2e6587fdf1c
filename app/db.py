"""Engine, sessions and the declarative base shared by every domain package."""

from __future__ import annotations

from collections.abc import AsyncIterator, Iterator
from contextlib import contextmanager
from typing import Any

from sqlalchemy import Engine, MetaData, create_engine, event
from sqlalchemy.orm import DeclarativeBase, Session, sessionmaker

from app.config import get_settings

NAMING = {
    "ix": "ix_%(table_name)s_%(column_0_N_name)s",
    "uq": "uq_%(table_name)s_%(column_0_N_name)s",
    "ck": "ck_%(table_name)s_%(constraint_name)s",
    "fk": "fk_%(table_name)s_%(column_0_name)s_%(referred_table_name)s",
    "pk": "pk_%(table_name)s",
}


class Base(DeclarativeBase):
    metadata = MetaData(naming_convention=NAMING)


def _sqlite_pragmas(dbapi_conn: Any, _record: Any) -> None:
    cur = dbapi_conn.cursor()
    cur.execute("PRAGMA foreign_keys=ON")
    cur.execute("PRAGMA journal_mode=WAL")
    cur.execute("PRAGMA synchronous=NORMAL")
    cur.execute("PRAGMA busy_timeout=30000")
    cur.execute("PRAGMA temp_store=FILE")
    cur.close()


def make_engine(url: str | None = None, **kw: Any) -> Engine:
    url = url or get_settings().database_url
    if url.startswith("sqlite"):
        engine = create_engine(url, connect_args={"check_same_thread": False, "timeout": 30}, **kw)
        event.listen(engine, "connect", _sqlite_pragmas)
        # pysqlite's own transaction handling defers BEGIN; take control so a write
        # transaction is one real BEGIN ... COMMIT (all-or-nothing ingests).
        @event.listens_for(engine, "connect")
        def _no_autobegin(dbapi_conn: Any, _r: Any) -> None:
            dbapi_conn.isolation_level = None

        @event.listens_for(engine, "begin")
        def _begin(conn: Any) -> None:
            conn.exec_driver_sql("BEGIN")

        return engine
    return create_engine(url, pool_pre_ping=True, **kw)


_engine: Engine | None = None
_sessionmaker: sessionmaker[Session] | None = None
_read: tuple[Engine, Engine, sessionmaker[Session]] | None = None  # (the engine it reads, read engine, sessions)


def get_engine() -> Engine:
    global _engine, _sessionmaker
    if _engine is None:
        _engine = make_engine()
        _sessionmaker = sessionmaker(_engine, expire_on_commit=False)
    return _engine


def engine_url() -> str:
    """The app's database URL, password included, for the processes that open their own engine on it."""
    return get_engine().url.render_as_string(hide_password=False)


def set_engine(engine: Engine) -> None:
    """Point the app at another engine (tests, CLI ``--database-url``)."""
    global _engine, _sessionmaker
    _engine = engine
    _sessionmaker = sessionmaker(engine, expire_on_commit=False)
    if _read is not None and _read[0] is not engine:
        _drop_read_engine()


def dispose_engines() -> None:
    """Close every pooled connection of the app's engine and of its read engine (SQLite checkpoints its WAL)."""
    _drop_read_engine()
    if _engine is not None:
        _engine.dispose()


def _drop_read_engine() -> None:
    global _read
    from app.replicas import close_replicas

    close_replicas()
    if _read is not None and _read[1] is not _read[0]:
        _read[1].dispose()
    _read = None


def read_session_factory() -> sessionmaker[Session]:
    """Sessions for requests that only read (curves, lookups, stored analyses).

    On PostgreSQL their connections run in autocommit, from a pool of their own: no BEGIN before the first
    statement and no ROLLBACK when the connection goes back to the pool, two of a stored analysis's five round
    trips (measured in docs/benchmarks_history.md, Session 10, "Reads without a transaction"). What a read
    sees does not change: under READ COMMITTED, PostgreSQL's default and ours, every statement takes its own
    snapshot inside a transaction too, and the read cache reads the store version before the data either way
    (app/read_cache.py). Nothing that writes may use these sessions: writes go through the ingest path and
    the services' own transactions on ``get_engine()``. On SQLite the read sessions are the ordinary ones.

    On PostgreSQL a read session picks its database at its first statement: a streaming replica when
    STABDB_READ_DATABASE_URL names any and the request may read one, else the primary (app/replicas.py). Its
    ``info["store"]`` names the primary, so cached answers are keyed alike wherever they were read."""
    global _read
    engine = get_engine()
    if _read is None or _read[0] is not engine:
        _drop_read_engine()
        if engine.dialect.name == "postgresql":
            from app.replicas import ReadSession

            reader = create_engine(engine.url, pool_pre_ping=True, isolation_level="AUTOCOMMIT")
            sessions: sessionmaker[Session] = sessionmaker(reader, class_=ReadSession, expire_on_commit=False,
                                                           info={"store": id(reader)})
        else:
            reader = engine
            sessions = sessionmaker(reader, expire_on_commit=False)
        _read = (engine, reader, sessions)
    return _read[2]


def session_factory() -> sessionmaker[Session]:
    get_engine()
    assert _sessionmaker is not None
    return _sessionmaker


async def get_session() -> AsyncIterator[Session]:
    """FastAPI dependency: one session per request; services decide when to commit.

    An async generator so FastAPI does not spend two thread-pool hops on it: creating a Session does no I/O
    (the connection is checked out on first use, inside the endpoint's worker thread)."""
    with session_factory()() as session:
        yield session


@contextmanager
def session_scope() -> Iterator[Session]:
    with session_factory()() as session:
        yield session


async def get_read_session() -> AsyncIterator[Session]:
    """FastAPI dependency for routes that only read: a session from ``read_session_factory``."""
    with read_session_factory()() as session:
        yield session


@contextmanager
def read_session_scope() -> Iterator[Session]:
    with read_session_factory()() as session:
        yield session
