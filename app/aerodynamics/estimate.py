"""A configuration's longitudinal derivatives from its DATCOM geometry, subsonic, in the linear range
(docs/estimation.md, "The methods" and "What is estimated").

``estimate`` takes the namelists of one case (a deck read by ``app.configurations.deck`` or a stored geometry
document), the Mach numbers and angles of attack, and builds the configuration up as the USAF DATCOM does:
the exposed wing panels (4.1.3.2), their interference with the body (4.3.1.2) and the body nose ahead of them
(4.2.1.1), the horizontal tail the same way, behind the wing's downwash (4.4.1), combined by 4.5.1.1 (lift) and
4.5.2.1 (moment); the pitch-rate and α̇ derivatives by 7.1.1.1 and 7.4.1.1-7.4.1.4. A deck asking for what these
methods do not cover is refused with the namelist and variable that asks for it (``Refused``); every input
default assumed and every approximation used is listed in the answer's ``notes``.

The build-up's steps, each in its module: the layout (surfaces, reference geometry, sections:
``estimate_layout``), the wing-body and the horizontal tail (``estimate_longitudinal``), the lateral and rotary
derivatives (``estimate_lateral``) and the drag (``estimate_drag``); a deck without a wing, ``body_tail``.

Pure Python and numpy: frozen dataclasses in and out. Lengths in the deck's DIM unit become metres here.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import replace
from functools import partial

import numpy as np

from app.aerodynamics import methods as m
from app.aerodynamics.body_tail import estimate_body_tail
from app.aerodynamics.buildup import PanelsOnBody, PowerIncrement, assemble, mach_zero_lift
from app.aerodynamics.drag import reynolds_at
from app.aerodynamics.estimate_drag import drag_at, drag_sections, wing_zero_lift_drag
from app.aerodynamics.estimate_lateral import lateral_at, lateral_sections, rotary_at, tail_alone_lift
from app.aerodynamics.estimate_layout import Layout, Tables, layout
from app.aerodynamics.estimate_longitudinal import WingBody, longitudinal_at, longitudinal_sections, wing_body_at
from app.aerodynamics.estimate_moment import wing_polar
from app.aerodynamics.lateral import Surface
from app.aerodynamics.lifting_body import estimate_lifting_body
from app.aerodynamics.pitch import first_alpha_wing_body_slope
from app.aerodynamics.planform import cranked_lift, cranked_lift_ratio, cranked_methods_apply, double_delta_lift
from app.aerodynamics.power import JetTail, jet_power
from app.aerodynamics.propeller import Tail, Wing, propeller_power
from app.aerodynamics.reader import (
    NamelistReader,
    Namelists,
    Refused,
    flight_values,
)
from app.aerodynamics.result import Estimate
from app.aerodynamics.section_reader import mach_zero_lift_shift, mach_zero_section_slope, section_moment

MAX_MACH = 0.6  # below every critical Mach of the sections these methods are used on; above it: refused
LINEAR_ALPHA_DEG = 8.0  # values are given at the scheduled α within ±this (the linear range)

# Namelists whose effects these methods do not model: a deck giving one is refused, naming it.
UNMODELLED = {
    "TRNJET": "transverse-jet control",
    "HYPEFF": "hypersonic flap effects", "GRNDEF": "ground effect", "TVTPAN": "twin vertical panels",
}
# Namelists read only for what this estimate leaves out (control devices): kept, noted. Power ($JETPWR,
# $PROPWR): app.aerodynamics.power, app.aerodynamics.propeller.
NOT_USED = {"SYMFLP": "symmetric flaps (control derivatives are not estimated)",
            "ASYFLP": "asymmetric controls (control derivatives are not estimated)",
            "CONTAB": "control tabs", "EXPR01": "experimental data"}


def _refuse_unmodelled(rd: NamelistReader) -> None:
    for namelist, what in UNMODELLED.items():
        if rd.has(namelist):
            raise Refused(namelist, rd.first(namelist), f"{what}: not among the implemented methods")
    if rd.raw("FLTCON", "HYPERS") is True:
        raise Refused("FLTCON", "HYPERS", "hypersonic methods are not implemented")
    if rd.raw("HTPLNF", "TYPE") == 2.0:  # LIFTCF's double-delta lift is the tail's too (M16O20): not written for it
        raise Refused("HTPLNF", "TYPE", "a double-delta horizontal tail (TYPE=2): 4.1.3.3's double-delta lift is "
                      "written for the wing only", "TYPE=3.0 with the same cards (the cranked-planform methods on the "
                      "same outline)")
    for namelist, what in NOT_USED.items():
        if rd.has(namelist):
            rd.notes.append(f"${namelist} not used: {what}")


def _conditions(rd: NamelistReader, machs: tuple[float, ...] | None,
                alphas_deg: tuple[float, ...] | None) -> tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]]:
    """The Mach numbers, the angles of attack [deg] within the linear range and all of them: the caller's or the
    case's $FLTCON (MACH, ALSCHD, as DATCOM reads them with NMACH, NALPHA: ``reader.flight_values``), refused beyond
    what the methods cover."""
    machs = machs if machs is not None else flight_values(rd, "MACH", "NMACH")
    if not machs:
        raise Refused("FLTCON", "MACH", "no Mach number given")
    for i, mach in enumerate(machs):
        if not 0.0 <= mach <= MAX_MACH:
            raise Refused("FLTCON", f"MACH({i + 1})", f"Mach {mach:g}: only subsonic flight below Mach "
                                                      f"{MAX_MACH:g} (subcritical) is implemented",
                          f"MACH({i + 1}) at most {MAX_MACH:g}, the highest Mach accepted" if mach > MAX_MACH else None)
    alphas = alphas_deg if alphas_deg is not None else flight_values(rd, "ALSCHD", "NALPHA")
    if not alphas:
        raise Refused("FLTCON", "ALSCHD", "no angle of attack given")
    linear = tuple(a for a in alphas if abs(a) <= LINEAR_ALPHA_DEG)
    if not linear:
        raise Refused("FLTCON", "ALSCHD", f"no angle of attack within the linear range (±{LINEAR_ALPHA_DEG:g}°)",
                      f"an ALSCHD angle between −{LINEAR_ALPHA_DEG:g}° and {LINEAR_ALPHA_DEG:g}°")
    if len(linear) < len(alphas):
        rd.notes.append(f"values given at α within ±{LINEAR_ALPHA_DEG:g}° only (the wing's lift along 4.1.3.3 is "
                        "computed over the whole α schedule for its local slope)")
    return tuple(machs), linear, tuple(alphas)


def _dihedral_break(rd: NamelistReader, cfg: Layout) -> tuple[float, float] | None:
    """The wing's dihedral break for 5.1.2.1's figure 31, as SUBLAT takes it (lines 28869-28870, 28922-28942): a
    straight-tapered wing (TYPE 1) with an outboard dihedral panel ($WGPLNF SSPNDD, its semispan, not zero) gives
    (η, Γ_o), η = (SSPN − SSPNDD)/SSPN, Γ_o = DHDADO [rad] (DHDADI where not given, M29O35 line 20193); else None."""
    sspndd = rd.array("WGPLNF", "SSPNDD", length=True)
    if not sspndd or sspndd[0] == 0.0 or cfg.wing.planform_type != 1:
        return None
    outboard = rd.raw("WGPLNF", "DHDADO")
    dihedral_out = math.radians(float(outboard)) if isinstance(outboard, float) else cfg.dihedral
    return (cfg.wing.semispan - sspndd[0]) / cfg.wing.semispan, dihedral_out


def _wing_alone_cp_arm(rd: NamelistReader, cfg: Layout, i: int, alphas_rad: tuple[float, ...],
                       t: Tables) -> tuple[float, ...] | None:
    """A wing alone's x̄ of 5.1.3.1 at each α as SUBLAT takes it (datcom.f lines 28867-28871): C_m/C_N of the
    estimate at that α over CBARR in the deck's own length unit (the program divides by the reference length a
    moment coefficient already referred to it), C_N = C_L cos α + C_D sin α (C_L cos α without a drag estimate), 0
    where C_N is; None for another configuration."""
    if cfg.body is not None or cfg.tail is not None or cfg.fin is not None or len(t.coefficients["Cm"]) != i + 1:
        return None
    a = np.array(alphas_rad)
    cl, cm = np.array(t.coefficients["CL"][-1]), np.array(t.coefficients["Cm"][-1])
    cd = np.array(t.drag["CD"][-1]) if len(t.drag["CD"]) == i + 1 else np.zeros(len(a))
    cn = cl * np.cos(a) + cd * np.sin(a)
    cbarr = cfg.ref.c_ref / rd.scale
    return tuple(float(m_ / n / cbarr) if n != 0.0 else 0.0 for m_, n in zip(cm, cn, strict=True))


def _tail_alone_cp_arm(rd: NamelistReader, cfg: Layout) -> tuple[float, ...] | None:
    """The horizontal tail alone's x̄ of 5.1.3.1 as SUBLAT's second pass takes it for its C_nβ (datcom.f lines
    28855-28862 on the tail's HT(41...), HT(61...)): C_m/C_N about the centre of gravity over CBARR in the deck's
    own length unit, as for a wing alone (``_wing_alone_cp_arm``). Approximated by the lift through the quarter
    chord of the tail's mean aerodynamic chord, its zero-lift moment left out: (x_cg − x_ac)/c̄ (the Citation II's
    −18.9 ft where the program's C_m/C_N puts −20.1 ft, its C_nβ HT(161) 3 % under the program's, 0.1 % of the
    aircraft's C_nβ); one value for every α."""
    tail = cfg.tail
    if tail is None:
        return None
    c_ref = cfg.ref.c_ref
    return ((cfg.ref.x_cg - tail.x_quarter_mac()) / c_ref / (c_ref / rd.scale),) * len(cfg.schedule)


def _planform_lift_at_mach_zero(cfg: Layout, alphas_rad: tuple[float, ...]) -> tuple[float, ...] | None:
    """A double-delta or cranked wing's C_L on S at Mach 0 at each α, 5.1.1.1's C_L,0 as CLMCH0 builds it
    (datcom.f lines 4122-4161: the lift routine at β = 1 with the section slope of the first Mach number); None for
    another wing (its C_L,0 ``lateral_static.surface_side_force``'s)."""
    wing = cfg.wing
    if wing.planform_type not in (2, 3) or (wing.planform_type == 3 and not cranked_methods_apply(wing)):
        return None
    e = wing.exposed()
    slope = m.lift_curve_slope(e.aspect, 0.0, cfg.wing_slopes[0], e.tan_sweep(0.5)) * e.area / cfg.ref.s_ref \
        * cranked_lift_ratio(e, 1.0)
    method = double_delta_lift if wing.planform_type == 2 else cranked_lift
    return tuple(float(x) for x in method(e, 1.0, slope, np.array(alphas_rad) + cfg.incidences[0]))


def _at_mach(rd: NamelistReader, cfg: Layout, i: int, mach: float, alphas_rad: tuple[float, ...],
             naca: Mapping[str, str], reynolds_per_m: float | None, t: Tables) -> None:
    """Every derivative at one Mach, component by component as DATCOM builds it up: the wing-body, the
    horizontal tail, C_L and C_m, the lateral derivatives, the drag, the rotary derivatives."""
    w = wing_body_at(rd, cfg, i, mach, alphas_rad, naca, t)
    t.wing_lift.append(_exposed_lift(cfg, w, tuple(math.radians(a) for a in cfg.schedule), t.parts["CLa_W_exposed"][i]))
    # the wing's C_D0, first for its wake's q_H/q (4.4.1; none without the deck's Reynolds number), then the drag's
    wake = cfg.tail is not None  # a canard configuration too: the main wing sits in the canard's wake
    cd0 = wing_zero_lift_drag(rd, cfg, mach, naca, reynolds_per_m)
    # the C_D0 with 4.1.5.1-28B's R_LS, CDRAG's B(46) = D(20) (datcom.f line 3502): the wake's, as DWASH and DYPRLS
    # take it, and the wing alone's polar's (WING(1...)), whose axial force the wing-body's moment takes
    correlated = wing_zero_lift_drag(rd, cfg, mach, naca, reynolds_per_m, correlated=True)
    polar = wing_polar(rd, cfg, i, mach, naca, reynolds_per_m, correlated[1]["CD0_W"] if correlated is not None else None)
    wake_cd0 = correlated if wake else None
    tail = longitudinal_at(rd, cfg, i, mach, w, alphas_rad, wake_cd0, t, naca, polar, reynolds_per_m)
    if tail is not None:  # its C_lβ along the tail alone's lift, as SUBLAT's HT(21...)
        # its side force and yawing moment at the case's first α (SUBLAT's J = 1), which may be outside the estimate's,
        # on its lift there and at Mach 0 (CLMCH0: the lift routine at β = 1, the first Mach number's section slope)
        first = math.radians(cfg.schedule[0]) if cfg.schedule else alphas_rad[0]
        over_schedule = t.per_alpha.get("tail_alone_lift")  # the longitudinal step's, at this Mach number
        lift = over_schedule[:1] if over_schedule and cfg.schedule else tail_alone_lift(rd, cfg, i, mach, naca, (first,))
        lift0 = tail_alone_lift(rd, cfg, 0, 0.0, naca, (first,))
        tail = replace(tail, cl=tail_alone_lift(rd, cfg, i, mach, naca, alphas_rad), cp_arm=_tail_alone_cp_arm(rd, cfg),
                       incidence=math.radians(rd.number("SYNTHS", "ALIH", 0.0, why="DATCOM's default")),
                       first=(first, lift[0], lift0[0]) if lift and lift0 else None)
    along = w.along  # the drag's lift: the panels' at the full incidence, without the body's cross-flow
    if along is not None and along.drag_slope is not None:
        along = along._replace(lift=along.drag_lift, slope=along.drag_slope)
    drag = drag_at(rd, cfg, i, mach, w.panels, alphas_rad, naca, reynolds_per_m, t, along, cd0)  # before C_nβ's x̄
    _first_alpha_moment_slope(rd, cfg, w.panels, alphas_rad, t)  # with the wing-body's drag
    kappa_w = m.section_slope_ratio(cfg.wing_slopes[i], mach)
    wing = Surface(cfg.wing, w.panels.lift, kappa_w, cfg.dihedral, cfg.zero_w, cfg.at_zero_w.twist,
                   math.radians(rd.number("SYNTHS", "ALIW", 0.0, why="DATCOM's default")),
                   cl=t.per_alpha["CL_WB"],  # the wing-body's C_L as printed, as SUBLAT's C_lβ takes it (BW(21...))
                   dihedral_break=_dihedral_break(rd, cfg),
                   cp_arm=_wing_alone_cp_arm(rd, cfg, i, alphas_rad, t),
                   cl_mach0=_planform_lift_at_mach_zero(cfg, alphas_rad) if w.along is not None else None,
                   alpha_zero_mach0=cfg.zero_w_mach0,
                   kappa_mach0=None if (slope0 := mach_zero_section_slope(rd, "WGSCHR")) is None
                   else slope0 / (2.0 * math.pi))
    reynolds = reynolds_at(rd, mach, reynolds_per_m)  # 5.2.3.1's K_Rl (the drag's own look-up notes what it assumed)
    upper, lower = rd.array("BODY", "ZU", length=True), rd.array("BODY", "ZL", length=True)
    method = rd.array("BODY", "METHOD")  # DATCOM's asymmetric-body routine for ZU/ZL with METHOD 1 (its default)
    lat_parts = lateral_at(cfg, i, mach, wing, tail, alphas_rad, t, reynolds,
                           (upper, lower) if upper is not None and lower is not None else None,
                           upper is not None and lower is not None and (not method or method[0] <= 1.5))
    rotary_at(cfg, i, mach, kappa_w, w.panels, alphas_rad, drag, lat_parts, t, w.along,
              partial(tail_alone_lift, rd, cfg, i, mach, naca))


def _first_alpha_moment_slope(rd: NamelistReader, cfg: Layout, wb: PanelsOnBody, alphas_rad: tuple[float, ...],
                              t: Tables) -> None:
    """The configuration's C_mα at the case's first α as Digital DATCOM prints it for a wing-body and a tail behind
    it: WBTAIL's own sum there (M10O12 takes the local slope from the second α on, datcom.f line 19254), its wing-body
    part ``pitch.first_alpha_wing_body_slope`` from the wing-body's C_mα and C_Lα at that α (longitudinal_at's
    ``Cma_WB_first``), its C_L and its C_D and dC_D/dα (``estimate_drag.drag_at``'s ``CD_WB``), at the height of
    the wing's aerodynamic centre BD(70) = z_W − x_W tan i_W − x_ac sin i_W − z_cg (M01O01 line 21718, BD(68)
    line 38220; x_ac the exposed panels' from their apex, C(6) c_r), in place of its local slope; the tail's part
    as it was (its drag's terms in WBT(88) left out). Unchanged without a drag estimate or where the first α
    printed is not the schedule's."""
    first = t.per_alpha.get("Cma_WB_first")
    if (first is None or cfg.canard or "CD_WB" not in t.per_alpha or "Cm_alpha" not in t.by_alpha
            or abs(alphas_rad[0] - math.radians(cfg.schedule[0])) > 1e-9):
        return
    i_w = math.radians(rd.number("SYNTHS", "ALIW", 0.0, why="DATCOM's default"))
    height = (cfg.wing.z - cfg.wing.x_apex * math.tan(i_w) - (wb.x_panels - cfg.wing.exposed().x_apex) * math.sin(i_w)
              - cfg.ref.z_cg) / cfg.ref.c_ref
    slope = first_alpha_wing_body_slope(alphas_rad[0], first[0], first[1], t.per_alpha["CL_WB"][0], t.per_alpha["CD_WB"][0],
                                        t.per_alpha["CD_alpha_WB"][0], height)
    row = t.by_alpha["Cm_alpha"][-1]
    t.by_alpha["Cm_alpha"][-1] = (row[0] - first[0] + slope, *row[1:])
    rd.notes.append("Cm_alpha at the first alpha of the schedule: Digital DATCOM's WBTAIL sum there, the wing-body's "
                    "normal-force slope at its C_malpha/C_Lalpha arm and its axial force's at the wing's height, with the "
                    "wing-body's C_L and C_D (4.5.2.1), not the local slope of C_m")


def _at_mach_zero_lift(rd: NamelistReader, cfg: Layout, mach: float, naca: Mapping[str, str]) -> Layout:
    """The layout with the wing's and tail's zero lift at ``mach`` (a cambered section's moved by figure 4.1.3.1-5:
    ``buildup.mach_zero_lift``)."""
    zero_w = mach_zero_lift(rd, "WGSCHR", "W", cfg.wing, naca, cfg.zero_w, "ALIW", mach)
    zero_h = cfg.zero_h if cfg.tail is None else mach_zero_lift(rd, "HTSCHR", "H", cfg.tail, naca, cfg.zero_h,
                                                                 "ALIH", mach)
    low = cfg.zero_w + mach_zero_lift_shift(rd, "WGSCHR", cfg.wing_slopes[0])  # CLMCH0's, for 5.1.1.1's C_L,0
    return replace(cfg, at_zero_w=cfg.at_zero_w._replace(alpha=zero_w), zero_h=zero_h,
                   zero_w_mach0=low if abs(low - zero_w) > 1e-12 else None)


def _exposed_lift(cfg: Layout, w: WingBody, alphas_rad: tuple[float, ...], slope: float) -> tuple[float, ...]:
    """The exposed panels' C_L on S_ref at each α, as PRPWEF takes the wing's (WING(21…)): along 4.1.3.3/4.1.3.4
    where the estimate follows the wing's lift along α, else its linear lift from the wing's zero-lift angle."""
    a = np.asarray(alphas_rad)
    lift = w.along.curve(a) if w.along is not None else slope * (a - cfg.zero_w)
    return tuple(float(x) for x in lift)


def _at_answer(increment: PowerIncrement, schedule: tuple[float, ...], linear: tuple[float, ...]) -> PowerIncrement:
    """The propellers' increment along the whole α ``schedule`` [deg] (its slopes along it, as DATCOM's) at the
    answer's α ``linear``."""
    at = [schedule.index(a) for a in linear]
    pick = [tuple(v[k] for k in at) if v else () for v in (increment.cl, increment.cm, increment.cl_alpha,
                                                           increment.cm_alpha, increment.cd, increment.cd_alpha)]
    return replace(increment, cl=pick[0], cm=pick[1], cl_alpha=pick[2], cm_alpha=pick[3], cd=pick[4], cd_alpha=pick[5])


def _withhold_undefined_depths(rd: NamelistReader, cfg: Layout, t: Tables) -> None:
    """Withholds C_nβ where 5.2.3.1's chart took the body's depths (``K_N``) but $BODY gives ZU or ZL at fewer
    stations than the body has: its side area and its depths at l/4 and 3l/4 are then not defined (Digital DATCOM
    takes the missing heights as nil, which makes the depth at 3l/4 vanish and the chart's √(h₁/h₂) unbounded;
    the estimate's fall-back to the half-widths would be a different body)."""
    heights = [rd.array("BODY", k) for k in ("ZU", "ZL")]
    if cfg.body is None or "K_N" not in t.parts or any(h is None for h in heights):
        return
    if all(h is not None and len(h) >= len(cfg.body.x) for h in heights):
        return
    t.by_alpha.pop("Cn_beta", None)
    rd.notes.append(f"Cn_beta not estimated: $BODY gives ZU/ZL at {min(len(h or ()) for h in heights)} of its "
                    f"{len(cfg.body.x)} stations, so the body's side area and depths that 5.2.3.1's chart takes are "
                    "not defined")


def estimate(namelists: Namelists, dim: str = "FT", machs: tuple[float, ...] | None = None,
             alphas_deg: tuple[float, ...] | None = None, naca: Mapping[str, str] | None = None,
             reynolds_per_m: tuple[float, ...] | None = None) -> Estimate:
    """The estimate of one case. ``machs`` and ``alphas_deg`` default to the case's $FLTCON (MACH, ALSCHD);
    ``naca`` maps a surface (W, H, V, F) to its NACA designation, as the deck's NACA cards give it;
    ``reynolds_per_m`` [1/m], one per Mach, stands in for a $FLTCON RNNUB the deck does not give (the caller's
    atmosphere at the condition's altitude: the core holds none). The build-up, step by step: the flight
    conditions, the layout (surfaces, reference geometry, sections), each Mach component by component, then the
    sections each derivative's methods come from."""
    rd = NamelistReader(namelists, dim)
    naca = naca or {}
    _refuse_unmodelled(rd)
    machs, linear, given = _conditions(rd, machs, alphas_deg)
    schedule = tuple(sorted(set(given)))
    if rd.has("LARWB"):  # a low-aspect-ratio wing-body given by its overall geometry
        return estimate_lifting_body(rd, machs, linear, schedule, reynolds_per_m)
    if not rd.has("WGPLNF"):  # a body alone or with its tails
        return estimate_body_tail(rd, machs, linear, naca, reynolds_per_m, schedule)
    if len(schedule) == 1:  # the downwash's and the moment's slopes need neighbours (DATCOM's would be zero)
        schedule = (schedule[0] - 1.0, schedule[0], schedule[0] + 1.0)
        rd.notes.append("a single angle of attack: the slopes of the downwash (dε/dα) and of C_m taken over α ± 1°")
    cfg = replace(layout(rd, machs, naca), schedule=schedule)
    alphas_rad = tuple(math.radians(a) for a in linear)
    t = Tables(schedule=tuple(math.radians(a) for a in sorted(set(given) | set(linear))), linear=linear)
    for i, mach in enumerate(machs):
        _at_mach(rd, _at_mach_zero_lift(rd, cfg, mach, naca), i, mach, alphas_rad, naca,
                 reynolds_per_m[i] if reynolds_per_m else None, t)
    _withhold_undefined_depths(rd, cfg, t)
    config, sections = longitudinal_sections(rd, cfg, t)
    lateral_sections(rd, cfg, t, sections)
    drag_sections(rd, machs, t, sections)
    return assemble(rd, config, machs, linear, t.values, t.by_alpha, sections, t.parts, cfg.ref,
                    _power(rd, cfg, machs, linear, t, naca))


def _power(rd: NamelistReader, cfg: Layout, machs: tuple[float, ...], linear: tuple[float, ...],
           t: Tables, naca: Mapping[str, str]) -> list[PowerIncrement] | None:
    """The deck's power increment at each Mach (4.6): its jet's (``power``) or its propellers' (``propeller``);
    None without power, or where not estimated (noted: ``buildup.without_power`` then withholds what it changes)."""
    if rd.has("JETPWR") and rd.has("PROPWR"):
        rd.notes.append("$JETPWR with $PROPWR: Digital DATCOM applies the one it read last, on the storage the two "
                        "namelists share, which these namelists do not order")
        return None
    if rd.has("JETPWR"):
        if cfg.canard:
            rd.notes.append("the jet wake's downwash at the horizontal tail (DATCOM 4.6.1) left out: a canard "
                            "configuration, whose $HTPLNF is the main wing")
        jet_tail = None if cfg.tail is None or cfg.canard else JetTail(
            cfg.tail, math.radians(rd.number("SYNTHS", "ALIH", 0.0, why="DATCOM's default")), t.tail_lift)
        return jet_power(rd, cfg.wing, cfg.zero_w, jet_tail, cfg.ref, linear, machs)
    if not rd.has("PROPWR"):
        return None
    if cfg.canard:
        rd.notes.append("$PROPWR with a canard: PRPWEF's wing and tail terms are written for a wing ahead of its tail")
        return None
    incidence = math.radians(rd.number("SYNTHS", "ALIW", 0.0, why="DATCOM's default"))
    schedule = cfg.schedule if set(linear) <= set(cfg.schedule) else linear
    # the wing's flat-plate C_f and own drag due to lift along the schedule at each Mach, for the propellers' drag
    # change (4.6.4: ``propeller_drag``), where the drag step gave them as CDRAG's (a straight-tapered wing's,
    # 4.1.5.2's twist terms in: D(36...), which PRPWEF takes); else none
    drag = t.wing_drag if len(t.wing_drag) == len(machs) else []
    out = []
    for i in range(len(t.values["CL_alpha"])):
        along = schedule is cfg.schedule and (cfg.tail is None or len(t.tail_lift[i].along) == 3)
        wing = Wing(cfg.wing, cfg.zero_w, incidence, t.parts["CLa_W_exposed"][i],
                    t.wing_lift[i] if along else (), section_moment(rd, "WGSCHR", "W", naca),
                    rd.number("WGPLNF", "CHSTAT", 0.0, why="the sweep given at the leading edge"),
                    drag[i][1] if along and drag else (), (drag[i][0], 0.0) if drag else (0.0, 0.0))
        tail = None if cfg.tail is None else Tail(
            cfg.tail, math.radians(rd.number("SYNTHS", "ALIH", 0.0, why="DATCOM's default")),
            *(t.tail_lift[i].along if along else (t.tail_lift[i].cl, t.tail_lift[i].epsilon_deg,
                                                   t.tail_lift[i].q_ratio)))
        increment = propeller_power(rd, wing, tail, cfg.ref, schedule if along else linear)
        if increment is None:
            return None
        out.append(_at_answer(increment, schedule, linear) if along else increment)
    return out
