"""A curves answer as a file, every form from one table: CSV, Parquet and MATLAB v5 (scipy.io), and JSON.

Each form carries the same columns: configuration, coefficient, source, kind, axes, units, the x variable, value,
uncertainty, batch, the other index fields and the note (docs/formats.md).
"""

from __future__ import annotations

import csv
import io
from typing import Any

import numpy as np

from app.derivatives.models import CONDITION_FIELDS
from app.query.schemas import CurvesOut


def _curve_table(result: CurvesOut) -> tuple[list[str], list[list[Any]]]:
    """The curves answer as one row per point: the columns of the CSV and Parquet forms, and the rows."""
    cols = [result.x, "value", "uncertainty", "batch", *[f for f in CONDITION_FIELDS if f != result.x], "note"]
    rows = []
    for s in result.series:
        for p in s.points:
            d = p.model_dump()
            rows.append([result.configuration, s.coefficient, s.source, s.kind, s.axes, s.units, *[d.get(c) for c in cols]])
    return ["configuration", "coefficient", "source", "kind", "axes", "units", *cols], rows


def curves_csv(result: CurvesOut) -> str:
    header, rows = _curve_table(result)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    w.writerows(["" if v is None else v for v in row] for row in rows)
    return buf.getvalue()


def curves_parquet(result: CurvesOut) -> bytes:
    """The curves answer as a Parquet file: the CSV form's columns, typed (numbers float64, batch int64; NULL
    where the CSV has an empty cell)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    header, rows = _curve_table(result)
    text_cols = {"configuration", "coefficient", "source", "kind", "axes", "units", "note"}
    types = {c: pa.string() if c in text_cols else pa.int64() if c == "batch" else pa.float64() for c in header}
    table = pa.table({c: pa.array([row[i] for row in rows], types[c]) for i, c in enumerate(header)})
    buf = io.BytesIO()
    pq.write_table(table, buf)
    return buf.getvalue()

def curves_mat(result: CurvesOut) -> bytes:
    """A curves answer as a .mat file: a cell array ``series`` of structs (coefficient, source, kind, axes, units,
    the x variable's name and vector, value, uncertainty (NaN where none is stated), batch), and ``fixed``."""
    import scipy.io  # only when asked

    cells = np.empty((len(result.series),), dtype=object)
    for i, s in enumerate(result.series):
        cells[i] = {"coefficient": s.coefficient, "source": s.source, "kind": s.kind, "axes": s.axes, "units": s.units,
                    "x_name": result.x, "x": np.array([float(getattr(p, result.x)) for p in s.points]),
                    "value": np.array([p.value for p in s.points]),
                    "uncertainty": np.array([np.nan if p.uncertainty is None else p.uncertainty for p in s.points]),
                    "batch": np.array([p.batch for p in s.points], dtype=float)}
    fixed = {k: (np.nan if v is None else float(v)) for k, v in result.fixed.items()}
    buf = io.BytesIO()
    scipy.io.savemat(buf, {"configuration": result.configuration, "series": cells, "fixed": fixed or np.zeros((0,))},
                     format="5", long_field_names=True, do_compression=True, oned_as="column")
    return buf.getvalue()


def encode(result: CurvesOut, fmt: str) -> bytes:
    """``result`` serialised as ``fmt``: json, csv, parquet or mat."""
    if fmt == "parquet":
        return curves_parquet(result)
    if fmt == "mat":
        return curves_mat(result)
    return curves_csv(result).encode() if fmt == "csv" else result.model_dump_json().encode()
