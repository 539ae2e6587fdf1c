"""Streaming CSV reader: an open binary file in, Arrow tables with physical line numbers out.

The file is read in blocks; comment (``#``) and blank lines are dropped before Arrow's C
parser sees the data, and every data row keeps the line number it had in the file, so
errors point at the line a person sees in an editor. ``# key = value`` comment lines
before the header declare file-wide options (units, angle_units, axes, configuration,
source). UTF-8 with or without BOM, comma or semicolon delimiters, LF or CRLF.
"""

from __future__ import annotations

import hashlib
import io
import re
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import BinaryIO

import numpy as np
import pyarrow as pa
import pyarrow.csv as pacsv

from app.errors import Invalid

BLOCK = 8 * 1024 * 1024
MAX_LINE = 64 * 1024  # a longer line is hostile or broken; refuse it
_DIRECTIVE = re.compile(rb"^#\s*([A-Za-z_]+)\s*[=:]\s*(\S+)\s*$")


@dataclass
class Chunk:
    table: pa.Table  # every column as string (parsed later, cell by cell where needed)
    lines: np.ndarray  # int64 physical line numbers, one per row


@dataclass
class CsvHeader:
    columns: list[str]
    delimiter: str
    header_line: int
    directives: dict[str, str] = field(default_factory=dict)


def sha256_of(fh: BinaryIO) -> str:
    h = hashlib.sha256()
    fh.seek(0)
    while block := fh.read(BLOCK):
        h.update(block)
    fh.seek(0)
    return h.hexdigest()


def _decode_header(raw: bytes, line_no: int) -> str:
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise Invalid(f"line {line_no}: file is not UTF-8 ({exc.reason} at byte {exc.start})",
                      [{"line": line_no, "message": "not UTF-8"}]) from exc


class CsvStream:
    """Iterate a CSV file as chunks of at most ``chunk_rows`` data rows."""

    def __init__(self, fh: BinaryIO, chunk_rows: int = 65536):
        self.fh = fh
        self.chunk_rows = chunk_rows
        fh.seek(0)
        self._carry = b""
        self._line = 0  # physical lines consumed so far
        self._eof = False
        self._pending: list[bytes] = []
        self.header = self._read_header()

    # -- raw line access -------------------------------------------------------------
    def _more(self) -> bool:
        if self._eof:
            return False
        block = self.fh.read(BLOCK)
        if not block:
            self._eof = True
            if self._carry:
                self._pending.append(self._carry)
                self._carry = b""
            return bool(self._pending)
        if self._line == 0 and not self._pending and not self._carry and block.startswith(b"\xef\xbb\xbf"):
            block = block[3:]
        parts = (self._carry + block).split(b"\n")
        self._carry = parts.pop()
        if len(self._carry) > MAX_LINE:
            raise Invalid(f"line {self._line + len(self._pending) + len(parts) + 1}: longer than {MAX_LINE} bytes")
        self._pending.extend(parts)
        return True

    def _next_raw(self) -> bytes | None:
        while not self._pending:
            if not self._more():
                return None
        self._line += 1
        return self._pending.pop(0)

    def _read_header(self) -> CsvHeader:
        directives: dict[str, str] = {}
        while True:
            raw = self._next_raw()
            if raw is None:
                raise Invalid("the file has no header line", [{"line": self._line, "message": "empty file"}])
            line = raw.rstrip(b"\r")
            stripped = line.strip()
            if not stripped:
                continue
            if stripped.startswith(b"#"):
                m = _DIRECTIVE.match(stripped)
                if m:
                    directives[m.group(1).decode("ascii").lower()] = _decode_header(m.group(2), self._line)
                continue
            text = _decode_header(line, self._line)
            delimiter = ";" if text.count(";") > text.count(",") else ","
            cols = [c.strip().strip('"').strip() for c in text.split(delimiter)]
            return CsvHeader(cols, delimiter, self._line, directives)

    # -- chunks ----------------------------------------------------------------------
    def __iter__(self) -> Iterator[Chunk]:
        header_bytes = self.header.delimiter.join(f'"{c}"' for c in self.header.columns).encode() + b"\n"
        ncols = len(self.header.columns)
        opts_read = pacsv.ReadOptions(column_names=None, autogenerate_column_names=False, use_threads=True)
        opts_parse = pacsv.ParseOptions(delimiter=self.header.delimiter, newlines_in_values=False,
                                        ignore_empty_lines=False)
        opts_conv = pacsv.ConvertOptions(column_types={c: pa.string() for c in self.header.columns},
                                         strings_can_be_null=False, quoted_strings_can_be_null=False)
        while True:
            rows: list[bytes] = []
            lines: list[int] = []
            while len(rows) < self.chunk_rows:
                if not self._pending and not self._more():
                    break
                take = self._pending[: self.chunk_rows - len(rows)]
                del self._pending[: len(take)]
                start = self._line + 1
                self._line += len(take)
                joined = b"\n".join(take)
                if b"#" not in joined and b"\n\n" not in joined and b"\n\r\n" not in joined \
                        and take and take[0].strip(b"\r") and take[-1].strip(b"\r"):
                    rows.extend(take)
                    lines.extend(range(start, start + len(take)))
                else:
                    for i, raw in enumerate(take):
                        s = raw.strip()
                        if not s or s.startswith(b"#"):
                            continue
                        rows.append(raw)
                        lines.append(start + i)
            if not rows:
                return
            buf = header_bytes + b"\n".join(rows) + b"\n"
            try:
                table = pacsv.read_csv(io.BytesIO(buf), read_options=opts_read, parse_options=opts_parse,
                                       convert_options=opts_conv)
            except (pa.ArrowInvalid, UnicodeDecodeError) as exc:
                raise self._locate_parse_error(rows, lines, ncols, exc) from exc
            yield Chunk(table, np.asarray(lines, dtype=np.int64))

    def _locate_parse_error(self, rows: list[bytes], lines: list[int], ncols: int, exc: Exception) -> Invalid:
        """Arrow reports a structural error without a usable line: find the row ourselves."""
        for raw, line in zip(rows, lines, strict=True):
            try:
                text = raw.decode("utf-8")
            except UnicodeDecodeError:
                return Invalid(f"line {line}: not valid UTF-8", [{"line": line, "message": "not valid UTF-8"}])
            n = len(text.rstrip("\r").split(self.header.delimiter))
            if n != ncols and '"' not in text:
                msg = f"line {line}: {n} fields, the header has {ncols}"
                return Invalid(msg, [{"line": line, "value": text[:200], "message": msg}])
        msg = f"unreadable CSV: {str(exc).splitlines()[0]}"
        return Invalid(msg, [{"line": lines[0] if lines else None, "message": msg}])
