"""The longitudinal steps of the estimate of a wing configuration (docs/estimation.md, "The methods"), one Mach at
a time: the wing's exposed panels on the body with the nose ahead of them (4.1.3.2, 4.3.1.2, 4.2.1.1), their
pitch-rate terms and the body's (7.1.1.1, 7.1.1.2, 7.2.1.1, 7.2.1.2, 7.3.1.1, 7.3.1.3), the wing-body's lift along α
(4.1.3.3, 4.1.3.4); then the horizontal tail behind the wing's downwash and wake (4.4.1; a canard configuration's
main wing behind the canard's vortices), its terms (4.5.1.1, 4.5.2.1, 7.4.1.1-7.4.1.4) and C_L, C_m at each α; and
the sections of the longitudinal derivatives, with what the configuration lacks left out and noted.

Pure Python and numpy: frozen dataclasses in and out. Lengths [m], angles [rad] unless named in degrees.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import replace
from typing import NamedTuple

import numpy as np

from app.aerodynamics import methods as m
from app.aerodynamics.aerodynamic_centre import damping_centre, panels_centre
from app.aerodynamics.buildup import Lifting, PanelsOnBody, lift_and_moment, panels_on_body, rate_interference
from app.aerodynamics.canard import canard_vortex
from app.aerodynamics.charts import chart
from app.aerodynamics.downwash import Downwash, downwash
from app.aerodynamics.estimate_lateral import tail_alone_lift
from app.aerodynamics.estimate_layout import DERIVATIVES, Layout, Tables, TailLift
from app.aerodynamics.estimate_lift import Along, downwash_stall_deg, linear_lift, wing_lift_along_alpha
from app.aerodynamics.estimate_moment import Polar, body_linear, incidence_shift, wing_body_moment_at
from app.aerodynamics.lateral import Surface
from app.aerodynamics.pitch import (
    TailTerms,
    body_pitch,
    tail_rate_slope,
    tail_terms,
    wake_geometry,
    wing_lift_table,
)
from app.aerodynamics.planform import Panel
from app.aerodynamics.reader import NamelistReader
from app.aerodynamics.section_shapes import section_shape
from app.aerodynamics.sections import thickness_station
from app.aerodynamics.surface_lift import tail_drag_moment, tail_lift_curve
from app.aerodynamics.wing_lift import (
    PanelSection,
    leading_edge_sharpness,
    local_slope,
    panel_section,
)

AC_UNCERTAINTY = 0.005  # [c̄] the neutral point against DATCOM: 90th percentile 0.003 over the wing, wing-body and
# wing-body-tail decks estimated (0.001, 0.002, 0.005 by family; 0.009 the worst), h_n = −C_mα/C_Lα at the α nearest 0;
# the canard configuration's too: 0.0029 over its 24 decks at their 48 Mach numbers (0.0040 the worst, canard-05 at
# M 0.57), with the body's k₂ − k₁ the program's chart and the main wing's zero-lift moment at its q_H/q
DOWNWASH_NOTE = ("downwash and q_H/q at the horizontal tail at each α: DATCOM 4.4.1's rolled-up vortex and wake "
                 "(app/aerodynamics/downwash.py) over the case's α schedule, from the exposed wing's C_L taken linear in "
                 "α (4.1.3.3's nonlinear lift not used)")
DOWNWASH_ALONG_NOTE = ("downwash and q_H/q at the horizontal tail at each α: DATCOM 4.4.1's rolled-up vortex and "
                       "wake (app/aerodynamics/downwash.py) over the case's α schedule, from the exposed wing's C_L "
                       "along 4.1.3.3")
DOWNWASH_PLACE_NOTE = ("; l2 and h_H in the wing's chord plane with the surfaces at their incidences, at α + i_W; "
                       "the effective aspect ratio of 4.4.1-66 ")


class WingBody(NamedTuple):
    """The wing-body at one Mach: its panels on the body with the body's own lift (``panels``), its longitudinal
    derivatives without the tail's (``derivatives``, 1/rad) and its lift along α (``along``: None where linear)."""

    panels: PanelsOnBody
    derivatives: dict[str, float]
    along: Along | None


