"""AVL (Drela & Youngren) stability-derivative output of the ``ST`` command, for one run case. Pure.

What is read: the run-case header (Sref, Cref, Bref, Xref/Yref/Zref, Alpha, Beta, Mach, the total
coefficients) and the ``Stability-axis derivatives...`` section: α and β derivatives, the rate
derivatives with respect to p̂' = p'b/2V, q̂ = qc̄/2V, r̂' = r'b/2V (stability-axis rates, so the cross
terms Cl'q, Cn'q, Cm p', Cm r' included), and the control derivatives ``CLd1``… with the control names from
the column header (``elevator d1  rudder d2``). AVL gives α/β/rate derivatives per radian and control
derivatives per degree of deflection; both are stored per radian. Values glued to the ``=`` or to the
previous number (``Cmb =-10.123``) are read as AVL prints them.

Not read (listed in the import notes): the body/geometry-axis section of the ``SB`` command, control
surfaces that are not elevator, aileron or rudder, hinge moments, and the Trefftz-plane quantities.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from dataclasses import dataclass

from app.formats.errors import FormatError

_PAIR = re.compile(r"([A-Za-z][A-Za-z0-9_']*)\s*=\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[EeDd][-+]?\d+)?)")
_CONTROL_HEAD = re.compile(r"([A-Za-z][\w\-]*)\s+(d\d+)\b")

# AVL stability-axis names → canonical names (per radian, stability axes).
STABILITY = {
    "CLa": "CL_alpha", "CYa": "CY_alpha", "Cla": "Cl_alpha", "Cma": "Cm_alpha", "Cna": "Cn_alpha", "CDa": "CD_alpha",
    "CLb": "CL_beta", "CYb": "CY_beta", "Clb": "Cl_beta", "Cmb": "Cm_beta", "Cnb": "Cn_beta", "CDb": "CD_beta",
    "CLp": "CL_p", "CLq": "CL_q", "CLr": "CL_r", "CYp": "CY_p", "CYq": "CY_q", "CYr": "CY_r",
    "Clp": "Cl_p", "Clq": "Cl_q", "Clr": "Cl_r", "Cmp": "Cm_p", "Cmq": "Cm_q", "Cmr": "Cm_r",
    "Cnp": "Cn_p", "Cnq": "Cn_q", "Cnr": "Cn_r",
}
# Run-case totals: stability axes (CL, CD, CY, Cm, Cl', Cn') and body axes in AVL's "standard orientation"
# (X forward, Z down: CX, CZ). The body-axis Cl and Cn share their names with the stability-axis Cl', Cn' stored
# here and are left out (the store converts axes on request).
TOTALS = {"CLtot": ("CL", "stability"), "CDtot": ("CD", "stability"), "CYtot": ("CY", "stability"),
          "Cmtot": ("Cm", "stability"), "Cl'tot": ("Cl", "stability"), "Cn'tot": ("Cn", "stability"),
          "CXtot": ("CX", "body"), "CZtot": ("CZ", "body")}
_CONTROL_KIND = (("elev", "de"), ("ail", "da"), ("rud", "dr"))


class AvlError(FormatError):
    """A file that cannot be read as AVL ST output."""


@dataclass(frozen=True)
class Entry:
    name: str  # canonical
    value: float  # per radian
    source_name: str  # as AVL prints it
    line: int
    axes: str = "stability"


@dataclass(frozen=True)
class RunCase:
    configuration: str
    run_case: str
    s_ref: float
    c_ref: float
    b_ref: float
    xref: float
    yref: float
    zref: float
    alpha_deg: float
    beta_deg: float
    mach: float
    entries: tuple[Entry, ...]
    notes: tuple[str, ...]


def _pairs(line: str) -> list[tuple[str, float]]:
    return [(k, float(v.replace("D", "E").replace("d", "e"))) for k, v in _PAIR.findall(line)]


def _by_number(names: list[str]) -> Callable[[str], str]:
    """The control named by AVL's number ``d01``… in the machine-readable layout's list of control names."""
    return lambda d: names[int(d) - 1] if 0 < int(d) <= len(names) else f"d{d}"


def _take(k: str, v: float, line: int, control_name: Callable[[str], str], seen: set[str], entries: list[Entry],
          notes: list[str]) -> None:
    """One ``name = value`` of the stability-axis section, in either layout: a canonical entry, or a note."""
    if not math.isfinite(v):
        raise AvlError(line, f"{k} = {v} is not finite", k, str(v))
    if k in seen:
        raise AvlError(line, f"{k} appears twice in the stability-axis section", k)
    seen.add(k)
    if k in STABILITY:
        entries.append(Entry(STABILITY[k], v, k, line))
        return
    m = re.match(r"^(CL|CY|Cl|Cm|Cn|CD)d0*(\d+)$", k)
    if m:
        cname = control_name(m.group(2))
        var = next((code for key, code in _CONTROL_KIND if key in cname.lower()), None)
        if var is None or f"{m.group(1)}_{var}" not in _KNOWN_CONTROLS:
            notes.append(f"{k} ({cname}) not stored: no canonical name")
            return
        entries.append(Entry(f"{m.group(1)}_{var}", v * 180.0 / math.pi, k, line))  # AVL: per degree of deflection
    elif not k.startswith(("CDff", "e")):
        notes.append(f"{k} not stored: no canonical name")


def parse(text: str) -> RunCase:
    """Either layout: AVL's printed ``ST`` output, or the machine-readable ``DERMATS`` file of AVL 3.5x."""
    first = [ln.strip() for ln in text.splitlines()[:2]]
    if first and first[0] == "DERMATS":
        return parse_mrf(text)
    lines = text.splitlines()
    start = next((i for i, ln in enumerate(lines) if "Vortex Lattice Output" in ln), None)
    if start is None:
        block = next((i for i, ln in enumerate(lines) if re.search(r"(Body|Geometry|Stability)-axis derivatives", ln)),
                     None)
        if block is not None:
            raise AvlError(block + 1, "a derivative block without AVL's run-case header ('Vortex Lattice Output -- "
                                      "Total Forces', Sref, Alpha, Mach): the file is an excerpt, and values "
                                      "without their reference geometry and flight condition cannot be indexed")
        raise AvlError(1, "no 'Vortex Lattice Output -- Total Forces' heading: not AVL ST output")
    stab = next((i for i, ln in enumerate(lines) if "Stability-axis derivatives" in ln), None)
    if stab is None:
        raise AvlError(len(lines), "no 'Stability-axis derivatives...' section: not the output of AVL's ST command")
    if stab < start:
        raise AvlError(stab + 1, "stability-axis section before the total-forces heading")
    header: dict[str, float] = {}
    config = run_case = ""
    for ln in lines[start:stab]:
        s = ln.strip()
        if s.startswith("Configuration:"):
            config = s.split(":", 1)[1].strip()
        elif s.startswith("Run case:"):
            run_case = s.split(":", 1)[1].strip()
        for k, v in _pairs(ln):
            header.setdefault(k, v)
    missing = [k for k in ("Sref", "Cref", "Bref", "Alpha", "Beta", "Mach") if k not in header]
    if missing:
        raise AvlError(stab + 1, f"the run-case header lacks {', '.join(missing)}", missing[0])
    for k in ("Sref", "Cref", "Bref"):
        if not header[k] > 0:
            raise AvlError(start + 1, f"{k} must be positive, not {header[k]}", k, str(header[k]))
    end = next((i for i in range(stab + 1, len(lines))
                if re.search(r"(Body|Geometry)-axis derivatives|Neutral point", lines[i])), len(lines))
    controls: dict[str, str] = {}
    entries: list[Entry] = []
    notes: list[str] = []
    seen: set[str] = set()
    for i in range(stab + 1, end):
        ln = lines[i]
        if "|" not in ln:
            for name, dn in _CONTROL_HEAD.findall(ln):
                controls[dn.lstrip("d").lstrip("0") or "0"] = name
            continue
        for k, v in _pairs(ln.split("|", 1)[1]):
            _take(k, v, i + 1, lambda d: controls.get(d, f"d{d}"), seen, entries, notes)
    if not any(e.name in STABILITY.values() for e in entries):
        raise AvlError(stab + 1, "the stability-axis section holds no derivatives (truncated file?)")
    if "Standard axis orientation" not in text[: text.find("Stability-axis")]:
        notes.append("no 'Standard axis orientation' line: body-axis totals CX, CZ not stored")
        totals = {k: v for k, v in TOTALS.items() if v[1] == "stability"}
    else:
        totals = TOTALS
    for k, (name, ax) in totals.items():
        if k in header:
            line = next(i + 1 for i in range(start, stab) if k + " " in lines[i] or k + "=" in lines[i])
            entries.append(Entry(name, header[k], k, line, ax))
    if end < len(lines) and re.search(r"(Body|Geometry)-axis derivatives", lines[end]):
        notes.append(f"the body/geometry-axis section at line {end + 1} is not stored: the stability-axis set is, "
                     "and the store converts axes on request")
    return RunCase(config, run_case, header["Sref"], header["Cref"], header["Bref"], header.get("Xref", 0.0),
                   header.get("Yref", 0.0), header.get("Zref", 0.0), header["Alpha"], header["Beta"], header["Mach"],
                   tuple(entries), tuple(notes))


