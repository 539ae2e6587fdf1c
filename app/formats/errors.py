"""The one error every file reader raises: where in the file (1-based line, column or field) and why."""

from __future__ import annotations

from typing import Any


class FormatError(ValueError):
    def __init__(self, line: int | None, message: str, column: str | None = None, value: Any = None):
        super().__init__(f"line {line}: {message}" if line else message)
        self.line, self.message, self.column, self.value = line, message, column, value
