"""Forced-oscillation reduction on request: parse runs, call the pure core, optionally store one batch."""

from __future__ import annotations

import csv
import io
import math
import re
import zipfile
from collections.abc import Callable, Iterator
from dataclasses import dataclass, replace
from typing import Any, TypeVar

import numpy as np
from sqlalchemy.orm import Session

from app.config import get_settings
from app.configurations.service import get_configuration
from app.dynamics.reduction import COEFFICIENT_COLUMNS, PRIMARY_COLUMN, ReductionError, reduce_oscillation
from app.errors import Invalid, TooLarge
from app.ingest.options import IngestOptions
from app.ingest.service import ingest_rows
from app.reduction.schemas import FitOut, ReducedDerivative, ReductionOut, RunOut

MAX_RUNS = 500
T = TypeVar("T")


@dataclass(frozen=True)
class RunMeta:
    configuration: str
    primary_axis: str
    alpha0_deg: float
    beta0_deg: float
    mach: float
    velocity: float | None = None
    reduced_frequency: float | None = None
    amplitude_deg: float | None = None
    frequency_hz: float | None = None
    angle_units: str = "deg"
    transient_s: float = 0.0
    trim: bool = False
    reynolds: float | None = None
    source: str | None = None


_META_FLOAT = {"alpha0_deg", "beta0_deg", "mach", "velocity", "reduced_frequency", "amplitude_deg", "frequency_hz",
               "transient_s", "reynolds"}


def parse_run(text: str, file_name: str, meta: RunMeta) -> tuple[RunMeta, dict[str, np.ndarray]]:
    """CSV with `time`, the primary angle column and coefficient columns; `# key = value` lines override metadata."""
    overrides: dict[str, object] = {}
    lines = []
    for line in text.splitlines():
        s = line.strip()
        if s.startswith("#"):
            key, sep, value = s[1:].partition("=")
            key = key.strip()
            if sep and key in _META_FLOAT:
                try:
                    overrides[key] = float(value)
                except ValueError as exc:
                    raise Invalid.at(key, value.strip(), "not a number", file_name) from exc
                if not math.isfinite(float(overrides[key])):  # type: ignore[arg-type]
                    raise Invalid.at(key, value.strip(), "must be finite", file_name)
            elif sep and key in ("primary_axis", "angle_units", "configuration", "source"):
                overrides[key] = value.strip()
            elif sep and key == "trim":
                overrides[key] = value.strip().lower() in ("1", "true", "yes")
            continue
        if s:
            lines.append(line)
    meta = replace(meta, **overrides)  # type: ignore[arg-type]
    if meta.primary_axis not in PRIMARY_COLUMN:
        raise Invalid.at("primary_axis", meta.primary_axis, "must be pitch, yaw or roll", file_name)
    if not lines:
        raise Invalid.at("file", None, "no data", file_name)
    delim = ";" if lines[0].count(";") > lines[0].count(",") else ","
    reader = csv.reader(lines, delimiter=delim)
    header = [h.strip().lstrip("\ufeff") for h in next(reader)]
    primary = PRIMARY_COLUMN[meta.primary_axis]
    for need in ("time", primary):
        if need not in header:
            raise Invalid.at(need, header, f"missing column '{need}' (a {meta.primary_axis} run needs time and {primary})",
                           file_name)
    wanted = ["time", primary, *[c for c in header if c in COEFFICIENT_COLUMNS]]
    unknown = [c for c in header if c not in wanted]
    if unknown:
        raise Invalid.at("header", unknown[0], f"unknown column '{unknown[0]}' (known: time, {primary}, "
                                               f"{', '.join(COEFFICIENT_COLUMNS)})", file_name)
    data = _numbers(lines[1:], delim, header, file_name)
    return meta, {c: data[:, i] for i, c in enumerate(header)}


_LOADTXT_ROW = re.compile(r"(?:at )?row (\d+)")


