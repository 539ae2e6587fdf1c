"""A configuration's longitudinal derivatives from its DATCOM geometry, subsonic, in the linear range
(docs/estimation.md, "The methods" and "What is estimated").

``estimate`` takes the namelists of one case (a deck read by ``app.configurations.deck`` or a stored geometry
document), the Mach numbers and angles of attack, and builds the configuration up as the USAF DATCOM does:
the exposed wing panels (4.1.3.2), their interference with the body (4.3.1.2) and the body nose ahead of them
(4.2.1.1), the horizontal tail the same way, behind the wing's downwash (4.4.1), combined by 4.5.1.1 (lift) and
4.5.2.1 (moment); the pitch-rate and α̇ derivatives by 7.1.1.1 and 7.4.1.1-7.4.1.4. A deck asking for what these
methods do not cover is refused with the namelist and variable that asks for it (``Refused``); every input
default assumed and every approximation used is listed in the answer's ``notes``.

Pure Python and numpy: frozen dataclasses in and out. Lengths in the deck's DIM unit become metres here.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from app.aerodynamics import methods as m
from app.aerodynamics.body_tail import estimate_body_tail
from app.aerodynamics.buildup import (
    Lifting,
    PanelsOnBody,
    ZeroLift,
    apparent_mass,
    assemble,
    lift_and_moment,
    panels_on_body,
    surface_zero_lift,
)
from app.aerodynamics.drag import DRAG_NOTES, chord_reynolds, reynolds_at, span_efficiency, wing_suction, zero_lift_drag
from app.aerodynamics.lateral import Fin, Surface, lateral, lateral_notes
from app.aerodynamics.planform import Body, Panel
from app.aerodynamics.reader import NamelistReader, Namelists, Refused, section_slopes, ventral_fin
from app.aerodynamics.result import Estimate
from app.aerodynamics.sections import section_shape
from app.aerodynamics.tail_lattice import junction
from app.aerodynamics.vortex import induced_drag_factor, roll_damping
from app.aerodynamics.wing_lift import ARCL_DEFAULT, local_slope, panel_section, wing_lift, wing_stall

MAX_MACH = 0.6  # below every critical Mach of the sections these methods are used on; above it: refused
LINEAR_ALPHA_DEG = 8.0  # values are given at the scheduled α within ±this (the linear range)
AC_UNCERTAINTY = 0.05  # [c̄] how well the wing-body aerodynamic centre is placed (ex3's against DATCOM: 3 % c̄)

# Namelists whose effects these methods do not model: a deck giving one is refused, naming it.
UNMODELLED = {
    "TRNJET": "transverse-jet control", "LARWB": "low-aspect-ratio wing-body methods",
    "HYPEFF": "hypersonic flap effects", "GRNDEF": "ground effect", "TVTPAN": "twin vertical panels",
}
# Namelists read only for what this estimate leaves out (control devices): kept, noted. Power ($PROPWR, $JETPWR):
# buildup.without_power.
NOT_USED = {"SYMFLP": "symmetric flaps (control derivatives are not estimated)",
            "ASYFLP": "asymmetric controls (control derivatives are not estimated)",
            "CONTAB": "control tabs", "EXPR01": "experimental data"}

DERIVATIVES = ("CL_alpha", "Cm_alpha", "CL_q", "Cm_q", "CL_alphadot", "Cm_alphadot", "Cl_p")
LATERAL = ("CY_beta", "Cn_beta", "Cl_beta", "Cn_r", "Cl_r")  # varying with α (app/aerodynamics/lateral.py)


def _refuse_unmodelled(rd: NamelistReader) -> None:
    for namelist, what in UNMODELLED.items():
        if rd.has(namelist):
            raise Refused(namelist, rd.first(namelist), f"{what}: not among the implemented methods")
    if rd.raw("FLTCON", "HYPERS") is True:
        raise Refused("FLTCON", "HYPERS", "hypersonic methods are not implemented")
    for namelist, what in NOT_USED.items():
        if rd.has(namelist):
            rd.notes.append(f"${namelist} not used: {what}")


def _conditions(rd: NamelistReader, machs: tuple[float, ...] | None,
                alphas_deg: tuple[float, ...] | None) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """The Mach numbers and the angles of attack [deg] within the linear range: the caller's or the case's
    $FLTCON (MACH, ALSCHD), refused beyond what the methods cover."""
    machs = machs if machs is not None else rd.array("FLTCON", "MACH")
    if not machs:
        raise Refused("FLTCON", "MACH", "no Mach number given")
    for i, mach in enumerate(machs):
        if not 0.0 <= mach <= MAX_MACH:
            raise Refused("FLTCON", f"MACH({i + 1})", f"Mach {mach:g}: only subsonic flight below Mach "
                                                      f"{MAX_MACH:g} (subcritical) is implemented")
    alphas = alphas_deg if alphas_deg is not None else rd.array("FLTCON", "ALSCHD")
    if not alphas:
        raise Refused("FLTCON", "ALSCHD", "no angle of attack given")
    linear = tuple(a for a in alphas if abs(a) <= LINEAR_ALPHA_DEG)
    if not linear:
        raise Refused("FLTCON", "ALSCHD", f"no angle of attack within the linear range (±{LINEAR_ALPHA_DEG:g}°)")
    if len(linear) < len(alphas):
        rd.notes.append(f"values given at α within ±{LINEAR_ALPHA_DEG:g}° only (the wing's lift along 4.1.3.3 is "
                        "computed over the whole α schedule for its local slope)")
    return tuple(machs), linear


@dataclass(frozen=True)
class _Layout:
    """A wing configuration as the build-up reads it: the surfaces and body, the reference geometry [m, m²] and
    moment centre [m], each surface's section lift slopes [1/rad] per Mach and zero lift [rad]."""

    wing: Panel
    body: Body | None
    tail: Panel | None
    fin: Panel | None
    ventral: Panel | None
    s_ref: float
    c_ref: float
    b_ref: float
    x_cg: float
    z_cg: float
    dihedral: float  # [rad] the wing's
    tail_dihedral: float  # [rad]
    eta: float  # q_H/q
    wing_slopes: tuple[float, ...]
    tail_slopes: tuple[float, ...]
    fin_slopes: tuple[float, ...]
    ventral_slopes: tuple[float, ...]
    fin_up: bool
    at_zero_w: ZeroLift
    zero_h: float
    cm0: float  # the surfaces' zero-lift moments, referred to S and c̄ (4.1.4.1)
    k2k1: float  # the body's apparent-mass factor (0 without a body)

    @property
    def zero_w(self) -> float:
        return self.at_zero_w.alpha


