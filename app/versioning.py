"""A store-wide version number, bumped inside every write transaction, and a per-process result cache keyed on it.

Every write (ingest commit, batch rollback, configuration, mass-case and source writes, restore) adds one to
``store_version.version`` in the same transaction as its data, just before commit (so the row lock is held
for the shortest time). A read path that caches its answer reads the version first and stores the answer
under it: a request that sees a newer version misses, so an answer is never served after the data it was
computed from changed, in any worker process. The cache is bounded (LRU) and off with
STABDB_QUERY_CACHE_ENTRIES=0.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Callable, Hashable
from typing import Any, TypeVar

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
    at most see a newer version, which only makes a cached answer miss)."""
    txn = db.get_transaction()
    memo = db.info.get("store_version")
    if txn is not None and memo is not None and memo[0] is txn:
        return memo[1]  # type: ignore[no-any-return]
    version = (id(db.get_bind()), int(db.execute(_READ).scalar() or 0))
    db.info["store_version"] = (db.get_transaction(), version)
    return version


class ResultCache:
    """Answers by (key, store version); the least recently used go first beyond ``size`` entries."""

    def __init__(self, size: int) -> None:
        self.size = size
        self._items: OrderedDict[Hashable, tuple[tuple[int, int], Any]] = OrderedDict()
        self._lock = threading.Lock()
        self.hits = self.misses = 0

    def get(self, key: Hashable, version: tuple[int, int]) -> Any | None:
        if self.size <= 0:
            return None
        with self._lock:
            item = self._items.get(key)
            if item is None or item[0] != version:
                self.misses += 1
                return None
            self._items.move_to_end(key)
            self.hits += 1
            return item[1]

    def put(self, key: Hashable, version: tuple[int, int], value: Any) -> None:
        if self.size <= 0:
            return
        with self._lock:
            self._items[key] = (version, value)
            self._items.move_to_end(key)
            while len(self._items) > self.size:
                self._items.popitem(last=False)

    def clear(self) -> None:
        with self._lock:
            self._items.clear()


_CACHE: ResultCache | None = None


def result_cache() -> ResultCache:
    """This process's cache of read answers (curves, interpolations), sized by STABDB_QUERY_CACHE_ENTRIES."""
    global _CACHE
    if _CACHE is None:
        from app.config import get_settings

        _CACHE = ResultCache(get_settings().query_cache_entries)
    return _CACHE


T = TypeVar("T")


def cached(db: Session, key: Hashable, compute: Callable[[], T]) -> T:
    """``compute()``'s answer for ``key``, from this process's cache while the store version is unchanged.

    The version is read before computing, so an answer is filed under a version no newer than its data; an
    exception (a 404, a 422) is raised each time and never cached."""
    version = current(db)
    hit = result_cache().get(key, version)
    if hit is not None:
        return hit  # type: ignore[no-any-return]
    value = compute()
    result_cache().put(key, version, value)
    return value

