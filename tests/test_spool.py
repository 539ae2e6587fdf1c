"""The web worker's spool directory (app.spool): its own, locked while it lives; a starting worker removes the
ones of workers that are gone, and only those (docs/ingest_crashes.md)."""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

from app import spool
from app.config import REPO_ROOT, get_settings


@pytest.fixture
def spool_root(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Iterator[Path]:
    monkeypatch.setenv("STABDB_SPOOL_DIR", str(tmp_path))
    get_settings.cache_clear()
    spool.release()
    try:
        yield tmp_path
    finally:
        spool.release()
        get_settings.cache_clear()


def _dead_pid() -> int:
    proc = subprocess.Popen(["true"])
    proc.wait()
    return proc.pid


def test_a_sweep_removes_the_spool_of_workers_that_are_gone_and_only_those(spool_root: Path) -> None:
    own = spool.own_spool()
    assert own == spool_root / f"stabdb-spool-{os.getpid()}" and own.is_dir()
    (own / "upload-live").write_bytes(b"x")
    # another live worker, holding its own spool's lock
    other = subprocess.Popen([sys.executable, "-c", "import sys, time; from app.spool import own_spool; "
                              "print(own_spool(), flush=True); time.sleep(60)"],
                             cwd=REPO_ROOT, env={**os.environ, "STABDB_SPOOL_DIR": str(spool_root)},
                             stdout=subprocess.PIPE, text=True)
    try:
        assert other.stdout is not None
        theirs = Path(other.stdout.readline().strip())
        assert theirs == spool_root / f"stabdb-spool-{other.pid}"
        dead = spool_root / f"stabdb-spool-{_dead_pid()}"
        reused = spool_root / f"stabdb-spool-{os.getppid()}"  # a live process that is not a worker: nobody holds it
        for d in (dead, reused):
            d.mkdir()
            (d / "upload-abc").write_bytes(b"left behind")
        (dead / "stabdb-upload-x").mkdir()
        (dead / "stabdb-upload-x" / "body").write_bytes(b"a stream's body")
        unrelated = spool_root / "someone-elses"
        unrelated.mkdir()
        assert sorted(spool.sweep()) == sorted([dead, reused])
        assert sorted(p.name for p in spool_root.iterdir()) == sorted([own.name, theirs.name, unrelated.name])
        assert (own / "upload-live").read_bytes() == b"x"
    finally:
        other.kill()
        other.wait()
    assert spool.sweep() == [theirs]  # its owner gone, its lock went with it


def test_a_worker_with_the_pid_of_a_dead_one_starts_clean(spool_root: Path) -> None:
    stale = spool_root / f"stabdb-spool-{os.getpid()}"  # a container restarted: the same pid, the old spool
    stale.mkdir()
    (stale / "upload-old").write_bytes(b"old")
    assert spool.sweep() == [stale]
    own = spool.own_spool()
    assert own == stale and list(own.iterdir()) == []
    spool.release()
    assert not own.exists()
