"""What one ingest reads: a file (CSV or Parquet) or rows handed over in memory (the importers, the estimator,
the JSON write), each opened once, as the chunks of typed or text columns the validator takes; and the pipeline
that reads, validates and encodes a chunk while the previous one is written."""

from __future__ import annotations

import queue
import threading
from collections.abc import Generator, Iterable
from dataclasses import dataclass
from typing import Any, BinaryIO

import numpy as np
import pyarrow as pa

import app.derivatives.suspects as suspects
from app.ingest.header import LONG_OPTIONAL, LONG_REQUIRED
from app.ingest.reader import TEXT_COLUMNS, Chunk, CsvStream, ParquetStream
from app.ingest.validate import ChunkValidator
from app.ingest.writer import BulkWriter, Encoded


class ChunkSource:
    """A file's columns, ``# key = value`` directives and header line, read once when it is opened, and its rows
    as chunks: from the first row each time ``chunks`` is called (an attempt run again reads the rows again, not
    the header)."""

    columns: list[str]
    directives: dict[str, str]
    header_line: int

    def chunks(self) -> Iterable[Chunk]:
        raise NotImplementedError


class CsvSource(ChunkSource):
    def __init__(self, fh: BinaryIO, chunk_rows: int):
        self.stream = CsvStream(fh, chunk_rows)
        self.columns, self.directives = self.stream.header.columns, self.stream.header.directives
        self.header_line = self.stream.header.header_line
        self._read = False

    def chunks(self) -> Iterable[Chunk]:
        if self._read:
            self.stream.rewind()
        self._read = True
        return self.stream


class ParquetSource(ChunkSource):
    """Its footer is read (and its row groups' sizes checked) once; each ``chunks`` reads the row groups."""

    def __init__(self, fh: BinaryIO, chunk_rows: int):
        self.stream = ParquetStream(fh, chunk_rows)
        self.columns, self.directives, self.header_line = self.stream.columns, {}, 0

    def chunks(self) -> Iterable[Chunk]:
        return self.stream


ROW_COLUMNS = (*LONG_REQUIRED, *LONG_OPTIONAL)
EXACT_INT = 2 ** 53  # an int up to this is the same float however it is converted
_NUMBER_TYPES = frozenset({float, int, type(None)})


def _file_cell(v: Any) -> str:
    """A value as a file's cell would hold it."""
    return "" if v is None else repr(v) if isinstance(v, float) else str(v)


def _number_column(values: list[Any]) -> pa.Array:
    """The float64 column of a numeric field, None as NULL (as the Parquet reader hands a numeric column over:
    no text in between, each value as it is). A column with a cell that is no plain number (a bool, a string,
    a numpy scalar, an int past 2**53) goes as a file's text cells instead, parsed and refused as a CSV's are."""
    kinds = {type(v) for v in values}
    if kinds <= _NUMBER_TYPES and (int not in kinds or all(-EXACT_INT <= v <= EXACT_INT for v in values
                                                            if type(v) is int)):
        return pa.array(values, pa.float64(), from_pandas=False)
    return pa.array([_file_cell(v) for v in values], pa.string())


def rows_table(rows: list[dict[str, Any]]) -> pa.Table:
    """Rows given as dicts with the long shape's column names as one table: the text fields as text, the numeric
    ones as float64 (``_number_column``)."""
    return pa.table({c: pa.array([_file_cell(r.get(c)) for r in rows], pa.string())
                     if c in TEXT_COLUMNS else _number_column([r.get(c) for r in rows]) for c in ROW_COLUMNS})


class RowsSource(ChunkSource):
    """Rows handed over in memory, one chunk; item n is line n unless ``lines`` gives each row's line in the file
    it came from."""

    def __init__(self, rows: list[dict[str, Any]], lines: list[int] | None = None):
        self.columns, self.directives, self.header_line = list(ROW_COLUMNS), {}, 0
        line_no = np.asarray(lines, dtype=np.int64) if lines is not None else np.arange(1, len(rows) + 1,
                                                                                          dtype=np.int64)
        self._chunk = Chunk(rows_table(rows), line_no)

    def chunks(self) -> Iterable[Chunk]:
        return [self._chunk]


_END = object()


@dataclass
class Pipeline:
    """Read, validate and encode the chunks on a second thread while this one writes the previous chunk, so parsing
    overlaps the database's own work (PostgreSQL's COPY runs in the server, SQLite's inserts without the GIL). One
    chunk waits in between, so memory stays flat. ``keep_checking`` (a staging write): once there are errors, the
    rows that have none are still encoded, for the duplicate and conflict checks. ``drop``: the positions of
    columns whose cells are not checked."""

    validator: ChunkValidator
    writer: BulkWriter
    sweeps: suspects.SweepStats
    keep_checking: bool
    drop: frozenset[int] = frozenset()
    failed: BaseException | None = None  # what ended the reading thread, once it has ended

    def _produce(self, chunks: Iterable[Chunk], put: Any) -> None:
        validator = self.validator
        try:
            for chunk in chunks:
                for p in chunk.problems:  # rows the reader could not split into the header's columns
                    validator.errors.add(p["line"], p["column"], p["value"], p["message"])
                table = chunk.table
                if self.drop:
                    table = table.select([i for i in range(table.num_columns) if i not in self.drop])
                typed = validator.validate(table, chunk.lines, keep_clean=self.keep_checking)
                clean = validator.errors.total == 0
                encoded = self.writer.encode(typed) if typed is not None and (clean or self.keep_checking) else None
                if encoded is not None and typed is not None and clean:
                    self.sweeps.add(typed)  # per-sweep sums for the suspect checks (app.derivatives.suspects)
                if not put((chunk.table.num_rows, encoded)):
                    return
            put(_END)
        except BaseException as exc:  # handed to the writing thread, raised there
            self.failed = exc
            put(exc)

    def run(self, chunks: Iterable[Chunk]) -> Generator[tuple[int, Encoded | None], None, None]:
        """(rows, encoded chunk or None when it had errors), chunk by chunk."""
        q: queue.Queue[Any] = queue.Queue(maxsize=1)
        stop = threading.Event()

        def put(item: Any) -> bool:
            while not stop.is_set():
                try:
                    q.put(item, timeout=0.1)
                    return True
                except queue.Full:
                    continue
            return False

        thread = threading.Thread(target=self._produce, args=(chunks, put), name="stabdb-ingest-read", daemon=True)
        thread.start()
        try:
            while (item := q.get()) is not _END:
                if isinstance(item, BaseException):
                    raise item
                yield item
        finally:
            stop.set()
            thread.join()
