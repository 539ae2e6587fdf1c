"""The one error every file reader raises: where in the file (1-based line, column or field) and why; and
the one way a refusal or a note lists what it names."""

from __future__ import annotations

from typing import Any


class FormatError(ValueError):
    def __init__(self, line: int | None, message: str, column: str | None = None, value: Any = None):
        super().__init__(f"line {line}: {message}" if line else message)
        self.line, self.message, self.column, self.value = line, message, column, value


SCREEN = 12  # a refusal or a note lists at most this many items and counts the rest


def listed(items: list[str], limit: int = SCREEN) -> str:
    """At most ``limit`` items, then how many more: a note stays a screenful."""
    more = len(items) - limit
    return "; ".join(items[:limit]) + (f"; and {more} more" if more > 0 else "")
