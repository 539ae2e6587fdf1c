"""The wing-body's pitching moment along α, a step of the estimate (app/aerodynamics/estimate.py): the exposed
panels' lift at their aerodynamic centre (4.1.4.2), its centre of pressure moving along α on a low-aspect-ratio
wing (4.1.4.3), the body alone's moment (4.2.2.1), the zero-lift moment (4.1.4.1) with its Mach factor and the wing's
axial force at its height (its drag polar: 4.1.5.1, 4.1.5.2), summed as Digital DATCOM's WBCM sums them
(docs/estimation.md, "The methods")."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping

import numpy as np

from app.aerodynamics import methods as m
from app.aerodynamics.aerodynamic_centre import carryover_centre, panels_centre
from app.aerodynamics.body_lift import body_slender, crossflow
from app.aerodynamics.body_tail import body_camber
from app.aerodynamics.buildup import PanelsOnBody, body_interference
from app.aerodynamics.cambered_body import cambered_lift, linear_slopes
from app.aerodynamics.charts import chart
from app.aerodynamics.drag import reynolds_at
from app.aerodynamics.estimate_layout import Layout, Tables
from app.aerodynamics.pitch import wing_body_moment
from app.aerodynamics.planform import Panel
from app.aerodynamics.reader import NamelistReader
from app.aerodynamics.wing_drag import double_delta_drag, leading_edge_radius, lift_drag
from app.aerodynamics.wing_lift import panel_section
from app.aerodynamics.wing_moment import nonlinear_range, pressure_shift


def _pressure_shift(rd: NamelistReader, cfg: Layout, i: int, mach: float, naca: Mapping[str, str],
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
                            cfg.wing_reynolds[i])
    if section is None:
        rd.notes.append("Cm linear in the wing's normal force: DATCOM 4.1.4.3's centre of pressure along α needs the "
                        "wing section's Δy ($WGSCHR DELTAY or a NACA card read)")
        return 0.0
    zero = cfg.zero_w + math.radians(rd.number("SYNTHS", "ALIW", 0.0, why="DATCOM's default"))  # the wing's own
    rd.notes.append("Cm of a low-aspect-ratio wing: its centre of pressure moved along α by DATCOM 4.1.4.3, with the "
                    "wing's α_CLmax by 4.1.3.4 (its high- or low-aspect-ratio method on the exposed planform; of a "
                    "cranked one its straight-tapered equivalent's)")
    return pressure_shift(cfg.wing, mach, cfg.wing_slopes[i], section, cfg.centres[0][i], cfg.arcl[0], zero,
                          cfg.ref.c_ref, wing_alphas)


def incidence_shift(cfg: Layout, panel: Panel, big_k: float, incidence: float) -> float:
    """[rad] How much less of a surface's incidence i (``incidence`` [rad], $SYNTHS ALIW or ALIH) the lift of its
    panels on the body sees than the surface alone's: (1 − (k_W(B) + k_B(W))/(K_W(B) + K_B(W))) i, ``big_k`` the
    panels' K_W(B) + K_B(W) (their lift from an angle of attack) and k_W(B), k_B(W) of figures 4.3.1.2-12-A1/-A2 at
    d/b (from an incidence). Digital DATCOM's WBLIFT reads the wing alone's lift (at its incidence) at α less that
    (ALPEF, datcom.f line 48006; WBTAIL the tail's, line 48177), and WBCM takes the incidence's normal force with k
    in place of K (lines 47696-47699). 0 off a body or without incidence."""
    if cfg.body is None or incidence == 0.0:
        return 0.0
    tau = panel.body_semiwidth / panel.semispan
    small = chart("4.3.1.2-12A1_kWB")(tau) + chart("4.3.1.2-12A2_kBW")(tau)
    return (1.0 - small / big_k) * incidence


def body_linear(rd: NamelistReader, cfg: Layout) -> tuple[float, float, float]:
    """The body's own linear terms in the wing-body: (C_Nα [1/rad] on S_ref, the centre of that lift [m], C_mα [1/rad]
    on S_ref and c̄ about the moment centre). Of a body of revolution the body alone's slender-body terms (4.2.1.1,
    4.2.2.1, ``body_lift.body_slender``), as Digital DATCOM's WBLIFT and WBCM add the body alone's lift and moment
    (BODY(J+20), BODY(J+40), datcom.f lines 48009 and 47689); of a cambered one (``body_tail.body_camber``) the
    potential terms of 4.2.1.2 (``cambered_body.linear_slopes``), the rest along α ``body_crossflow``'s; of a body
    given by outlines the program's asymmetric-body routine does not take (METHOD 2),
    the nose's ahead of the exposed panels (4.2.1.1) and the straight body's moment, noted."""
    body, ref = cfg.body, cfg.ref
    if body is None:
        return 0.0, ref.x_cg, 0.0
    moment = body_slender(body, cfg.k2k1, ref.s_ref, ref.c_ref, ref.x_cg, program_moment=True)[1]
    camber = body_camber(rd, body, ref) if _outlined(rd) else None
    if camber is not None:
        lift, moment = linear_slopes(camber, ref.s_ref, ref.c_ref)
        rd.notes.append("the wing-body's body: its lift and moment along α by DATCOM 4.2.1.2's method for a body of "
                        "arbitrary camber (Digital DATCOM's BODOPT), as WBLIFT and WBCM take the body alone's; its "
                        "C_D0's share of its lift (C_D sin α) left out")
    elif _outlined(rd):
        rd.notes.append("the wing-body's lift with the nose's ahead of the exposed panels (4.2.1.1) in place of the "
                        "body alone's: DATCOM's lift of this body given by its outlines is not written")
        x_end = cfg.wing.exposed().x_apex
        area_end = body.area_at(x_end)
        lift = m.nose_lift_slope(cfg.k2k1, area_end, ref.s_ref)
        return lift, x_end - body.volume_to(x_end) / area_end if area_end > 0 else x_end, moment
    else:
        lift = body_slender(body, cfg.k2k1, ref.s_ref, ref.c_ref, ref.x_cg)[0]
    return lift, ref.x_cg - moment * ref.c_ref / lift if lift > 0.0 else ref.x_cg, moment


def _outlined(rd: NamelistReader) -> bool:
    return rd.array("BODY", "ZU") is not None or rd.array("BODY", "ZL") is not None


def body_crossflow(rd: NamelistReader, cfg: Layout, mach: float, alphas: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(ΔC_L, ΔC_m) of the body beyond its linear terms (``body_linear``) at each α [rad]: of a body of revolution
    its viscous cross-flow's (4.2.1.2, ``body_lift.crossflow``), of a cambered body the rest of its 4.2.1.2 lift and
    moment along α (its zero-lift angle and moment and its vortex term: ``cambered_body.cambered_lift``, its C_D0 left
    out of the lift), as Digital DATCOM's wing-body lift and moment take the body alone's (BODY(J+20), BODY(J+40) in
    WBLIFT and WBCM, datcom.f lines 48009 and 47689); zeros without a body or for an outlined body the asymmetric-body
    routine does not take."""
    a = np.asarray(alphas, dtype=float)
    body, ref = cfg.body, cfg.ref
    if body is None:
        return np.zeros_like(a), np.zeros_like(a)
    if not _outlined(rd):
        return crossflow(body, mach, a, ref.s_ref, ref.c_ref, ref.x_cg)
    camber = body_camber(rd, body, ref)
    if camber is None:
        return np.zeros_like(a), np.zeros_like(a)
    lift, moment, _ = cambered_lift(camber, a, 0.0, ref.s_ref, ref.c_ref)
    slopes = linear_slopes(camber, ref.s_ref, ref.c_ref)
    return lift - slopes[0] * a, moment - slopes[1] * a