def wing_body_at(rd: NamelistReader, cfg: Layout, i: int, mach: float, alphas_rad: tuple[float, ...],
                 naca: Mapping[str, str], t: Tables) -> WingBody:
    """The wing-body at the ``i``-th Mach ``mach``: its panels on the body with the body's own lift (4.1.3.2,
    4.3.1.2, 4.2.1.1: ``_wing_body``), their pitch-rate terms and the body's (7.3.1.1, 7.3.1.3) and its lift along α (4.1.3.3,
    4.1.3.4 where the section is known), the intermediate quantities into ``t``."""
    body = body_linear(rd, cfg)
    wb = _wing_body(cfg, mach, cfg.wing_slopes[i], i, body[:2])
    d = _wing_body_pitch(cfg, i, mach, wb, t, body[2])
    return WingBody(wb, d, wing_lift_along_alpha(rd, cfg, i, mach, wb, alphas_rad, naca, t))


def longitudinal_at(rd: NamelistReader, cfg: Layout, i: int, mach: float, w: WingBody, alphas_rad: tuple[float, ...],
                    wing_cd0: tuple[float, dict[str, float]] | None, t: Tables,
                    naca: Mapping[str, str], polar: Polar | None = None,
                    reynolds_per_m: float | None = None) -> Surface | None:
    """The longitudinal derivatives and C_L, C_m at each α of the ``i``-th Mach into ``t``: the wing-body's ``w``
    with the horizontal tail's terms behind the wing's downwash and wake (its q_H/q from the wing's C_D0,
    ``wing_cd0``: ``estimate_drag.wing_zero_lift_drag``; 4.4.1, 4.5.1.1, 4.5.2.1, 7.4.1.1-7.4.1.4), C_L and C_m
    about the moment centre (4.5.1.1, 4.5.2.1, 4.1.4.1), the wing's axial force at its height from its drag polar
    ``polar`` (``estimate_moment.wing_polar``; none without); the tail as the lateral methods take it (None without)."""
    wb, d, along = w
    lift, slope = (along.lift, along.slope) if along is not None else linear_lift(rd, cfg, mach, wb,
                                                                                    np.asarray(t.schedule), alphas_rad)
    lifting = [Lifting(wb.lift, cfg.zero_w, wb.x_ac, lift)]
    t.per_alpha = {}
    tail_lateral = None
    cm_full, cma_full = wing_body_moment_at(rd, cfg, wb, along.curve if along is not None else None, d, t, i, mach,
                                            naca, polar)
    at = [int(np.argmin(np.abs(np.radians(cfg.schedule) - a))) for a in alphas_rad]
    cl_cm = (lift_and_moment(alphas_rad, lifting, cfg.cm0, cfg.ref.x_cg, cfg.ref.c_ref)[0],
             tuple(float(cm_full[j]) for j in at))
    t.per_alpha["CL_WB"] = cl_cm[0]  # the wing-body's C_L (without the tail's): C_lβ's, SUBLAT's BW(21...)
    if cfg.tail is not None:
        tail_lateral, terms, tail_full = _tail_pitch(rd, cfg, cfg.tail, i, mach, wb, d, alphas_rad,
                                                     None if wing_cd0 is None else wing_cd0[1]["CD0_W"], t, naca, along,
                                                     _tail_section(rd, cfg, i, naca))
        # the downwash and dynamic pressure at the tail for its drag (estimate_drag.tail_drag)
        t.per_alpha.update(tail_epsilon_deg=terms.epsilon_deg, tail_q_ratio=terms.q_ratio, tail_gradient=terms.gradient)
        # the tail alone's lift over the schedule (HT(21...)), which its polar squares (the drag's too)
        alone = tail_alone_lift(rd, cfg, i, mach, naca, tuple(float(x) for x in np.radians(cfg.schedule)))
        if alone is not None:
            t.per_alpha["tail_alone_lift"] = alone
        drag = tail_drag_moment(rd, cfg, i, mach, naca, reynolds_per_m, tail_full, alone)
        # its C_m along the schedule (with its zero-lift moment at q_H/q), its drag's share of WBTAIL's first-α C_mα
        drag_moment = _tail_zero_moment(cfg, mach, tail_full, None if drag is None else drag[0])
        if drag_moment is not None:
            first = 0.0 if drag is None else drag[1]
            tail_full = replace(tail_full, cm=tuple(c + x for c, x in zip(tail_full.cm, drag_moment, strict=True)),
                                cm_alpha=(tail_full.cm_alpha[0] + first, *tail_full.cm_alpha[1:]))
            terms = replace(terms, cm=tuple(c + drag_moment[j] for c, j in zip(terms.cm, at, strict=True)))
        # the wing-body's C_mα and C_Lα at the first α, for WBTAIL's sum there (estimate._first_alpha_moment_slope)
        t.per_alpha["Cma_WB_first"] = (float(cma_full[0]), float(slope[0]))
        # DATCOM's C_mα with a tail: the local slope of the whole C_m along α (M10O12, datcom.f lines 19255-19258)
        cma_full = local_slope(np.radians(cfg.schedule), cm_full + np.asarray(tail_full.cm),
                               cma_full[0] + tail_full.cm_alpha[0])
        # and its C_Lα: the tail's the local slope of its lift along α too (its first α's linear, as C_mα's)
        tail_cla = local_slope(np.radians(cfg.schedule), np.asarray(tail_full.cl), tail_full.cl_alpha[0])
        t.per_alpha["CL_alpha"] = tuple(d["CL_alpha"] + float(tail_cla[j]) for j in at)
        if not cfg.canard:
            separation = ("; the flow's separation at the leading or trailing edge by 4.4.1-68A at the wing "
                          "section's Δy ($WGSCHR DELTAY, else the NACA card's)" if _wing_delta_y(cfg, naca) is not None
                          else "; no NACA card read for the wing's section, nor $WGSCHR DELTAY: the flow taken to "
                          "separate at the trailing edge (4.4.1-68A not read)")
            rd.notes.append((DOWNWASH_NOTE if along is None else DOWNWASH_ALONG_NOTE) + DOWNWASH_PLACE_NOTE + (
                "A (the wing's α_CLmax not known)" if t.parts.get("alpha_CLmax_downwash") is None else "at the "
                "fraction of the wing's α_CLmax at M = 0 as Digital DATCOM takes it (CLMCH0)") + separation)
        rd.notes.append("CL_q and Cm_q: the tail's terms (7.4.1.1, 7.4.1.3) with q_H/q at the case's first α, the one "
                        "value Digital DATCOM prints for all α")
        if t.parts.get("CLa_H_rate"):
            rd.notes.append("CL_q, Cm_q, CL_alphadot and Cm_alphadot: the tail's lift slope in 7.4.1.x the local slope "
                            "at the case's first α of its own lift along α (4.1.3.3 to 4.1.3.4's maximum), as Digital "
                            "DATCOM takes it for a tail of A ≤ 6/((C1 + 1) cos Λ_LE)")
        if wing_cd0 is None:
            rd.notes.append(f"q_H/q = 1 assumed at the {'main wing' if cfg.canard else 'horizontal tail'}: the "
                            f"{'canard' if cfg.canard else 'wing'}'s C_D0, which sets its wake's loss (4.4.1), is not "
                            "estimated")
        cl_cm = (tuple(x + y for x, y in zip(cl_cm[0], terms.cl, strict=True)),
                 tuple(x + y for x, y in zip(cl_cm[1], terms.cm, strict=True)))
    n = len(alphas_rad)  # the local slopes in place of the linear ones
    t.per_alpha["Cm_alpha"] = tuple(float(cma_full[j]) for j in at)
    cl_alpha = t.per_alpha.get("CL_alpha", (d["CL_alpha"],) * n)
    t.per_alpha["CL_alpha"] = tuple(float(c + x - wb.lift) for c, x in zip(cl_alpha, slope, strict=True))
    for k, coefficient in zip(("CL", "Cm"), cl_cm, strict=True):
        t.coefficients[k].append(coefficient)
    for k in DERIVATIVES:
        t.values[k].append(d[k])
        if k in t.per_alpha:
            t.by_alpha.setdefault(k, []).append(t.per_alpha[k])
    return tail_lateral