def _surfaces(rd: NamelistReader) -> tuple[Panel, Body | None, Panel | None, Panel | None, Panel | None]:
    """The wing, body, horizontal and vertical tails and ventral fin; a canard is refused, naming why."""
    wing = rd.panel("WGPLNF", "XW", "ZW")
    body = rd.body()
    tail = rd.panel("HTPLNF", "XH", "ZH") if rd.has("HTPLNF") else None
    fin = rd.panel("VTPLNF", "XV", "ZV") if rd.has("VTPLNF") else None
    ventral = ventral_fin(rd, fin is not None)
    if tail is not None and tail.x_quarter_mac() < wing.x_quarter_mac():
        raise Refused("SYNTHS", "XH", "the horizontal surface is ahead of the wing (a canard): not implemented")
    if tail is not None and tail.area > wing.area:
        # DATCOM's canard convention: the forward surface is $WGPLNF and the main wing behind it $HTPLNF
        raise Refused("HTPLNF", "SSPN", "the horizontal surface is larger than the wing: a canard configuration as "
                                        "DATCOM describes one (its canard downwash method is not implemented)")
    return wing, body, tail, fin, ventral


def _layout(rd: NamelistReader, machs: tuple[float, ...], naca: Mapping[str, str]) -> _Layout:
    """The configuration's surfaces, reference geometry ($OPTINS, or the wing's), moment centre ($SYNTHS), section
    slopes (at each surface's exposed-MAC Reynolds number from the deck's RNNUB, ``drag.chord_reynolds``) and zero
    lift, every default assumed noted in the order it is read."""
    wing, body, tail, fin, ventral = _surfaces(rd)
    s_ref = rd.number("OPTINS", "SREF", wing.area / rd.scale ** 2, why="the theoretical wing area",
                      positive=True) * rd.scale ** 2
    c_ref = rd.number("OPTINS", "CBARR", wing.mac / rd.scale, length=True, why="the wing's mean aerodynamic chord",
                      positive=True)
    b_ref = rd.number("OPTINS", "BLREF", wing.span / rd.scale, length=True, why="the wing span", positive=True)
    x_cg = rd.number("SYNTHS", "XCG", 0.0, length=True, why="DATCOM's default")
    z_cg = rd.number("SYNTHS", "ZCG", 0.0, length=True, why="DATCOM's default")
    dihedral = math.radians(rd.number("WGPLNF", "DHDADI", 0.0, why="no dihedral"))
    eta = 1.0
    if tail is not None:
        rd.notes.append("tail dynamic-pressure ratio q_H/q = 1 assumed (DATCOM 4.4.1's wake method is not applied)")
    def slopes(namelist: str, surface: str, panel: Panel) -> tuple[float, ...]:
        return section_slopes(rd, namelist, machs, surface, naca, chord_reynolds(rd, machs, panel))

    wing_slopes = slopes("WGSCHR", "W", wing)
    tail_slopes = slopes("HTSCHR", "H", tail) if tail is not None else ()
    fin_slopes = slopes("VTSCHR", "V", fin) if fin is not None else ()
    ventral_slopes = slopes("VFSCHR", "F", ventral) if ventral is not None else ()
    # the angle of attack of each surface's zero lift (reader.zero_lift), with the first Mach's section slope
    at_zero_w = surface_zero_lift(rd, "WGPLNF", "WGSCHR", "W", wing, wing_slopes[0], naca, "ALIW")
    at_zero_h = None if tail is None else surface_zero_lift(rd, "HTPLNF", "HTSCHR", "H", tail, tail_slopes[0], naca,
                                                             "ALIH")
    tail_dihedral = math.radians(rd.number("HTPLNF", "DHDADI", 0.0, why="no dihedral")) if tail is not None else 0.0
    # the surfaces' zero-lift moments about their quarter-MAC (4.1.4.1), referred to S and c̄
    cm0 = at_zero_w.moment * wing.area * wing.mac / (s_ref * c_ref)
    if tail is not None and at_zero_h is not None:
        cm0 += eta * at_zero_h.moment * tail.area * tail.mac / (s_ref * c_ref)
    k2k1 = apparent_mass(rd, body) if body is not None else 0.0
    if body is not None:
        rd.notes.append("wing-body aerodynamic centre: panel lift at the exposed panels' quarter-MAC, the lift carried "
                        "over onto the body at the exposed root chord's quarter chord, nose lift at its slender-body "
                        "centre of pressure (an approximation of DATCOM 4.3.2.2)")
    return _Layout(wing, body, tail, fin, ventral, s_ref, c_ref, b_ref, x_cg, z_cg, dihedral, tail_dihedral, eta,
                   wing_slopes, tail_slopes, fin_slopes, ventral_slopes, rd.raw("SYNTHS", "VERTUP") is not False,
                   at_zero_w, 0.0 if at_zero_h is None else at_zero_h.alpha, cm0, k2k1)


