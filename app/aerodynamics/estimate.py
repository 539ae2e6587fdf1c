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
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from typing import NamedTuple

import numpy as np

from app.aerodynamics import methods as m
from app.aerodynamics.aerodynamic_centre import panels_centre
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
from app.aerodynamics.canard import canard_vortex
from app.aerodynamics.charts import chart
from app.aerodynamics.downwash import Downwash, downwash
from app.aerodynamics.drag import (
    DRAG_NOTES,
    chord_reynolds,
    reynolds_at,
    span_efficiency,
    wing_suction,
    zero_lift_drag,
)
from app.aerodynamics.lateral import Fin, Surface, body_slender, lateral, lateral_notes
from app.aerodynamics.pitch import (
    TailTerms,
    body_pitch,
    tail_terms,
    wake_geometry,
    wing_body_moment,
    wing_lift_table,
)
from app.aerodynamics.planform import Body, Panel
from app.aerodynamics.reader import (
    NamelistReader,
    Namelists,
    Refused,
    section_centres,
    section_slopes,
    surface_arcl,
    ventral_fin,
)
from app.aerodynamics.result import Estimate
from app.aerodynamics.rotary import (
    ROTARY_NOTES,
    FinArm,
    WingGeometry,
    WingPolar,
    fin_rotary,
    wing_rotary,
    zero_lift_roll_damping,
)
from app.aerodynamics.sections import section_shape
from app.aerodynamics.tail_lattice import junction
from app.aerodynamics.vortex import induced_drag_factor
from app.aerodynamics.wing_lift import ARCL_DEFAULT, local_slope, panel_section, wing_lift, wing_stall
from app.aerodynamics.wing_moment import nonlinear_range, pressure_shift

MAX_MACH = 0.6  # below every critical Mach of the sections these methods are used on; above it: refused
LINEAR_ALPHA_DEG = 8.0  # values are given at the scheduled α within ±this (the linear range)
AC_UNCERTAINTY = 0.04  # [c̄] the neutral point against DATCOM: 90th percentile 0.041 (wing-body-tail), 0.013 (wing-body)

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

DOWNWASH_NOTE = ("downwash and q_H/q at the horizontal tail at each α: DATCOM 4.4.1's rolled-up vortex and wake "
                 "(app/aerodynamics/downwash.py) over the case's α schedule, from the exposed wing's C_L taken linear in "
                 "α (4.1.3.3's nonlinear lift not used) and its effective aspect ratio A (4.4.1-66 without the stall "
                 "angle), l2 without the surfaces' incidence rotations")
DOWNWASH_ALONG_NOTE = ("downwash and q_H/q at the horizontal tail at each α: DATCOM 4.4.1's rolled-up vortex and "
                       "wake (app/aerodynamics/downwash.py) over the case's α schedule, from the exposed wing's C_L "
                       "along 4.1.3.3 and its effective aspect ratio at α_CLmax's fraction (4.4.1-66), l2 without "
                       "the surfaces' incidence rotations")
DERIVATIVES = ("CL_alpha", "Cm_alpha", "CL_q", "Cm_q", "CL_alphadot", "Cm_alphadot")
LATERAL = ("CY_beta", "Cn_beta", "Cl_beta")  # varying with α (app/aerodynamics/lateral.py)
ROTARY = ("Cl_p", "CY_p", "Cn_p", "Cn_r", "Cl_r")  # varying with α (app/aerodynamics/rotary.py)


def _refuse_unmodelled(rd: NamelistReader) -> None:
    for namelist, what in UNMODELLED.items():
        if rd.has(namelist):
            raise Refused(namelist, rd.first(namelist), f"{what}: not among the implemented methods")
    if rd.raw("FLTCON", "HYPERS") is True:
        raise Refused("FLTCON", "HYPERS", "hypersonic methods are not implemented")
    for namelist in ("WGPLNF", "HTPLNF"):
        if rd.raw(namelist, "TYPE") == 2.0:
            # the double-delta planform's geometry is DATCOM's (example 2's C_Lα at -6° to 0.3 %), but on the 24
            # generated wing and wing-body decks with one (tests/aerodynamics/data/datcom-runs) C_Lα missed Digital
            # DATCOM's by +50 to +180 % at α = 0: refused rather than answered wrong
            raise Refused(namelist, "TYPE", "a double-delta planform (TYPE=2): its estimate misses Digital DATCOM's "
                          "C_Lα by 50-180 % on generated decks, so it is not given",
                          "TYPE=3.0 with the same cards (the cranked-planform methods on the same outline, an "
                          "approximation for a double delta)")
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
                                                      f"{MAX_MACH:g} (subcritical) is implemented",
                          f"MACH({i + 1}) at most {MAX_MACH:g}, the highest Mach accepted" if mach > MAX_MACH else None)
    alphas = alphas_deg if alphas_deg is not None else rd.array("FLTCON", "ALSCHD")
    if not alphas:
        raise Refused("FLTCON", "ALSCHD", "no angle of attack given")
    linear = tuple(a for a in alphas if abs(a) <= LINEAR_ALPHA_DEG)
    if not linear:
        raise Refused("FLTCON", "ALSCHD", f"no angle of attack within the linear range (±{LINEAR_ALPHA_DEG:g}°)",
                      f"an ALSCHD angle between −{LINEAR_ALPHA_DEG:g}° and {LINEAR_ALPHA_DEG:g}°")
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
    schedule: tuple[float, ...] = ()  # [deg] every α of the case (the downwash's table, 4.4.1)
    delta_y: float | None = None  # [% chord] the wing section's Δy ($WGSCHR DELTAY), for 4.4.1-68A
    body_length: float = 0.0  # [m] DATCOM's l_B: $BODY BLN + BLA, or the last station's x
    canard: bool = False  # DATCOM's canard configuration: $WGPLNF the canard, $HTPLNF the main wing behind it
    incidences: tuple[float, float] = (0.0, 0.0)  # [rad] ALIW, ALIH (the canard's vortex geometry)
    centres: tuple[tuple[float | None, ...], ...] = ((), ())  # the wing's and tail's section x_ac/c per Mach (4.1.4.2)
    arcl: tuple[float, float] = (3.5, 3.5)  # the wing's and tail's ARCL (4.1.4.2's classification)

    @property
    def zero_w(self) -> float:
        return self.at_zero_w.alpha


