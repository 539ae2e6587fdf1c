"""Zero-lift drag of the components, subsonic (docs/estimation.md, "Drag and zero lift"): DATCOM 4.1.5.1 for a
lifting surface and 4.2.3.1 for a body, the skin friction of a turbulent flat plate at the component's Reynolds
number. Coefficients referred to the estimate's S; lengths [m].

Approximations (each in an estimate's notes when used):
- the turbulent flat-plate skin friction is Prandtl-Schlichting's 0.455/(log₁₀ Re)^2.58 with the compressibility
  factor (1 + 0.144 M²)^-0.65, standing for DATCOM 4.1.5.1's chart (within 1 % of the coefficients Digital
  DATCOM printed at Mach 0.16, 4-5 % above them at Mach 0.6), at the Reynolds number of the component's length
  or, where lower, the cut-off Reynolds number of its surface roughness (``roughness_cutoff``);
- a lifting surface's wetted area is twice its exposed area; 4.1.5.1's lifting-surface correlation factor R_LS
  (figure 4.1.5.1-28B against the sweep of the maximum-thickness line and Mach, ``lifting_surface_factor``) is
  in the configuration's drag polar and the rotary derivatives' (``zero_lift_drag``'s ``correlated``), as CDRAG
  computes each surface's C_D0; the wing's C_D0 for its wake's dynamic pressure at the tail (4.4.1) is taken
  with R_LS = 1.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from app.aerodynamics.charts import CLAMP, QUADRATIC, chart
from app.aerodynamics.planform import Body, Panel
from app.aerodynamics.reader import NamelistReader
from app.aerodynamics.sections import thickness
from app.units import CM, FT, INCH

DRAG_NOTES = (
    "CD: turbulent skin friction by Prandtl-Schlichting with (1 + 0.144 M²)^-0.65 for DATCOM 4.1.5.1's chart, at "
    "the Reynolds number held at 4.1.5.1's roughness cut-off ($OPTINS ROUGFC, DATCOM's default 0.16e-3 in); surfaces' "
    "wetted area twice the exposed, with 4.1.5.1's R_LS (figure 4.1.5.1-28B; 1 in the wing's C_D0 for its wake at the "
    "tail, 4.4.1); the wing's and the horizontal tail's drag "
    "due to lift as noted (4.1.5.2, 4.5.3.1); on a body the wing-body interference factor R_WB of 4.3.3.1; no "
    "camber, trim or control drag",
)

DOUBLE_DELTA_DRAG_NOTE = ("CD: the double-delta wing's drag due to lift 0.95 C_L tan(α + ALIW), as Digital DATCOM takes "
                          "4.1.5.2 for one (CDRAG), in place of the C_L²/(π A e) noted")


BOAT_TAIL_BASE = 0.3  # the least base area of 4.2.3.1's base drag, a fraction of S_B (datcom.f line 1899)


TURBULENT_MIN = 1.0e5  # the least Reynolds number the turbulent skin friction is taken at


def skin_friction(reynolds: float, mach: float) -> float:
    """Turbulent flat-plate skin-friction coefficient at the Reynolds number ``reynolds`` of the component's
    length (see the module)."""
    if reynolds <= TURBULENT_MIN:
        raise ValueError(f"Reynolds number {reynolds:g}: too low for turbulent skin friction")
    return float(0.455 / math.log10(reynolds) ** 2.58 * (1.0 + 0.144 * mach * mach) ** -0.65)


ROUGHNESS_DEFAULT = 1.6e-4  # [in] DATCOM's $OPTINS ROUGFC default (datcom.f line 6968)
CUTOFF_MACH = (0.0, 1.0, 2.0, 3.0)  # figure 4.1.5.1-27's equation, its intercept against Mach (CDRAG X27M, X27I)
CUTOFF_INTERCEPT = (1.57780, 1.67221, 1.98509, 2.28874)


def roughness_cutoff(length: float, roughness: float, mach: float) -> float:
    """The cut-off Reynolds number of figure 4.1.5.1-27, R_cutoff = (l/k)^1.0482 10^c(M), l the component's length and
    k its equivalent sand roughness (the same unit), c linear in Mach between the program's points (CDRAG lines
    3283-3284, 3452, 3487-3490; the body's, lines 1861-1862, 1901-1910): the skin friction is taken at the lower of it and the
    Reynolds number of the length."""
    return float((length / roughness) ** 1.0482 * 10.0 ** np.interp(mach, CUTOFF_MACH, CUTOFF_INTERCEPT))


def deck_roughness(rd: NamelistReader) -> float:
    """[m] The deck's $OPTINS ROUGFC (inches with DIM FT or IN, centimetres with M or CM, as DATCOM reads it: datcom.f
    lines 5657-5681), DATCOM's default 0.16·10⁻³ in without it."""
    given = rd.raw("OPTINS", "ROUGFC")
    if not isinstance(given, float) or given <= 0.0:
        return ROUGHNESS_DEFAULT * INCH
    return given * (INCH if rd.scale in (FT, INCH) else CM)


