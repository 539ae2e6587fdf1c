"""PostgreSQL binary COPY data from an Arrow table, built with numpy (no Python object per row or cell).

Binary COPY spares the server the text parsing of every number, which is a sixth of a bulk load's server
time on our table. The format (PostgreSQL docs, "COPY — Binary Format"): an 11-byte signature, two int32
(flags, header extension length), then per row an int16 field count and per field an int32 length (−1 for
NULL) followed by the value in network byte order, and an int16 −1 trailer.

A row's layout depends only on its strings and on which of its fields are NULL, so rows are grouped by
those; each group is one numpy structured array with big-endian fields, written with ``tobytes``. Row order
inside a chunk is therefore not kept (nothing depends on it: staging rows carry their line number).
"""

from __future__ import annotations

from datetime import UTC, datetime

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc

SIGNATURE = b"PGCOPY\n\xff\r\n\x00" + (0).to_bytes(4, "big") + (0).to_bytes(4, "big")
TRAILER = (-1).to_bytes(2, "big", signed=True)
PG_EPOCH = datetime(2000, 1, 1, tzinfo=UTC)
# column kinds: "int4", "int8", "float8", "text"
_NUMERIC = {"int4": (">i4", 4), "int8": (">i8", 8), "float8": (">f8", 8)}


def timestamptz(t: datetime) -> int:
    """A timestamptz as PostgreSQL's binary form: microseconds since 2000-01-01 UTC."""
    d = t - PG_EPOCH
    return (d.days * 86400 + d.seconds) * 1_000_000 + d.microseconds


def encode(table: pa.Table, kinds: dict[str, str]) -> bytes:
    """Binary COPY data (with signature and trailer) of ``table``'s columns ``kinds`` (in that order)."""
    names = list(kinds)
    n = table.num_rows
    key_parts: list[tuple[np.ndarray, int]] = []  # (per-row code, number of codes)
    numeric: dict[str, np.ndarray] = {}
    nulls: dict[str, np.ndarray] = {}
    texts: dict[str, list[bytes]] = {}
    for name in names:
        col = table.column(name)
        arr = col.combine_chunks() if isinstance(col, pa.ChunkedArray) else col
        if kinds[name] == "text":
            if arr.null_count:  # never the case for the columns the ingest sends (both are validated non-empty)
                raise ValueError(f"{name}: NULL in a text column is not supported")
            enc = pc.dictionary_encode(arr)
            texts[name] = [s.encode() for s in enc.dictionary.to_pylist()]
            key_parts.append((enc.indices.to_numpy(zero_copy_only=False).astype(np.int64), max(len(texts[name]), 1)))
            continue
        if arr.null_count:
            nulls[name] = arr.is_null().to_numpy(zero_copy_only=False)
            key_parts.append((nulls[name].astype(np.int64), 2))
            arr = arr.fill_null(0)
        numeric[name] = arr.to_numpy(zero_copy_only=False)
    # one mixed-radix code per row for its layout, one stable sort, groups where the code changes
    code = np.zeros(n, dtype=np.int64)
    radix = []
    mult = 1
    for part, size in key_parts:
        code += part * mult
        radix.append(mult)
        mult *= size
    order = np.argsort(code, kind="stable")
    sorted_code = code[order]
    starts = np.flatnonzero(np.r_[True, sorted_code[1:] != sorted_code[:-1]]) if n else np.zeros(0, dtype=np.int64)
    bounds = np.r_[starts, n]
    uniq = [[int(c) // m % size for m, (_, size) in zip(radix, key_parts, strict=True)] for c in sorted_code[starts]]
    out = [SIGNATURE]
    for g, key in enumerate(uniq):
        rows = order[bounds[g]:bounds[g + 1]]
        fields: list[tuple[str, str]] = [("count", ">i2")]
        fill: dict[str, object] = {"count": len(names)}
        k = 0
        for j, name in enumerate(names):
            kind = kinds[name]
            fields.append((f"len{j}", ">i4"))
            if kind == "text":
                value = texts[name][int(key[k])]
                k += 1
                fill[f"len{j}"] = len(value)
                if value:
                    fields.append((f"val{j}", f"S{len(value)}"))
                    fill[f"val{j}"] = value
                continue
            if name in nulls:
                is_null = bool(key[k])
                k += 1
                if is_null:
                    fill[f"len{j}"] = -1
                    continue
            fmt, size = _NUMERIC[kind]
            fields.append((f"val{j}", fmt))
            fill[f"len{j}"] = size
            fill[f"val{j}"] = numeric[name][rows]
        block = np.empty(len(rows), dtype=np.dtype(fields))
        for field, content in fill.items():
            block[field] = content
        out.append(block.tobytes())
    out.append(TRAILER)
    return b"".join(out)
