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

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from app.aerodynamics import methods as m
from app.aerodynamics.charts import CHARTS, CLAMP, QUADRATIC, chart
from app.aerodynamics.planform import Body, Panel
from app.aerodynamics.reader import NamelistReader
from app.aerodynamics.section_shapes import section_shape
from app.aerodynamics.sections import thickness
from app.aerodynamics.vortex import induced_drag_factor
from app.aerodynamics.wing_lift import local_slope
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


# The wing's drag due to lift, DATCOM 4.1.5.2 as Digital DATCOM computes it for a straight-tapered wing (routine
# CDRAG, datcom.f lines 3503-3547): C_D,L = C_L²/(π A e) on the wing's own area, with
# e = 1.1 (C_Lα/A)/(R C_Lα/A + (1 − R) π), C_Lα [1/rad] its linear lift slope and R the leading-edge suction
# parameter of figure 4.1.5.2-53 against the leading-edge Reynolds number R_v and A λ/cos Λ_LE; a linearly twisted
# wing's adds C_L θ c_lα v + (θ c_lα)² w (figures 4.1.5.2-42 and -48, lines 3528-3545: ``twist_factors``).
SUCTION_REYNOLDS_SPLIT = 1.3e5  # R_v up to which figure 53-A's polynomials apply (CDRAG line 3514)


def suction_parameter(rv: float, z: float) -> float:
    """R of figure 4.1.5.2-53: for R_v ≤ 1.3·10⁵ the fifth-degree polynomial in log₁₀ R_v of the curves of A λ/cos Λ_LE
    (``4.1.5.2-53A_poly.csv``, routine FIG53A lines 9467-9502: linear between the curves, the last curve beyond it, at
    least 0), above it the table against A λ/cos Λ_LE (``4.1.5.2-53B_R_suction.csv``, held at its ends)."""
    if rv <= 0.0:
        return 0.0
    if rv > SUCTION_REYNOLDS_SPLIT:
        return chart("4.1.5.2-53B_R_suction")(z)
    lines = [ln for ln in (CHARTS / "4.1.5.2-53A_poly.csv").read_text().splitlines()
             if ln and not ln.startswith("#")][1:]
    curves = [[float(v) for v in ln.split(",")] for ln in lines]
    x = math.log10(rv)

    def poly(c: list[float]) -> float:
        return c[1] * x ** 5 + c[2] * x ** 4 + c[3] * x ** 3 + c[4] * x ** 2 + c[5] * x

    for lo, hi in itertools.pairwise(curves):
        if lo[0] <= z < hi[0]:
            r = poly(lo) + (z - lo[0]) / (hi[0] - lo[0]) * (poly(hi) - poly(lo))
            return max(r, 0.0)
    return max(poly(curves[-1] if z >= curves[-1][0] else curves[0]), 0.0)


def span_efficiency(lift_slope: float, aspect: float, suction: float) -> float:
    """e = 1.1 (C_Lα/A)/(R C_Lα/A + (1 − R) π) of DATCOM 4.1.5.2, C_Lα [1/rad] on the wing's own area."""
    ratio = lift_slope / aspect
    return 1.1 * ratio / (suction * ratio + (1.0 - suction) * math.pi)


def wing_suction(panel: Panel, mach: float, reynolds_per_m: float, le_radius: float) -> float:
    """R of ``suction_parameter`` for ``panel`` at ``mach``: R_v = Re_LER cot Λ_LE √(1 − M² cos² Λ_LE), Re_LER the
    Reynolds number on the leading-edge radius (``le_radius`` [c] times the MAC), with A λ/cos Λ_LE (CDRAG lines
    3503-3507)."""
    tan_le = panel.tan_sweep(0.0)
    cos_le = 1.0 / math.sqrt(1.0 + tan_le * tan_le)
    re_ler = reynolds_per_m * le_radius * panel.mac
    rv = math.inf if abs(tan_le) < 1e-12 else re_ler / abs(tan_le) * math.sqrt(1.0 - (mach * cos_le) ** 2)
    return suction_parameter(rv, panel.aspect * panel.taper / cos_le)