@dataclass
class _Tables:
    """What the build-up gathers Mach by Mach: derivatives constant in α, those varying with it, the drag polar,
    C_L and C_m, and the intermediate quantities (``parts``)."""

    values: dict[str, list[float]] = field(default_factory=lambda: {d: [] for d in DERIVATIVES})
    by_alpha: dict[str, list[tuple[float, ...]]] = field(default_factory=lambda: {d: [] for d in LATERAL})
    drag: dict[str, list[tuple[float, ...]]] = field(default_factory=lambda: {"CD": [], "CD_alpha": []})
    coefficients: dict[str, list[tuple[float, ...]]] = field(default_factory=lambda: {"CL": [], "Cm": []})
    lateral_sections: tuple[str, ...] = ()
    schedule: tuple[float, ...] = ()  # [rad] the whole α schedule, the linear range's α among it (wing_lift)
    parts: dict[str, list[float]] = field(default_factory=lambda: {k: [] for k in (
        "CLa_WB", "xac_WB", "K_W(B)", "K_B(W)", "CLa_H", "K_H(B)", "K_B(H)", "deps_dalpha", "CLa_W_exposed",
        "Clp_wing", "Clp_dihedral_factor")})

    def part(self, name: str, value: float) -> None:
        self.parts.setdefault(name, []).append(value)


def _wing_body(cfg: _Layout, mach: float, slope: float) -> PanelsOnBody:
    """The wing's panels on the body with the nose ahead of them (4.2.1.1)."""
    panels = panels_on_body(cfg.wing, slope, mach, cfg.s_ref, cfg.body is not None)
    if cfg.body is None:
        return panels
    x_nose_end = cfg.wing.exposed().x_apex
    area_end = cfg.body.area_at(x_nose_end)
    nose = m.nose_lift_slope(cfg.k2k1, area_end, cfg.s_ref)
    x_nose = x_nose_end - cfg.body.volume_to(x_nose_end) / area_end if area_end > 0 else x_nose_end
    total = panels.lift + nose
    return panels._replace(lift=total, x_ac=(panels.lift * panels.x_ac + nose * x_nose) / total)


