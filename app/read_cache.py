"""A per-process cache of read answers, keyed on the store version (app/store_version.py).

A read path that caches its answer reads the version first and stores the answer under it: a request that sees a
newer version misses, so an answer is never served after the data it was computed from changed, in any worker
process. The cache is bounded (LRU) and off with STABDB_QUERY_CACHE_ENTRIES=0.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Callable, Hashable
from typing import Any, TypeVar

from sqlalchemy.orm import Session

from app.store_version import current

# Called with "hit" or "miss" on each lookup: the web app's metrics (app/metrics.py) count them; the command line
# never loads prometheus-client for this.
LOOKUP_HOOKS: list[Callable[[str], None]] = []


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
            hit = item is not None and item[0] == version
            if hit:
                self._items.move_to_end(key)
                self.hits += 1
            else:
                self.misses += 1
        for hook in LOOKUP_HOOKS:
            hook("hit" if hit else "miss")
        return item[1] if hit and item is not None else None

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

