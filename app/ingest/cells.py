"""The cells of a chunk's columns: numbers parsed and checked, text trimmed and looked up, and the errors
they make (each naming the line, the column and the value), column-wise with numpy and Arrow."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc

# (low, high, inclusive-low) bounds per numeric column; None = only finiteness
BOUNDS: dict[str, tuple[float, float, bool]] = {
    "mach": (0.0, 50.0, True),
    "alpha_deg": (-180.0, 180.0, True),
    "beta_deg": (-90.0, 90.0, True),
    "offset_x": (-1e6, 1e6, True),
    "offset_y": (-1e6, 1e6, True),
    "offset_z": (-1e6, 1e6, True),
    "delta_deg": (-180.0, 180.0, True),
    "k": (0.0, 100.0, True),
    "amplitude_deg": (0.0, 90.0, False),
    "reynolds": (0.0, 1e12, False),
    "uncertainty": (0.0, 1e12, True),
    "value": (-1e12, 1e12, True),
}
SHOWN = 200  # characters of an offending cell kept in a report (a 60 KB cell must not become a 60 MB report)


def _shown(value: Any) -> Any:
    return value[:SHOWN] + "…" if isinstance(value, str) and len(value) > SHOWN else value


# How to make what a file names and the store lacks (README, "Command line": the CLI has the API's fields).
CREATE_HINT = {
    "configuration": "stabdb configurations create {slug} --name NAME --vehicle-kind aircraft --s-ref S --b-ref B "
                     "--c-ref C (or POST /api/v1/configurations)",
    "source": "stabdb sources create {slug} --kind measured --name NAME (or POST /api/v1/sources)",
}


@dataclass
class ErrorCollector:
    cap: int = 1000
    total: int = 0
    items: list[dict[str, Any]] = field(default_factory=list)
    _missing: dict[tuple[str, str], dict[str, Any]] = field(default_factory=dict)
    _rows: dict[tuple[str, str], int] = field(default_factory=dict)
    marked: list[np.ndarray] | None = None  # while a chunk is checked row by row: the lines of its errors
    # rows found wrong so far, each time: a slug said once for the file still makes every chunk naming it wrong
    rows_wrong: int = 0

    def _mark(self, lines: np.ndarray) -> None:
        self.rows_wrong += max(int(np.size(lines)), 1)
        if self.marked is not None:
            self.marked.append(np.asarray(lines, dtype=np.int64))

    def add(self, line: int | None, column: str | None, value: Any, message: str) -> None:
        if line is not None:
            self._mark(np.array([line]))
        else:
            self.rows_wrong += 1
        self.total += 1
        if len(self.items) < self.cap:
            self.items.append({"line": line, "column": column, "value": _shown(value), "message": message})

    def add_mask(self, mask: np.ndarray, lines: np.ndarray, column: str, values: Any,
                 message: str | Callable[[Any], str]) -> None:
        idx = np.flatnonzero(mask)
        if idx.size == 0:
            return
        room = max(self.cap - len(self.items), 0)
        self.total += int(idx.size)
        self._mark(lines[idx])
        for i in idx[:room]:
            v = values[i] if values is not None else None
            v = _shown(v.as_py() if isinstance(v, pa.Scalar) else (v.item() if isinstance(v, np.generic) else v))
            msg = message(v) if callable(message) else message
            self.items.append({"line": int(lines[i]), "column": column, "value": v, "message": msg})

    def missing(self, name: str, slugs: np.ndarray, lines: np.ndarray) -> None:
        """Rows naming a configuration or source the store does not have: one error per slug for the whole file
        (its first line, the count of rows, and how to create it), however many rows and chunks name it."""
        self._mark(lines)
        for slug in dict.fromkeys(slugs.tolist()):
            at = slugs == slug
            entry = self._missing.get((name, slug))
            if entry is None:
                self.total += 1
                entry = {"line": int(lines[at][0]), "column": name, "value": _shown(slug), "message": ""}
                self._missing[(name, slug)] = entry
                self._rows[(name, slug)] = 0
                if len(self.items) < self.cap:
                    self.items.append(entry)
            n = self._rows[(name, slug)] = self._rows[(name, slug)] + int(at.sum())
            entry["message"] = (f"no {name} with slug {slug!r} ({n} row{'s' * (n != 1)}, from this line on); "
                                f"create it first: {CREATE_HINT[name].format(slug=slug)}")

    def sorted_items(self) -> list[dict[str, Any]]:
        return sorted(self.items, key=lambda e: (e["line"] or 0, e["column"] or ""))


Resolver = Callable[[str], int | None]


MAX_NUMBER_CHARS = 100  # a cell longer than this is no number a file means (a float's repr is ≤ 24 characters)


def to_float(col: pa.ChunkedArray | pa.Array, lines: np.ndarray, name: str,
              errors: ErrorCollector) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Strings -> float64 values, the null mask (empty or bad) and the mask of truly empty cells; bad cells
    become errors. Cells longer than ``MAX_NUMBER_CHARS`` are refused before any parsing, so a file of
    60 KB digit strings costs no more to refuse than to read."""
    arr = col.combine_chunks() if isinstance(col, pa.ChunkedArray) else col
    if pa.types.is_floating(arr.type) or pa.types.is_integer(arr.type):  # typed already (Parquet, in-memory rows): no parsing
        none = arr.is_null().to_numpy(zero_copy_only=False)
        vals = pc.fill_null(pc.cast(arr, pa.float64()), float("nan")).to_numpy(zero_copy_only=False)
        return vals, none, none
    long = pc.greater(pc.binary_length(arr), MAX_NUMBER_CHARS).to_numpy(zero_copy_only=False)
    if long.any():
        errors.add_mask(long, lines, name, arr, f"longer than {MAX_NUMBER_CHARS} characters: not a number")
        vals, none, empty = to_float(pc.if_else(pa.array(~long), arr, pa.scalar("", pa.string())), lines, name,
                                      errors)
        return vals, none | long, empty & ~long
    try:  # the common case, every cell a plain number: one cast (an empty or odd cell makes it raise)
        vals = pc.cast(arr, pa.float64()).to_numpy(zero_copy_only=False)
        none = np.zeros(len(vals), dtype=bool)
        return vals, none, none
    except pa.ArrowInvalid:
        pass
    empty = pc.equal(pc.utf8_length(pc.utf8_trim_whitespace(arr)), 0).to_numpy(zero_copy_only=False)
    try:
        vals = pc.cast(pc.if_else(pc.invert(pa.array(empty)), arr, pa.scalar(None, pa.string())),
                       pa.float64()).to_numpy(zero_copy_only=False)
        vals = np.where(empty, np.nan, vals).astype(np.float64)
    except pa.ArrowInvalid:
        raw = arr.to_pylist()
        vals = np.full(len(raw), np.nan)
        bad = np.zeros(len(raw), dtype=bool)
        for i, s in enumerate(raw):
            if empty[i]:
                continue
            try:
                vals[i] = float(s)
            except ValueError:
                bad[i] = True
        errors.add_mask(bad, lines, name, raw, "not a number")
        return vals, empty | bad, empty
    return vals, empty, empty