def _surfaces(rd: NamelistReader) -> tuple[Panel, Body | None, Panel | None, Panel | None, Panel | None]:
    """The wing, body, horizontal and vertical tails and ventral fin (of a canard configuration, DATCOM's: the canard
    the wing, the main wing the horizontal tail, app/aerodynamics/canard.py); a horizontal surface ahead of the wing
    and smaller than it is refused, naming why."""
    wing = rd.panel("WGPLNF", "XW", "ZW")
    body = rd.body()
    tail = rd.panel("HTPLNF", "XH", "ZH") if rd.has("HTPLNF") else None
    fin = rd.panel("VTPLNF", "XV", "ZV") if rd.has("VTPLNF") else None
    ventral = ventral_fin(rd, fin is not None)
    if tail is not None and tail.x_quarter_mac() < wing.x_quarter_mac():
        raise Refused("SYNTHS", "XH", "the horizontal surface is ahead of the wing: a canard is given as DATCOM's "
                                      "convention has it, the canard as $WGPLNF and the main wing behind it $HTPLNF")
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
    eta = 1.0  # the zero-lift moment's; q_H/q at each α: app/aerodynamics/downwash.py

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
    # the surfaces' zero-lift moments about their quarter-MAC (4.1.4.1), the exposed panels' referred to S and c̄
    cm0 = at_zero_w.moment * wing.exposed().area * wing.exposed().mac / (s_ref * c_ref)
    if tail is not None and at_zero_h is not None:
        cm0 += eta * at_zero_h.moment * tail.exposed().area * tail.exposed().mac / (s_ref * c_ref)
    k2k1 = apparent_mass(rd, body) if body is not None else 0.0
    if body is not None:
        rd.notes.append("wing-body moment: the panels' lift at their aerodynamic centre (4.1.4.2), the lift carried "
                        "over onto the body at its centre (4.3.2.2), the body alone's moment (4.2.2.1), as DATCOM's "
                        "WBCM sums them")
    delta_y = rd.raw("WGSCHR", "DELTAY")
    body_length = 0.0 if body is None else body.length
    if body is not None and isinstance(rd.raw("BODY", "BLN"), float) and isinstance(rd.raw("BODY", "BLA"), float):
        body_length = rd.number("BODY", "BLN", length=True) + rd.number("BODY", "BLA", length=True)
    canard = tail is not None and tail.area > wing.area  # the larger surface behind: the main wing (DATCOM's canard)
    if canard:
        rd.notes.append("a canard configuration ($HTPLNF larger than $WGPLNF, behind it): the main wing's lift with the "
                        "canard vortices' interference of DATCOM 4.4.1's canard method (at α = 0) in place of a "
                        "downwash, as its effective dε/dα in the tail methods (4.5.1.1, 4.5.2.1, 7.4.1.x); the main "
                        "wing's C_lp in full (b_W/b_H < 1.5)" + ("" if wing.tip_chord == 0.0 else
                        "; DATCOM gives a canard of non-zero taper no α̇ term of the main wing, the estimate 7.4.1.4's"))
    return _Layout(wing, body, tail, fin, ventral, s_ref, c_ref, b_ref, x_cg, z_cg, dihedral, tail_dihedral, eta,
                   wing_slopes, tail_slopes, fin_slopes, ventral_slopes, rd.raw("SYNTHS", "VERTUP") is not False,
                   at_zero_w, 0.0 if at_zero_h is None else at_zero_h.alpha, cm0, k2k1,
                   delta_y=delta_y if isinstance(delta_y, float) else None, body_length=body_length, canard=canard,
                   incidences=(math.radians(rd.number("SYNTHS", "ALIW", 0.0, why="DATCOM's default")),
                               math.radians(rd.number("SYNTHS", "ALIH", 0.0, why="DATCOM's default")))
                   if canard else (0.0, 0.0),
                   centres=(section_centres(rd, "WGSCHR", machs, "W", naca, chord_reynolds(rd, machs, wing)),
                            () if tail is None else section_centres(rd, "HTSCHR", machs, "H", naca,
                                                                    chord_reynolds(rd, machs, tail))),
                   arcl=(surface_arcl(rd, "WGPLNF"), surface_arcl(rd, "HTPLNF")))