def _tail_zero_moment(cfg: Layout, mach: float, full: TailTerms,
                      drag_moment: tuple[float, ...] | None) -> tuple[float, ...] | None:
    """The tail's drag moment ``drag_moment`` over the schedule (``surface_lift.tail_drag_moment``) with its
    zero-lift moment at its q_H/q at each α (``full.q_ratio``) in place of the q_H/q = 1 that ``Layout.cm0`` holds:
    WBTAIL's CMOHQ = C_m0,H q_H/q (datcom.f lines 48238-48240), the Mach factor of 4.1.4.1-6 as the wing-body's
    zero-lift moment takes it. Of a cambered tail, or a canard configuration's main wing in the canard's wake, its
    local slope is C_m0,H d(q_H/q)/dα in the C_mα DATCOM prints."""
    if cfg.cm0_tail == 0.0:
        return drag_moment
    zero = cfg.cm0_tail * chart("4.1.4.1-6_cm0_mach")(mach) * (np.asarray(full.q_ratio) - cfg.eta)
    return tuple(float(x) for x in (zero if drag_moment is None else zero + np.asarray(drag_moment)))


def _wing_body(cfg: Layout, mach: float, slope: float, i: int, body: tuple[float, float]) -> PanelsOnBody:
    """The wing's panels on the body with the body's own lift ``body`` (its C_Nα [1/rad] and the centre of that lift
    [m]: ``estimate_moment.body_linear``), as Digital DATCOM's WBLIFT adds the body alone's lift."""
    panels = panels_on_body(cfg.wing, slope, mach, cfg.ref.s_ref, cfg.body is not None, cfg.centres[0][i],
                            cfg.arcl[0])
    if cfg.body is None:
        return panels
    total = panels.lift + body[0]
    return panels._replace(lift=total, x_ac=(panels.lift * panels.x_ac + body[0] * body[1]) / total)


