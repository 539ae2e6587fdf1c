"""Running a block of a test under other STABDB_* settings (the one settings object is cached)."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

import pytest

from app.config import get_settings


@contextmanager
def settings_from(monkeypatch: pytest.MonkeyPatch, **env: str) -> Iterator[None]:
    """The block runs with the environment variables ``env`` set and the settings read again; afterwards both are
    as they were."""
    for name, value in env.items():
        monkeypatch.setenv(name, value)
    get_settings.cache_clear()
    try:
        yield
    finally:
        monkeypatch.undo()
        get_settings.cache_clear()