@dataclass
class _Tables:
    """What the build-up gathers Mach by Mach: derivatives constant in α, those varying with it, the drag polar,
    C_L and C_m, and the intermediate quantities (``parts``)."""

    values: dict[str, list[float]] = field(default_factory=lambda: {d: [] for d in DERIVATIVES})
    by_alpha: dict[str, list[tuple[float, ...]]] = field(default_factory=lambda: {d: [] for d in LATERAL + ROTARY})
    drag: dict[str, list[tuple[float, ...]]] = field(default_factory=lambda: {"CD": [], "CD_alpha": []})
    coefficients: dict[str, list[tuple[float, ...]]] = field(default_factory=lambda: {"CL": [], "Cm": []})
    lateral_sections: tuple[str, ...] = ()
    schedule: tuple[float, ...] = ()  # [rad] the whole α schedule, the linear range's α among it (wing_lift)
    linear: tuple[float, ...] = ()  # [deg] the α the answer is given at
    parts: dict[str, list[float]] = field(default_factory=lambda: {k: [] for k in (
        "CLa_WB", "xac_WB", "K_W(B)", "K_B(W)", "CLa_H", "K_H(B)", "K_B(H)", "deps_dalpha", "CLa_W_exposed",
    )})

    per_alpha: dict[str, tuple[float, ...]] = field(default_factory=dict)  # this Mach's terms varying with α

    def part(self, name: str, value: float) -> None:
        self.parts.setdefault(name, []).append(value)


def _wing_body(cfg: _Layout, mach: float, slope: float, i: int = 0) -> PanelsOnBody:
    """The wing's panels on the body with the nose ahead of them (4.2.1.1)."""
    panels = panels_on_body(cfg.wing, slope, mach, cfg.s_ref, cfg.body is not None, cfg.centres[0][i], cfg.arcl[0])
    if cfg.body is None:
        return panels
    x_nose_end = cfg.wing.exposed().x_apex
    area_end = cfg.body.area_at(x_nose_end)
    nose = m.nose_lift_slope(cfg.k2k1, area_end, cfg.s_ref)
    x_nose = x_nose_end - cfg.body.volume_to(x_nose_end) / area_end if area_end > 0 else x_nose_end
    total = panels.lift + nose
    return panels._replace(lift=total, x_ac=(panels.lift * panels.x_ac + nose * x_nose) / total)


def _wing_body_pitch(cfg: _Layout, i: int, mach: float, wb: PanelsOnBody, t: _Tables) -> dict[str, float]:
    """The wing-body's C_Lα, C_mα (4.3.1.2, 4.2.1.1), C_Lq and C_mq (7.3.1.1, 7.3.1.3) at one Mach: the exposed
    panels' C_Lq (7.1.1.1) and C_mq (7.1.2.2's equation, ``methods.wing_pitch_damping``) about the moment centre
    on their own area and chord, times K_W(B) + K_B(W) and referred to S and c̄, plus the body's (7.2.1.1,
    7.2.1.2: ``pitch.body_pitch``), as DATCOM's DNPAWB adds them (datcom.f lines 7726-7727)."""
    for k, v in (("CLa_W_exposed", wb.exposed), ("CLa_WB", wb.lift), ("xac_WB", wb.x_ac), ("K_W(B)", wb.k_panels),
                 ("K_B(W)", wb.k_body)):
        t.parts[k].append(v)
    e = cfg.wing.exposed()
    x_bar = (e.x_quarter_mac() - cfg.x_cg) / e.mac
    k_sum = wb.k_panels + wb.k_body
    cl_q = k_sum * m.wing_pitch_rate_lift(wb.exposed, x_bar) * e.mac / cfg.c_ref
    cm_q_w = m.wing_pitch_damping(cfg.wing_slopes[i] * m.prandtl_glauert_beta(mach), e.aspect,
                                  math.atan(e.tan_sweep(0.25)), x_bar, mach) * e.area / cfg.s_ref * (e.mac / cfg.c_ref) ** 2
    t.part("Cmq_W_exposed", cm_q_w)
    cm_q = k_sum * cm_q_w
    if cfg.body is not None:
        cl_q_b, cm_q_b = body_pitch(cfg.body, cfg.body_length, cfg.k2k1, cfg.s_ref, cfg.c_ref, cfg.x_cg)[:2]
        t.part("CLq_body", cl_q_b)
        t.part("Cmq_body", cm_q_b)
        cl_q += cl_q_b
        cm_q += cm_q_b
    cm_body = body_slender(cfg.body, cfg.k2k1, cfg.s_ref, cfg.c_ref, cfg.x_cg)[1] if cfg.body is not None else 0.0
    if cfg.body is not None:  # the body alone's moment in place of its nose lift's (WBCM, datcom.f line 47689)
        t.part("Cma_body", cm_body)
    cm_alpha = cm_body - (k_sum * wb.exposed) * (wb.x_panels - cfg.x_cg) / cfg.c_ref
    return {"CL_alpha": wb.lift, "Cm_alpha": cm_alpha, "CL_q": cl_q, "Cm_q": cm_q,
            "CL_alphadot": 0.0, "Cm_alphadot": 0.0}


def _constant_downwash(schedule: tuple[float, ...], gradient: float, zero_w: float, q_ratio: float) -> Downwash:
    """A downwash of constant dε/dα = ``gradient`` from the wing's zero lift ``zero_w`` [rad], at ``q_ratio``, over
    ``schedule`` [deg] (the canard's vortices, taken at α = 0: app/aerodynamics/canard.py)."""
    eps = tuple(gradient * (a - math.degrees(zero_w)) for a in schedule)
    n = len(schedule)
    return Downwash(tuple(schedule), eps, (gradient,) * n, (q_ratio,) * n, (0.0,) * n, (0.0,) * n, (0.0,) * n)