def _wing_body_pitch(cfg: Layout, i: int, mach: float, wb: PanelsOnBody, t: Tables,
                     cm_body: float = 0.0) -> dict[str, float]:
    """The wing-body's C_Lα, C_mα (4.3.1.2, 4.2.1.1), C_Lq and C_mq (7.3.1.1, 7.3.1.3) at one Mach: the exposed
    panels' C_Lq (7.1.1.1) and C_mq (7.1.1.2's equation, ``methods.wing_pitch_damping``) about the moment centre
    on their own area and chord, times K_W(B) + K_B(W) and referred to S and c̄, plus the body's (7.2.1.1,
    7.2.1.2: ``pitch.body_pitch``), as DATCOM's DNPAWB adds them (datcom.f lines 7726-7727). As SUBPAW takes them
    (lines 29376-29400): C_Lq with x̄ from the panels' 4.1.4.2 centre at the Mach number (its C(7),
    ``aerodynamic_centre.panels_centre``), C_mq with x̄ from the centre at M = 0 (DYN(21),
    ``aerodynamic_centre.damping_centre``) and, for a cranked planform, the inboard panel's quarter-chord sweep
    (WTGEOM's A(67), A(68)), its c_lα,M=0 at every Mach the first Mach's section slope times β there (CLASM,
    line 29382: ``Layout.damping_slope``)."""
    for k, v in (("CLa_W_exposed", wb.exposed), ("CLa_WB", wb.lift), ("xac_WB", wb.x_ac), ("K_W(B)", wb.k_panels),
                 ("K_B(W)", wb.k_body)):
        t.parts[k].append(v)
    e = cfg.wing.exposed()
    x_w = panels_centre(cfg.wing, mach, cfg.wing_slopes[i], cfg.centres[0][i], cfg.arcl[0])
    x_bar = (x_w - cfg.ref.x_cg) / e.mac
    k_sum = wb.k_panels + wb.k_body
    k_rate = rate_interference(cfg.wing, cfg.body is not None)  # DNPAWB's WB(2) + WB(3)
    cl_q = k_rate * m.wing_pitch_rate_lift(wb.exposed, x_bar) * e.mac / cfg.ref.c_ref
    x_0 = (damping_centre(cfg.wing, cfg.wing_slopes[i], cfg.arcl[0]) - cfg.ref.x_cg) / e.mac
    cm_q_w = m.wing_pitch_damping(cfg.damping_slope or cfg.wing_slopes[i] * m.prandtl_glauert_beta(mach), e.aspect,
                                  math.atan(e.panel_tan_sweeps(0.25)[0]), x_0, mach) \
        * e.area / cfg.ref.s_ref * (e.mac / cfg.ref.c_ref) ** 2
    t.part("Cmq_W_exposed", cm_q_w)
    cm_q = k_rate * cm_q_w
    if cfg.body is not None:
        cl_q_b, cm_q_b = body_pitch(cfg.body, cfg.body_length, cfg.k2k1, cfg.ref.s_ref, cfg.ref.c_ref, cfg.ref.x_cg,
                                    slopes=cfg.body_slopes)[:2]
        t.part("CLq_body", cl_q_b)
        t.part("Cmq_body", cm_q_b)
        cl_q += cl_q_b
        cm_q += cm_q_b
    ref = cfg.ref
    if cfg.body is not None:  # the body alone's moment in place of its nose lift's (WBCM, datcom.f line 47689)
        t.part("Cma_body", cm_body)
    cm_alpha = cm_body - (k_sum * wb.exposed) * (wb.x_panels - ref.x_cg) / ref.c_ref
    return {"CL_alpha": wb.lift, "Cm_alpha": cm_alpha, "CL_q": cl_q, "Cm_q": cm_q, "CL_alphadot": 0.0,
            "Cm_alphadot": 0.0}