def surface_form_factor(t_over_c: float, x_t: float) -> float:
    """DATCOM 4.1.5.1's thickness factor 1 + L (t/c) + 100 (t/c)⁴, L = 1.2 with the maximum thickness at or aft of
    0.3 of the chord and 2.0 ahead of it."""
    return 1.0 + (1.2 if x_t >= 0.3 else 2.0) * t_over_c + 100.0 * t_over_c ** 4


def surface_zero_lift_drag(cf: float, t_over_c: float, x_t: float, exposed_area: float, s_ref: float) -> float:
    """C_D0 of a lifting surface, DATCOM 4.1.5.1: C_f [1 + L (t/c) + 100 (t/c)⁴] S_wet/S with S_wet twice the exposed
    area, before its R_LS (``lifting_surface_factor``, which ``zero_lift_drag`` applies where ``correlated``)."""
    return cf * surface_form_factor(t_over_c, x_t) * 2.0 * exposed_area / s_ref


def lifting_surface_factor(mach: float, tan_sweep_thickest: float, dashed: bool = False) -> float:
    """R_LS of DATCOM 4.1.5.1, figure 4.1.5.1-28B, against the Mach number (held at the ends of 0.25-0.9) and the
    cosine of the sweep of the maximum-thickness line, as Digital DATCOM's CDRAG reads it: its solid curves
    (continued along the parabola of the last three points below a cosine of 0.5; datcom.f lines 3498, 3605), or
    ``dashed`` its dashed ones, held at their ends (the inboard panel of a cranked or double-delta wing, line
    3577)."""
    cos_sweep = 1.0 / math.sqrt(1.0 + tan_sweep_thickest ** 2)
    if dashed:
        return chart("4.1.5.1-28B_R_LS_dashed")(mach, cos_sweep)
    return chart("4.1.5.1-28B_R_LS")(mach, cos_sweep, below=(CLAMP, QUADRATIC), above=(CLAMP, QUADRATIC))


def _drag_panels(panel: Panel, x_thickest: float) -> list[tuple[float, float, float, bool | None]]:
    """The exposed panels 4.1.5.1 takes one by one: (area [m²], MAC [m], tan Λ of the maximum-thickness line,
    whether R_LS is the dashed curves'); a cranked or double-delta wing's inboard and outboard panels apart, each
    on its own MAC (CDRAG, datcom.f lines 3550-3611), any other planform whole."""
    e = panel.exposed()
    if e.crank is None or panel.planform_type == 1:
        return [(e.area, e.mac, e.tan_sweep(x_thickest), False)]
    halves = e._halves()
    tans = e.panel_tan_sweeps(x_thickest)
    out: list[tuple[float, float, float, bool | None]] = []
    for k, ((y0, _, c0, y1, c1), tan) in enumerate(zip(halves, tans, strict=True)):
        out.append(((c0 + c1) * (y1 - y0), 2.0 / 3.0 * (c0 * c0 + c0 * c1 + c1 * c1) / (c0 + c1), tan, k == 0))
    return out


def body_zero_lift_drag(cf: float, fineness: float, wetted_area: float, max_area: float, base_area: float,
                        s_ref: float) -> tuple[float, float, float]:
    """(friction, pressure, base) C_D0 of a body, DATCOM 4.2.3.1: C_f S_wet/S, C_f [60/(l/d)³ + 0.0025 l/d]
    S_wet/S, and the base 0.029 (d_b/d)³/√C_Df on the maximum cross-section S_B (C_Df the friction and pressure
    drag referred to it), d_b/d = √(S_base/S_B), the base area taken as at least 0.3 S_B
    (Digital DATCOM's "adjust base area if body is boat tailed", its body C_D0, datcom.f lines 1897-1900): a body
    closing to a point keeps the base drag of a base of 0.3 S_B."""
    friction = cf * wetted_area / s_ref
    pressure = friction * (60.0 / fineness ** 3 + 0.0025 * fineness)
    base_area = max(base_area, BOAT_TAIL_BASE * max_area)
    on_max = (friction + pressure) * s_ref / max_area
    base = 0.029 * (base_area / max_area) ** 1.5 / math.sqrt(on_max) * max_area / s_ref
    return friction, pressure, base


def _reynolds_per_metre(rd: NamelistReader, mach: float, given: float | None, note: bool = True) -> float | None:
    """The Reynolds number per metre [1/m] at ``mach``: the deck's RNNUB at that Mach (scaled from its first
    condition's in proportion to the Mach number for one it does not give, noted), else ``given``; None, noted,
    with neither (noted only when ``note``)."""
    notes: list[str] = rd.notes if note else []
    rn = rd.array("FLTCON", "RNNUB")
    if not rn:
        if given is None:
            notes.append("CD not estimated: $FLTCON RNNUB (the Reynolds number per unit length) not given, nor an "
                            "altitude to take it from")
        return given
    deck_machs = rd.array("FLTCON", "MACH") or ()
    at = [j for j, dm in enumerate(deck_machs) if abs(dm - mach) < 1e-9]
    if at:
        return rn[min(at[0], len(rn) - 1)] / rd.scale
    if not deck_machs or deck_machs[0] <= 0.0:
        notes.append(f"CD not estimated: no Reynolds number at Mach {mach:g} (the deck's $FLTCON gives none)")
        return None
    notes.append(f"CD at Mach {mach:g}: $FLTCON RNNUB scaled from Mach {deck_machs[0]:g} in proportion to the "
                    "Mach number (the same altitude assumed)")
    return rn[0] / rd.scale * mach / deck_machs[0]