def _wing_body_pitch(cfg: _Layout, wb: PanelsOnBody, t: _Tables) -> dict[str, float]:
    """The wing-body's C_Lα, C_mα (4.3.1.2, 4.2.1.1) and C_Lq (7.3.1.1) at one Mach."""
    for k, v in (("CLa_W_exposed", wb.exposed), ("CLa_WB", wb.lift), ("xac_WB", wb.x_ac), ("K_W(B)", wb.k_panels),
                 ("K_B(W)", wb.k_body)):
        t.parts[k].append(v)
    # 7.3.1.1: the exposed panels' C_Lq (7.1.1.1, about their own quarter-MAC and chord) times K_W(B) + K_B(W),
    # referred to S and c̄; the body's own pitch-rate lift (7.2.1.1) is left out
    e = cfg.wing.exposed()
    cl_q = (wb.k_panels + wb.k_body) * m.wing_pitch_rate_lift(wb.exposed, (e.x_quarter_mac() - cfg.x_cg) / e.mac) \
        * e.mac / cfg.c_ref
    return {"CL_alpha": wb.lift, "Cm_alpha": -wb.lift * (wb.x_ac - cfg.x_cg) / cfg.c_ref, "CL_q": cl_q, "Cm_q": 0.0,
            "CL_alphadot": 0.0, "Cm_alphadot": 0.0}


def _tail_pitch(cfg: _Layout, tail: Panel, i: int, mach: float, d: dict[str, float], lifting: list[Lifting],
                t: _Tables) -> Surface:
    """The horizontal tail behind the wing's downwash (4.4.1) added to ``d``: 4.5.1.1, 4.5.2.1, 7.4.1.1-7.4.1.4;
    its lift for C_L and C_m appended to ``lifting``; the tail as the lateral methods take it."""
    wing, eta = cfg.wing, cfg.eta
    ht = panels_on_body(tail, cfg.tail_slopes[i], mach, cfg.s_ref, cfg.body is not None)
    cla_h, xac_h = ht.lift, ht.x_ac
    slope_ratio = (m.lift_curve_slope(wing.aspect, mach, cfg.wing_slopes[i], wing.tan_sweep(0.5))
                   / m.lift_curve_slope(wing.aspect, 0.0, cfg.wing_slopes[i] * m.prandtl_glauert_beta(mach),
                                        wing.tan_sweep(0.5)))
    deps = m.downwash_gradient(wing.aspect, wing.taper, wing.tan_sweep(0.25), (tail.z - wing.z) / wing.span,
                               (tail.x_quarter_mac() - wing.x_quarter_mac()) / wing.span, slope_ratio)
    arm = (xac_h - cfg.x_cg) / cfg.c_ref
    d["CL_alpha"] += cla_h * eta * (1.0 - deps)
    d["Cm_alpha"] -= cla_h * eta * (1.0 - deps) * arm
    d["CL_q"] += m.tail_pitch_rate_lift(cla_h, eta, arm)
    d["Cm_q"] = m.tail_pitch_damping(cla_h, eta, arm)
    d["CL_alphadot"] = m.tail_alphadot_lift(cla_h, eta, deps, arm)
    d["Cm_alphadot"] = m.tail_alphadot_moment(cla_h, eta, deps, arm)
    # behind the downwash ε = (dε/dα)(α − α0,W): its lift is zero where α − α0,H = ε
    lifting.append(Lifting(cla_h * eta * (1.0 - deps), (cfg.zero_h - deps * cfg.zero_w) / (1.0 - deps), xac_h))
    for k, v in (("CLa_H", cla_h), ("K_H(B)", ht.k_panels), ("K_B(H)", ht.k_body), ("deps_dalpha", deps)):
        t.parts[k].append(v)
    return Surface(tail, cla_h * eta * (1.0 - deps), m.section_slope_ratio(cfg.tail_slopes[i], mach),
                   cfg.tail_dihedral, cfg.zero_h)


def _roll_damping(cfg: _Layout, i: int, mach: float, kappa_w: float, t: _Tables) -> float:
    """C_lp: 7.1.2.1 (the theoretical wing, by the vortex lattice: app/aerodynamics/vortex.py) with its dihedral
    factor, and 7.4.2.1's horizontal-tail term."""
    wing, tail = cfg.wing, cfg.tail
    clp_wing = roll_damping(wing, mach, kappa_w)
    dihedral_factor = m.roll_damping_dihedral_factor((wing.z - cfg.z_cg) / wing.span, cfg.dihedral)
    t.parts["Clp_wing"].append(clp_wing)
    t.parts["Clp_dihedral_factor"].append(dihedral_factor)
    cl_p = clp_wing * wing.area / cfg.s_ref * (wing.span / cfg.b_ref) ** 2 * dihedral_factor
    if tail is not None:
        cl_p += m.tail_roll_damping(roll_damping(tail, mach, m.section_slope_ratio(cfg.tail_slopes[i], mach)),
                                    tail.area / cfg.s_ref, tail.span / cfg.b_ref)
    return cl_p