def _tail_pitch(cfg: _Layout, tail: Panel, i: int, mach: float, wb: PanelsOnBody, d: dict[str, float],
                alphas_rad: tuple[float, ...], cd0_w: float | None, t: _Tables,
                along: _Along | None = None) -> tuple[Surface, TailTerms, TailTerms]:
    """The horizontal tail behind the wing's downwash and wake (4.4.1 at each α, app/aerodynamics/downwash.py), or
    for a canard configuration the main wing behind the canard's vortices (4.4.1's canard method,
    app/aerodynamics/canard.py), added to the wing-body's ``d`` (its terms then at each α, ``_Tables.per_alpha``):
    4.5.1.1, 4.5.2.1, 7.4.1.1-7.4.1.4 (app/aerodynamics/pitch.py); the tail as the lateral methods take it."""
    ht = panels_on_body(tail, cfg.tail_slopes[i], mach, cfg.s_ref, cfg.body is not None, cfg.centres[1][i], cfg.arcl[1])
    cla_h = ht.lift
    # the tail's arm: its panels' aerodynamic centre alone, as WBTAIL's BD(63) and DATCOM's 7.4.1.x take it
    arm = (panels_centre(tail, mach, cfg.tail_slopes[i], cfg.centres[1][i], cfg.arcl[1]) - cfg.x_cg) / cfg.c_ref
    if cfg.canard:  # the canard's vortices on the main wing, at α = 0, as its effective dε/dα
        vortex = canard_vortex(cfg.wing, tail, mach, wb.exposed, wb.k_panels, ht.exposed, ht.k_panels + ht.k_body,
                               cfg.eta, cfg.s_ref, *cfg.incidences)
        t.part("canard_vortex_i", vortex.interference)
        t.part("canard_dCLa", vortex.lift_increment)
        flow = _constant_downwash(cfg.schedule, vortex.downwash, cfg.zero_w, cfg.eta)
    else:  # the exposed wing's C_L over the case's schedule: along 4.1.3.3 where known, else linear in α
        wake_wing, place = wake_geometry(cfg.wing, tail, cfg.dihedral, wb.k_panels, cfg.delta_y)
        wing_cl = along.exposed if along is not None else wing_lift_table(cfg.schedule, wb.exposed, cfg.zero_w)
        flow = downwash(wake_wing, place, cfg.s_ref, cfg.schedule, wing_cl, math.degrees(cfg.zero_w),
                        along.stall_deg if along is not None else None, cd0_w)
    terms = tail_terms(flow, tuple(math.degrees(a) for a in alphas_rad), cla_h, arm, cfg.zero_h,
                       None if cfg.canard else (tail.z - cfg.z_cg) / cfg.c_ref)  # its height: WBTAIL's BD(64)
    for k, tail_term in (("CL_alpha", terms.cl_alpha), ("Cm_alpha", terms.cm_alpha), ("CL_q", terms.cl_q),
                         ("Cm_q", terms.cm_q), ("CL_alphadot", terms.cl_alphadot), ("Cm_alphadot", terms.cm_alphadot)):
        t.per_alpha[k] = tuple(d[k] + x for x in tail_term)
    if cfg.canard:  # the vortex increment once, not doubled (DNPWBT, datcom.f lines 7880-7895)
        dcla = t.parts["canard_dCLa"][-1]
        t.per_alpha["CL_q"] = tuple(x + dcla * arm for x in t.per_alpha["CL_q"])
        t.per_alpha["Cm_q"] = tuple(x - dcla * arm ** 2 for x in t.per_alpha["Cm_q"])
    for k, v in (("CLa_H", cla_h), ("K_H(B)", ht.k_panels), ("K_B(H)", ht.k_body),
                 ("deps_dalpha", sum(terms.gradient) / len(terms.gradient))):
        t.parts[k].append(v)
    mean = sum(terms.cl_alpha) / len(terms.cl_alpha)
    full = tail_terms(flow, cfg.schedule, cla_h, arm, cfg.zero_h, None if cfg.canard else (tail.z - cfg.z_cg) / cfg.c_ref)
    return (Surface(tail, mean, m.section_slope_ratio(cfg.tail_slopes[i], mach), cfg.tail_dihedral, cfg.zero_h), terms,
            full)


def _tail_roll_damping(cfg: _Layout, i: int, mach: float) -> float:
    """7.4.2.1's horizontal-tail term of C_lp (the tail's own at zero lift from 7.1.2.1's chart, as the wing's)."""
    tail = cfg.tail
    if tail is None:
        return 0.0
    # 7.4.2.1's ½ only where b_W/b_H >= 1.5 (datcom.f line 12368): a canard's main wing in full
    return m.tail_roll_damping(zero_lift_roll_damping(tail, mach, m.section_slope_ratio(cfg.tail_slopes[i], mach)),
                               tail.area / cfg.s_ref, tail.span / cfg.b_ref) \
        * (1.0 if cfg.wing.span >= 1.5 * tail.span else 2.0)


