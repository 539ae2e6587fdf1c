"""DAVE-ML 2.0 (ANSI/AIAA S-119-2011): read function tables of derivatives, write a store selection back.

Pure: bytes in, frozen dataclasses out (app.formats.daveml_model); XML text out. Parsing goes through
defusedxml: no entity expansion, no external entities or DTD retrieval (the DOCTYPE line itself is allowed
and ignored).

Read: ``variableDef`` (units, initial values, reference geometry), ``breakpointDef``, ``griddedTableDef``
and ``ungriddedTableDef`` (top level or inline in ``functionDefn``), the simple ``independentVarPts`` /
``dependentVarPts`` form, and ``uncertainty`` (normal or uniform, additive / multiplicative / percentage /
absolute bounds), turned into a 1σ absolute uncertainty per point. Gridded data are unravelled with the
last breakpoint set varying fastest, as S-119 defines.
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from typing import Any

from defusedxml import DefusedXmlException
from defusedxml.ElementTree import DefusedXMLParser

from app.formats.daveml_model import CheckCase, Function, Model, Signal, Variable
from app.formats.errors import FormatError
from app.formats.mathml import local_name

__all__ = ["NS", "CheckCase", "DaveError", "Function", "Model", "Signal", "Variable", "parse", "sigma"]

NS = "http://daveml.org/2010/DAVEML"
_SPLIT = re.compile(r"[,\s]+")


class DaveError(FormatError):
    """A file that cannot be read as DAVE-ML."""


class _LineBuilder(ET.TreeBuilder):
    """A tree builder that notes the source line of every element (``el.attrib['__line']``)."""

    parser: Any = None

    def start(self, tag: Any, attrs: Any) -> ET.Element:
        el = super().start(tag, attrs)
        el.set("__line", str(self.parser.parser.CurrentLineNumber if self.parser else 0))
        return el


def _children(el: ET.Element, name: str) -> list[ET.Element]:
    return [c for c in el if local_name(c.tag) == name]


def _child(el: ET.Element, name: str) -> ET.Element | None:
    found = _children(el, name)
    return found[0] if found else None


def _line(el: ET.Element) -> int:
    return int(el.get("__line", "0"))


def _floats(text: str | None, el: ET.Element, what: str) -> list[float]:
    out: list[float] = []
    body = re.sub(r"<!--.*?-->", " ", text or "", flags=re.S)
    for tok in _SPLIT.split(body.strip()):
        if not tok:
            continue
        try:
            v = float(tok)
        except ValueError as exc:
            raise DaveError(_line(el), f"{what}: {tok!r} is not a number", what, tok) from exc
        if not math.isfinite(v):
            raise DaveError(_line(el), f"{what}: {tok!r} is not finite", what, tok)
        out.append(v)
    return out


def sigma(unc: ET.Element | None, values: Sequence[float], n: int) -> list[float | None]:
    """1σ absolute uncertainty per point from an S-119 ``uncertainty`` element."""
    if unc is None:
        return [None] * n
    effect = unc.get("effect", "additive")
    pdf = _child(unc, "normalPDF")
    if pdf is not None:
        try:
            k = float(pdf.get("numSigmas", "1"))
        except ValueError as exc:
            raise DaveError(_line(pdf), "numSigmas is not a number", "numSigmas", pdf.get("numSigmas")) from exc
        if not k > 0:
            raise DaveError(_line(pdf), "numSigmas must be positive", "numSigmas", k)
        bounds = _children(pdf, "bounds")[:1]
    else:
        pdf = _child(unc, "uniformPDF")
        if pdf is None:
            raise DaveError(_line(unc), "uncertainty without normalPDF or uniformPDF")
        k = math.sqrt(3.0)  # a uniform half-width b has σ = b/√3
        bounds = _children(pdf, "bounds")
    if not bounds:
        raise DaveError(_line(pdf), "uncertainty without bounds")
    raw: list[list[float]] = []
    for b in bounds:
        table = _child(b, "dataTable")
        vals = _floats(table.text if table is not None else b.text, b, "bounds")
        if len(vals) == 1:
            vals = vals * n
        if len(vals) != n:
            raise DaveError(_line(b), f"uncertainty bounds hold {len(vals)} values for a table of {n}", "bounds", len(vals))
        raw.append(vals)
    if effect == "absolute":
        # S-119 §uniformPDF: absolute bounds are the range the value takes, and must bracket the nominal value;
        # a uniform distribution over [lo, hi] has σ = (hi − lo)/√12.
        if local_name(pdf.tag) != "uniformPDF" or len(raw) != 2:
            raise DaveError(_line(unc), "absolute uncertainty is a uniformPDF with two bounds (the range of the "
                                        "value), as S-119 defines it", "effect", effect)
        out: list[float | None] = []
        for lo, hi, v in zip(raw[0], raw[1], values, strict=True):
            lo, hi = min(lo, hi), max(lo, hi)
            if not lo <= v <= hi:
                raise DaveError(_line(bounds[0]), f"absolute bounds {lo:g} … {hi:g} do not bracket the nominal value "
                                                  f"{v:g}", "bounds", v)
            out.append((hi - lo) / math.sqrt(12.0))
        return out
    half = [sum(abs(h[i]) for h in raw) / len(raw) for i in range(n)]  # two uniform bounds: mean half-width
    scale: list[float]
    if effect == "additive":
        scale = [1.0] * n
    elif effect == "multiplicative":
        scale = [abs(v) for v in values]
    elif effect == "percentage":
        scale = [abs(v) / 100.0 for v in values]
    else:
        raise DaveError(_line(unc), f"unknown uncertainty effect {effect!r}", "effect", effect)
    return [h * s / k for h, s in zip(half, scale, strict=True)]


def _gridded(tab: ET.Element, bps: Mapping[str, list[float]]) -> tuple[
        list[tuple[float, ...]], list[float], list[float | None], tuple[tuple[float, ...], ...]]:
    refs = _child(tab, "breakpointRefs")
    if refs is None:
        raise DaveError(_line(tab), "griddedTableDef without breakpointRefs")
    axes: list[list[float]] = []
    for r in _children(refs, "bpRef"):
        bp = r.get("bpID", "").strip()
        if bp not in bps:
            raise DaveError(_line(r), f"bpRef to unknown breakpointDef {bp!r}", "bpID", bp)
        axes.append(bps[bp])
    data = _child(tab, "dataTable")
    if data is None:
        raise DaveError(_line(tab), "griddedTableDef without dataTable")
    values = _floats(data.text, data, "dataTable")
    size = math.prod(len(a) for a in axes)
    if len(values) != size:
        raise DaveError(_line(data), f"dataTable holds {len(values)} values; the breakpoints "
                                     f"({' × '.join(str(len(a)) for a in axes)}) need {size}", "dataTable", len(values))
    points: list[tuple[float, ...]] = [()]
    for a in axes:  # last breakpoint set varies fastest (S-119 §dataTable)
        points = [(*p, v) for p in points for v in a]
    return points, values, sigma(_child(tab, "uncertainty"), values, len(values)), tuple(tuple(a) for a in axes)


def _ungridded(tab: ET.Element, n_in: int) -> tuple[list[tuple[float, ...]], list[float], list[float | None]]:
    points, values = [], []
    for dp in _children(tab, "dataPoint"):
        row = _floats(dp.text, dp, "dataPoint")
        if len(row) != n_in + 1:
            raise DaveError(_line(dp), f"dataPoint holds {len(row)} numbers; {n_in} inputs and one output need {n_in + 1}",
                            "dataPoint", len(row))
        points.append(tuple(row[:n_in]))
        values.append(row[n_in])
    if not points:
        raise DaveError(_line(tab), "ungriddedTableDef without dataPoint")
    return points, values, sigma(_child(tab, "uncertainty"), values, len(values))


def parse(data: bytes) -> Model:
    """A DAVE-ML document read element by element: ``fileHeader``, ``variableDef``, ``breakpointDef``, the
    ``function`` elements with their gridded or ungridded tables, ``checkData``."""
    root = _document(data)
    header = _child(root, "fileHeader")
    variables = _variables(root)
    functions = _functions(root, variables, _breakpoints(root))
    check = _child(root, "checkData")
    checks = tuple(_check_case(shot) for shot in (_children(check, "staticShot") if check is not None else []))
    author = _child(header, "author") if header is not None else None
    created = _child(header, "creationDate") if header is not None else None
    desc = _child(header, "description") if header is not None else None
    return Model(
        name=header.get("name", "") if header is not None else "",
        author=", ".join(x for x in (author.get("name", ""), author.get("org", "")) if x) if author is not None else "",
        created=created.get("date", "") if created is not None else "",
        description=" ".join((desc.text or "").split()) if desc is not None else "",
        variables=variables, functions=tuple(functions),
        check_cases=len(checks), checks=checks,
    )


def _document(data: bytes) -> ET.Element:
    """The root ``DAVEfunc`` element, every element noting its line; entities and external references refused."""
    builder = _LineBuilder()
    parser = DefusedXMLParser(target=builder, forbid_dtd=False, forbid_entities=True, forbid_external=True)
    builder.parser = parser
    try:
        parser.feed(data)
        root: ET.Element = parser.close()
    except ET.ParseError as exc:
        line = exc.position[0] if getattr(exc, "position", None) else None
        raise DaveError(line, f"not well-formed XML: {exc}") from exc
    except DefusedXmlException as exc:
        raise DaveError(None, f"refused: {exc} (entity declarations and external references are not read)") from exc
    if local_name(root.tag) != "DAVEfunc":
        raise DaveError(_line(root), f"root element is {local_name(root.tag)!r}, not DAVEfunc")
    return root


def _variables(root: ET.Element) -> dict[str, Variable]:
    """Every ``variableDef``, by varID (a later one of the same varID wins)."""
    variables: dict[str, Variable] = {}
    for v in _children(root, "variableDef"):
        var = _variable(v)
        variables[var.var_id] = var
    return variables


def _variable(v: ET.Element) -> Variable:
    """One ``variableDef``: its attributes, description, MathML calculation, flags, limits and uncertainty."""
    vid = v.get("varID")
    if not vid:
        raise DaveError(_line(v), "variableDef without varID", "varID")
    init = v.get("initialValue")
    try:
        initial = float(init) if init not in (None, "") else None
    except ValueError as exc:
        raise DaveError(_line(v), f"initialValue {init!r} is not a number", "initialValue", init) from exc
    d = _child(v, "description")
    calc = _child(v, "calculation")
    math_el = _child(calc, "math") if calc is not None else None
    if calc is not None and math_el is None:
        raise DaveError(_line(calc), f"variableDef {vid!r}: <calculation> without a MathML <math> element")
    limits = []
    for attr in ("minValue", "maxValue"):
        raw = v.get(attr)
        try:
            limits.append(float(raw) if raw not in (None, "") else None)
        except ValueError as exc:
            raise DaveError(_line(v), f"{attr} {raw!r} is not a number", attr, raw) from exc
    return Variable(vid, v.get("name", vid).strip(), v.get("units", "").strip(), initial,
                    " ".join((d.text or "").split()) if d is not None else "", _line(v),
                    calculation=math_el, axis_system=v.get("axisSystem", "").strip(),
                    standard=_child(v, "isStdAIAA") is not None,
                    is_input=_child(v, "isInput") is not None,
                    is_output=_child(v, "isOutput") is not None,
                    min_value=limits[0], max_value=limits[1], uncertainty=_child(v, "uncertainty"))


def _breakpoints(root: ET.Element) -> dict[str, list[float]]:
    """Every ``breakpointDef``'s ``bpVals``, by bpID."""
    bps: dict[str, list[float]] = {}
    for bp in _children(root, "breakpointDef"):
        vals = _child(bp, "bpVals")
        if vals is None:
            raise DaveError(_line(bp), "breakpointDef without bpVals")
        bps[bp.get("bpID", "").strip()] = _floats(vals.text, vals, "bpVals")
    return bps