def _lateral(cfg: _Layout, i: int, mach: float, wing: Surface, tail: Surface | None, alphas_rad: tuple[float, ...],
             t: _Tables) -> None:
    """The lateral-directional derivatives at each α (app/aerodynamics/lateral.py) into ``t``."""
    fin = Fin(cfg.fin, cfg.fin_slopes[i], cfg.fin_up) if cfg.fin is not None else None
    ventral = Fin(cfg.ventral, cfg.ventral_slopes[i], False) if cfg.ventral is not None else None
    lat = lateral(wing, cfg.body, cfg.k2k1, tail, fin, mach, alphas_rad, cfg.s_ref, cfg.b_ref, cfg.c_ref, cfg.x_cg,
                  cfg.z_cg, ventral)
    for k, v in (("CY_beta", lat.cy_beta), ("Cn_beta", lat.cn_beta), ("Cl_beta", lat.cl_beta),
                 ("Cn_r", lat.cn_r), ("Cl_r", lat.cl_r)):
        if v is not None:
            t.by_alpha[k].append(v)
    for k, x in lat.parts.items():
        t.part(k, x)
    t.lateral_sections = lat.sections


def _drag_due_to_lift_factor(rd: NamelistReader, cfg: _Layout, i: int, mach: float, naca: Mapping[str, str],
                             reynolds_per_m: float | None, t: _Tables) -> float:
    """1/(π A e) of the wing's drag due to lift (4.1.5.2, ``drag.span_efficiency``) on its exposed panels' aspect
    ratio and lift slope, from the section's leading-edge radius ($WGSCHR LERI or the NACA card's), for a wing alone;
    on a body, or without a radius, noted, the vortex lattice's induced drag."""
    e = cfg.wing.exposed()
    leri = rd.raw("WGSCHR", "LERI")
    shape = section_shape(naca["W"]) if "W" in naca else None
    radius = leri if isinstance(leri, float) else (shape.le_radius if shape is not None else None)
    per_metre = reynolds_at(rd, mach, reynolds_per_m)
    if cfg.body is not None:  # DATCOM's wing-body drag polar (its minimum at α = 0 on a cambered wing) is not written
        rd.notes.append("CD: the wing-body's drag due to lift by the vortex lattice's induced drag of the wing along the "
                        "wing-body's C_L (DATCOM's wing-body drag polar is not written)")
        return float(induced_drag_factor(cfg.wing, mach))
    if radius is None or per_metre is None:
        rd.notes.append("CD: the wing's drag due to lift by the vortex lattice's induced drag (no leading-edge radius, "
                        "$WGSCHR LERI or a NACA card, for DATCOM 4.1.5.2's suction parameter)")
        return float(induced_drag_factor(cfg.wing, mach))
    suction = wing_suction(e, mach, per_metre, radius)
    slope = m.lift_curve_slope(e.aspect, mach, cfg.wing_slopes[i], e.tan_sweep(0.5))
    efficiency = span_efficiency(slope, e.aspect, suction)
    t.part("R_suction_W", suction)
    t.part("e_W", efficiency)
    rd.notes.append("CD: the wing's drag due to lift C_L²/(π A e) by DATCOM 4.1.5.2 on the exposed panels, e from the "
                    "leading-edge suction parameter of figure 4.1.5.2-53 and the lift slope, with the wing's C_L along "
                    "α; its twist terms (figures 4.1.5.2-42, -48) are not included")
    return 1.0 / (math.pi * e.aspect * efficiency) * cfg.wing.area / e.area


def _drag(rd: NamelistReader, cfg: _Layout, i: int, mach: float, wb: PanelsOnBody, alphas_rad: tuple[float, ...],
          naca: Mapping[str, str], reynolds_per_m: float | None, t: _Tables,
          along: tuple[tuple[float, ...], np.ndarray] | None = None) -> None:
    """The drag polar: the components' C_D0 (4.1.5.1, 4.2.3.1) and the wing's drag due to lift (4.1.5.2) along its
    C_L (``along``: the wing-body's lift and local slope at each α, else linear), and 7.1.3.3's profile-drag term of
    the wing's C_nr with the wing's own C_D0."""
    wing, s_ref = cfg.wing, cfg.s_ref
    t.part("alpha_zero_W", cfg.zero_w)
    surfaces = [("WGSCHR", "W", wing, False)] + ([("HTSCHR", "H", cfg.tail, False)] if cfg.tail is not None else []) \
        + ([("VTSCHR", "V", cfg.fin, True)] if cfg.fin is not None else []) \
        + ([("VFSCHR", "F", cfg.ventral, True)] if cfg.ventral is not None else [])
    cd0 = zero_lift_drag(rd, mach, cfg.body, surfaces, naca, s_ref, reynolds_per_m)
    if cd0 is None:
        return
    if along is None:
        cl_own = wb.lift * (np.array(alphas_rad) - cfg.zero_w) * s_ref / wing.area
        slope_own = np.full(len(alphas_rad), wb.lift * s_ref / wing.area)
    else:
        cl_own, slope_own = np.asarray(along[0]) * s_ref / wing.area, along[1] * s_ref / wing.area
    k_i = _drag_due_to_lift_factor(rd, cfg, i, mach, naca, reynolds_per_m, t)
    t.drag["CD"].append(tuple(float(x) for x in cd0[0] + k_i * cl_own ** 2 * wing.area / s_ref))
    t.drag["CD_alpha"].append(tuple(float(x) for x in 2.0 * k_i * cl_own * slope_own * wing.area / s_ref))
    for k, v in (*cd0[1].items(), ("CD0", cd0[0]), ("CDi/CL2_wing", k_i)):
        t.part(k, v)
    if cfg.fin is not None:  # 7.1.3.3's profile-drag term of the wing's C_nr, with the wing's own C_D0
        profile = m.wing_profile_yaw_damping(wing.taper, cd0[1]["CD0_W"] * s_ref / wing.area) \
            * wing.area * wing.span ** 2 / (s_ref * cfg.b_ref ** 2)
        t.part("dCnr_wing_profile", profile)
        t.by_alpha["Cn_r"][-1] = tuple(x + profile for x in t.by_alpha["Cn_r"][-1])