def _rotary(cfg: _Layout, i: int, mach: float, kappa_w: float, wb: PanelsOnBody, alphas_rad: tuple[float, ...],
            drag: tuple[float, float] | None, lat_parts: dict[str, float], t: _Tables,
            along: _Along | None = None) -> None:
    """C_lp, C_Yp, C_np, C_nr, C_lr at each α (app/aerodynamics/rotary.py): the wing's along its C_L and C_D (the
    exposed panels' lift, along 4.1.3.3 where ``along`` knows it, else 4.1.3.2's straight line from the wing's zero
    lift, on the theoretical wing's area, as DATCOM's wing arrays hold it in a wing-body: example 5's DUMP
    DYN(45); its C_D0 and induced drag from ``drag``, (C_D0, C_Di/C_L²) on its own area), the horizontal tail's
    C_lp, the vertical panels' terms."""
    wing = cfg.wing
    lift = wb.exposed * cfg.s_ref / wing.area
    # the polar at each α and ½° either side of it, so that its slopes along α are there for any schedule (one α
    # included); the derivatives are then taken at the α asked for
    half = math.radians(0.5)
    alpha = np.array(sorted({a + d for a in alphas_rad for d in (-half, 0.0, half)}))
    at = [int(np.argmin(np.abs(alpha - a))) for a in alphas_rad]
    cl = lift * (alpha - cfg.zero_w) if along is None else along.curve(alpha) * cfg.s_ref / wing.area
    cd0, k_i = drag if drag is not None else (None, induced_drag_factor(wing, mach))
    cd = (cd0 or 0.0) + k_i * cl ** 2
    polar = WingPolar(tuple(float(a) for a in alpha), tuple(cl), tuple(cd), cfg.zero_w, cd0)
    e = wing.exposed()
    # x̄: the moment centre ahead of the wing's aerodynamic centre (its quarter-MAC), in the exposed panels' MAC
    geometry = WingGeometry(wing, (wing.x_quarter_mac() - cfg.x_cg) / e.mac, wing.z - cfg.z_cg, cfg.dihedral,
                            math.degrees(cfg.at_zero_w.twist))
    r = wing_rotary(geometry, polar, zero_lift_roll_damping(wing, mach, kappa_w), mach, cfg.s_ref, cfg.b_ref)
    fins = tuple(FinArm(lat_parts[f"CYb_{tag}"], lat_parts[f"l_{tag}"], lat_parts[f"z_{tag}"])
                 for tag in ("V", "VF") if f"CYb_{tag}" in lat_parts)
    f = fin_rotary(fins, alphas_rad, cfg.b_ref)
    tail = _tail_roll_damping(cfg, i, mach)
    values = {"Cl_p": np.array(r.cl_p)[at] + tail + f["Cl_p"], "CY_p": np.array(r.cy_p)[at] + f["CY_p"],
              "Cn_p": np.array(r.cn_p)[at] + f["Cn_p"], "Cl_r": np.array(r.cl_r)[at] + f["Cl_r"],
              "Cn_r": np.array(r.cn_r)[at] + f["Cn_r"]}
    for k, v in values.items():
        t.by_alpha[k].append(tuple(float(x) for x in v))
    for k, x in r.parts.items():
        t.part(k, x)
    t.part("Clp_tail", tail)


def _lateral(cfg: _Layout, i: int, mach: float, wing: Surface, tail: Surface | None, alphas_rad: tuple[float, ...],
             t: _Tables, reynolds_per_m: float | None = None,
             body_heights: tuple[tuple[float, ...], tuple[float, ...]] | None = None) -> dict[str, float]:
    """The lateral-directional derivatives at each α (app/aerodynamics/lateral.py) into ``t``."""
    fin = Fin(cfg.fin, cfg.fin_slopes[i], cfg.fin_up) if cfg.fin is not None else None
    ventral = Fin(cfg.ventral, cfg.ventral_slopes[i], False) if cfg.ventral is not None else None
    lat = lateral(wing, cfg.body, cfg.k2k1, tail, fin, mach, alphas_rad, cfg.s_ref, cfg.b_ref, cfg.c_ref, cfg.x_cg,
                  cfg.z_cg, ventral, reynolds_per_m, body_heights)
    for k, v in (("CY_beta", lat.cy_beta), ("Cn_beta", lat.cn_beta), ("Cl_beta", lat.cl_beta)):
        t.by_alpha[k].append(v)
    for k, x in lat.parts.items():
        t.part(k, x)
    t.lateral_sections = lat.sections
    return lat.parts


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
          along: _Along | None = None) -> tuple[float, float] | None:
    """The drag polar: the components' C_D0 (4.1.5.1, 4.2.3.1) and the wing's drag due to lift (4.1.5.2) along its
    C_L (``along``: the wing-body's lift and local slope at each α, else linear); the wing's own (C_D0, C_Di/C_L²)
    on its area, for the rotary derivatives (None without a drag estimate)."""
    wing, s_ref = cfg.wing, cfg.s_ref
    t.part("alpha_zero_W", cfg.zero_w)
    surfaces = [("WGSCHR", "W", wing, False)] + ([("HTSCHR", "H", cfg.tail, False)] if cfg.tail is not None else []) \
        + ([("VTSCHR", "V", cfg.fin, True)] if cfg.fin is not None else []) \
        + ([("VFSCHR", "F", cfg.ventral, True)] if cfg.ventral is not None else [])
    cd0 = zero_lift_drag(rd, mach, cfg.body, surfaces, naca, s_ref, reynolds_per_m)
    if cd0 is None:
        return None
    if along is None:
        cl_own = wb.lift * (np.array(alphas_rad) - cfg.zero_w) * s_ref / wing.area
        slope_own = np.full(len(alphas_rad), wb.lift * s_ref / wing.area)
    else:
        cl_own, slope_own = np.asarray(along.lift) * s_ref / wing.area, along.slope * s_ref / wing.area
    k_i = _drag_due_to_lift_factor(rd, cfg, i, mach, naca, reynolds_per_m, t)
    t.drag["CD"].append(tuple(float(x) for x in cd0[0] + k_i * cl_own ** 2 * wing.area / s_ref))
    t.drag["CD_alpha"].append(tuple(float(x) for x in 2.0 * k_i * cl_own * slope_own * wing.area / s_ref))
    for k, v in (*cd0[1].items(), ("CD0", cd0[0]), ("CDi/CL2_wing", k_i)):
        t.part(k, v)
    return float(cd0[1]["CD0_W"]) * s_ref / wing.area, k_i


