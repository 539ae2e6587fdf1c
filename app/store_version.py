"""A store-wide version number, bumped inside every write transaction (read caches key on it: app/read_cache.py).

Every write (ingest commit, batch rollback, configuration, mass-case and source writes, restore) adds one to
``store_version.version`` in the same transaction as its data, just before commit (so the row lock is held
for the shortest time).
"""

from __future__ import annotations

from sqlalchemy import Connection, Integer, text
from sqlalchemy.orm import Mapped, Session, mapped_column

from app.db import Base


class StoreVersion(Base):
    __tablename__ = "store_version"

    id: Mapped[int] = mapped_column(Integer, primary_key=True)
    version: Mapped[int] = mapped_column(Integer, default=0)


_BUMP = text("UPDATE store_version SET version = version + 1 WHERE id = 1")
_READ = text("SELECT version FROM store_version WHERE id = 1")


def bump(conn: Connection | Session) -> None:
    """Mark the store changed; call inside the write's transaction."""
    conn.execute(_BUMP)
    if isinstance(conn, Session):
        conn.info.pop("store_version", None)


def current(db: Session) -> tuple[int, int]:
    """(engine identity, version): one process may hold several engines (tests), each with its own count.

    Read once per transaction: a request's lookups share one reading (a later one in the same transaction would
    at most see a newer version, which only makes a cached answer miss). A read session names its store in
    ``info["store"]`` (app/db.py): the primary's, whether it reads the primary or one of its replicas, which hold
    the same data at the same version."""
    txn = db.get_transaction()
    memo = db.info.get("store_version")
    if txn is not None and memo is not None and memo[0] is txn:
        return memo[1]  # type: ignore[no-any-return]
    # through the Core connection: the ORM's execution context costs more than this one-row read
    version = (db.info.get("store") or id(db.get_bind()), int(db.connection().execute(_READ).scalar() or 0))
    db.info["store_version"] = (db.get_transaction(), version)
    return version