TWIST_SECTION_SLOPE = 2.0 * math.pi  # c_lα [1/rad] in the twist terms' θ c_lα: CDRAG's 2π θ (line 3539)
TWIST_BELOW, TWIST_ABOVE = (CLAMP, QUADRATIC, CLAMP), (QUADRATIC, QUADRATIC, CLAMP)  # TLIN3X flags 0,2,0 / 2,2,0


def twist_factors(panel: Panel, mach: float) -> tuple[float, float]:
    """v and w of DATCOM 4.1.5.2's drag due to lift of a linearly twisted wing, C_D,L = C_L²/(π A e) + C_L θ c_lα v +
    (θ c_lα)² w on its own area, as Digital DATCOM's CDRAG reads them (datcom.f lines 3528-3541) for ``panel`` at
    ``mach``: v of figure 4.1.5.2-42 (``4.1.5.2-42_twist_v.csv``, D(33)) and β w of figure 4.1.5.2-48
    (``4.1.5.2-48_twist_beta_w.csv``, D(32)), w = (β w)/β, each against atan(tan Λ_c/4 / β) [deg], β A and λ (the
    sweep argument read along the parabola through its last three points past one end, held past the other; β A
    along the parabola past both; λ held). [1], [1]."""
    beta = m.prandtl_glauert_beta(mach)
    x = (math.degrees(math.atan(panel.tan_sweep(0.25) / beta)), beta * panel.aspect, panel.taper)
    v = chart("4.1.5.2-42_twist_v")(*x, below=TWIST_BELOW, above=TWIST_ABOVE)
    beta_w = chart("4.1.5.2-48_twist_beta_w")(*x, below=TWIST_BELOW, above=TWIST_ABOVE)
    return v, beta_w / beta


def twist_drag(lift: Sequence[float] | np.ndarray, twist: float, v: float, w: float) -> np.ndarray:
    """The twist terms of 4.1.5.2's drag due to lift, C_L θ c_lα v + (θ c_lα)² w at each C_L on the wing's own area,
    on that area: θ [rad] the linear twist of the tip to the root (negative for washout), c_lα = 2π [1/rad] as CDRAG
    takes it (line 3539), v and w of ``twist_factors``; nil where θ = 0."""
    t = twist * TWIST_SECTION_SLOPE
    out: np.ndarray = np.asarray(lift, dtype=float) * t * v + t * t * w
    return out


def drag_due_to_lift(lift: Sequence[float] | np.ndarray, aspect: float, efficiency: float) -> np.ndarray:
    """C_D − C_D0 = C_L²/(π A e) at each C_L (on the wing's own area)."""
    out: np.ndarray = np.asarray(lift, dtype=float) ** 2 / (math.pi * aspect * efficiency)
    return out


@dataclass(frozen=True)
class SuctionSlopes:
    """The slopes 7.1.2.1/7.1.2.3's leading-edge-suction factor K is built from, at each α, per radian: of
    C_L tan(α − α0), of C_D − C_D0 and of C_L²/(π A), and K = (dC_Lt − dC_Dl)/(dC_Lt − dC_Li) itself, 1 where
    C_L = 0 (routine SUBRYW, datcom.f lines 29852-29875)."""

    lift_tangent: np.ndarray
    drag_due_to_lift: np.ndarray
    ideal_drag: np.ndarray
    k: np.ndarray


def suction_slopes(alphas: Sequence[float] | np.ndarray, lift: Sequence[float] | np.ndarray,
                   drag: Sequence[float] | np.ndarray, zero_lift_drag: float, alpha_zero: float,
                   aspect: float) -> SuctionSlopes:
    """The wing's ``SuctionSlopes`` along its α schedule [rad] from its C_L and C_D there (on its own area), C_D0 its
    drag at zero lift, α0 [rad] its zero-lift angle and A its theoretical aspect ratio; the slopes are the
    three-point derivatives on the schedule (``wing_lift.local_slope``)."""
    a = np.asarray(alphas, dtype=float)
    cl, cd = np.asarray(lift, dtype=float), np.asarray(drag, dtype=float)
    d_t = local_slope(a, cl * np.tan(a - alpha_zero))
    d_l = local_slope(a, cd - zero_lift_drag)
    d_i = local_slope(a, cl ** 2 / (math.pi * aspect))
    with np.errstate(divide="ignore", invalid="ignore"):
        k = np.where(np.abs(cl) < 1e-12, 1.0, (d_t - d_l) / (d_t - d_i))
    return SuctionSlopes(d_t, d_l, d_i, k)