class _Along(NamedTuple):
    """The wing-body's lift at each α of the linear range and its local slope dC_L/dα there [1/rad]; the exposed
    panels' own lift on S_ref at each α [deg] of the layout's schedule (the downwash's input, 4.4.1) and the α of
    the wing's maximum lift [deg] (None for a wing of low aspect ratio, whose lift is linear); and that lift at
    any α."""

    lift: tuple[float, ...]
    slope: np.ndarray
    exposed: tuple[float, ...]
    stall_deg: float | None
    curve: Callable[[np.ndarray], np.ndarray]  # the exposed panels' lift on S_ref at any α [rad]


def _wing_lift_along_alpha(rd: NamelistReader, cfg: _Layout, i: int, mach: float, wb: PanelsOnBody,
                           alphas_rad: tuple[float, ...], naca: Mapping[str, str], t: _Tables) -> _Along | None:
    """The exposed panels' lift along 4.1.3.3/4.1.3.4 (``wing_lift``) over the whole α schedule, times K_W(B) +
    K_B(W), with the nose's linear lift from α = 0 (4.2.1.1), as ``_Along``; None, noted, where the section's Δy or
    c_lmax is not known."""
    if cfg.wing.planform_type != 1:
        rd.notes.append("CL linear in α: DATCOM's lift along α of a double-delta or cranked planform (TYPE=2, 3) is "
                        "not written (4.1.3.3/4.1.3.4 are for straight-tapered wings)")
        return None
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
    def exposed(alphas: np.ndarray) -> np.ndarray:
        out: np.ndarray = wing_lift(stall, slope_e, cfg.zero_w, alphas) * e.area / cfg.s_ref
        return out

    return _Along(tuple(float(curve[j]) for j in at), local_slope(schedule, curve, wb.lift)[at],
                  tuple(float(x) for x in exposed(np.radians(cfg.schedule))),
                  math.degrees(stall.alpha_span + cfg.zero_w) if stall.high_aspect else None, exposed)


def _pressure_shift(rd: NamelistReader, cfg: _Layout, i: int, mach: float, naca: Mapping[str, str],
                    wing_alphas: np.ndarray) -> np.ndarray | float:
    """How far aft of its aerodynamic centre 4.1.4.3 moves the exposed wing's centre of pressure at each of its own
    angles ``wing_alphas`` [rad], over c̄ (``wing_moment``); 0 outside its range or where the wing's α_CLmax (4.1.3.4,
    high aspect ratio, its section's Δy and c_lmax known) is not."""
    e = cfg.wing.exposed()
    if not nonlinear_range(e):
        return 0.0
    clmax, deltay = rd.array("WGSCHR", "CLMAX"), rd.raw("WGSCHR", "DELTAY")
    section = panel_section(deltay if isinstance(deltay, float) else None,
                            clmax[min(i, len(clmax) - 1)] if clmax else None, naca.get("W"),
                            chord_reynolds(rd, (mach,), cfg.wing)[0])
    if section is None:
        rd.notes.append("Cm linear in the wing's normal force: DATCOM 4.1.4.3's centre of pressure along α needs the "
                        "wing section's Δy ($WGSCHR DELTAY or a NACA card read)")
        return 0.0
    zero = cfg.zero_w + math.radians(rd.number("SYNTHS", "ALIW", 0.0, why="DATCOM's default"))  # the wing's own
    rd.notes.append("Cm of a low-aspect-ratio wing: its centre of pressure moved along α by DATCOM 4.1.4.3, with the "
                    "wing's α_CLmax by 4.1.3.4 (its high- or low-aspect-ratio method on the exposed planform; of a "
                    "cranked one its straight-tapered equivalent's)")
    return pressure_shift(cfg.wing, mach, cfg.wing_slopes[i], section, cfg.centres[0][i], cfg.arcl[0], zero,
                          cfg.c_ref, wing_alphas)