def _wing_lift_along_alpha(rd: NamelistReader, cfg: _Layout, i: int, mach: float, wb: PanelsOnBody,
                           alphas_rad: tuple[float, ...], naca: Mapping[str, str], t: _Tables) -> \
        tuple[tuple[float, ...], np.ndarray] | None:
    """The wing-body's lift at each α of the linear range and its local slope dC_L/dα there [1/rad], the exposed
    panels' lift along 4.1.3.3/4.1.3.4 (``wing_lift``) over the whole α schedule, times K_W(B) + K_B(W), with the
    nose's linear lift from α = 0 (4.2.1.1); None, noted, where the section's Δy or c_lmax is not known."""
    e = cfg.wing.exposed()
    clmax = rd.array("WGSCHR", "CLMAX")
    deltay = rd.raw("WGSCHR", "DELTAY")
    section = panel_section(deltay if isinstance(deltay, float) else None,
                            clmax[min(i, len(clmax) - 1)] if clmax else None, naca.get("W"),
                            chord_reynolds(rd, (mach,), cfg.wing)[0])
    if section is None:
        rd.notes.append("CL linear in α: the wing section's leading-edge sharpness and maximum lift ($WGSCHR DELTAY "
                        "and CLMAX, or a NACA card read) are not known, so DATCOM 4.1.3.3/4.1.3.4 are not applied")
        return None
    slope_e = m.lift_curve_slope(e.aspect, mach, cfg.wing_slopes[i], e.tan_sweep(0.5))
    arcl = rd.raw("WGPLNF", "ARCL")
    stall = wing_stall(e.aspect, e.taper, e.tan_sweep(0.0), mach, section.delta_y, section.clmax, slope_e,
                       cfg.zero_w, min(max(arcl, 3.0), 4.0) if isinstance(arcl, float) else ARCL_DEFAULT)
    for k, v in (("CLmax_W_exposed", stall.cl_max * e.area / cfg.s_ref),
                 ("alpha_CLmax_W", stall.alpha_span + cfg.zero_w), ("delta_y_W", section.delta_y),
                 ("clmax_section_W", section.clmax)):
        t.part(k, v)
    schedule = np.asarray(t.schedule)
    k_sum = wb.k_panels + wb.k_body
    curve = k_sum * wing_lift(stall, slope_e, cfg.zero_w, schedule) * e.area / cfg.s_ref \
        + (wb.lift - k_sum * wb.exposed) * schedule  # the nose lifts from α = 0 (4.2.1.1)
    at = [int(np.argmin(np.abs(schedule - a))) for a in alphas_rad]
    rd.notes.append("CL along α: the exposed wing panels' lift by DATCOM 4.1.3.3 up to the maximum of 4.1.3.4 "
                    f"({section.source}; Δy {section.delta_y:.2f} % chord), times K_W(B) + K_B(W) with the nose's "
                    "linear lift; CL_alpha and Cm_alpha the local slope of that curve over the α schedule as DATCOM "
                    "prints them (charts read linearly, held at their ends)"
                    + ("" if stall.high_aspect else "; the wing is of low aspect ratio for 4.1.3.4: its lift kept "
                       "linear (DATCOM's low-aspect-ratio maximum lift is not written)"))
    if stall.high_aspect and float(np.max(schedule)) >= stall.alpha_span + cfg.zero_w:
        rd.notes.append("CL above the wing's α_CLmax by 4.1.3.3's formula carried on: DATCOM's post-stall branch is "
                        "not written")
    return tuple(float(curve[j]) for j in at), local_slope(schedule, curve, wb.lift)[at]


