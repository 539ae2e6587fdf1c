"""Reading a small multipart upload into memory, bounded by STABDB_MAX_UPLOAD_MB (large CSVs are spooled instead)."""

from __future__ import annotations

from fastapi import UploadFile

from app.config import get_settings
from app.errors import TooLarge


def read_upload(file: UploadFile) -> bytes:
    """The whole upload, or a 413 as soon as it passes the limit (never more than limit + 1 bytes are read)."""
    limit = get_settings().max_upload_bytes
    data = file.file.read(limit + 1)
    if len(data) > limit:
        raise TooLarge(f"upload larger than STABDB_MAX_UPLOAD_MB ({limit // (1024 * 1024)} MiB)")
    return data