def _wing_body_moment(rd: NamelistReader, cfg: _Layout, wb: PanelsOnBody, along: _Along | None, d: dict[str, float],
                      t: _Tables, alphas_rad: tuple[float, ...], i: int = 0, mach: float = 0.0,
                      naca: Mapping[str, str] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The wing-body's C_m and C_mα at each α of the whole schedule (``pitch.wing_body_moment``): the panels' lift
    along 4.1.3.3 where ``along`` knows it, else linear, with the body alone's moment."""
    schedule = np.radians(cfg.schedule)  # the whole schedule (a single α with its neighbours ± 1°)
    k_sum = wb.k_panels + wb.k_body
    panels = k_sum * (along.curve(schedule) if along is not None else wb.exposed * (schedule - cfg.zero_w))
    incidence = math.radians(rd.number("SYNTHS", "ALIW", 0.0, why="DATCOM's default"))
    arm = (wb.x_panels - cfg.x_cg) / cfg.c_ref + _pressure_shift(rd, cfg, i, mach, naca or {}, schedule + incidence) \
        * wb.k_panels / k_sum
    cm, slope = wing_body_moment(schedule, panels, incidence, arm,
                                 t.parts["Cma_body"][-1] if cfg.body is not None else 0.0,
                                 cfg.cm0 * chart("4.1.4.1-6_cm0_mach").line(mach),  # 4.1.4.1's Mach factor
                                 d["Cm_alpha"] if cfg.body is None else None)
    return cm, slope


def _at_mach(rd: NamelistReader, cfg: _Layout, i: int, mach: float, alphas_rad: tuple[float, ...],
             naca: Mapping[str, str], reynolds_per_m: float | None, t: _Tables) -> None:
    """Every derivative at one Mach, component by component as DATCOM builds it up: the wing-body, the
    horizontal tail, roll damping, C_L and C_m, the lateral derivatives, the drag."""
    wb = _wing_body(cfg, mach, cfg.wing_slopes[i], i)
    d = _wing_body_pitch(cfg, i, mach, wb, t)
    along = _wing_lift_along_alpha(rd, cfg, i, mach, wb, alphas_rad, naca, t)
    lifting = [Lifting(wb.lift, cfg.zero_w, wb.x_ac, along.lift if along is not None else None)]
    t.per_alpha = {}
    tail_lateral = None
    cm_full, cma_full = _wing_body_moment(rd, cfg, wb, along, d, t, alphas_rad, i, mach, naca)
    at = [int(np.argmin(np.abs(np.radians(cfg.schedule) - a))) for a in alphas_rad]
    cl_cm = (lift_and_moment(alphas_rad, lifting, cfg.cm0, cfg.x_cg, cfg.c_ref)[0],
             tuple(float(cm_full[j]) for j in at))
    if cfg.tail is not None:  # the wing's C_D0 for its wake's q_H/q (4.4.1); none without the deck's Reynolds number
        cd0 = None if cfg.canard else zero_lift_drag(rd, mach, None, [("WGSCHR", "W", cfg.wing, False)], naca,
                                                     cfg.s_ref, reynolds_per_m)
        tail_lateral, terms, tail_full = _tail_pitch(cfg, cfg.tail, i, mach, wb, d, alphas_rad,
                                                     None if cd0 is None else cd0[1]["CD0_W"], t, along)
        # DATCOM's C_mα with a tail: the local slope of the whole C_m along α (M10O12, datcom.f lines 19255-19258)
        cma_full = local_slope(np.radians(cfg.schedule), cm_full + np.asarray(tail_full.cm),
                               cma_full[0] + tail_full.cm_alpha[0])
        if not cfg.canard:
            separation = (" with leading-edge separation (4.4.1-68A at $WGSCHR DELTAY)" if cfg.delta_y is not None
                          else "; no $WGSCHR DELTAY: the flow taken to separate at the trailing edge (4.4.1-68A not "
                          "read)")
            rd.notes.append((DOWNWASH_NOTE if along is None else DOWNWASH_ALONG_NOTE) + separation)
        if cd0 is None and not cfg.canard:
            rd.notes.append("q_H/q = 1 assumed at the horizontal tail: the wing's C_D0, which sets its wake's loss "
                            "(4.4.1), is not estimated")
        cl_cm = (tuple(x + y for x, y in zip(cl_cm[0], terms.cl, strict=True)),
                 tuple(x + y for x, y in zip(cl_cm[1], terms.cm, strict=True)))
    n = len(alphas_rad)  # the local slopes in place of the linear ones
    t.per_alpha["Cm_alpha"] = tuple(float(cma_full[j]) for j in at)
    cl_alpha = t.per_alpha.get("CL_alpha", (d["CL_alpha"],) * n)
    slope = along.slope if along is not None else (wb.lift,) * n
    t.per_alpha["CL_alpha"] = tuple(float(c + x - wb.lift) for c, x in zip(cl_alpha, slope, strict=True))
    kappa_w = m.section_slope_ratio(cfg.wing_slopes[i], mach)
    for k, coefficient in zip(("CL", "Cm"), cl_cm, strict=True):
        t.coefficients[k].append(coefficient)
    for k in DERIVATIVES:
        t.values[k].append(d[k])
        if k in t.per_alpha:
            t.by_alpha.setdefault(k, []).append(t.per_alpha[k])
    wing = Surface(cfg.wing, wb.lift, kappa_w, cfg.dihedral, cfg.zero_w, cfg.at_zero_w.twist,
                   math.radians(rd.number("SYNTHS", "ALIW", 0.0, why="DATCOM's default")))
    reynolds = reynolds_at(rd, mach, reynolds_per_m)  # 5.2.3.1's K_Rl (the drag's own look-up notes what it assumed)
    upper, lower = rd.array("BODY", "ZU", length=True), rd.array("BODY", "ZL", length=True)
    lat_parts = _lateral(cfg, i, mach, wing, tail_lateral, alphas_rad, t, reynolds,
                         (upper, lower) if upper is not None and lower is not None else None)
    drag = _drag(rd, cfg, i, mach, wb, alphas_rad, naca, reynolds_per_m, t, along)
    _rotary(cfg, i, mach, kappa_w, wb, alphas_rad, drag, lat_parts, t, along)


def _longitudinal_sections(rd: NamelistReader, cfg: _Layout, t: _Tables) -> tuple[str, dict[str, tuple[str, ...]]]:
    """The configuration's name as DATCOM prints it and the sections of the longitudinal derivatives; what the
    configuration lacks is left out, and noted."""
    sections = {"CL_alpha": ("4.1.3.2", "4.3.1.2", "4.2.1.1"), "Cm_alpha": ("4.1.3.2", "4.3.1.2", "4.2.1.1"),
                "CL_q": ("7.1.1.1", "7.3.1.1") + (("7.2.1.1",) if cfg.body is not None else ()),
                "Cm_q": ("7.1.1.2",) + (("7.2.1.2", "7.3.1.3") if cfg.body is not None else ()), "Cl_p": ("7.1.2.1",)}
    config = ("WING-BODY" if cfg.body is not None else "WING") + ("-VERTICAL TAIL" if cfg.fin is not None else "")
    rd.notes.append("CL_q and Cm_q of the wing: DATCOM 7.1.1.1 and 7.1.1.2's equations about the exposed panels' "
                    "quarter-MAC (not 4.1.4.2's aerodynamic centre)" + (
                        ", times K_W(B) + K_B(W), with the body's 7.2.1.1 and 7.2.1.2 terms (Digital DATCOM's "
                        "equations, from the body's slender-body C_Lalpha and C_malpha)" if cfg.body is not None else ""))
    if cfg.tail is None:
        for d in ("CL_alphadot", "Cm_alphadot"):
            del t.values[d]
        rd.notes.append("no horizontal tail: CL_alphadot and Cm_alphadot are not estimated (Digital DATCOM gives the "
                        "wing's, 7.1.4.1 and 7.1.4.2, only for a pointed wing, taper 0, and the wing-body's with them)")
    else:  # the tail's methods after the wing-body's
        for name, more in (("CL_alpha", ("4.4.1", "4.5.1.1")), ("Cm_alpha", ("4.4.1", "4.5.2.1")), ("CL_q", ("7.4.1.1",)),
                           ("Cm_q", ("7.4.1.3",)), ("CL_alphadot", ("4.4.1", "7.4.1.4")),
                           ("Cm_alphadot", ("4.4.1", "7.4.1.4")), ("Cl_p", ("7.4.2.1",))):
            sections[name] = sections.get(name, ()) + more
        rd.notes.append("CL_alphadot and Cm_alphadot: the horizontal tail's terms with the downwash gradient at each α "
                        "(as Digital DATCOM gives them for a tapered wing: no wing or body terms)")
        config += "-HORIZONTAL TAIL"
    config += "-VENTRAL FIN" if cfg.ventral is not None else ""
    # The aerodynamic centre is estimated to within a few per cent of the chord (docs/estimation.md, "Accuracy"):
    # with the moment centre nearer than that, not even the sign of Cm_alpha is known, and none is given, and the
    # moment coefficient goes with it. The margin is the one at the α nearest 0 (the aerodynamic centre's): along α
    # a low-aspect-ratio wing's centre of pressure moves by 4.1.4.3 and C_mα may change sign as DATCOM's does.
    cm_alpha = t.by_alpha.get("Cm_alpha") or [(x,) for x in t.values["Cm_alpha"]]
    cl_alpha = t.by_alpha.get("CL_alpha") or [(x,) for x in t.values["CL_alpha"]]
    near = min(range(len(cm_alpha[0])), key=lambda j: abs(t.linear[j])) if len(cm_alpha[0]) > 1 else 0
    margins = [-cms[near] / cls[near] for cms, cls in zip(cm_alpha, cl_alpha, strict=True)]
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
        t.by_alpha.pop("Cm_alpha", None)
        del t.by_alpha["Cm"]
        rd.notes.append(f"Cm_alpha and Cm not given: the moment centre is within {AC_UNCERTAINTY:.0%} of the chord of the "
                        f"estimated neutral point (static margin {min(margins, key=abs):+.3f} c̄), inside the "
                        "accuracy of the aerodynamic-centre estimate")
    return config, sections


def _lateral_sections(rd: NamelistReader, cfg: _Layout, t: _Tables, sections: dict[str, tuple[str, ...]]) -> None:
    """The sections of the lateral derivatives; what the configuration lacks is left out, and noted."""
    fin = cfg.fin
    for name in LATERAL:
        sections[name] = t.lateral_sections
    fin_sections = ("5.3.1.1", "5.4.1.1") if fin is not None else ()
    sections["Cl_p"] = sections["Cl_p"] + (("7.4.2.1",) if fin is not None and "7.4.2.1" not in sections["Cl_p"]
                                           else ())
    sections["CY_p"] = ("7.1.2.1",) + fin_sections + (("7.4.2.2",) if fin is not None else ())
    sections["Cn_p"] = ("7.1.2.1", "7.1.2.3") + fin_sections + (("7.4.2.3",) if fin is not None else ())
    sections["Cn_r"] = ("7.1.3.3",) + fin_sections + (("7.4.3.3",) if fin is not None else ())
    sections["Cl_r"] = ("7.1.3.2",) + fin_sections + (("7.4.3.2",) if fin is not None else ())
    rd.notes.extend(ROTARY_NOTES)
    if not t.drag["CD"]:
        rd.notes.append("no drag estimate: the wing's C_D0 is taken as 0 in Cn_r (7.1.3.3's C_nr/C_D0 term, with the "
                        "induced drag alone) and Cl_p (7.1.2.1's -C_D0/8)")
    if cfg.body is None and fin is None:
        del t.by_alpha["CY_beta"]
        rd.notes.append("wing alone: CY_beta is not estimated (the wing's side force at lift is not implemented)")
    cranked = cfg.wing.crank is not None or (cfg.tail is not None and cfg.tail.crank is not None)
    rd.notes.extend(lateral_notes(fin is not None, cfg.body is not None,
                                  junction(fin, cfg.tail, cfg.fin_up)[2] if fin is not None else "none",
                                  horizontal=cfg.tail is not None, reynolds="K_N" in t.parts, cranked=cranked,
                                  ventral=cfg.ventral is not None))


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
    schedule = tuple(sorted(set(alphas_deg or rd.array("FLTCON", "ALSCHD") or linear)))
    if len(schedule) == 1:  # the downwash's and the moment's slopes need neighbours (DATCOM's would be zero)
        schedule = (schedule[0] - 1.0, schedule[0], schedule[0] + 1.0)
        rd.notes.append("a single angle of attack: the slopes of the downwash (dε/dα) and of C_m taken over α ± 1°")
    cfg = replace(_layout(rd, machs, naca), schedule=schedule)
    alphas_rad = tuple(math.radians(a) for a in linear)
    given = alphas_deg if alphas_deg is not None else rd.array("FLTCON", "ALSCHD") or linear
    t = _Tables(schedule=tuple(math.radians(a) for a in sorted(set(given) | set(linear))), linear=linear)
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