def _functions(root: ET.Element, variables: Mapping[str, Variable], bps: Mapping[str, list[float]]) -> list[Function]:
    """Every ``function``: the simple form (``independentVarPts`` / ``dependentVarPts``) or a ``functionDefn``
    with its table, inline or a reference to a top-level ``griddedTableDef`` / ``ungriddedTableDef``."""
    tables = {t.get("gtID", "").strip(): t for t in _children(root, "griddedTableDef")}
    utables = {t.get("utID", "").strip(): t for t in _children(root, "ungriddedTableDef")}
    functions: list[Function] = []
    for fn in _children(root, "function"):
        dep = _child(fn, "dependentVarRef")
        if dep is None:
            functions.append(_simple_function(fn))
        else:
            functions.append(_table_function(fn, dep, variables, bps, tables, utables))
    return functions


def _simple_function(fn: ET.Element) -> Function:
    """A ``function`` in the simple form: ``independentVarPts`` per input and ``dependentVarPts``."""
    name = fn.get("name", "")
    ipts = _children(fn, "independentVarPts")
    dpts = _child(fn, "dependentVarPts")
    if not ipts or dpts is None:
        raise DaveError(_line(fn), f"function {name!r} has neither dependentVarRef nor dependentVarPts")
    axes = [_floats(p.text, p, "independentVarPts") for p in ipts]
    dep_vals = _floats(dpts.text, dpts, "dependentVarPts")
    size = math.prod(len(a) for a in axes)
    if len(dep_vals) != size:
        raise DaveError(_line(dpts), f"dependentVarPts holds {len(dep_vals)} values; the inputs need {size}",
                        "dependentVarPts", len(dep_vals))
    pts: list[tuple[float, ...]] = [()]
    for a in axes:
        pts = [(*p, x) for p in pts for x in a]
    return Function(name, dpts.get("varID", ""), tuple(p.get("varID", "") for p in ipts),
                    tuple(pts), tuple(dep_vals), (None,) * len(dep_vals), _line(fn))