Polar = Callable[[np.ndarray, np.ndarray], np.ndarray]  # the wing alone's C_D at its C_L and α [rad], on S_ref


def wing_polar(rd: NamelistReader, cfg: Layout, i: int, mach: float, naca: Mapping[str, str],
               reynolds_per_m: float | None, cd0_w: float | None) -> Polar:
    """The wing alone's drag polar as the axial force of its moment needs it (C_D at its C_L on S_ref and α [rad]),
    Digital DATCOM's WING(1...) from CDRAG: its C_D0 ``cd0_w`` (4.1.5.1 with R_LS, CDRAG's D(20) = B(46); 0 where
    not estimated) and 4.1.5.2's drag due to lift, C_L²/(π A e) on the exposed panels (e from the leading-edge
    suction parameter, ``wing_drag.span_efficiency``; e = 1 without the section's leading-edge radius or the Reynolds
    number), of a double delta 0.95 C_L tan(α + i_W) (``wing_drag.double_delta_drag``; datcom.f lines 3674-3684). On a
    body CDRAG takes the lift and its slope times K_W(B) of figure 4.3.1.2-10A (its RKWB, lines 3461-3472, the
    table ``buildup.body_interference`` reads) before it restores the lift: C_D,L at K_W(B) C_L, e at K_W(B) C_Lα."""
    cd0 = cd0_w or 0.0
    k_wb = body_interference(cfg.wing.body_semiwidth / cfg.wing.semispan)[0] if cfg.body is not None else 1.0
    if cfg.wing.planform_type == 2:
        def double_delta(lift: np.ndarray, alphas: np.ndarray) -> np.ndarray:
            return cd0 + double_delta_drag(k_wb * lift, alphas + cfg.incidences[0])

        return double_delta
    e = cfg.wing.exposed()
    radius, per_metre = leading_edge_radius(rd, "WGSCHR", "W", naca), reynolds_at(rd, mach, reynolds_per_m)
    k = (lift_drag(cfg.wing, cfg.wing_slopes[i], mach, per_metre, radius, k_wb, cfg.ref.s_ref).factor
         if radius is not None and per_metre is not None
         else k_wb ** 2 * cfg.ref.s_ref / (math.pi * e.aspect * e.area))

    def polar(lift: np.ndarray, alphas: np.ndarray) -> np.ndarray:
        out: np.ndarray = cd0 + k * np.asarray(lift, dtype=float) ** 2
        return out

    return polar


