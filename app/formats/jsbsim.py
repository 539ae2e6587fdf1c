"""JSBSim ``<aerodynamics>`` fragment from stored derivative tables. Pure.

JSBSim's conventions: forces on the LIFT, DRAG and SIDE axes (wind axes), moments on ROLL, PITCH and YAW
(body axes); every function is ``qbar-psf · Sw-sqft [· bw-ft | cbarw-ft] · multiplier · table``, tables over
``aero/alpha-rad`` (rows) and ``velocities/mach`` (columns) with α in radians; rate terms use JSBSim's
``aero/bi2vel`` (b/2V) and ``aero/ci2vel`` (c̄/2V) times the body rate in rad/s. Rolling and yawing moment
derivatives stored in stability axes are rotated to body axes at each α first (app.dynamics.axes;
docs/conventions.md, Body and stability axes),
with a missing partner taken as zero (said in the function's description). Where a table of the absolute
coefficient (CL, CD, Cm) exists, the matching α derivative is left out, because the table already holds it.

The title (configuration and source names: user text) is the ``name`` attribute of ``<aerodynamics>``, which
JSBSim reads as the model's name (``FGAerodynamics::Load``), never a comment: a ``--`` in a name would end the
file's well-formedness there (XML 1.0 §2.5; app.formats.xmltext).
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping

from app.dynamics import axes
from app.formats.xmltext import attr, text
from app.units import FT

AXIS = {"CL": "LIFT", "CD": "DRAG", "CY": "SIDE", "Cl": "ROLL", "Cm": "PITCH", "Cn": "YAW"}
_LENGTH = {"Cl": "metrics/bw-ft", "Cn": "metrics/bw-ft", "Cm": "metrics/cbarw-ft"}
MULTIPLIER: dict[str | None, tuple[str, ...]] = {
    None: (),
    "alpha": ("aero/alpha-rad",),
    "beta": ("aero/beta-rad",),
    "p": ("aero/bi2vel", "velocities/p-aero-rad_sec"),
    "r": ("aero/bi2vel", "velocities/r-aero-rad_sec"),
    "q": ("aero/ci2vel", "velocities/q-aero-rad_sec"),
    "alphadot": ("aero/ci2vel", "aero/alphadot-rad_sec"),
    "betadot": ("aero/bi2vel", "aero/betadot-rad_sec"),
    "de": ("fcs/elevator-pos-rad",),
    "da": ("fcs/left-aileron-pos-rad",),
    "dr": ("fcs/rudder-pos-rad",),
}

Point = tuple[float, float]  # (mach, alpha_deg)


def body_moment_tables(points: Mapping[Point, Mapping[str, tuple[float, str]]]) -> dict[str, dict[Point, float]]:
    """Per coefficient, its value at each (Mach, α) in JSBSim's axes (stability-axis moments rotated to body)."""
    out: dict[str, dict[Point, float]] = {}
    for pt, vals in points.items():
        stab: dict[str, float] = {}
        body: dict[str, float] = {}
        for n, (v, ax) in vals.items():
            try:
                axes.split_name(n)
            except ValueError:
                continue  # combined forms are not JSBSim terms
            (stab if ax == "stability" else body)[n] = v
        rotated = axes.stability_to_body(stab, math.radians(pt[1])) if stab else {}
        merged = {**rotated, **body}
        for n, v in merged.items():
            out.setdefault(n, {})[pt] = v
    return out


def _fmt(v: float) -> str:
    return f"{v:.8g}"


def _table(values: Mapping[Point, float]) -> list[str] | None:
    machs = sorted({m for m, _ in values})
    alphas = sorted({a for _, a in values})
    if len(machs) == 1:
        rows = ["        <independentVar lookup=\"row\">aero/alpha-rad</independentVar>", "        <tableData>"]
        rows += [f"          {_fmt(math.radians(a)):>14} {_fmt(values[(machs[0], a)]):>14}" for a in alphas]
        return ["      <table>", *rows, "        </tableData>", "      </table>"]
    if len(values) != len(machs) * len(alphas):
        return None
    rows = ["        <independentVar lookup=\"row\">aero/alpha-rad</independentVar>",
            "        <independentVar lookup=\"column\">velocities/mach</independentVar>", "        <tableData>",
            "          " + " " * 15 + " ".join(f"{_fmt(m):>14}" for m in machs)]
    rows += [f"          {_fmt(math.radians(a)):>14} " + " ".join(f"{_fmt(values[(m, a)]):>14}" for m in machs)
             for a in alphas]
    return ["      <table>", *rows, "        </tableData>", "      </table>"]


def aerodynamics(tables: Mapping[str, Mapping[Point, float]], title: str, *, s_ref: float, b_ref: float,
                 c_ref: float) -> tuple[str, list[str]]:
    """The fragment and notes on what was left out. ``title`` is the fragment's name attribute; s_ref [m^2],
    b_ref and c_ref [m] go in a comment giving the ``<metrics>`` the aircraft file must declare (in ft, as
    JSBSim's properties are)."""
    notes: list[str] = []
    by_axis: dict[str, list[str]] = {a: [] for a in AXIS.values()}
    for name in sorted(tables):
        coef, var = axes.split_name(name)
        if coef not in AXIS:
            notes.append(f"{name}: body-axis force {coef} has no place beside LIFT/DRAG/SIDE; left out")
            continue
        if var not in MULTIPLIER:
            notes.append(f"{name}: no JSBSim property for {var}; left out")
            continue
        if var == "alpha" and coef in ("CL", "CD", "Cm") and coef in tables:
            notes.append(f"{name}: left out, the {coef} table over α already holds it")
            continue
        body = _table(tables[name])
        if body is None:
            notes.append(f"{name}: values do not fill the α × Mach grid; left out")
            continue
        props = ["aero/qbar-psf", "metrics/Sw-sqft"] + ([_LENGTH[coef]] if coef in _LENGTH else []) + list(MULTIPLIER[var])
        fname = "aero/coefficient/" + re.sub(r"[^A-Za-z0-9_]", "_", name)
        desc = f"{name}{' (body axes; stability-axis partners rotated at each alpha)' if coef in ('Cl', 'Cn') else ''}"
        by_axis[AXIS[coef]].append("\n".join([
            f"    <function name=\"{fname}\">",
            f"      <description>{text(desc)}</description>",
            "      <product>",
            *[f"        <property>{p}</property>" for p in props],
            *["  " + ln for ln in body],
            "      </product>",
            "    </function>"]))
    lines = [
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>",
        "<!-- JSBSim aerodynamics exported by StabDB; its name attribute says of what -->",
        f"<!-- expects <metrics>: wingarea {s_ref / FT ** 2:.6g} FT2, wingspan {b_ref / FT:.6g} FT, "
        f"chord {c_ref / FT:.6g} FT -->",
        f"<aerodynamics name={attr(title)}>",
    ]
    for axis_name in ("LIFT", "DRAG", "SIDE", "ROLL", "PITCH", "YAW"):
        lines.append(f"  <axis name=\"{axis_name}\">")
        lines.extend(by_axis[axis_name])
        lines.append("  </axis>")
    lines.append("</aerodynamics>")
    return "\n".join(lines) + "\n", notes