def check_numeric(vals: np.ndarray, null: np.ndarray, lines: np.ndarray, name: str, errors: ErrorCollector,
                   required: bool, missing: np.ndarray, bounds: str | None = None) -> None:
    """Finiteness, presence and range of one column; ``bounds`` names its BOUNDS entry if not ``name``."""
    present = ~null
    nonfinite = present & ~np.isfinite(vals)
    errors.add_mask(nonfinite, lines, name, vals, lambda v: f"{v} is not a finite number")
    if required:
        errors.add_mask(missing, lines, name, None, "missing value (required)")
    lo, hi, inc_lo = BOUNDS[bounds or name]
    with np.errstate(invalid="ignore"):
        below = (vals < lo) if inc_lo else (vals <= lo)
        out = present & np.isfinite(vals) & (below | (vals > hi))
    rng = f"[{lo:g}, {hi:g}]" if inc_lo else f"({lo:g}, {hi:g}]"
    errors.add_mask(out, lines, name, vals, lambda v: f"{v} outside the allowed range {rng}")


@dataclass(frozen=True)
class Text:
    """A text column as its distinct cells, whitespace-trimmed (an empty one replaced by the default), and each
    row's code into them: every check and lookup runs once per distinct cell, not once per row, and a chunk of
    16,384 rows naming one source is trimmed and looked up once."""

    values: list[str]
    codes: np.ndarray
    raw: list[str]  # the distinct cells as the file has them
    column: pa.Array  # the column itself

    def per_row(self, per_value: np.ndarray) -> np.ndarray:
        out: np.ndarray = per_value[self.codes]
        return out

    def rows(self) -> np.ndarray:
        """Each row's (trimmed) cell, as objects: for error messages, which name the value."""
        return self.per_row(np.array(self.values, dtype=object))

    def array(self) -> pa.Array:
        """The column as trimmed strings (the column itself when no cell needed trimming or a default)."""
        if self.values == self.raw:
            return self.column
        return pc.take(pa.array(self.values, pa.string()), pa.array(self.codes))


def text_column(col: pa.ChunkedArray, default: str | None = None) -> Text:
    arr = col.combine_chunks()
    enc = pc.dictionary_encode(arr, null_encoding="encode")
    raw = enc.dictionary.to_pylist()
    values = pc.utf8_trim_whitespace(enc.dictionary).to_pylist()
    if default:
        values = [v or default for v in values]
    return Text(values, enc.indices.to_numpy(zero_copy_only=False).astype(np.int64), raw, arr)


def resolve(text: Text, lines: np.ndarray, name: str, resolver: Resolver, errors: ErrorCollector) -> np.ndarray:
    ids = {slug: resolver(slug) if slug else None for slug in dict.fromkeys(text.values)}
    lookup = np.array([ids[s] if ids[s] is not None else -1 for s in text.values], dtype=np.int64)
    out = text.per_row(lookup)
    missing = out < 0
    if missing.any():
        empty = text.per_row(np.array([not s for s in text.values], dtype=bool))
        errors.add_mask(missing & empty, lines, name, None, f"missing {name} slug (required)")
        unknown = missing & ~empty
        if unknown.any():
            errors.missing(name, text.rows()[unknown], lines[unknown])
    return out
