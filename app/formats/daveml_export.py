"""Write a store selection as DAVE-ML 2.0 (ANSI/AIAA S-119): one function per coefficient and axis system,
gridded when the stored points fill the grid, ungridded otherwise; uncertainty as additive 1σ normal
bounds; provenance; ``checkData`` static shots taken from the stored values (docs/formats.md, DAVE-ML).
Pure: dataclasses in, XML text out. Names and descriptions (user text) go into element text and attributes,
escaped (app.formats.xmltext), never into a comment."""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass

from app.formats import xmltext
from app.formats.daveml import NS


@dataclass(frozen=True)
class ExportTable:
    """One coefficient's stored values over (Mach, α [deg], β [deg]) for export."""

    coefficient: str
    units: str  # "1/rad" or "ND"
    points: tuple[tuple[float, float, float], ...]  # (mach, alpha_deg, beta_deg)
    values: tuple[float, ...]
    sigma: tuple[float | None, ...]
    description: str = ""
    axes: str = "stability"  # written as the output's axisSystem, read back by the importer
    var_id: str = ""  # the output's varID (default: from the coefficient; distinct when one name has two axes)


@dataclass(frozen=True)
class ExportHeader:
    name: str
    author: str
    org: str
    created: str  # ISO date
    description: str
    provenance: str
    s_ref: float  # [m^2]
    b_ref: float  # [m]
    c_ref: float  # [m]


_INPUTS = (("MACH", "mach", "ND"), ("ALPHA", "angleOfAttack", "deg"), ("BETA", "angleOfSideslip", "deg"))
_Grid = tuple[list[int], list[list[float]]]  # a gridded table's input dimensions (into _INPUTS) and breakpoints


def var_id(name: str) -> str:
    """A canonical name as an XML ID (``Cm_q+Cm_alphadot`` → ``Cm_q_p_Cm_alphadot``); the name attribute keeps it."""
    s = name.replace("+", "_p_").replace("-", "_m_").replace("*", "_x_")
    s = re.sub(r"[^A-Za-z0-9_]", "_", s)
    return s if re.match(r"[A-Za-z_]", s) else "_" + s


def _fmt(v: float) -> str:
    return repr(float(v))


def export(header: ExportHeader, tables: Sequence[ExportTable], checks: int = 3) -> str:
    """A DAVE-ML 2.0 document: one function per coefficient, gridded over the breakpoints it has when the
    stored points fill the grid, ungridded otherwise; uncertainty as additive 1σ normal bounds; and
    ``checkData`` static shots taken from the stored values themselves."""
    out = _file_header(header) + _variable_defs(header, tables)
    grids, bp_lines = _breakpoint_defs(tables)
    out.extend(bp_lines)
    for n, (t, grid) in enumerate(grids):
        out.extend(_function(header, t, grid, n == 0))
    out.extend(_check_data(tables, checks))
    out.append("</DAVEfunc>")
    return "\n".join(out) + "\n"


def _file_header(header: ExportHeader) -> list[str]:
    """The XML declaration, the DOCTYPE, the root element and its ``fileHeader``."""
    return ['<?xml version="1.0" encoding="UTF-8"?>',
            '<!DOCTYPE DAVEfunc PUBLIC "-//AIAA//DTD for Flight Dynamic Models - Functions 2.0//EN"',
            '  "http://www.daveml.org/DTDs/2p0/DAVEfunc.dtd">',
            f'<DAVEfunc xmlns="{NS}">',
            f"  <fileHeader name={xmltext.attr(header.name)}>",
            f"    <author name={xmltext.attr(header.author)} org={xmltext.attr(header.org)}/>",
            f"    <creationDate date={xmltext.attr(header.created)}/>",
            f"    <description>{xmltext.text(header.description)}</description>",
            "  </fileHeader>"]


def _variable_defs(header: ExportHeader, tables: Sequence[ExportTable]) -> list[str]:
    """``variableDef`` of the inputs (Mach, α, β), the reference geometry and every table's output."""
    out = [f'  <variableDef name="{name}" varID="{vid}" units="{units}"><isInput/><isStdAIAA/></variableDef>'
           for vid, name, units in _INPUTS]
    out.append(f'  <variableDef name="referenceWingArea" varID="SREF" units="m2" initialValue="{_fmt(header.s_ref)}">'
               "<isStdAIAA/></variableDef>")
    out.append(f'  <variableDef name="referenceWingSpan" varID="BREF" units="m" initialValue="{_fmt(header.b_ref)}">'
               "<isStdAIAA/></variableDef>")
    out.append(f'  <variableDef name="referenceWingChord" varID="CBAR" units="m" initialValue="{_fmt(header.c_ref)}">'
               "<isStdAIAA/></variableDef>")
    for t in tables:
        out.append(f"  <variableDef name={xmltext.attr(t.coefficient)} varID={xmltext.attr(t.var_id or var_id(t.coefficient))} "
                   f'units="{t.units}" axisSystem={xmltext.attr(t.axes)}><isOutput/></variableDef>')
    return out


