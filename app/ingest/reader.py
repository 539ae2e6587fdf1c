"""Streaming CSV reader: an open binary file in, Arrow tables with physical line numbers out.

The file is read in blocks; comment (``#``) and blank lines are dropped before Arrow's C
parser sees the data, and every data row keeps the line number it had in the file, so
errors point at the line a person sees in an editor. ``# key = value`` comment lines
before the header declare file-wide options (units, angle_units, axes, configuration,
source). UTF-8 with or without BOM, comma or semicolon delimiters, LF or CRLF.
"""

from __future__ import annotations

import csv
import hashlib
import re
from collections import deque
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any, BinaryIO

import numpy as np
import pyarrow as pa
import pyarrow.csv as pacsv

from app.config import get_settings
from app.errors import Invalid

BLOCK = 1024 * 1024
MAX_LINE = 64 * 1024  # a longer line is hostile or broken; refuse it
CHUNK_BYTES = 4 * 1024 * 1024  # a chunk is cut at this size too (a 16,384-row chunk of normal rows is ~1 MB)
# the first chunk is small and each next one twice the last, up to chunk_rows: the database starts writing
# after a small fraction of a full chunk's reading and validating, while the reading thread gets ahead
FIRST_CHUNK_ROWS = 2048
_DIRECTIVE = re.compile(rb"^#\s*([A-Za-z_]+)\s*[=:]\s*(\S+)\s*$")


@dataclass
class Chunk:
    table: pa.Table  # every column as string (parsed later, cell by cell where needed)
    lines: np.ndarray  # int64 physical line numbers, one per row
    # rows the reader had to drop (ragged: not the header's number of fields), as report errors; empty as a rule
    problems: list[dict[str, Any]] = field(default_factory=list)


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

    def __init__(self, fh: BinaryIO, chunk_rows: int = 16384):
        self.fh = fh
        self.chunk_rows = chunk_rows
        fh.seek(0)
        self._carry = b""
        self._line = 0  # physical lines consumed so far
        self._eof = False
        self._pending: deque[bytes] = deque()  # popleft is O(1): 400k blank lines stay linear
        self.header = self._read_header()
        # where the rows start: the file's position and what was read past the header (``rewind``)
        self._start = (fh.tell(), tuple(self._pending), self._carry, self._line, self._eof)

    def rewind(self) -> None:
        """Back to the first line after the header, to read the rows again (the header is not read again)."""
        position, pending, self._carry, self._line, self._eof = self._start
        self.fh.seek(position)
        self._pending = deque(pending)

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
        return self._pending.popleft()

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
    def _buffered(self) -> bytes:
        """What the header reader had read beyond the header, as bytes starting at a line start."""
        rest = b"".join(line + b"\n" for line in self._pending) + self._carry
        self._pending, self._carry = deque(), b""
        return rest

    def _check_line_length(self, buf: bytearray, newlines: int) -> None:
        tail = len(buf) - (buf.rfind(b"\n") + 1)
        if tail > MAX_LINE:
            line = self._line + newlines + 1
            raise Invalid(f"line {line}: longer than {MAX_LINE} bytes", [{"line": line, "message": "line too long"}])

    def _pieces(self) -> Iterator[tuple[bytes, np.ndarray]]:
        """Blocks of whole lines, at most ``chunk_rows`` lines (``FIRST_CHUNK_ROWS`` for the first, doubling) and
        about ``CHUNK_BYTES`` each, cut with numpy on
        the raw bytes (no Python object per line): a 1M-row file never exists as a million ``bytes`` objects.
        The buffer grows in place and only each new block's newlines are counted, so reading stays linear
        however long the lines are."""
        buf = bytearray(self._buffered())
        newlines = buf.count(b"\n")
        eof = self._eof
        rows = min(FIRST_CHUNK_ROWS, self.chunk_rows)
        while True:
            while not eof and len(buf) < CHUNK_BYTES and newlines < rows:
                block = self.fh.read(BLOCK)
                if not block:
                    eof = True
                    break
                buf += block
                newlines += block.count(b"\n")
                self._check_line_length(buf, newlines)
            if not buf:
                return
            # the read loop stops with chunk_rows whole lines or CHUNK_BYTES in hand, or at the end of the file
            where = np.flatnonzero(np.frombuffer(buf, dtype=np.uint8) == 10)
            cut = int(where[rows - 1]) + 1 if len(where) >= rows else len(buf)
            if cut > CHUNK_BYTES:  # cut by size as well: the last whole line within CHUNK_BYTES
                within = where[where < CHUNK_BYTES]
                cut = int(within[-1]) + 1 if len(within) else cut
            piece = bytes(buf[:cut])
            del buf[:cut]
            k = int(np.searchsorted(where, cut))
            newlines = len(where) - k
            ends = where[:k]
            if not piece.endswith(b"\n"):
                piece += b"\n"
                ends = np.append(ends, len(piece) - 1)
            rows = min(2 * rows, self.chunk_rows)
            yield piece, ends

    def __iter__(self) -> Iterator[Chunk]:
        ncols = len(self.header.columns)
        names = [f"c{i}" for i in range(ncols)]  # positional: the header may repeat or blank a name
        opts_read = pacsv.ReadOptions(column_names=names, autogenerate_column_names=False, use_threads=True)
        opts_parse = pacsv.ParseOptions(delimiter=self.header.delimiter, newlines_in_values=False,
                                        ignore_empty_lines=False)
        opts_conv = pacsv.ConvertOptions(column_types={c: pa.string() for c in names},
                                         strings_can_be_null=False, quoted_strings_can_be_null=False)
        for piece, ends in self._pieces():
            start = self._line + 1
            n = len(ends)
            self._line += n
            # a line shorter than the header's delimiters can only be blank (LF, CRLF, spaces) or broken: such a
            # piece, or one with a comment, goes the slow way, line by line
            lengths = np.diff(ends, prepend=-1) - 1
            if b"#" not in piece and not bool(np.any(lengths < ncols - 1)):
                data, lines = piece, np.arange(start, start + n, dtype=np.int64)
            else:  # comment or blank lines inside: drop them, keep every other line's number
                kept = [(i, raw) for i, raw in enumerate(piece[:-1].split(b"\n")) if raw.strip()
                        and not raw.strip().startswith(b"#")]
                if not kept:
                    continue
                data = b"\n".join(raw for _, raw in kept) + b"\n"
                lines = np.fromiter((start + i for i, _ in kept), dtype=np.int64, count=len(kept))
            problems: list[dict[str, Any]] = []
            try:
                table = pacsv.read_csv(pa.BufferReader(data), read_options=opts_read,
                                       parse_options=opts_parse, convert_options=opts_conv)
            except (pa.ArrowInvalid, UnicodeDecodeError) as exc:
                # only now, on a broken piece: drop its ragged rows (each one error) and read the rest
                rows = data[:-1].split(b"\n")
                problems, keep = self._ragged(rows, lines.tolist(), ncols)
                if not problems:
                    raise self._locate_parse_error(rows, lines.tolist(), ncols, exc) from exc
                lines = lines[keep]
                data = b"".join(rows[i] + b"\n" for i in np.flatnonzero(keep))
                try:
                    table = pacsv.read_csv(pa.BufferReader(data), read_options=opts_read,
                                           parse_options=opts_parse, convert_options=opts_conv)
                except (pa.ArrowInvalid, UnicodeDecodeError) as again:
                    raise self._locate_parse_error(data[:-1].split(b"\n"), lines.tolist(), ncols, again) from again
            yield Chunk(table.rename_columns(self.header.columns), lines, problems)

    def _ragged(self, rows: list[bytes], lines: list[int], ncols: int) -> tuple[list[dict[str, Any]], np.ndarray]:
        """The rows of a piece that have not the header's number of fields (quoted fields counted as the csv
        module reads them), as errors, and the mask of the other rows."""
        problems: list[dict[str, Any]] = []
        keep = np.ones(len(rows), dtype=bool)
        for i, (raw, line) in enumerate(zip(rows, lines, strict=True)):
            try:
                text = raw.decode("utf-8").rstrip("\r")
            except UnicodeDecodeError:
                continue  # said by _locate_parse_error if the rest does not read
            n = len(next(csv.reader([text], delimiter=self.header.delimiter))) if '"' in text \
                else len(text.split(self.header.delimiter))
            if n != ncols:
                keep[i] = False
                problems.append({"line": line, "column": None, "value": text[:200],
                                 "message": f"{n} fields, the header has {ncols}: the row was not checked"})
        return problems, keep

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


