"""A file's header: its shape (long or wide) and what is wrong with its columns."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from app import registry
from app.derivatives.models import OPTIONAL_INDEX, REQUIRED_CONDITION
from app.ingest.options import IngestOptions

LONG_REQUIRED = ("configuration", "source", "coefficient", *REQUIRED_CONDITION, "value")
LONG_OPTIONAL = ("uncertainty", *OPTIONAL_INDEX, "axes", "units")
WIDE_INDEX_REQUIRED = REQUIRED_CONDITION
WIDE_INDEX_OPTIONAL = (*OPTIONAL_INDEX, "axes", "units", "configuration", "source")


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