def _at_mach(rd: NamelistReader, cfg: _Layout, i: int, mach: float, alphas_rad: tuple[float, ...],
             naca: Mapping[str, str], reynolds_per_m: float | None, t: _Tables) -> None:
    """Every derivative at one Mach, component by component as DATCOM builds it up: the wing-body, the
    horizontal tail, roll damping, C_L and C_m, the lateral derivatives, the drag."""
    wb = _wing_body(cfg, mach, cfg.wing_slopes[i])
    d = _wing_body_pitch(cfg, wb, t)
    along = _wing_lift_along_alpha(rd, cfg, i, mach, wb, alphas_rad, naca, t)
    lifting = [Lifting(wb.lift, cfg.zero_w, wb.x_ac, along[0] if along is not None else None)]
    tail_lateral = _tail_pitch(cfg, cfg.tail, i, mach, d, lifting, t) if cfg.tail is not None else None
    if along is not None:  # the wing-body's local slope in place of its linear one, the tail's terms kept
        extra = along[1] - wb.lift
        t.by_alpha.setdefault("CL_alpha", []).append(tuple(float(x) for x in d["CL_alpha"] + extra))
        t.by_alpha.setdefault("Cm_alpha", []).append(
            tuple(float(x) for x in d["Cm_alpha"] - extra * (wb.x_ac - cfg.x_cg) / cfg.c_ref))
    kappa_w = m.section_slope_ratio(cfg.wing_slopes[i], mach)
    d["Cl_p"] = _roll_damping(cfg, i, mach, kappa_w, t)
    for k, coefficient in zip(("CL", "Cm"), lift_and_moment(alphas_rad, lifting, cfg.cm0, cfg.x_cg, cfg.c_ref),
                              strict=True):
        t.coefficients[k].append(coefficient)
    for k in DERIVATIVES:
        t.values[k].append(d[k])
    wing = Surface(cfg.wing, wb.lift, kappa_w, cfg.dihedral, cfg.zero_w, cfg.at_zero_w.twist)
    _lateral(cfg, i, mach, wing, tail_lateral, alphas_rad, t)
    _drag(rd, cfg, i, mach, wb, alphas_rad, naca, reynolds_per_m, t, along)


def _longitudinal_sections(rd: NamelistReader, cfg: _Layout, t: _Tables) -> tuple[str, dict[str, tuple[str, ...]]]:
    """The configuration's name as DATCOM prints it and the sections of the longitudinal derivatives; what the
    configuration lacks is left out, and noted."""
    sections = {"CL_alpha": ("4.1.3.2", "4.3.1.2", "4.2.1.1"), "Cm_alpha": ("4.1.3.2", "4.3.1.2", "4.2.1.1"),
                "CL_q": ("7.1.1.1", "7.3.1.1"), "Cl_p": ("7.1.2.1",)}
    config = ("WING-BODY" if cfg.body is not None else "WING") + ("-VERTICAL TAIL" if cfg.fin is not None else "")
    if cfg.tail is None:
        for d in ("Cm_q", "CL_alphadot", "Cm_alphadot"):
            del t.values[d]
        rd.notes.append("no horizontal tail: Cm_q, CL_alphadot and Cm_alphadot are not estimated (the wing's own "
                        "terms, DATCOM 7.1.1.3 and 7.1.1.4, are not implemented)")
    else:  # the tail's methods after the wing-body's
        for name, more in (("CL_alpha", ("4.4.1", "4.5.1.1")), ("Cm_alpha", ("4.4.1", "4.5.2.1")), ("CL_q", ("7.4.1.1",)),
                           ("Cm_q", ("7.4.1.3",)), ("CL_alphadot", ("4.4.1", "7.4.1.4")),
                           ("Cm_alphadot", ("4.4.1", "7.4.1.4")), ("Cl_p", ("7.4.2.1",))):
            sections[name] = sections.get(name, ()) + more
        rd.notes.append("Cm_q: the horizontal tail's term (DATCOM 7.4.1.3) only; the wing-body's own pitch damping "
                        "(7.3.1.3) is not included")
        config += "-HORIZONTAL TAIL"
    config += "-VENTRAL FIN" if cfg.ventral is not None else ""
    # The aerodynamic centre is estimated to within a few per cent of the chord (docs/estimation.md, "Accuracy"):
    # with the moment centre nearer than that, not even the sign of Cm_alpha is known, and none is given, and the
    # moment coefficient goes with it.
    margins = [-cma / cla for cma, cla in zip(t.values["Cm_alpha"], t.values["CL_alpha"], strict=True)]
    t.by_alpha.update(t.coefficients)
    sections["CL"] = sections["CL_alpha"]
    sections["Cm"] = sections["Cm_alpha"] + ("4.1.4.1",)
    rd.notes.append("CL and Cm: each surface's lift from its zero lift (its section's and its incidence; the wing-body's "
                    "along DATCOM 4.1.3.3 where noted, else linear; the tail's linear behind the downwash, zero at the "
                    "wing's zero lift), Cm about the moment centre with the surfaces' "
                    "zero-lift moments (DATCOM 4.1.4.1 without its twist and Mach terms); the vertical offsets of the "
                    "lifts and the drag's moment are not included")
    if any(abs(h) < AC_UNCERTAINTY for h in margins):
        del t.values["Cm_alpha"]
        del t.by_alpha["Cm"]
        t.by_alpha.pop("Cm_alpha", None)
        rd.notes.append(f"Cm_alpha and Cm not given: the moment centre is within {AC_UNCERTAINTY:.0%} of the chord of the "
                        f"estimated neutral point (static margin {min(margins, key=abs):+.3f} c̄), inside the "
                        "accuracy of the aerodynamic-centre estimate")
    rd.notes.append("Cl_p: the wing's lifting-surface roll damping by a vortex lattice (the theory DATCOM 7.1.2.1's "
                    "chart plots), its dihedral factor and the horizontal tail's term; the vertical tail's term of "
                    "7.4.2.1 and the drag term are not included")
    return config, sections


