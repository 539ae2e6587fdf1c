"""Column-wise validation of ingested rows (numpy / Arrow, no Python loop per row).

Each chunk (a CSV's text cells, or the numbers Parquet and in-memory rows hand over as they are) becomes typed
columns ready for the database, or errors that name the line, the column, the value and what is wrong with it;
the cells' checks are in ``app.ingest.cells``, the header's in ``app.ingest.header``.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc

from app import registry
from app.derivatives.models import AXES, CONDITION_FIELDS, OPTIONAL_INDEX, REQUIRED_CONDITION
from app.ingest.cells import ErrorCollector, Resolver, check_numeric, resolve, text_column, to_float
from app.ingest.header import WIDE_INDEX_OPTIONAL, WIDE_INDEX_REQUIRED, detect_shape
from app.ingest.options import UNITS, IngestOptions
from app.units import RAD_TO_DEG

FLOAT_COLUMNS = (*CONDITION_FIELDS, "value", "uncertainty")
OUTPUT_COLUMNS = ("line", "configuration_id", "source_id", "coefficient", *CONDITION_FIELDS, "axes",
                  "value", "uncertainty")


class ChunkValidator:
    """Turns chunks (text cells from a CSV, typed numbers from Parquet or in-memory rows) into typed, converted
    columns, or into errors."""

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
            return resolve(text_column(table.column(name), default), lines, name, resolver, self.errors)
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
        text = text_column(table.column(name), default)
        bad = text.per_row(np.array([v not in allowed for v in text.values], dtype=bool))
        if bad.any():
            self.errors.add_mask(bad, lines, name, text.rows(), lambda v: f"{v!r} is not one of {', '.join(allowed)}")
        return text.array()

    def _floats(self, table: pa.Table, lines: np.ndarray, name: str, required: bool) -> tuple[np.ndarray, np.ndarray]:
        n = table.num_rows
        if name not in table.column_names:
            return np.full(n, np.nan), np.ones(n, dtype=bool)
        vals, null, empty = to_float(table.column(name), lines, name, self.errors)
        check_numeric(vals, null, lines, name, self.errors, required, empty)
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
                check_numeric(v, null, lines, name, self.errors, False, np.zeros_like(null))
            cols[name] = (v, null)
        for name in OPTIONAL_INDEX:
            cols[name] = self._floats(table, lines, name, required=False)
        cols["axes"] = self._choice(table, lines, "axes", self.opts.axes, AXES)
        cols["units"] = self._choice(table, lines, "units", self.opts.units, UNITS)
        return cols

    def _validate_long(self, table: pa.Table, lines: np.ndarray) -> pa.Table:
        cols = self._index_columns(table, lines)
        text = text_column(table.column("coefficient"))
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
            vals, null, _empty = to_float(col, lines, column, self.errors)
            check_numeric(vals, null, lines, column, self.errors, False, np.zeros_like(null), bounds="value")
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