def reynolds_at(rd: NamelistReader, mach: float, given: float | None) -> float | None:
    """The Reynolds number per metre [1/m] at ``mach`` (``_reynolds_per_metre``, not noted again)."""
    return _reynolds_per_metre(rd, mach, given, note=False)


def chord_reynolds(rd: NamelistReader, machs: Sequence[float], panel: Panel) -> tuple[float | None, ...]:
    """The Reynolds number on ``panel``'s exposed mean aerodynamic chord at each Mach from the deck's own
    $FLTCON RNNUB (``_reynolds_per_metre``), None where the deck gives none: what Digital DATCOM's section method
    takes (RNNUB times the exposed panel's MAC, routines THEORY and SECI, datcom.f lines 40459, 26506-26525). A deck
    giving its altitude instead has no Reynolds number yet when the sections are computed, and DATCOM takes 10⁶
    (SLOPE, line 27057): its printed slopes for such decks (example: the Citation's NACA 23014 at Mach 0.4, 0.10164
    per degree) are those at 10⁶."""
    chord = panel.exposed().mac
    out = []
    for mach in machs:
        per_metre = _reynolds_per_metre(rd, mach, None, note=False)
        out.append(None if per_metre is None else per_metre * chord)
    return tuple(out)


def zero_lift_drag(rd: NamelistReader, mach: float, body: Body | None,
                   surfaces: Sequence[tuple[str, str, Panel, bool]], naca: Mapping[str, str],
                   s_ref: float, reynolds_per_m: float | None = None,
                   correlated: bool = False) -> tuple[float, dict[str, float]] | None:
    """The configuration's C_D0 at ``mach``: the body's (4.2.3.1) and each surface's (4.1.5.1; given as
    (namelist of its section, NACA surface letter, planform, a single fin panel)), with the parts; None, noted,
    when the deck lacks what it needs (its Reynolds number per length ``$FLTCON RNNUB``, or the caller's
    ``reynolds_per_m`` [1/m] in its place, a section's thickness). ``correlated``: each surface's with its
    lifting-surface correlation factor R_LS and a cranked or double-delta one panel by panel, as Digital DATCOM's
    CDRAG computes the wing's C_D0 (``_drag_panels``, ``lifting_surface_factor``); else R_LS = 1 (the module)."""
    per_metre = _reynolds_per_metre(rd, mach, reynolds_per_m)
    if per_metre is None:
        return None
    parts: dict[str, float] = {}
    k = deck_roughness(rd)
    lengths = ([body.length] if body is not None else []) + [panel.exposed().mac for _, _, panel, _ in surfaces]
    if any(min(per_metre * x, roughness_cutoff(x, k, mach)) <= TURBULENT_MIN for x in lengths):
        rd.notes.append(f"CD not estimated: a component's Reynolds number (or its roughness cut-off, $OPTINS ROUGFC) at "
                        f"Mach {mach:g} is below {TURBULENT_MIN:g}, where the turbulent skin friction does not hold")
        return None
    if body is not None:
        cf = skin_friction(min(per_metre * body.length, roughness_cutoff(body.length, k, mach)), mach)
        friction, pressure, base = body_zero_lift_drag(cf, body.fineness, body.wetted_area, body.max_area,
                                                       body.area_at(body.x[-1]), s_ref)
        parts.update({"CD0_body_friction": friction, "CD0_body_pressure": pressure, "CD0_body_base": base})
    for namelist, surface, panel, single in surfaces:
        tovc, xovc = rd.raw(namelist, "TOVC"), rd.raw(namelist, "XOVC")
        section = ((tovc, xovc if isinstance(xovc, float) else 0.3) if isinstance(tovc, float)
                   else thickness(naca[surface]) if surface in naca else None)
        if section is None:
            rd.notes.append(f"CD not estimated: the {surface} section's thickness (${namelist} TOVC or a NACA card) "
                            "not given")
            return None
        panels = _drag_panels(panel, section[1]) if correlated else [(panel.exposed().area, panel.exposed().mac,
                                                                         0.0, None)]
        parts[f"CD0_{surface}"] = sum(
            surface_zero_lift_drag(skin_friction(min(per_metre * mac, roughness_cutoff(mac, k, mach)), mach),
                                   section[0], section[1], area / 2.0 if single else area, s_ref)
            * (1.0 if dashed is None else lifting_surface_factor(mach, tan_thickest, dashed))
            for area, mac, tan_thickest, dashed in panels)
    return sum(parts.values()), parts
