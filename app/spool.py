"""The web worker's spool directory, where uploads are written to disk while they are ingested.

Spool files live in a directory of the web worker's own, ``stabdb-spool-<pid>`` in STABDB_SPOOL_DIR (the temporary
directory by default), which the worker holds an exclusive ``flock`` on for as long as it lives. A file is removed
when its request ends, whatever the outcome; a worker that was killed (SIGKILL, out of memory) cannot do that, so
a starting worker removes the directories of workers that are gone (``sweep``): the pid in the name is not alive,
or it is alive but does not hold the lock (a pid reused after a restart, a container's pid 1 again). The lock, not
the pid alone, is what tells a live owner, so the sweep of one worker never takes a sibling's spool
(docs/ingest_crashes.md)."""

from __future__ import annotations

import fcntl
import logging
import os
import re
import shutil
import tempfile
import threading
import time
from pathlib import Path

from app.config import get_settings

PREFIX = "stabdb-spool-"
_OWNED = re.compile(rf"^{PREFIX}(\d+)$")
_NEW = ".stabdb-spool-new-"  # made and locked under this name, then renamed: never seen unlocked by a sweep
_NEW_STALE_S = 60.0  # [s] a directory left under the new name (killed between mkdir and rename) goes after this
log = logging.getLogger("stabdb.spool")
_own: dict[Path, tuple[int, Path, int]] = {}  # spool root: (pid, directory, descriptor holding its lock)
_own_lock = threading.Lock()


def _root() -> Path:
    return get_settings().spool_dir or Path(tempfile.gettempdir())


def _try_lock(fd: int) -> bool:
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        return True
    except BlockingIOError:
        return False


def own_spool() -> Path:
    """This process's spool directory in STABDB_SPOOL_DIR, made (and locked) on first use."""
    root = _root()
    with _own_lock:
        mine = _own.get(root)
        if mine is None or mine[0] != os.getpid():  # none yet, or one inherited through fork
            root.mkdir(parents=True, exist_ok=True)
            fresh = Path(tempfile.mkdtemp(dir=root, prefix=_NEW))
            fd = os.open(fresh, os.O_RDONLY)  # not inherited by the ingest processes (PEP 446)
            _try_lock(fd)
            final = root / f"{PREFIX}{os.getpid()}"
            if final.exists():  # a dead process's of the same pid (this one has none yet)
                shutil.rmtree(final, ignore_errors=True)
            os.rename(fresh, final)
            mine = _own[root] = (os.getpid(), final, fd)
        return mine[1]


def _gone(entry: Path) -> bool:
    """The directory's owner is gone: no live process holds its lock."""
    try:
        fd = os.open(entry, os.O_RDONLY)
    except OSError:
        return False  # removed meanwhile, or not ours to read
    try:
        return _try_lock(fd)
    finally:
        os.close(fd)  # releases the lock just taken


def sweep() -> list[Path]:
    """Remove the spool directories of web workers that are gone (at start-up); the ones removed."""
    root = _root()
    removed: list[Path] = []
    try:
        entries = list(root.iterdir())
    except FileNotFoundError:
        return removed
    own = {d for pid, d, _fd in _own.values() if pid == os.getpid()}
    for entry in entries:
        owned = _OWNED.match(entry.name)
        if entry in own or not entry.is_dir() or not (owned or entry.name.startswith(_NEW)):
            continue
        if entry.name.startswith(_NEW) and time.time() - entry.stat().st_mtime < _NEW_STALE_S:
            continue  # another worker is making its own right now
        if _gone(entry):
            shutil.rmtree(entry, ignore_errors=True)
            removed.append(entry)
    if removed:
        log.info("removed the spool of %d web worker(s) that ended without cleaning up: %s", len(removed),
                 ", ".join(p.name for p in removed))
    return removed


def release() -> None:
    """Remove this process's spool directories (web app shutdown)."""
    with _own_lock:
        for pid, directory, fd in _own.values():
            if pid == os.getpid():
                shutil.rmtree(directory, ignore_errors=True)
                os.close(fd)
        _own.clear()