def _lateral_sections(rd: NamelistReader, cfg: _Layout, t: _Tables, sections: dict[str, tuple[str, ...]]) -> None:
    """The sections of the lateral derivatives; what the configuration lacks is left out, and noted."""
    fin = cfg.fin
    for name in LATERAL:
        sections[name] = t.lateral_sections
    sections["Cn_r"] = ("5.3.1.1", "5.4.1.1", "7.1.3.3", "7.4.3.3")
    sections["Cl_r"] = ("7.1.3.2",) + (("5.3.1.1", "5.4.1.1", "7.4.3.2") if fin is not None else ())
    rd.notes.append("Cl_r: the wing's term (DATCOM 7.1.3.2: its zero-Mach chart of C_lr/C_L by the vortex lattice, "
                    "its Mach correction and dihedral term)" + (" and the vertical tail's (7.4.3.2)" if fin is not None
                                                                 else ""))
    if fin is None:
        del t.by_alpha["Cn_r"]
        rd.notes.append("no vertical tail: Cn_r is not estimated (the wing's 7.1.3.3 drag terms alone, without the "
                        "fin's 7.4.3.3 term, would leave out most of it)")
    else:
        rd.notes.append("Cn_r: the vertical tail's term (DATCOM 7.4.3.3), the wing's induced-drag term (7.1.3.3's "
                        "C_nr/C_L², by the vortex lattice) and, where CD is estimated, its profile-drag term (7.1.3.3's "
                        "C_nr/C_D0, by strips); the body's is not included")
    if cfg.body is None and fin is None:
        del t.by_alpha["CY_beta"]
        rd.notes.append("wing alone: CY_beta is not estimated (the wing's side force at lift is not implemented)")
    rd.notes.extend(lateral_notes(fin is not None, cfg.body is not None,
                                  junction(fin, cfg.tail, cfg.fin_up)[2] if fin is not None else "none"))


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
    machs, linear = _conditions(rd, machs, alphas_deg)
    if not rd.has("WGPLNF"):
        return estimate_body_tail(rd, machs, linear, naca)  # a body alone or with its tails
    cfg = _layout(rd, machs, naca)
    alphas_rad = tuple(math.radians(a) for a in linear)
    schedule = alphas_deg if alphas_deg is not None else rd.array("FLTCON", "ALSCHD") or linear
    t = _Tables(schedule=tuple(math.radians(a) for a in sorted(set(schedule) | set(linear))))
    for i, mach in enumerate(machs):
        _at_mach(rd, cfg, i, mach, alphas_rad, naca, reynolds_per_m[i] if reynolds_per_m else None, t)
    config, sections = _longitudinal_sections(rd, cfg, t)
    _lateral_sections(rd, cfg, t, sections)
    if len(t.drag["CD"]) == len(machs):
        t.by_alpha.update(t.drag)
        sections.update({"CD": ("4.1.5.1", "4.1.5.2", "4.2.3.1"), "CD_alpha": ("4.1.5.2",)})
        rd.notes.extend(DRAG_NOTES)
    return assemble(rd, config, machs, linear, t.values, t.by_alpha, sections, t.parts, cfg.s_ref, cfg.b_ref,
                    cfg.c_ref, (cfg.x_cg, cfg.z_cg))