def _vortex_downwash(schedule: tuple[float, ...], gradient: tuple[float, ...], zero_w: float,
                     q_ratio: tuple[float, ...]) -> Downwash:
    """The canard's vortices as a downwash: dε/dα = ``gradient`` at each α of ``schedule`` [deg] (the vortex's height
    there, WGEOTL), ε = dε/dα (α − α0) from the canard's zero lift ``zero_w`` [rad] (WBTAIL's FACT(J+101), datcom.f
    lines 48189-48190), at ``q_ratio`` (one per α): app/aerodynamics/canard.py."""
    eps = tuple(g * (a - math.degrees(zero_w)) for g, a in zip(gradient, schedule, strict=True))
    n = len(schedule)
    return Downwash(tuple(schedule), eps, tuple(gradient), q_ratio, (0.0,) * n, (0.0,) * n, (0.0,) * n)


def _wing_delta_y(cfg: Layout, naca: Mapping[str, str]) -> float | None:
    """The wing section's Δy [% chord] for 4.4.1-68A: $WGSCHR DELTAY, else the NACA card's (as the program
    sets its DELTAY from the card, the one DWASH reads); None without either."""
    shape = section_shape(naca["W"]) if cfg.delta_y is None and "W" in naca else None
    return cfg.delta_y if shape is None else leading_edge_sharpness(shape)