def double_delta_drag(lift: np.ndarray, alphas: np.ndarray) -> np.ndarray:
    """The drag due to lift of a double-delta wing (TYPE=2) as Digital DATCOM takes 4.1.5.2 for one (CDRAG, datcom.f
    lines 3674-3684, its factor D(3) = 1 at line 3453): ΔC_D = 0.95 C_L tan α, C_L at each α [rad] of the wing's
    chord plane (α plus the incidence), on the area ``lift`` is referred to."""
    out: np.ndarray = 0.95 * np.asarray(lift, dtype=float) * np.tan(np.asarray(alphas, dtype=float))
    return out


def cranked_suction(panel: Panel, mach: float, reynolds_per_m: float, radii: tuple[float, float]) -> float:
    """R' of a cranked wing (TYPE=3), DATCOM 4.1.5.2 as CDRAG takes it (datcom.f lines 3614-3650): each panel's
    leading-edge suction parameter of figure 4.1.5.2-53 (``suction_parameter``) at its own R_v = Re_LER cot Λ_LE
    √(1 − M² cos² Λ_LE), Re_LER on its leading-edge radius ``radii`` [c] (inboard, outboard) times its own MAC, the
    inboard panel's at A λ/cos Λ_LE = 0 and the outboard's at its own, weighted by the panels' shares of the
    semispan: R' = R_i b_i/b + R_o (1 − b_i/b)."""
    c = panel.crank
    if c is None or not 0.0 < c.y < panel.semispan:
        raise ValueError("a cranked planform needs its two panels")
    spans = (c.y, panel.semispan - c.y)
    chords = ((panel.root_chord, c.chord), (c.chord, c.chord_tip))
    out = []
    for k, (tan_le, (c0, c1), radius) in enumerate(zip(panel.panel_tan_sweeps(0.0), chords, radii, strict=True)):
        cos_le = 1.0 / math.sqrt(1.0 + tan_le * tan_le)
        mac = 2.0 / 3.0 * (c0 * c0 + c0 * c1 + c1 * c1) / (c0 + c1)
        re_ler = reynolds_per_m * radius * mac
        rv = math.inf if abs(tan_le) < 1e-12 else re_ler / abs(tan_le) * math.sqrt(1.0 - (mach * cos_le) ** 2)
        z = 0.0 if k == 0 else 4.0 * spans[1] / (c0 + c1) * (c1 / c0) / cos_le
        out.append(suction_parameter(rv, z))
    share = spans[0] / panel.semispan
    return out[0] * share + out[1] * (1.0 - share)


def cranked_span_efficiency(lift_slope: float, aspect: float, suction: float) -> float:
    """e = (C_Lα/A)/(R' C_Lα/A + (1 − R') π) of a cranked wing (CDRAG line 3654: without the straight-tapered
    wing's factor 1.1), C_Lα [1/rad] on the wing's own area."""
    ratio = lift_slope / aspect
    return ratio / (suction * ratio + (1.0 - suction) * math.pi)


def cranked_drag_increment(lift: Sequence[float] | np.ndarray, aspect: float) -> np.ndarray:
    """ΔC_D,L of figure 4.1.5.2-54, a cranked wing's drag due to lift beyond C_L²/(π A e), at each C_L (on the
    wing's own area) and its aspect ratio A, on that area (CDRAG lines 3652-3662; the chart held at its ends)."""
    f = chart("4.1.5.2-54_cranked_dCDL")
    out: np.ndarray = np.array([f(abs(x) / aspect, aspect) for x in np.asarray(lift, dtype=float)])
    return out