def _table_of(fn: ET.Element, tables: Mapping[str, ET.Element],
              utables: Mapping[str, ET.Element]) -> tuple[ET.Element, str]:
    """The table a ``functionDefn`` holds or refers to, and its kind (its element's local name)."""
    name = fn.get("name", "")
    defn = _child(fn, "functionDefn")
    if defn is None:
        raise DaveError(_line(fn), f"function {name!r} without functionDefn")
    body = next(iter(defn), None)
    if body is None:
        raise DaveError(_line(defn), f"function {name!r}: empty functionDefn")
    kind = local_name(body.tag)
    if kind == "griddedTableRef":
        ref = body.get("gtID", "").strip()  # an ID is a name token: surrounding blanks are not part of it
        if ref not in tables:
            also = " (an ungriddedTableDef has that utID: the file refers to it with the wrong element)" \
                if ref in utables else ""
            raise DaveError(_line(body), f"griddedTableRef to unknown gtID {ref!r}{also}", "gtID", ref)
        return tables[ref], "griddedTableDef"
    if kind == "ungriddedTableRef":
        ref = body.get("utID", "").strip()
        if ref not in utables:
            raise DaveError(_line(body), f"ungriddedTableRef to unknown utID {ref!r}", "utID", ref)
        return utables[ref], "ungriddedTableDef"
    return body, kind


