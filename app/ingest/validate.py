"""Column-wise validation of ingested rows (numpy / Arrow, no Python loop per row).

Each chunk of strings becomes typed columns ready for the database, or errors that
name the line, the column, the value and what is wrong with it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc

from app import registry
from app.derivatives.models import AXES, CONDITION_FIELDS, OPTIONAL_INDEX, REQUIRED_CONDITION
from app.ingest.options import UNITS, IngestOptions
from app.units import RAD_TO_DEG

LONG_REQUIRED = ("configuration", "source", "coefficient", *REQUIRED_CONDITION, "value")
LONG_OPTIONAL = ("uncertainty", *OPTIONAL_INDEX, "axes", "units")
WIDE_INDEX_REQUIRED = REQUIRED_CONDITION
WIDE_INDEX_OPTIONAL = (*OPTIONAL_INDEX, "axes", "units", "configuration", "source")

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
FLOAT_COLUMNS = (*CONDITION_FIELDS, "value", "uncertainty")
OUTPUT_COLUMNS = ("line", "configuration_id", "source_id", "coefficient", *CONDITION_FIELDS, "axes",
                  "value", "uncertainty")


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


def detect_shape(columns: list[str]) -> str:
    return "long" if "coefficient" in columns and "value" in columns else "wide"


UNCHECKED = "; its cells were not checked"


@dataclass(frozen=True)
class HeaderCheck:
    """What the header says is wrong, and what the rows can still be checked by: ``drop``, the positions of the
    columns whose cells cannot be checked (unknown, or a second of one name), and ``rows_checkable``, False
    when a problem of the header leaves no row checkable (a required column missing, say)."""

    errors: list[dict[str, Any]]
    drop: frozenset[int]
    rows_checkable: bool


def check_header(columns: list[str], shape: str, opts: IngestOptions, line: int) -> HeaderCheck:
    """Header-level errors: missing, unknown or repeated columns."""
    errs: list[dict[str, Any]] = []
    drop: set[int] = set()
    blocking = False
    seen: set[str] = set()
    for i, c in enumerate(columns):
        if c in seen:
            errs.append({"line": line, "column": c, "value": c, "message": "column appears twice" + UNCHECKED})
            drop.add(i)
        seen.add(c)
    if shape == "long":
        for c in LONG_REQUIRED:
            if c not in seen:
                blocking = True
                errs.append({"line": line, "column": c, "value": None, "message": f"required column {c!r} missing"})
        for i, c in enumerate(columns):
            if c not in LONG_REQUIRED and c not in LONG_OPTIONAL:
                drop.add(i)
                errs.append({"line": line, "column": c, "value": c,
                             "message": "unknown column for the long shape" + UNCHECKED})
        return HeaderCheck(errs, frozenset(drop), not blocking)
    for c in WIDE_INDEX_REQUIRED:
        if c not in seen:
            blocking = True
            errs.append({"line": line, "column": c, "value": None, "message": f"required column {c!r} missing"})
    coefs = [(i, c) for i, c in enumerate(columns) if c not in WIDE_INDEX_REQUIRED and c not in WIDE_INDEX_OPTIONAL]
    if not coefs:
        blocking = True
        errs.append({"line": line, "column": None, "value": None,
                     "message": "no coefficient columns: a long file needs 'coefficient' and 'value', "
                                "a wide file one column per canonical name"})
    named: dict[str, str] = {}  # canonical name -> the column that gave it
    for i, c in coefs:
        canon = registry.canonical_name(c)
        if canon is None:
            hint = registry.suggest(c)
            drop.add(i)
            errs.append({"line": line, "column": c, "value": c,
                         "message": "unknown coefficient name" + (f" (did you mean {hint!r}?)" if hint else "")
                                    + UNCHECKED})
        elif canon in named and named[canon] != c:  # (the same head twice is said above)
            drop.add(i)
            errs.append({"line": line, "column": c, "value": c,
                         "message": f"{c!r} and {named[canon]!r} both name {canon}" + UNCHECKED})
        else:
            named[canon] = c
    for name, opt in (("configuration", opts.configuration), ("source", opts.source)):
        if name not in seen and not opt:
            blocking = True
            errs.append({"line": line, "column": name, "value": None,
                         "message": f"a wide file needs --{name} (or a '# {name} = slug' line or column)"})
    if not blocking and len(drop) == len(coefs):
        blocking = True  # every coefficient column unknown: nothing left to check
    return HeaderCheck(errs, frozenset(drop), not blocking)


MAX_NUMBER_CHARS = 100  # a cell longer than this is no number a file means (a float's repr is ≤ 24 characters)


def _to_float(col: pa.ChunkedArray | pa.Array, lines: np.ndarray, name: str,
              errors: ErrorCollector) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Strings -> float64 values, the null mask (empty or bad) and the mask of truly empty cells; bad cells
    become errors. Cells longer than ``MAX_NUMBER_CHARS`` are refused before any parsing, so a file of
    60 KB digit strings costs no more to refuse than to read."""
    arr = col.combine_chunks() if isinstance(col, pa.ChunkedArray) else col
    if pa.types.is_floating(arr.type) or pa.types.is_integer(arr.type):  # typed already (Parquet): no parsing
        none = arr.is_null().to_numpy(zero_copy_only=False)
        vals = pc.fill_null(pc.cast(arr, pa.float64()), float("nan")).to_numpy(zero_copy_only=False)
        return vals, none, none
    long = pc.greater(pc.binary_length(arr), MAX_NUMBER_CHARS).to_numpy(zero_copy_only=False)
    if long.any():
        errors.add_mask(long, lines, name, arr, f"longer than {MAX_NUMBER_CHARS} characters: not a number")
        vals, none, empty = _to_float(pc.if_else(pa.array(~long), arr, pa.scalar("", pa.string())), lines, name,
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


def _check_numeric(vals: np.ndarray, null: np.ndarray, lines: np.ndarray, name: str, errors: ErrorCollector,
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
class _Text:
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


def _text(col: pa.ChunkedArray, default: str | None = None) -> _Text:
    arr = col.combine_chunks()
    enc = pc.dictionary_encode(arr, null_encoding="encode")
    raw = enc.dictionary.to_pylist()
    values = pc.utf8_trim_whitespace(enc.dictionary).to_pylist()
    if default:
        values = [v or default for v in values]
    return _Text(values, enc.indices.to_numpy(zero_copy_only=False).astype(np.int64), raw, arr)


def _resolve(text: _Text, lines: np.ndarray, name: str, resolver: Resolver, errors: ErrorCollector) -> np.ndarray:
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


class ChunkValidator:
    """Turns string chunks into typed, converted columns, or into errors."""

    def __init__(self, columns: list[str], opts: IngestOptions, resolve_configuration: Resolver,
                 resolve_source: Resolver, errors: ErrorCollector, directives: dict[str, str] | None = None):
        self.columns = columns
        self.shape = detect_shape(columns)
        self.opts = opts.with_directives(directives or {})
        self.opts.check()
        self.resolve_configuration = resolve_configuration
        self.resolve_source = resolve_source
        self.errors = errors
        self.coef_columns = [c for c in columns if c not in WIDE_INDEX_REQUIRED and c not in WIDE_INDEX_OPTIONAL]
        self.angle_names = registry.angle_unit_names()

    def _slug_ids(self, table: pa.Table, lines: np.ndarray, name: str, default: str | None,
                  resolver: Resolver) -> np.ndarray:
        n = table.num_rows
        if name in table.column_names:
            return _resolve(_text(table.column(name), default), lines, name, resolver, self.errors)
        assert default is not None
        ident = resolver(default)
        if ident is None:
            self.errors.add(int(lines[0]) if n else None, name, default, f"no {name} with slug {default!r}")
            return np.full(n, -1, dtype=np.int64)
        return np.full(n, ident, dtype=np.int64)

    def _choice(self, table: pa.Table, lines: np.ndarray, name: str, default: str,
                allowed: tuple[str, ...]) -> pa.Array:
        n = table.num_rows
        if name not in table.column_names:
            return pa.repeat(pa.scalar(default, pa.string()), n)
        text = _text(table.column(name), default)
        bad = text.per_row(np.array([v not in allowed for v in text.values], dtype=bool))
        if bad.any():
            self.errors.add_mask(bad, lines, name, text.rows(), lambda v: f"{v!r} is not one of {', '.join(allowed)}")
        return text.array()

    def _floats(self, table: pa.Table, lines: np.ndarray, name: str, required: bool) -> tuple[np.ndarray, np.ndarray]:
        n = table.num_rows
        if name not in table.column_names:
            return np.full(n, np.nan), np.ones(n, dtype=bool)
        vals, null, empty = _to_float(table.column(name), lines, name, self.errors)
        _check_numeric(vals, null, lines, name, self.errors, required, empty)
        return vals, null

    def validate(self, table: pa.Table, lines: np.ndarray, keep_clean: bool = False) -> pa.Table | None:
        """Typed output table for this chunk, or None when it had any error; with ``keep_clean``, the rows of a
        chunk with errors that have none themselves (for the duplicate and conflict checks of a file refused
        anyway: one report lists every problem)."""
        before = self.errors.rows_wrong
        self.errors.marked = [] if keep_clean else None
        try:
            out = self._validate_long(table, lines) if self.shape == "long" else self._validate_wide(table, lines)
            if self.errors.rows_wrong == before:
                return out
            if not keep_clean:
                return None
            bad = np.concatenate(self.errors.marked) if self.errors.marked else np.zeros(0, dtype=np.int64)
        finally:
            self.errors.marked = None
        line = out.column("line").to_numpy()
        ok = ~np.isin(line, bad) & (out.column("configuration_id").to_numpy() >= 0) \
            & (out.column("source_id").to_numpy() >= 0)
        return out.filter(pa.array(ok))

    def _index_columns(self, table: pa.Table, lines: np.ndarray) -> dict[str, Any]:
        cols: dict[str, Any] = {}
        cols["configuration_id"] = self._slug_ids(table, lines, "configuration", self.opts.configuration,
                                                  self.resolve_configuration)
        cols["source_id"] = self._slug_ids(table, lines, "source", self.opts.source, self.resolve_source)
        for name in REQUIRED_CONDITION:
            v, null = self._floats(table, lines, name, required=True)
            if self.opts.angle_units == "rad" and name != "mach":
                v = np.round(v * RAD_TO_DEG, 9)
                _check_numeric(v, null, lines, name, self.errors, False, np.zeros_like(null))
            cols[name] = (v, null)
        for name in OPTIONAL_INDEX:
            cols[name] = self._floats(table, lines, name, required=False)
        cols["axes"] = self._choice(table, lines, "axes", self.opts.axes, AXES)
        cols["units"] = self._choice(table, lines, "units", self.opts.units, UNITS)
        return cols

    def _validate_long(self, table: pa.Table, lines: np.ndarray) -> pa.Table:
        cols = self._index_columns(table, lines)
        text = _text(table.column("coefficient"))
        text = replace(text, values=[registry.as_canonical(v) for v in text.values])  # DATCOM's CMA is Cm_alpha
        coef = text.array()
        known = text.per_row(np.array([v in registry.NAMES for v in text.values], dtype=bool))

        def unknown_msg(v: Any) -> str:
            hint = registry.suggest(v) if v else None
            return "missing coefficient name" if not v else (
                f"unknown coefficient {v!r}" + (f" (did you mean {hint!r}?)" if hint else ""))

        if not known.all():
            self.errors.add_mask(~known, lines, "coefficient", text.rows(), unknown_msg)
        value, _ = self._floats(table, lines, "value", required=True)
        unc, unc_null = self._floats(table, lines, "uncertainty", required=False)
        angle = text.per_row(np.array([v in self.angle_names for v in text.values], dtype=bool))
        return self._assemble(cols, lines, coef, value, unc, unc_null, angle)

    def _validate_wide(self, table: pa.Table, lines: np.ndarray) -> pa.Table:
        cols = self._index_columns(table, lines)
        parts = []
        for column in self.coef_columns:
            name = registry.canonical_name(column)  # the column as the file heads it, the values under its name
            if name is None:
                continue
            col = table.column(column)
            vals, null, _empty = _to_float(col, lines, column, self.errors)
            _check_numeric(vals, null, lines, column, self.errors, False, np.zeros_like(null), bounds="value")
            keep = ~null
            if not keep.any():
                continue
            sub = {k: (v[0][keep], v[1][keep]) if isinstance(v, tuple) else
                   (v.filter(pa.array(keep)) if isinstance(v, pa.Array) else v[keep]) for k, v in cols.items()}
            n = int(keep.sum())
            coef = pa.repeat(pa.scalar(name, pa.string()), n)
            angle = np.full(n, name in self.angle_names)
            parts.append(self._assemble(sub, lines[keep], coef, vals[keep], np.full(n, np.nan),
                                        np.ones(n, dtype=bool), angle))
        if not parts:
            return pa.table({c: pa.array([], type=_OUT_TYPES[c]) for c in OUTPUT_COLUMNS})
        return pa.concat_tables(parts)

    def _assemble(self, cols: dict[str, Any], lines: np.ndarray, coef: pa.Array, value: np.ndarray,
                  unc: np.ndarray, unc_null: np.ndarray, angle: np.ndarray) -> pa.Table:
        per_deg = pc.equal(cols["units"], "per_deg").to_numpy(zero_copy_only=False)
        # per degree -> per radian (docs/conventions.md, Non-dimensional derivatives)
        factor = np.where(per_deg & angle, RAD_TO_DEG, 1.0)
        data: dict[str, pa.Array] = {
            "line": pa.array(lines, pa.int64()),
            "configuration_id": pa.array(cols["configuration_id"], pa.int64()),
            "source_id": pa.array(cols["source_id"], pa.int64()),
            "coefficient": coef,
        }
        for name in FLOAT_COLUMNS[:10]:
            v, null = cols[name]
            data[name] = pa.array(v, pa.float64(), mask=null)
        data["axes"] = cols["axes"]
        data["value"] = pa.array(value * factor, pa.float64())
        data["uncertainty"] = pa.array(unc * factor, pa.float64(), mask=unc_null)
        return pa.table(data)


_OUT_TYPES: dict[str, pa.DataType] = {
    "line": pa.int64(), "configuration_id": pa.int64(), "source_id": pa.int64(), "coefficient": pa.string(),
    "axes": pa.string(), **{c: pa.float64() for c in FLOAT_COLUMNS},
}
