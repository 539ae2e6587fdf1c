"""Import an AVL ``ST`` stability-derivative file (app.formats.avl reads it)."""

from __future__ import annotations

import hashlib

from app.errors import Invalid
from app.formats import avl, datcom
from app.formats.common import LENGTH_UNITS, ConfigSpec, ImportOptions, ImportResult, SourceSpec, rejected, slugify, store
from app.formats.errors import FormatError


def import_avl(data: bytes, file_name: str, opts: ImportOptions, created_by: str = "") -> ImportResult:
    sha = hashlib.sha256(data).hexdigest()
    if opts.length_unit not in LENGTH_UNITS:
        raise Invalid.at("length_unit", opts.length_unit, f"one of {', '.join(LENGTH_UNITS)}")
    if opts.kind not in (None, "cfd", "estimated"):
        raise Invalid.at("kind", opts.kind, "an AVL source is cfd (vortex lattice) or estimated")
    try:
        case = avl.parse(datcom.decode(data))
    except FormatError as exc:
        return rejected("avl", file_name, sha, exc.line, exc.message, exc.column, exc.value)
    k = LENGTH_UNITS[opts.length_unit]
    title = case.configuration or file_name
    cslug = opts.configuration or slugify(title)
    sslug = opts.source or slugify(f"avl-{cslug}")
    rows = [{"configuration": cslug, "source": sslug, "coefficient": e.name, "mach": case.mach,
             "alpha_deg": case.alpha_deg, "beta_deg": case.beta_deg, "value": e.value, "units": "per_rad",
             "axes": e.axes} for e in case.entries]
    configs = [ConfigSpec(slug=cslug, name=title, s_ref=case.s_ref * k * k, b_ref=case.b_ref * k, c_ref=case.c_ref * k,
                          mrp=(case.xref * k, case.yref * k, case.zref * k),
                          mrp_datum="AVL geometry origin (X aft, Y right, Z up)",
                          description=f"created by importing {file_name} (AVL)")]
    sources = [SourceSpec(slug=sslug, kind=opts.kind or "cfd", name=f"AVL: {title}, run case {case.run_case}",
                          facility="AVL", method="vortex lattice", citation=file_name, notes="; ".join(case.notes))]
    return store("avl", file_name, sha, rows, [e.line for e in case.entries], configs, sources, opts,
                  list(case.notes), created_by)