def _numbers(rows: list[str], delim: str, header: list[str], file_name: str) -> np.ndarray:
    """The data rows as one float array, parsed by numpy's C reader (8 bytes a cell, not a Python float each);
    a 422 naming the line (the header is line 1) and the column of the first bad cell."""
    if not rows:
        return np.empty((0, len(header)))
    try:
        data = np.loadtxt(rows, delimiter=delim, ndmin=2, dtype=np.float64, comments=None)
    except ValueError as exc:
        text = str(exc)
        m = _LOADTXT_ROW.search(text)
        line = int(m.group(1)) + 1 if m else None
        if line is not None and "number of columns" in text:
            cells = next(csv.reader([rows[line - 2]], delimiter=delim))
            raise Invalid.at("row", cells, f"line {line} has {len(cells)} cells, the header {len(header)}",
                             file_name) from exc
        col = re.search(r"column (\d+)", text)
        name = header[int(col.group(1)) - 1] if col and int(col.group(1)) <= len(header) else "row"
        cell = re.search(r"string '([^']*)'", text)
        raise Invalid.at(name, cell.group(1) if cell else None, f"line {line}: not a number", file_name) from exc
    if data.shape[1] != len(header):
        raise Invalid.at("row", None, f"line 2 has {data.shape[1]} cells, the header {len(header)}", file_name)
    bad = ~np.isfinite(data)
    if bad.any():
        r, c = (int(i) for i in np.argwhere(bad)[0])
        raise Invalid.at(header[c], str(data[r, c]), f"line {r + 2}: not finite", file_name)
    return data


def _runs(data: bytes, file_name: str, meta: RunMeta) -> Iterator[tuple[str, RunMeta, dict[str, np.ndarray]]]:
    if file_name.lower().endswith(".zip") or data[:4] == b"PK\x03\x04":
        try:
            archive = zipfile.ZipFile(io.BytesIO(data))
        except zipfile.BadZipFile as exc:
            raise Invalid.at("file", file_name, "not a readable zip", file_name) from exc
        names = sorted(n for n in archive.namelist() if n.lower().endswith(".csv") and not n.startswith("__MACOSX"))
        if not names:
            raise Invalid.at("file", file_name, "the zip holds no .csv runs", file_name)
        if len(names) > MAX_RUNS:
            raise Invalid.at("file", len(names), f"at most {MAX_RUNS} runs per request", file_name)
        limit = get_settings().max_unzipped_bytes
        bad = [n for n in names if n.startswith(("/", "\\")) or ".." in n.replace("\\", "/").split("/")]
        if bad:
            raise Invalid.at("file", bad[0], "member names may not be absolute or climb out with '..'", file_name)
        if sum(i.file_size for i in archive.infolist() if i.filename in names) > limit:
            raise TooLarge(f"{file_name}: the runs unpack to more than STABDB_MAX_UNZIPPED_MB")
        unpacked = 0
        for n in names:
            with archive.open(n) as fh:  # read at most the limit: a member's declared size can lie (zip bomb)
                raw = fh.read(limit - unpacked + 1)
            unpacked += len(raw)
            if unpacked > limit:
                raise TooLarge(f"{file_name}: the runs unpack to more than STABDB_MAX_UNZIPPED_MB")
            yield n, *_parse_bytes(raw, n, file_name, meta)
    else:
        yield file_name, *_parse_bytes(data, file_name, file_name, meta)


def _parse_bytes(raw: bytes, name: str, file_name: str, meta: RunMeta) -> tuple[RunMeta, dict[str, np.ndarray]]:
    """One run from its bytes (UTF-8, BOM allowed); a 422 naming the run otherwise."""
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise Invalid.at("file", name, "not UTF-8 text", file_name) from exc
    return parse_run(text, name, meta)


def _here(fn: Callable[..., T], *args: Any) -> T:
    return fn(*args)