_NUM = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[EeDd][-+]?\d+)?$")


def _mrf_line(line: str, n: int) -> tuple[list[float], list[str]]:
    """``  1.0E+00  2.0E+00  | z' force CL  : CLa, CLb`` → ([1.0, 2.0], ["CLa", "CLb"])."""
    data, _, label = line.partition("|")
    toks = data.split()
    if not all(_NUM.match(t) for t in toks):
        raise AvlError(n, f"values {data.strip()!r} before '|' are not numbers", "value", data.strip())
    values = [float(t.replace("D", "E").replace("d", "e")) for t in toks]
    _, colon, names = label.partition(":")
    names = names if colon else label
    keys = [k.strip().split()[-1] if k.strip() else "" for k in names.split(",")]
    return values, keys


def parse_mrf(text: str) -> RunCase:
    """AVL 3.5x machine-readable stability-derivative file (``DERMATS``, ``VERSION 1.0``), laid out as AVL's
    ``DERMATS``/``MRFTOT`` routines write it (aoutput.f, aoutmrf.f): ``values | label`` lines, controls as a
    count, their names one per line, then one line of values per coefficient (``CLd*``). The same names,
    units (control derivatives per degree) and axes as the printed layout."""
    lines = text.splitlines()
    if len(lines) < 2 or not lines[1].strip().startswith("VERSION"):
        raise AvlError(2, "a DERMATS file's second line is its VERSION", "VERSION")
    header: dict[str, tuple[float, int]] = {}
    config = run_case = ""
    entries: list[Entry] = []
    notes: list[str] = []
    seen: set[str] = set()
    stab = next((row for row, ln in enumerate(lines) if ln.strip().startswith("Stability-axis derivatives")), None)
    if stab is None:
        raise AvlError(len(lines), "no 'Stability-axis derivatives...' line: truncated DERMATS file?")
    labelled = [row for row in range(2, stab) if "|" in lines[row]]
    if "Vortex Lattice Output" in lines[2]:
        config = lines[3].strip() if len(lines) > 3 else ""
    for row in range(2, stab):  # the run-case title follows the axis-orientation line
        if lines[row].strip().startswith(("Standard axis orientation", "Geometric axis orientation")):
            run_case = lines[row + 1].strip() if row + 1 < stab and "|" not in lines[row + 1] else ""
    for row in labelled:
        vals, keys = _mrf_line(lines[row], row + 1)
        for key, v in zip(keys, vals, strict=False):
            header.setdefault(key, (v, row + 1))
    missing = [k for k in ("Sref", "Cref", "Bref", "Alpha", "Beta", "Mach") if k not in header]
    if missing:
        raise AvlError(stab + 1, f"the run-case header lacks {', '.join(missing)}", missing[0])
    for k in ("Sref", "Cref", "Bref"):
        if not header[k][0] > 0:
            raise AvlError(header[k][1], f"{k} must be positive, not {header[k][0]}", k, str(header[k][0]))
    i = stab + 1
    controls: list[str] = []
    while i < len(lines):
        ln = lines[i]
        if "|" not in ln or "Neutral point" in ln or "Clb Cnr / Clr Cnb" in ln:
            i += 1
            continue
        vals, keys = _mrf_line(ln, i + 1)
        if "# control vars" in ln or "# design vars" in ln:
            count = int(vals[0]) if vals else 0
            names = [lines[i + 1 + j].strip() for j in range(count)]
            if "# control vars" in ln:
                controls = names
            i += 1 + count
            continue
        if len(keys) == 1 and keys[0].endswith("*"):
            stem = keys[0][:-1]
            n_expect = len(controls) if stem.endswith("d") else None
            if n_expect is not None and len(vals) != n_expect:
                raise AvlError(i + 1, f"{keys[0]} holds {len(vals)} values for {n_expect} controls", keys[0])
            if stem.endswith("d"):
                keys = [f"{stem}{j + 1:02d}" for j in range(len(vals))]
            else:
                i += 1
                continue  # design-variable sensitivities (CLg*…) are not derivatives the store holds
        if len(vals) != len(keys):
            raise AvlError(i + 1, f"{len(vals)} value(s) for {len(keys)} label(s) {', '.join(keys)}", keys[0])
        for k, v in zip(keys, vals, strict=True):
            _take(k, v, i + 1, _by_number(controls), seen, entries, notes)
        i += 1
    if not any(e.name in STABILITY.values() for e in entries):
        raise AvlError(stab + 1, "the stability-axis section holds no derivatives (truncated file?)")
    body_axes = any(ln.strip().startswith("Standard axis orientation") for ln in lines[2:stab])
    for k, (name, ax) in TOTALS.items():
        if k in header and (ax == "stability" or body_axes):
            entries.append(Entry(name, header[k][0], k, header[k][1], ax))
    if not body_axes:
        notes.append("no 'Standard axis orientation' line: body-axis totals CX, CZ not stored")
    return RunCase(config, run_case, header["Sref"][0], header["Cref"][0], header["Bref"][0],
                   header.get("Xref", (0.0, 0))[0], header.get("Yref", (0.0, 0))[0], header.get("Zref", (0.0, 0))[0],
                   header["Alpha"][0], header["Beta"][0], header["Mach"][0], tuple(entries), tuple(notes))


_KNOWN_CONTROLS = {"Cm_de", "CL_de", "CD_de", "CZ_de", "Cl_da", "Cn_da", "CY_da", "Cl_dr", "Cn_dr", "CY_dr"}