def _table_function(fn: ET.Element, dep: ET.Element, variables: Mapping[str, Variable],
                    bps: Mapping[str, list[float]], tables: Mapping[str, ET.Element],
                    utables: Mapping[str, ET.Element]) -> Function:
    """A ``function`` with ``independentVarRef`` / ``dependentVarRef`` and a table; without an uncertainty of
    its own, the table takes its output variable's."""
    name = fn.get("name", "")
    refs = _children(fn, "independentVarRef")
    inputs = tuple(r.get("varID", "").strip() for r in refs)
    extrapolate = tuple(r.get("extrapolate", "neither").strip() for r in refs)
    interpolate = tuple(r.get("interpolate", "linear").strip() for r in refs)
    body, kind = _table_of(fn, tables, utables)
    out_id = dep.get("varID", "").strip()
    out_var = variables.get(out_id)
    grid: tuple[tuple[float, ...], ...] | None = None
    if kind in ("griddedTableDef", "griddedTable"):
        points, values, sig, grid = _gridded(body, bps)
        if len(grid) != len(inputs):
            raise DaveError(_line(body), f"function {name!r}: {len(inputs)} independentVarRef for a table of "
                                         f"{len(grid)} breakpoint sets")
    elif kind in ("ungriddedTableDef", "ungriddedTable"):
        points, values, sig = _ungridded(body, len(inputs))
    else:
        raise DaveError(_line(body), f"function {name!r}: unsupported functionDefn content {kind!r}")
    if all(x is None for x in sig) and out_var is not None and out_var.uncertainty is not None:
        sig = sigma(out_var.uncertainty, values, len(values))  # the output variable's own uncertainty
    return Function(name, out_id, inputs, tuple(points), tuple(values), tuple(sig), _line(fn),
                    grid=grid, extrapolate=extrapolate, interpolate=interpolate)


def _signals(parent: ET.Element | None, what: str) -> tuple[Signal, ...]:
    out: list[Signal] = []
    for sig in _children(parent, "signal") if parent is not None else []:
        name_el = _child(sig, "signalName")
        if name_el is None:
            name_el = _child(sig, "varID")
        value_el = _child(sig, "signalValue")
        if name_el is None or value_el is None:
            raise DaveError(_line(sig), f"{what} signal without signalName (or varID) and signalValue")
        vals = _floats(value_el.text, value_el, "signalValue")
        if len(vals) != 1:
            raise DaveError(_line(value_el), f"signalValue holds {len(vals)} numbers", "signalValue", len(vals))
        tol_el = _child(sig, "tol")
        tol = _floats(tol_el.text, tol_el, "tol") if tol_el is not None else []
        units_el = _child(sig, "signalUnits")
        out.append(Signal((name_el.text or "").strip(), (units_el.text or "").strip() if units_el is not None else "",
                          vals[0], tol[0] if tol else None))
    return tuple(out)


def _check_case(shot: ET.Element) -> CheckCase:
    return CheckCase(shot.get("name", "").strip(), _line(shot), _signals(_child(shot, "checkInputs"), "checkInputs"),
                     _signals(_child(shot, "checkOutputs"), "checkOutputs"))