def reduce_upload(db: Session, data: bytes, file_name: str, meta: RunMeta, store: bool,
                  created_by: str = "", compute: Callable[..., Any] = _here) -> ReductionOut:
    """The runs of an upload reduced (by ``compute(reduce_runs, ...)``: in the web app an analysis process,
    ``app.compute``; by default here) for the configuration ``meta`` names, and stored as one batch if ``store``."""
    config = get_configuration(db, meta.configuration)
    runs, rows = compute(reduce_runs, data, file_name, meta, config.slug, config.c_ref, config.b_ref)
    stored = None
    if store:
        if not meta.source and any(r["source"] is None for r in rows):
            raise Invalid.at("source", None, "store=true needs the source the derivatives belong to", file_name)
        report = ingest_rows(rows, f"reduction:{file_name}", IngestOptions(on_conflict="reject"), kind="reduction",
                             created_by=created_by)
        if not report.ok:
            raise Invalid(f"storing the reduced derivatives was refused: {report.message}", report.errors[:50])
        stored = report.as_dict()
    first = runs[0]
    return ReductionOut(derivatives=first.derivatives, fit=first.fit, loops=first.loops, runs=runs, stored=stored)


def reduce_runs(data: bytes, file_name: str, meta: RunMeta, slug: str, c_ref: float, b_ref: float
                ) -> tuple[list[RunOut], list[dict[str, object]]]:
    """Each run of an upload (a CSV, or a zip of them) reduced for the configuration ``slug`` of reference chord
    ``c_ref`` and span ``b_ref`` [m]: the answer's runs, and the rows that storing them writes."""
    runs: list[RunOut] = []
    rows: list[dict[str, object]] = []
    for name, m, cols in _runs(data, file_name, meta):
        if m.configuration != slug:
            raise Invalid.at("configuration", m.configuration,
                             "every run of one request must be for the same configuration", name)
        to_rad = math.pi / 180 if m.angle_units == "deg" else 1.0
        if m.angle_units not in ("deg", "rad"):
            raise Invalid.at("angle_units", m.angle_units, "deg or rad", name)
        if m.velocity is None and m.reduced_frequency is None:
            raise Invalid.at("velocity", None, "give velocity [m/s] or reduced_frequency", name)
        primary = PRIMARY_COLUMN[m.primary_axis]
        ref = c_ref if m.primary_axis == "pitch" else b_ref
        coefs = {k: v for k, v in cols.items() if k in COEFFICIENT_COLUMNS}
        try:
            red = reduce_oscillation(cols["time"], cols[primary] * to_rad, coefs, m.primary_axis, ref, m.velocity,
                                     m.reduced_frequency, m.frequency_hz, m.transient_s, m.trim,
                                     None if m.amplitude_deg is None else math.radians(m.amplitude_deg))
        except ReductionError as exc:
            raise Invalid.at(exc.field, None, exc.message, name) from exc
        degenerate = [d.name for d in red.derivatives if not math.isfinite(d.value)]
        if degenerate:  # never a NaN for a derivative: the record cannot give it
            raise Invalid.at("file", None, f"the run gives no finite value for {', '.join(degenerate)} (a record "
                             "too short, flat or noisy for the fit)", name)
        derivs = [ReducedDerivative(name=d.name, coefficient=d.coefficient, value=d.value, uncertainty=d.uncertainty, kind=d.kind,
                                    per_cycle=list(d.per_cycle)) for d in red.derivatives]
        fit = FitOut(frequency_hz=red.frequency_hz, reduced_frequency=red.k, amplitude_deg=math.degrees(red.amplitude),
                     cycles=red.cycles, t_start=red.t_start, t_end=red.t_end, primary_r2=red.primary_r2,
                     transient_cycles=red.transient_cycles,
                     residual_rms=red.residual_rms, mean=red.mean, unnamed=list(red.unnamed))
        runs.append(RunOut(file_name=name, alpha0_deg=m.alpha0_deg, beta0_deg=m.beta0_deg, mach=m.mach,
                           primary_axis=m.primary_axis, derivatives=derivs, fit=fit, loops=red.loops))
        for d in red.derivatives:
            rows.append({"configuration": slug, "source": m.source, "coefficient": d.name, "mach": m.mach,
                         "alpha_deg": m.alpha0_deg, "beta_deg": m.beta0_deg, "value": d.value, "uncertainty": d.uncertainty,
                         "k": red.k, "amplitude_deg": math.degrees(red.amplitude), "reynolds": m.reynolds, "axes": "body"})
    return runs, rows