def _tail_section(rd: NamelistReader, cfg: Layout, i: int,
                  naca: Mapping[str, str]) -> tuple[float, PanelSection | None, float | None]:
    """The horizontal tail's incidence [rad] ($SYNTHS ALIH), its section's Δy and c_lmax ($HTSCHR DELTAY, CLMAX or
    the NACA card's: ``panel_section``) and maximum thickness's x_t/c ($HTSCHR XOVC or the card's:
    ``sections.thickness_station``), for its lift along α."""
    deltay, xovc, clmax = rd.raw("HTSCHR", "DELTAY"), rd.raw("HTSCHR", "XOVC"), rd.array("HTSCHR", "CLMAX")
    reynolds = cfg.tail_reynolds[i] if i < len(cfg.tail_reynolds) else None
    section = panel_section(deltay if isinstance(deltay, float) else None,
                            clmax[min(i, len(clmax) - 1)] if clmax else None, naca.get("H"), reynolds)
    return (math.radians(rd.number("SYNTHS", "ALIH", 0.0, why="DATCOM's default")), section,
            xovc if isinstance(xovc, float) else thickness_station(naca.get("H")))


def _tail_pitch(rd: NamelistReader, cfg: Layout, tail: Panel, i: int, mach: float, wb: PanelsOnBody,
                d: dict[str, float], alphas_rad: tuple[float, ...], cd0_w: float | None, t: Tables,
                naca: Mapping[str, str], along: Along | None = None,
                section: tuple[float, PanelSection | None, float | None] = (0.0, None, None)) -> tuple[
                    Surface, TailTerms, TailTerms]:
    """The horizontal tail behind the wing's downwash and wake (4.4.1 at each α, app/aerodynamics/downwash.py), or
    for a canard configuration the main wing behind the canard's vortices (4.4.1's canard method,
    app/aerodynamics/canard.py), added to the wing-body's ``d`` (its terms then at each α, ``Tables.per_alpha``):
    4.5.1.1, 4.5.2.1, 7.4.1.1-7.4.1.4 (app/aerodynamics/pitch.py), its incidence ($SYNTHS ALIH) lifting with k, not K
    (``incidence_shift``, WBTAIL), its lift along α where its section is known (``surface_lift.tail_lift_curve``);
    the tail as the lateral methods take it."""
    ht = panels_on_body(tail, cfg.tail_slopes[i], mach, cfg.ref.s_ref, cfg.body is not None, cfg.centres[1][i],
                        cfg.arcl[1])
    cla_h = ht.lift
    # the tail's arm: its panels' aerodynamic centre alone, as WBTAIL's BD(63) and DATCOM's 7.4.1.x take it
    arm = (panels_centre(tail, mach, cfg.tail_slopes[i], cfg.centres[1][i], cfg.arcl[1]) - cfg.ref.x_cg) / cfg.ref.c_ref
    height = (tail.z - cfg.ref.z_cg) / cfg.ref.c_ref  # its height: WBTAIL's BD(64), a canard's main wing's too
    # the exposed wing's C_L over the case's schedule (along 4.1.3.3 where known, else linear in α) for 4.4.1's
    # downwash and wake at the tail; a canard's wake sets q_H/q at the main wing (DATCOM's DWASH(1...) there)
    # in the wing's chord plane, as DWASH takes them: the tail placed there, the α of the schedule the wing's own
    # (α + i_W, the program's B(23...)), its zero lift and stall too; the answers at the schedule's points
    i_w = math.radians(rd.number("SYNTHS", "ALIW", 0.0, why="DATCOM's default"))
    hinge = rd.raw("SYNTHS", "HINAX")
    wake_wing, place = wake_geometry(cfg.wing, tail, cfg.dihedral, wb.k_panels, _wing_delta_y(cfg, naca), (i_w, section[0]),
                                     rd.number("SYNTHS", "HINAX", length=True) if isinstance(hinge, float) else None)
    wing_cl = along.exposed if along is not None else wing_lift_table(cfg.schedule, wb.exposed, cfg.zero_w)
    shift = math.degrees(i_w)
    stall = downwash_stall_deg(rd, cfg, naca)
    if stall is not None:
        t.part("alpha_CLmax_downwash", math.radians(stall))
    flow = downwash(wake_wing, place, cfg.ref.s_ref, tuple(a + shift for a in cfg.schedule), wing_cl,
                    math.degrees(cfg.zero_w) + shift, None if stall is None else stall + shift, cd0_w)
    flow = replace(flow, alphas_deg=tuple(cfg.schedule))
    if cfg.canard:  # the canard's vortices on the main wing at each α (the vortex's height there, WGEOTL) with the
        # wake's q/q there (WBTAIL's DWASH(J)), as its effective dε/dα in the downwash's place
        vortices = [canard_vortex(cfg.wing, tail, mach, wb.exposed, wb.k_panels, ht.exposed, ht.k_panels + ht.k_body,
                                  q, cfg.ref.s_ref, *cfg.incidences, math.radians(a))
                    for a, q in zip(cfg.schedule, flow.q_ratio, strict=True)]
        at_zero = min(range(len(cfg.schedule)), key=lambda j: abs(cfg.schedule[j]))
        t.part("canard_vortex_i", vortices[at_zero].interference)
        t.part("canard_dCLa", vortices[at_zero].lift_increment)
        flow = _vortex_downwash(cfg.schedule, tuple(v.downwash for v in vortices), cfg.zero_w, flow.q_ratio)
    own = tail_rate_slope(tail, mach, cfg.tail_slopes[i], cfg.zero_h, *section, cfg.schedule, cfg.ref.s_ref, cfg.arcl[1])
    k_rate = rate_interference(tail, cfg.body is not None)  # DNPWBT's and WBTAIL's first α's WBT(1) + WBT(2)
    rate = None if own is None else k_rate * own
    t.part("K_H_rate", k_rate)
    if rate is not None:
        t.part("CLa_H_rate", rate)
    rate_terms = k_rate * (ht.exposed if own is None else own)
    incidence = math.radians(rd.number("SYNTHS", "ALIH", 0.0, why="DATCOM's default"))
    zero_h = cfg.zero_h + incidence_shift(cfg, tail, ht.k_panels + ht.k_body, incidence)
    curve = tail_lift_curve(rd, cfg, tail, i, mach, ht, zero_h, incidence, naca)
    behind = not cfg.canard  # its arm and height turned through α − ε (WBTAIL's ALPA)
    terms = tail_terms(flow, tuple(math.degrees(a) for a in alphas_rad), cla_h, arm, zero_h, height, curve,
                       rate_slope=rate_terms, rate_q=flow.q_ratio[0], downwash_axes=behind)
    for k, tail_term in (("CL_alpha", terms.cl_alpha), ("Cm_alpha", terms.cm_alpha), ("CL_q", terms.cl_q),
                         ("Cm_q", terms.cm_q), ("CL_alphadot", terms.cl_alphadot), ("Cm_alphadot", terms.cm_alphadot)):
        t.per_alpha[k] = tuple(d[k] + x for x in tail_term)
    if cfg.canard:  # the vortex increment once, not doubled (DNPWBT, datcom.f lines 7880-7895), at the first α
        # with the main wing's slope there, as the C_Lq DATCOM prints takes it (its DTJ(1), WBTAIL lines 48168-48170)
        dcla = canard_vortex(cfg.wing, tail, mach, wb.exposed, wb.k_panels, ht.exposed if own is None else own,
                             ht.k_panels + ht.k_body, flow.q_ratio[0], cfg.ref.s_ref, *cfg.incidences,
                             math.radians(cfg.schedule[0])).lift_increment
        t.part("canard_dCLa_first_alpha", dcla)
        t.per_alpha["CL_q"] = tuple(x + dcla * arm for x in t.per_alpha["CL_q"])
        t.per_alpha["Cm_q"] = tuple(x - dcla * arm ** 2 for x in t.per_alpha["Cm_q"])
    for k, v in (("CLa_H", cla_h), ("K_H(B)", ht.k_panels), ("K_B(H)", ht.k_body),
                 ("deps_dalpha", sum(terms.gradient) / len(terms.gradient))):
        t.parts[k].append(v)
    mean = sum(terms.cl_alpha) / len(terms.cl_alpha)
    full = tail_terms(flow, cfg.schedule, cla_h, arm, zero_h, height, curve, rate_slope=rate_terms, rate_q=flow.q_ratio[0],
                      downwash_axes=behind)
    t.tail_lift.append(TailLift(terms.cl, terms.epsilon_deg, terms.q_ratio, ht.exposed if own is None else own,
                                (full.cl, full.epsilon_deg, full.q_ratio)))  # the propeller's terms (4.6.3) along α
    if rate is not None:  # at the first α WBTAIL's C_Lα and C_mα take the tail's CLAH(1) (lines 37903-37933,
        # 38016-38029), its own local slope there, as the 7.4.1.x terms do; the local slopes after it
        first = tail_terms(flow, cfg.schedule[:1], rate, arm, zero_h, height, curve, downwash_axes=behind)
        full = replace(full, cl_alpha=first.cl_alpha + full.cl_alpha[1:], cm_alpha=first.cm_alpha + full.cm_alpha[1:])
    return (Surface(tail, mean, m.section_slope_ratio(cfg.tail_slopes[i], mach), cfg.tail_dihedral, cfg.zero_h), terms,
            full)