def _normal_force_moment(cfg: Layout, wb: PanelsOnBody, mach: float, i: int, incidence: float, own: np.ndarray,
                         cd: np.ndarray, shift: np.ndarray | float, schedule: np.ndarray) -> np.ndarray:
    """C_m of the panels' and the carry-over's normal force at each α [rad] of ``schedule`` as Digital DATCOM's
    WBCM sums it (datcom.f lines 47682-47701), from the wing alone's C_L ``own`` and C_D ``cd`` at each α (on S_ref,
    the incidence in them): its normal force C_N,W = C_L cos α + C_D sin α (M31O37, line 20325), C_Nα,W its 4.1.3.2
    slope and i_W the incidence ``incidence`` [rad];

        −(x_cp,W − x_cg)/c̄ · r (K_W(B) C_N,W − (K_W(B) − k_W(B)) C_Nα,W i_W)
        − (x_ac,B(W) − x_cg)/c̄ · (K_B(W) C_N,W − (K_B(W) − k_B(W)) C_Nα,W i_W),

    K_W(B), K_B(W) of figures 4.3.1.2-10A/-B as the program's tables hold them (WBCM's WB(2), WB(3):
    ``buildup.body_interference``; the lift's, slender-body theory's, are within 1.2 % of their sum up to d/b =
    0.35), k of figures 4.3.1.2-12A1/-A2, all at d/b. The wing's centre of pressure is its 4.1.4.2 centre with 4.1.4.3's
    ``shift`` [c̄] along its own α, the carry-over's 4.3.2.2's (``aerodynamic_centre``). WBCM takes the wing's arm
    from its moment, (C_m,W − C_m0)/C_N,W, which CMALPH computed from the normal force C_L/cos(α + i_W) before
    CACALC added the drag's: r = C_L/(cos(α + i_W) C_N,W), nil where the wing alone's lift is (a cranked or
    double-delta wing, or one of a symmetrical section, at α = −i_W: there the panels' incidence lift is left out
    of the moment)."""
    tau = cfg.wing.body_semiwidth / cfg.wing.semispan
    large = body_interference(tau)  # WBCM's WB(2), WB(3): figures 4.3.1.2-10A/B as WBLIFT reads them
    small = (chart("4.3.1.2-12A1_kWB")(tau), chart("4.3.1.2-12A2_kBW")(tau)) if incidence != 0.0 else (0.0, 0.0)
    normal = own * np.cos(schedule) + cd * np.sin(schedule)
    lifted = own / np.cos(schedule + incidence)
    ratio = np.divide(lifted, normal, out=np.zeros_like(normal), where=(normal != 0.0) & (own != 0.0))
    arms = [(panels_centre(cfg.wing, mach, cfg.wing_slopes[i], cfg.centres[0][i], cfg.arcl[0]) - cfg.ref.x_cg)
            / cfg.ref.c_ref + shift, (carryover_centre(cfg.wing, mach) - cfg.ref.x_cg) / cfg.ref.c_ref]
    out: np.ndarray = -sum(arm * r * (big * normal - (big - k) * wb.exposed * incidence)
                           for big, k, arm, r in ((large[0], small[0], arms[0], ratio),
                                                  (large[1], small[1], arms[1], 1.0)))
    return out