def _breakpoint_defs(tables: Sequence[ExportTable]) -> tuple[list[tuple[ExportTable, _Grid | None]], list[str]]:
    """Per table its grid (None for an ungridded table: the points do not fill one), and the ``breakpointDef``
    lines of the gridded ones. β is a dimension only when a table has a β other than 0."""
    grids: list[tuple[ExportTable, _Grid | None]] = []
    bp_lines: list[str] = []
    for t in tables:
        axes = [sorted({p[d] for p in t.points}) for d in range(3)]
        tid = t.var_id or var_id(t.coefficient)
        dims = [0, 1] + ([2] if len(axes[2]) > 1 or axes[2] != [0.0] else [])
        full = len(set(t.points)) == len(t.points) == math.prod(len(axes[d]) for d in dims) \
            and all(len(axes[d]) == 1 for d in range(3) if d not in dims)
        if full:
            kept = [axes[d] for d in dims]
            for d, vals in zip(dims, kept, strict=True):
                bp_lines.append(f'  <breakpointDef bpID="{tid}_{_INPUTS[d][0]}" '
                                f'units="{_INPUTS[d][2]}"><bpVals>{", ".join(map(_fmt, vals))}</bpVals></breakpointDef>')
            grids.append((t, (dims, kept)))
        else:
            grids.append((t, None))
    return grids, bp_lines


def _function(header: ExportHeader, t: ExportTable, grid: _Grid | None, first: bool) -> list[str]:
    """One ``function``: description, provenance (in full in the first function, referred to after), the
    input and output references and its table."""
    vid = t.var_id or var_id(t.coefficient)
    out = [f"  <function name={xmltext.attr(t.coefficient)}>"]
    if t.description:
        out.append(f"    <description>{xmltext.text(t.description)}</description>")
    if first:
        out.append('    <provenance provID="STORE">')
        out.append(f"      <author name={xmltext.attr(header.author)} org={xmltext.attr(header.org)}/>")
        out.append(f"      <creationDate date={xmltext.attr(header.created)}/>")
        out.append(f"      <description>{xmltext.text(header.provenance)}</description>")
        out.append("    </provenance>")
    else:
        out.append('    <provenanceRef provID="STORE"/>')
    out.extend(_gridded_table(t, vid, grid) if grid is not None else _ungridded_table(t, vid))
    out.append("  </function>")
    return out


def _gridded_table(t: ExportTable, vid: str, grid: _Grid) -> list[str]:
    """The references and the ``griddedTableDef`` of a table that fills its grid (last breakpoint set fastest),
    with its 1σ as additive normal bounds when any is stored."""
    dims, breakpoints = grid
    out = [f'    <independentVarRef varID="{_INPUTS[d][0]}"/>' for d in dims]
    out.append(f'    <dependentVarRef varID="{vid}"/>')
    lookup = {tuple(p[d] for d in dims): (v, s) for p, v, s in zip(t.points, t.values, t.sigma, strict=True)}
    keys: list[tuple[float, ...]] = [()]
    for axis in breakpoints:
        keys = [(*k, x) for k in keys for x in axis]
    out.append(f'    <functionDefn><griddedTableDef gtID="{vid}_table"><breakpointRefs>')
    out.extend(f'      <bpRef bpID="{vid}_{_INPUTS[d][0]}"/>' for d in dims)
    out.append("    </breakpointRefs>")
    if any(s is not None for s in t.sigma):
        sig = ", ".join(_fmt(lookup[k][1] or 0.0) for k in keys)
        out.append('    <uncertainty effect="additive"><normalPDF numSigmas="1"><bounds>'
                   f"<dataTable>{sig}</dataTable></bounds></normalPDF></uncertainty>")
    out.append(f"    <dataTable>{', '.join(_fmt(lookup[k][0]) for k in keys)}</dataTable>")
    out.append("    </griddedTableDef></functionDefn>")
    return out


def _ungridded_table(t: ExportTable, vid: str) -> list[str]:
    """The references (Mach, α, β) and the ``ungriddedTableDef`` of a table whose points do not fill a grid."""
    out = [f'    <independentVarRef varID="{vid_in}"/>' for vid_in, _n, _u in _INPUTS]
    out.append(f'    <dependentVarRef varID="{vid}"/>')
    out.append(f'    <functionDefn><ungriddedTableDef utID="{vid}_table">')
    out.extend(f"      <dataPoint>{', '.join(map(_fmt, p))}, {_fmt(v)}</dataPoint>"
               for p, v in zip(t.points, t.values, strict=True))
    out.append("    </ungriddedTableDef></functionDefn>")
    return out


def _check_data(tables: Sequence[ExportTable], checks: int) -> list[str]:
    """``checkData``: up to ``checks`` static shots per table (its first, middle and last stored point), each
    expecting the stored value; nothing when there are none."""
    shots = []
    for t in tables:
        idx = sorted({0, len(t.points) // 2, len(t.points) - 1})[:checks]
        for i in idx:
            shots.append((t, t.points[i], t.values[i]))
    if not shots:
        return []
    out = ["  <checkData>"]
    for n, (t, p, v) in enumerate(shots, 1):
        out.append(f"    <staticShot name={xmltext.attr(f'stored value {n}: {t.coefficient}')}>")
        out.append("      <checkInputs>")
        for (_vid, name, units), x in zip(_INPUTS, p, strict=True):
            out.append(f"        <signal><signalName>{name}</signalName><signalUnits>{units}</signalUnits>"
                       f"<signalValue>{_fmt(x)}</signalValue></signal>")
        out.append("      </checkInputs>")
        out.append(f"      <checkOutputs><signal><signalName>{xmltext.text(t.coefficient)}</signalName>"
                   f"<signalUnits>{t.units}</signalUnits><signalValue>{_fmt(v)}</signalValue>"
                   f"<tol>{_fmt(max(abs(v) * 1e-9, 1e-12))}</tol></signal></checkOutputs>")
        out.append("    </staticShot>")
    out.append("  </checkData>")
    return out