def leading_edge_radius(rd: NamelistReader, schr: str, surface: str, naca: Mapping[str, str]) -> float | None:
    """The section's leading-edge radius [c]: ``schr`` LERI, else the NACA card's section, else None."""
    leri = rd.raw(schr, "LERI")
    shape = section_shape(naca[surface]) if surface in naca else None
    return leri if isinstance(leri, float) else (shape.le_radius if shape is not None else None)


class LiftDrag(NamedTuple):
    """A lifting surface's drag due to lift as Digital DATCOM's CDRAG takes it (4.1.5.2): C_D,L = ``factor`` C_Le² +
    ``linear`` C_Le + ``constant`` (the last two a twisted surface's terms, ``twist_factors``; nil without twist), C_Le
    its exposed panels' lift on S_ref, C_D,L on S_ref; and the leading-edge suction parameter R and span efficiency e
    (None where the vortex lattice's induced drag stands for it)."""

    factor: float
    suction: float | None
    efficiency: float | None
    linear: float = 0.0
    constant: float = 0.0

    def at(self, lift: Sequence[float] | np.ndarray) -> np.ndarray:
        """C_D,L [on S_ref] at each C_Le [on S_ref]."""
        cl = np.asarray(lift, dtype=float)
        out: np.ndarray = self.factor * cl ** 2 + self.linear * cl + self.constant
        return out

    def slope(self, lift: Sequence[float] | np.ndarray, lift_slope: Sequence[float] | np.ndarray) -> np.ndarray:
        """dC_D,L/dα at each C_Le and its slope dC_Le/dα [1/rad]."""
        out: np.ndarray = (2.0 * self.factor * np.asarray(lift, dtype=float) + self.linear) * np.asarray(lift_slope)
        return out


def lift_drag(panel: Panel, section_slope: float, mach: float, per_metre: float | None, radius: float | None,
              k_body: float, s_ref: float, twist: float = 0.0) -> LiftDrag:
    """``LiftDrag`` of ``panel`` on a body (K_W(B) ``k_body``, 1 without one): C_D,L = (K C_Le)²/(π A_e e) S/S_e on the
    exposed panels (A_e, S_e), e = 1.1 (C_Lα/A)/(R C_Lα/A + (1 − R) π) with C_Lα = K times the exposed panels' own
    4.1.3.2 slope and R of figure 4.1.5.2-53 from the leading-edge radius ``radius`` [c] (``drag.span_efficiency``,
    ``drag.wing_suction``): Digital DATCOM scales the surface's lift and its slope by K_W(B) when a body is present
    (CDRAG, datcom.f lines 3461-3472, 3521-3547). Without a radius or a Reynolds number, the vortex lattice's
    C_Di/C_L² of the theoretical panel (``vortex.induced_drag_factor``) in place of 1/(π A_e e) S/S_e. A linear twist
    ``twist`` θ [rad] adds 4.1.5.2's terms (``twist_factors``, ``twist_drag``) of the exposed panels, on S_ref: K C_Le θ
    c_lα v + (θ c_lα)² w S_e/S, the lift times K as in the first term (CDRAG lines 3538-3545)."""
    e = panel.exposed()
    linear = constant = 0.0
    if twist != 0.0:
        v, w = twist_factors(e, mach)
        t = twist * TWIST_SECTION_SLOPE
        linear, constant = k_body * t * v, t * t * w * e.area / s_ref
    if radius is None or per_metre is None:
        return LiftDrag(k_body ** 2 * float(induced_drag_factor(panel, mach)) * s_ref / panel.area, None, None,
                        linear, constant)
    suction = wing_suction(e, mach, per_metre, radius)
    efficiency = span_efficiency(k_body * m.lift_curve_slope(e.aspect, mach, section_slope, e.tan_sweep(0.5)),
                                 e.aspect, suction)
    return LiftDrag(k_body ** 2 * s_ref / (math.pi * e.aspect * efficiency * e.area), suction, efficiency, linear,
                    constant)
