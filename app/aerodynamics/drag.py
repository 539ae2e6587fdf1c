"""Zero-lift drag of the components, subsonic (docs/estimation.md, "Drag and zero lift"): DATCOM 4.1.5.1 for a
lifting surface and 4.2.3.1 for a body, the skin friction of a turbulent flat plate at the component's Reynolds
number. Coefficients referred to the estimate's S; lengths [m].

Approximations (each in an estimate's notes when used):
- the turbulent flat-plate skin friction is Prandtl-Schlichting's 0.455/(log₁₀ Re)^2.58 with the compressibility
  factor (1 + 0.144 M²)^-0.65, standing for DATCOM 4.1.5.1's chart (within 1 % of the coefficients Digital
  DATCOM printed at Mach 0.16, 4-5 % above them at Mach 0.6); no roughness cut-off;
- a lifting surface's wetted area is twice its exposed area, and 4.1.5.1's lifting-surface correlation factor
  R_LS (a chart against the sweep of the maximum-thickness line and Mach) is taken as 1: Digital DATCOM's own
  values imply 1.00 on example 3's 45°-swept surfaces at Mach 0.6 and 1.07 on the Navion's straight ones.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

from app.aerodynamics.planform import Body, Panel
from app.aerodynamics.reader import NamelistReader
from app.aerodynamics.sections import thickness

DRAG_NOTES = (
    "CD: turbulent skin friction by Prandtl-Schlichting with (1 + 0.144 M²)^-0.65 for DATCOM 4.1.5.1's chart, no "
    "roughness cut-off; surfaces' wetted area twice the exposed, R_LS = 1; the wing's induced drag by the vortex "
    "lattice (4.1.5.2), the tails' left out; no interference, camber, trim or control drag",
)


def skin_friction(reynolds: float, mach: float) -> float:
    """Turbulent flat-plate skin-friction coefficient at the Reynolds number ``reynolds`` of the component's
    length (see the module)."""
    if reynolds <= 1.0e5:
        raise ValueError(f"Reynolds number {reynolds:g}: too low for turbulent skin friction")
    return float(0.455 / math.log10(reynolds) ** 2.58 * (1.0 + 0.144 * mach * mach) ** -0.65)


def surface_form_factor(t_over_c: float, x_t: float) -> float:
    """DATCOM 4.1.5.1's thickness factor 1 + L (t/c) + 100 (t/c)⁴, L = 1.2 with the maximum thickness at or aft of
    0.3 of the chord and 2.0 ahead of it."""
    return 1.0 + (1.2 if x_t >= 0.3 else 2.0) * t_over_c + 100.0 * t_over_c ** 4


def surface_zero_lift_drag(cf: float, t_over_c: float, x_t: float, exposed_area: float, s_ref: float) -> float:
    """C_D0 of a lifting surface, DATCOM 4.1.5.1: C_f [1 + L (t/c) + 100 (t/c)⁴] R_LS S_wet/S with S_wet twice the
    exposed area and R_LS = 1 (see the module)."""
    return cf * surface_form_factor(t_over_c, x_t) * 2.0 * exposed_area / s_ref


def body_zero_lift_drag(cf: float, fineness: float, wetted_area: float, max_area: float, base_area: float,
                        s_ref: float) -> tuple[float, float, float]:
    """(friction, pressure, base) C_D0 of a body, DATCOM 4.2.3.1: C_f S_wet/S, C_f [60/(l/d)³ + 0.0025 l/d]
    S_wet/S, and the base 0.029 (d_b/d)³/√C_Df on the maximum cross-section S_B (C_Df the friction and pressure
    drag referred to it), d_b/d = √(S_base/S_B)."""
    friction = cf * wetted_area / s_ref
    pressure = friction * (60.0 / fineness ** 3 + 0.0025 * fineness)
    base = 0.0
    if base_area > 0.0:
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
                   s_ref: float, reynolds_per_m: float | None = None) -> tuple[float, dict[str, float]] | None:
    """The configuration's C_D0 at ``mach``: the body's (4.2.3.1) and each surface's (4.1.5.1; given as
    (namelist of its section, NACA surface letter, planform, a single fin panel)), with the parts; None, noted,
    when the deck lacks what it needs (its Reynolds number per length ``$FLTCON RNNUB``, or the caller's
    ``reynolds_per_m`` [1/m] in its place, a section's thickness)."""
    per_metre = _reynolds_per_metre(rd, mach, reynolds_per_m)
    if per_metre is None:
        return None
    parts: dict[str, float] = {}
    if body is not None:
        cf = skin_friction(per_metre * body.length, mach)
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
        exposed = panel.exposed()
        cf = skin_friction(per_metre * exposed.mac, mach)
        parts[f"CD0_{surface}"] = surface_zero_lift_drag(cf, section[0], section[1],
                                                         exposed.area / 2.0 if single else exposed.area, s_ref)
    return sum(parts.values()), parts
