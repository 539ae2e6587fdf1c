"""A write that lost to a concurrent one, run again from its start (deadlock victims, SQLite's busy lock)."""

from __future__ import annotations

import logging
import random
import sqlite3
import time
from collections.abc import Callable
from typing import TypeVar

from app.errors import Unavailable

log = logging.getLogger("stabdb.ingest")
WRITE_ATTEMPTS = 4  # a write that lost to a concurrent one is run again, from the start, this many times in all
TRANSIENT_SQLSTATES = ("40P01", "40001")  # deadlock_detected, serialization_failure (PostgreSQL, Appendix A)


def is_unique_violation(exc: BaseException) -> bool:
    """psycopg's UniqueViolation (SQLSTATE 23505), matched without importing the driver: the CLI ingesting into
    SQLite does not load it at start-up. Raw-driver errors (COPY, executemany) are not wrapped by SQLAlchemy."""
    return getattr(exc, "sqlstate", None) == "23505"


def is_transient(exc: BaseException) -> bool:
    """The transaction lost to a concurrent one and may simply be run again: PostgreSQL aborted it as a deadlock
    or serialization victim, or SQLite's write lock stayed taken past busy_timeout ("database is locked",
    SQLITE_BUSY). Raw-driver errors (COPY, executemany) come unwrapped, the others inside SQLAlchemy's."""
    orig = getattr(exc, "orig", None) or exc
    if getattr(orig, "sqlstate", None) in TRANSIENT_SQLSTATES:
        return True
    if isinstance(orig, sqlite3.OperationalError):
        message = str(orig).lower()
        return "locked" in message or "busy" in message
    return False


T = TypeVar("T")


def retrying(what: str, attempt: Callable[[int], T]) -> T:
    """``attempt(n)`` for n = 1, 2, …, each a whole transaction, until one ends without losing to a concurrent
    write (``is_transient``); a short random pause between, so two victims do not meet again at once. After
    WRITE_ATTEMPTS lost ones: a 503, and nothing written (each attempt rolled back whole)."""
    for n in range(1, WRITE_ATTEMPTS + 1):
        try:
            return attempt(n)
        except Exception as exc:
            if not is_transient(exc):
                raise
            reason = str(getattr(exc, "orig", None) or exc).splitlines()[0][:200]
            if n == WRITE_ATTEMPTS:
                log.warning("%s lost to concurrent writes %d times; giving up: %s", what, n, reason)
                raise Unavailable(f"{what} lost to concurrent writes {n} times and was not written; try again",
                                  [{"field": None, "value": None, "message": reason}],
                                  headers={"Retry-After": "1"}) from exc
            log.info("%s lost to a concurrent write (attempt %d), running it again: %s", what, n, reason)
            time.sleep(random.uniform(0.05, 0.25) * n)
    raise AssertionError("unreachable")