def wing_body_moment_at(rd: NamelistReader, cfg: Layout, wb: PanelsOnBody,
                        curve: Callable[[np.ndarray], np.ndarray] | None, d: dict[str, float], t: Tables, i: int,
                        mach: float, naca: Mapping[str, str],
                        polar: Polar | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The wing-body's C_m and C_mα at each α of the whole schedule (``pitch.wing_body_moment``): the wing alone's lift
    along 4.1.3.3 where ``curve`` gives it (the exposed panels' lift on S_ref at any α [rad]), else linear; on a
    body its normal force and the carry-over's as WBCM sums them (``_normal_force_moment``, the wing alone's C_D
    ``polar``'s: ``wing_polar``), with the body alone's moment and its cross-flow's (4.2.1.2, ``body_crossflow``)
    and the wing alone's axial force C_A = C_D cos α − C_L sin α at the wing's height z_W − z_cg (WINGC(40+J)·(ZW −
    ZCG)/c̄, datcom.f line 47701; the wing alone's C_A, CNCA line 5430); a wing alone's normal force C_L/cos(α +
    i_W) at its centre of pressure."""
    schedule = np.radians(cfg.schedule)  # the whole schedule (a single α with its neighbours ± 1°)
    incidence = math.radians(rd.number("SYNTHS", "ALIW", 0.0, why="DATCOM's default"))
    shift = _pressure_shift(rd, cfg, i, mach, naca, schedule + incidence)
    own = curve(schedule) if curve is not None else wb.exposed * (schedule - cfg.zero_w)  # the wing alone's C_L
    if cfg.body is None:
        arm = (wb.x_panels - cfg.ref.x_cg) / cfg.ref.c_ref + shift
        return wing_body_moment(schedule, -own / np.cos(schedule + incidence) * arm, 0.0,
                                cfg.cm0 * chart("4.1.4.1-6_cm0_mach")(mach), d["Cm_alpha"])
    cd = polar(own, schedule) if polar is not None else np.zeros_like(own)
    extra = body_crossflow(rd, cfg, mach, schedule)[1]  # the body's cross-flow moment (4.2.1.2)
    if polar is not None:
        extra = extra + (cd * np.cos(schedule) - own * np.sin(schedule)) * (cfg.wing.z - cfg.ref.z_cg) / cfg.ref.c_ref
    return wing_body_moment(schedule, _normal_force_moment(cfg, wb, mach, i, incidence, own, cd, shift, schedule),
                            t.parts["Cma_body"][-1], cfg.cm0 * chart("4.1.4.1-6_cm0_mach")(mach),  # 4.1.4.1's Mach factor
                            None, extra)
