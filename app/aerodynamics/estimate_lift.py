"""The wing-body's lift along α, one Mach at a time, as the longitudinal steps take it (``estimate_longitudinal``;
docs/estimation.md, "The lift along α"): a straight-tapered wing's along 4.1.3.3 to 4.1.3.4's maximum, a double
delta's and a cranked wing's by 4.1.3.3's methods for them, else linear (4.1.3.2), each with the body's own and the
body's cross-flow lift (4.2.1.1, 4.2.1.2) and the wing's incidence lifting with k (4.3.1.2), and its local slope
as DATCOM prints C_Lα.

Pure Python and numpy. Lengths [m], angles [rad] unless named in degrees.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import replace
from typing import NamedTuple

import numpy as np

from app.aerodynamics import methods as m
from app.aerodynamics.buildup import PanelsOnBody
from app.aerodynamics.estimate_layout import Layout, Tables
from app.aerodynamics.estimate_moment import body_crossflow, incidence_shift
from app.aerodynamics.planform import cranked_break, cranked_lift, double_delta_lift
from app.aerodynamics.reader import NamelistReader
from app.aerodynamics.wing_lift import (
    ARCL_DEFAULT,
    CRANKED_LINEAR_NOTE,
    CRANKED_NOTE,
    DOUBLE_DELTA_NOTE,
    local_slope,
    panel_section,
    wing_lift,
    wing_stall,
)


class Along(NamedTuple):
    """The wing-body's lift at each α of the linear range and its local slope dC_L/dα there [1/rad]; the exposed
    panels' own lift on S_ref at each α [deg] of the layout's schedule (the downwash's input, 4.4.1) and the α of
    the wing's maximum lift [deg] (None for a wing of low aspect ratio, whose lift is linear); that lift at any α;
    and the wing-body's lift and slope as the drag polar takes them (its panels' at the wing's full incidence,
    without the body's cross-flow: DATCOM's drag adds the wing alone's own, WBDRAG)."""

    lift: tuple[float, ...]
    slope: np.ndarray
    exposed: tuple[float, ...]
    stall_deg: float | None
    curve: Callable[[np.ndarray], np.ndarray]  # the exposed panels' lift on S_ref at any α [rad]
    drag_lift: tuple[float, ...] = ()  # the lift the drag polar takes: without the incidence's k or the cross-flow
    drag_slope: np.ndarray | None = None
    panels_lift: tuple[float, ...] = ()  # the lateral methods' C_L: no cross-flow, a low-aspect-ratio wing's linear


def linear_lift(rd: NamelistReader, cfg: Layout, mach: float, wb: PanelsOnBody, schedule: np.ndarray,
                 alphas_rad: tuple[float, ...]) -> tuple[tuple[float, ...], np.ndarray]:
    """The wing-body's lift linear in α at each α and its local slope there [1/rad]: the panels' from their zero lift,
    the incidence's with k (``incidence_shift``, WBLIFT), the body's own from α = 0 (4.2.1.1) and its cross-flow
    (4.2.1.2), the slope over the whole α ``schedule`` [rad] as DATCOM prints it."""
    k_sum = wb.k_panels + wb.k_body
    curve = k_sum * wb.exposed * (schedule - cfg.zero_w - _wing_shift(rd, cfg, wb)) \
        + (wb.lift - k_sum * wb.exposed) * schedule + body_crossflow(rd, cfg, mach, schedule)[0]
    at = [int(np.argmin(np.abs(schedule - a))) for a in alphas_rad]
    first = None if cfg.body is not None else wb.lift  # WBAERO differentiates the table at every α (47285-47287)
    slope = local_slope(schedule, curve, first) if len(schedule) > 1 else np.full(1, wb.lift)
    return tuple(float(curve[j]) for j in at), slope[at]


def _wing_shift(rd: NamelistReader, cfg: Layout, wb: PanelsOnBody) -> float:
    """[rad] The wing's incidence ($SYNTHS ALIW) the wing-body's lift does not see (``incidence_shift``: its lift
    with k, not K, WBLIFT)."""
    incidence = math.radians(rd.number("SYNTHS", "ALIW", 0.0, why="DATCOM's default"))
    return incidence_shift(cfg, cfg.wing, wb.k_panels + wb.k_body, incidence)


def wing_lift_along_alpha(rd: NamelistReader, cfg: Layout, i: int, mach: float, wb: PanelsOnBody,
                           alphas_rad: tuple[float, ...], naca: Mapping[str, str], t: Tables) -> Along | None:
    """The exposed panels' lift along 4.1.3.3/4.1.3.4 (``wing_lift``) over the whole α schedule, times K_W(B) +
    K_B(W), with the body's own linear lift from α = 0 (``estimate_longitudinal._wing_body``), as ``Along``; None,
    noted, where the section's Δy or c_lmax is not known."""
    if cfg.wing.planform_type == 2:  # 4.1.3.3's double-delta lift (planform.double_delta_lift), no stall
        def dd(a: np.ndarray) -> np.ndarray:  # the exposed panels' on S_ref, at the wing's chord plane α + ALIW
            return double_delta_lift(cfg.wing.exposed(), m.prandtl_glauert_beta(mach), wb.exposed, a + cfg.incidences[0])

        schedule, k_sum = np.asarray(t.schedule), wb.k_panels + wb.k_body
        shift = _wing_shift(rd, cfg, wb)
        nose = (wb.lift - k_sum * wb.exposed) * schedule  # the body's from α = 0 (4.2.1.1)
        rd.notes.append(DOUBLE_DELTA_NOTE)
        first = None if cfg.body is not None else wb.lift  # WBAERO differentiates the table at every α (47285-47287)
        shifted = k_sum * dd(schedule - shift) + nose
        return _along(rd, cfg, mach, schedule, alphas_rad, (shifted, k_sum * dd(schedule) + nose, shifted), first,
                      tuple(float(x) for x in dd(np.radians(cfg.schedule))), None, dd)
    if cfg.wing.planform_type == 3:
        return _cranked_along(rd, cfg, mach, wb, alphas_rad, t)
    e = cfg.wing.exposed()
    clmax = rd.array("WGSCHR", "CLMAX")
    deltay, xovc = rd.raw("WGSCHR", "DELTAY"), rd.raw("WGSCHR", "XOVC")
    section = panel_section(deltay if isinstance(deltay, float) else None,
                            clmax[min(i, len(clmax) - 1)] if clmax else None, naca.get("W"),
                            cfg.wing_reynolds[i], xovc if isinstance(xovc, float) else None)
    if section is None:
        rd.notes.append("CL linear in α: the wing section's leading-edge sharpness and maximum lift ($WGSCHR DELTAY "
                        "and CLMAX, or a NACA card read) are not known, so DATCOM 4.1.3.3/4.1.3.4 are not applied")
        return None
    slope_e = m.lift_curve_slope(e.aspect, mach, cfg.wing_slopes[i], e.tan_sweep(0.5))
    arcl = rd.raw("WGPLNF", "ARCL")
    incidence = math.radians(rd.number("SYNTHS", "ALIW", 0.0, why="DATCOM's default"))
    stall = wing_stall(e.aspect, e.taper, e.tan_sweep(0.0), mach, section.delta_y, section.clmax, slope_e,
                       cfg.zero_w, min(max(arcl, 3.0), 4.0) if isinstance(arcl, float) else ARCL_DEFAULT,
                       (section.x_thickness, incidence))
    for k, v in (("CLmax_W_exposed", stall.cl_max * e.area / cfg.ref.s_ref),
                 ("alpha_CLmax_W", stall.alpha_span + cfg.zero_w), ("delta_y_W", section.delta_y),
                 ("clmax_section_W", section.clmax)):
        t.part(k, v)
    schedule = np.asarray(t.schedule)
    k_sum = wb.k_panels + wb.k_body
    shift = _wing_shift(rd, cfg, wb)
    nose = (wb.lift - k_sum * wb.exposed) * schedule  # the body lifts from α = 0 (4.2.1.1)
    # the drag's as before: at the full incidence, a low-aspect-ratio wing's linear (its polar is the drag's step);
    # the lateral methods' with the incidence's k, a low-aspect-ratio wing's linear (their C_l_beta/C_L is theirs)
    linear = replace(stall, along=stall.high_aspect)
    curves = [k_sum * wing_lift(s, slope_e, cfg.zero_w, schedule - d) * e.area / cfg.ref.s_ref + nose
              for s, d in ((stall, shift), (linear, 0.0), (linear, shift))]
    rd.notes.append("CL along α: the exposed wing panels' lift by DATCOM 4.1.3.3 up to the maximum of 4.1.3.4 "
                    f"({section.source}; Δy {section.delta_y:.2f} % chord), times K_W(B) + K_B(W) with the body's "
                    "linear lift; CL_alpha and Cm_alpha the local slope of that curve over the α schedule as DATCOM "
                    "prints them (charts read linearly, held at their ends)"
                    + ("" if stall.high_aspect else "; the wing is of low aspect ratio for 4.1.3.4: its C_Lmax and "
                       "α_CLmax by 4.1.3.4's low-aspect-ratio method (figures 4.1.3.4-23, -24A, -25), the section "
                       f"thickest at x/c {section.x_thickness:.2f}"))
    if float(np.max(schedule)) >= stall.alpha_span + cfg.zero_w:
        rd.notes.append("CL above the wing's α_CLmax by 4.1.3.3's formula carried on: DATCOM's post-stall branch is "
                        "not written")
    def exposed(alphas: np.ndarray) -> np.ndarray:
        out: np.ndarray = wing_lift(stall, slope_e, cfg.zero_w, alphas) * e.area / cfg.ref.s_ref
        return out

    first = None if cfg.body is not None else wb.lift  # WBAERO differentiates the table at every α (47285-47287)
    return _along(rd, cfg, mach, schedule, alphas_rad, (curves[0], curves[1], curves[2]), first,
                  tuple(float(x) for x in exposed(np.radians(cfg.schedule))),
                  math.degrees(stall.alpha_span + cfg.zero_w) if stall.high_aspect else None, exposed)


def _along(rd: NamelistReader, cfg: Layout, mach: float, schedule: np.ndarray, alphas_rad: tuple[float, ...],
           curves: tuple[np.ndarray, np.ndarray, np.ndarray], first: float | None, exposed: tuple[float, ...],
           stall_deg: float | None, curve: Callable[[np.ndarray], np.ndarray]) -> Along:
    """``Along`` from the wing-body's lift over the α ``schedule`` [rad], ``curves``: its own (the incidence's with
    k), the drag's and the lateral methods' (as they took it before this lift: the incidence's with K, a wing of
    low aspect ratio linear; the incidence's with k, linear), the body's cross-flow lift (4.2.1.2) added to the
    first: their values at ``alphas_rad`` and local slopes (``local_slope``, ``first`` at the first α)."""
    lift = curves[0] + body_crossflow(rd, cfg, mach, schedule)[0]
    at = [int(np.argmin(np.abs(schedule - a))) for a in alphas_rad]
    return Along(tuple(float(lift[j]) for j in at), local_slope(schedule, lift, first)[at], exposed, stall_deg, curve,
                 tuple(float(curves[1][j]) for j in at), local_slope(schedule, curves[1], first)[at],
                 tuple(float(curves[2][j]) for j in at))


def _cranked_along(rd: NamelistReader, cfg: Layout, mach: float, wb: PanelsOnBody, alphas_rad: tuple[float, ...],
                   t: Tables) -> Along | None:
    """The lift along α of a cranked (TYPE=3, planform.cranked_lift) wing by 4.1.3.3's method for it, no stall,
    times K_W(B) + K_B(W), its incidence's with k (WBLIFT's ALPEF, datcom.f line 48006), with the body's own linear
    lift from α = 0 and the body's cross-flow (``_along``);
    None, noted, for a cranked wing whose break figure 4.1.3.3-57 has no positive angle for."""
    e, beta = cfg.wing.exposed(), m.prandtl_glauert_beta(mach)
    try:
        brk = cranked_break(e)
    except ValueError:
        rd.notes.append(CRANKED_LINEAR_NOTE + " (its inboard panel is not swept back)")
        return None
    if brk < 0.0:
        rd.notes.append(CRANKED_LINEAR_NOTE + f" (figure 4.1.3.3-57 carried to the inboard panel's cot Λ_LE as "
                        f"DATCOM does gives a break at {brk:.0f}°, and the program's C_L then not nil at zero "
                        "angle)")
        return None

    def lift(a: np.ndarray) -> np.ndarray:  # the exposed panels' on S_ref, at the wing's chord plane α + ALIW
        return cranked_lift(e, beta, wb.exposed, a + cfg.incidences[0])

    schedule, k_sum = np.asarray(t.schedule), wb.k_panels + wb.k_body
    nose = (wb.lift - k_sum * wb.exposed) * schedule  # the body's from α = 0 (4.2.1.1)
    shifted = k_sum * lift(schedule - _wing_shift(rd, cfg, wb)) + nose  # the incidence's with k (WBLIFT's ALPEF)
    rd.notes.append(CRANKED_NOTE)
    first = None if cfg.body is not None else wb.lift  # WBAERO differentiates the table at every α (47285-47287)
    return _along(rd, cfg, mach, schedule, alphas_rad, (shifted, k_sum * lift(schedule) + nose, shifted), first,
                  tuple(float(x) for x in lift(np.radians(cfg.schedule))), None, lift)


def downwash_stall_deg(rd: NamelistReader, cfg: Layout, naca: Mapping[str, str]) -> float | None:
    """[deg] The straight-tapered wing's α_CLmax as 4.4.1-66's effective aspect ratio takes it in Digital DATCOM
    (DWASH's A(127), set once by CLMCH0, datcom.f lines 4122-4159): 4.1.3.4's at M = 0 (``wing_stall``, the first
    Mach's section slope) with the section's low-speed maximum lift $WGSCHR CLMAXL, else the NACA card's c_lmax at
    the first Mach's Reynolds number; a section given by $WGSCHR without CLMAXL has it 0, the program's unset
    value (noted). None where the section's Δy is not known, or for a double-delta or cranked wing."""
    if cfg.wing.planform_type in (2, 3) or not cfg.wing_slopes:
        return None
    deltay, xovc, low = rd.raw("WGSCHR", "DELTAY"), rd.raw("WGSCHR", "XOVC"), rd.raw("WGSCHR", "CLMAXL")
    deltay = deltay if isinstance(deltay, float) else None
    xovc = xovc if isinstance(xovc, float) else None
    reynolds = cfg.wing_reynolds[0] if cfg.wing_reynolds else None
    section = panel_section(deltay, low if isinstance(low, float) else None, naca.get("W"), reynolds, xovc)
    if section is None and deltay is not None:
        section = panel_section(deltay, rd.number("WGSCHR", "CLMAXL", 0.0, why="Digital DATCOM's unset value, "
                                                  "in 4.4.1-66's α_CLmax (CLMCH0)"), None, reynolds, xovc)
    if section is None:
        return None
    e = cfg.wing.exposed()
    arcl = rd.raw("WGPLNF", "ARCL")
    incidence = math.radians(rd.number("SYNTHS", "ALIW", 0.0, why="DATCOM's default"))
    stall = wing_stall(e.aspect, e.taper, e.tan_sweep(0.0), 0.0, section.delta_y, section.clmax,
                       m.lift_curve_slope(e.aspect, 0.0, cfg.wing_slopes[0], e.tan_sweep(0.5)), cfg.zero_w,
                       min(max(arcl, 3.0), 4.0) if isinstance(arcl, float) else ARCL_DEFAULT,
                       (section.x_thickness, incidence))
    return math.degrees(stall.alpha_span + cfg.zero_w)
