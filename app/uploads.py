"""Reading an upload, bounded by STABDB_MAX_UPLOAD_MB as its bytes arrive: a small file into memory, a large CSV
spooled to disk (in the worker's own spool directory, ``app.spool``) and hashed as it is copied."""

from __future__ import annotations

import hashlib
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING

from app.config import get_settings
from app.errors import TooLarge
from app.spool import own_spool

if TYPE_CHECKING:
    from starlette.datastructures import UploadFile  # FastAPI's UploadFile is a subclass

BLOCK = 1024 * 1024


def read_upload(file: UploadFile) -> bytes:
    """The whole upload, or a 413 as soon as it passes the limit (never more than limit + 1 bytes are read)."""
    limit = get_settings().max_upload_bytes
    data = file.file.read(limit + 1)
    if len(data) > limit:
        raise TooLarge.upload(limit)
    return data


@contextmanager
def spooled(file: UploadFile) -> Iterator[tuple[Path, str]]:
    """The upload copied to a file in this process's spool directory, and its SHA-256 (hashed as it is copied, so
    the ingest does not read it twice); a 413 as soon as the copy passes the limit. The file is gone on leaving."""
    limit = get_settings().max_upload_bytes
    with tempfile.NamedTemporaryFile(dir=own_spool(), prefix="upload-") as spool:
        size = 0
        digest = hashlib.sha256()
        while block := file.file.read(BLOCK):
            size += len(block)
            if size > limit:
                raise TooLarge.upload(limit)
            spool.write(block)
            digest.update(block)
        spool.flush()
        yield Path(spool.name), digest.hexdigest()