def longitudinal_sections(rd: NamelistReader, cfg: Layout, t: Tables) -> tuple[str, dict[str, tuple[str, ...]]]:
    """The configuration's name as DATCOM prints it and the sections of the longitudinal derivatives; what the
    configuration lacks is left out, and noted."""
    sections = {"CL_alpha": ("4.1.3.2", "4.3.1.2", "4.2.1.1"), "Cm_alpha": ("4.1.3.2", "4.3.1.2", "4.2.1.1"),
                "CL_q": ("7.1.1.1", "7.3.1.1") + (("7.2.1.1",) if cfg.body is not None else ()),
                "Cm_q": ("7.1.1.2",) + (("7.2.1.2", "7.3.1.3") if cfg.body is not None else ()), "Cl_p": ("7.1.2.1",)}
    config = ("WING-BODY" if cfg.body is not None else "WING") + ("-VERTICAL TAIL" if cfg.fin is not None else "")
    rd.notes.append("CL_q and Cm_q of the wing: DATCOM 7.1.1.1's equation about the exposed panels' 4.1.4.2 "
                    "aerodynamic centre and 7.1.1.2's about that centre at M = 0 (a straight wing of high aspect "
                    "ratio: the theoretical planform's quarter-MAC), a cranked planform's with its inboard panel's "
                    "sweep, as Digital DATCOM takes them" + (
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
    rd.notes.append("CL and Cm: each surface's lift from its zero lift (its section's and its incidence, on a body the "
                    "incidence's with k_W(B) + k_B(W) of 4.3.1.2-12; the wing-body's along DATCOM 4.1.3.3 where noted, "
                    "else linear, with a body of revolution's viscous cross-flow lift, 4.2.1.2; the tail's behind the downwash, "
                    "along 4.1.3.3 where noted, else linear), Cm about the moment centre with the surfaces' "
                    "zero-lift moments (DATCOM 4.1.4.1 without its twist and Mach terms)" + (
                        "; on a body the wing alone's axial force, C_D cos α − C_L sin α from its C_D0 (4.1.5.1) and "
                        "drag due to lift (4.1.5.2), at the wing's height above the moment centre (Digital DATCOM's "
                        "WBCM); the other vertical offsets of the lifts and drags are not included"
                        if cfg.body is not None else "; the vertical offsets of the lifts and the drag's moment are "
                        "not included"))
    uncertainty = AC_UNCERTAINTY
    if any(abs(h) < uncertainty for h in margins):
        del t.values["Cm_alpha"]
        t.by_alpha.pop("Cm_alpha", None)
        del t.by_alpha["Cm"]
        rd.notes.append(f"Cm_alpha and Cm not given: the moment centre is within {uncertainty:.1%} of the chord of the "
                        f"estimated neutral point (static margin {min(margins, key=abs):+.3f} c̄), inside the "
                        "accuracy of the aerodynamic-centre estimate")
    return config, sections