PARQUET_MAGIC = b"PAR1"
TEXT_COLUMNS = frozenset({"configuration", "source", "coefficient", "axes", "units"})  # read as text whatever their type


def is_parquet(fh: BinaryIO) -> bool:
    """Whether the file starts with Parquet's magic bytes (the position is left at the start)."""
    fh.seek(0)
    head = fh.read(len(PARQUET_MAGIC))
    fh.seek(0)
    return head == PARQUET_MAGIC


class ParquetStream:
    """A Parquet file (long or wide shape, the CSV shapes' column names) as the same chunks the CSV reader makes:
    read a batch at a time (row group by row group); numeric columns stay numbers (the validator takes them as
    they are, a NULL as an empty cell), every other column becomes the strings a CSV would hold; row numbers,
    counted from 1, stand in for line numbers. The footer is checked before any data is read: a row group whose
    stated uncompressed size passes STABDB_PARQUET_MAX_ROW_GROUP_MB is refused."""

    def __init__(self, fh: BinaryIO, chunk_rows: int = 16384):
        import pyarrow.parquet as pq

        try:
            self.file = pq.ParquetFile(fh)
        except (pa.ArrowInvalid, OSError) as exc:
            raise Invalid(f"not a readable Parquet file: {exc}", [{"line": None, "message": "unreadable Parquet"}]) \
                from exc
        meta = self.file.metadata
        limit = int(get_settings().parquet_max_row_group_mb * 1024 * 1024)
        for i in range(meta.num_row_groups):
            size = meta.row_group(i).total_byte_size
            if size > limit:
                raise Invalid(f"row group {i} holds {size:,} bytes uncompressed, over STABDB_PARQUET_MAX_ROW_GROUP_MB "
                              f"({limit:,} bytes); write the file with smaller row groups",
                              [{"line": None, "column": None, "value": size, "message": "row group too large"}])
        self.columns = list(self.file.schema_arrow.names)
        self.chunk_rows = chunk_rows

    def __iter__(self) -> Iterator[Chunk]:
        import pyarrow.compute as pc

        row = 0
        try:
            for batch in self.file.iter_batches(batch_size=self.chunk_rows):
                cols = {name: col if (pa.types.is_floating(col.type) or pa.types.is_integer(col.type))
                        and name not in TEXT_COLUMNS else pc.fill_null(pc.cast(col, pa.string()), "")
                        for name, col in zip(batch.schema.names, batch.columns, strict=True)}
                n = batch.num_rows
                yield Chunk(pa.table(cols), np.arange(row + 1, row + n + 1, dtype=np.int64))
                row += n
        except (pa.ArrowInvalid, pa.ArrowNotImplementedError, OSError) as exc:
            raise Invalid(f"Parquet file unreadable after row {row}: {exc}",
                          [{"line": row + 1, "message": "unreadable Parquet"}]) from exc
