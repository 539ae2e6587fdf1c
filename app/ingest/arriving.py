"""An upload ingested while it is still arriving: the web worker writes the request body to a spool file as its
bytes come in, and the ingest process reads that same file behind it, so parsing and writing to the database start
with the first megabyte instead of after the last (``POST /api/v1/ingest/stream``, docs/benchmarks_history.md, session 15).

The two sides share nothing but the spool directory. The writer (``Arrival``, in the web worker) appends blocks and
hashes them; at the end it writes a small marker beside the body with the size and SHA-256, or a marker saying the
upload was abandoned (the client went away, the body passed the size limit). The reader (``ArrivingFile``, in the
ingest process) reads what is there, and at the current end of the file waits for more until the marker says the
end is reached; it is seekable, so Parquet (read from its footer) and the re-read of a CSV that the ingest does
after a duplicate (``service._ingest``) work as on a finished file, they only wait for the end first.

Standard library only: both processes import it."""

from __future__ import annotations

import hashlib
import io
import json
import os
import shutil
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

T = TypeVar("T")

IDLE_S = 300.0  # [s] the reader gives up on an upload that neither grows nor ends for this long
_POLL_FIRST, _POLL_MAX = 0.0005, 0.01  # [s] the reader's wait at the end of what has arrived, doubling


class Abandoned(Exception):
    """The upload ended before its end: the ingest reading it stops, and its transaction is rolled back."""


def _marker(body: Path) -> Path:
    return body.with_name(body.name + ".end")


class Arrival:
    """The web worker's side: a body written to a private directory in ``spool_dir`` as it arrives."""

    def __init__(self, spool_dir: Path | None, limit: int) -> None:
        self._dir = Path(tempfile.mkdtemp(dir=spool_dir, prefix="stabdb-upload-"))
        self.path = self._dir / "body"
        self._fd: int | None = os.open(self.path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
        self.limit = limit
        self.size = 0
        self._digest = hashlib.sha256()

    def write(self, block: bytes, keep: bool = True) -> bool:
        """Append ``block`` (``keep`` False: only count and hash it, for the rest of a body whose ingest has
        already answered); False, and nothing done, once the body would pass ``limit`` bytes."""
        if self.size + len(block) > self.limit:
            return False
        if keep:
            assert self._fd is not None
            view = memoryview(block)
            while view:
                view = view[os.write(self._fd, view):]
        self.size += len(block)
        self._digest.update(block)
        return True

    @property
    def sha256(self) -> str:
        return self._digest.hexdigest()

    def _mark(self, content: dict[str, Any]) -> None:
        tmp = self._dir / "end.tmp"
        tmp.write_text(json.dumps(content))
        os.replace(tmp, _marker(self.path))  # the reader sees the whole marker or none

    def end(self) -> None:
        """The body is complete: its size and hash for the reader."""
        self._mark({"size": self.size, "sha256": self.sha256})

    def abandon(self) -> None:
        self._mark({"abandoned": True})

    def close(self) -> None:
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None
        shutil.rmtree(self._dir, ignore_errors=True)


class ArrivingFile(io.RawIOBase):
    """The ingest process's side: the body read as it is written (see the module docstring). ``read`` returns
    b"" only at the true end; an abandoned upload raises ``Abandoned``; one that stalls for ``idle_s`` too."""

    def __init__(self, path: Path, idle_s: float = IDLE_S) -> None:
        super().__init__()
        self._path = path
        self._f = path.open("rb", buffering=0)
        self._marker = _marker(path)
        self._end: dict[str, Any] | None = None
        self._idle_s = idle_s

    def readable(self) -> bool:
        return True

    def seekable(self) -> bool:
        return True

    def _ended(self) -> dict[str, Any] | None:
        if self._end is None:
            try:
                self._end = json.loads(self._marker.read_text())
            except FileNotFoundError:
                if not self._path.exists():  # the writer is gone and took its directory with it
                    raise Abandoned("the upload's spool file was removed before its end") from None
                return None
        if self._end is not None and self._end.get("abandoned"):
            raise Abandoned("the upload ended before its end")
        return self._end

    def _wait_end(self) -> dict[str, Any]:
        return self._await(self._ended)

    def _await(self, ready: Callable[[], T | None]) -> T:
        delay, since = _POLL_FIRST, time.monotonic()
        while (got := ready()) is None:
            if time.monotonic() - since > self._idle_s:
                raise Abandoned(f"the upload neither grew nor ended for {self._idle_s:g} s")
            time.sleep(delay)
            delay = min(2 * delay, _POLL_MAX)
        return got

    def readinto(self, buffer: Any) -> int:
        def some() -> int | None:
            n = self._f.readinto(buffer)
            if n:
                return n
            end = self._ended()
            # the marker is written after the last block, so at the marker's size the file is complete
            if end is not None and self._f.tell() >= end["size"]:
                return 0
            return None

        return self._await(some)

    def seek(self, offset: int, whence: int = io.SEEK_SET) -> int:
        if whence == io.SEEK_END:
            return self._f.seek(self._wait_end()["size"] + offset, io.SEEK_SET)
        return self._f.seek(offset, whence)

    def tell(self) -> int:
        return self._f.tell()

    def sha256(self) -> str:
        """The body's SHA-256, once it has all arrived (waits for that)."""
        return str(self._wait_end()["sha256"])

    def close(self) -> None:
        self._f.close()
        super().close()
