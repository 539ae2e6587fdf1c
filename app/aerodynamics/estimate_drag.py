"""The drag step of the estimate of a wing configuration (docs/estimation.md, "Drag and zero lift"), one Mach at
a time: the components' C_D0 (4.1.5.1, 4.2.3.1, ``app.aerodynamics.drag``), the wing's first (its wake sets the
horizontal tail's q_H/q, 4.4.1), and the wing's drag due to lift (4.1.5.2) along its C_L, into the polar C_D and
C_D_alpha at each α; the wing's own C_D0 and induced drag for the rotary derivatives.

Pure Python and numpy: frozen dataclasses in and out. Lengths [m], angles [rad].
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from app.aerodynamics import methods as m
from app.aerodynamics.buildup import PanelsOnBody
from app.aerodynamics.drag import (
    DOUBLE_DELTA_DRAG_NOTE,
    DRAG_NOTES,
    cranked_drag_increment,
    cranked_span_efficiency,
    cranked_suction,
    double_delta_drag,
    reynolds_at,
    span_efficiency,
    wing_suction,
    zero_lift_drag,
)
from app.aerodynamics.estimate_layout import Layout, Tables
from app.aerodynamics.estimate_longitudinal import Along
from app.aerodynamics.planform import cranked_lift_ratio, cranked_methods_apply
from app.aerodynamics.reader import NamelistReader
from app.aerodynamics.sections import section_shape
from app.aerodynamics.vortex import induced_drag_factor

CRANKED_DRAG_NOTE = ("CD: the cranked wing's (TYPE=3) drag due to lift by DATCOM 4.1.5.2 as Digital DATCOM's CDRAG "
                     "takes it: C_L²/(π A e) with e = (C_Lα/A)/(R' C_Lα/A + (1 − R') π), R' its two panels' "
                     "suction parameters of figure 4.1.5.2-53 weighted by their spans, plus figure 4.1.5.2-54's "
                     "increment at |C_L|/A")


def wing_zero_lift_drag(rd: NamelistReader, cfg: Layout, mach: float, naca: Mapping[str, str],
                         reynolds_per_m: float | None) -> tuple[float, dict[str, float]] | None:
    """The wing's C_D0 (4.1.5.1, ``drag.zero_lift_drag``) on S at ``mach``; None, noted, without its Reynolds number
    or section thickness."""
    return zero_lift_drag(rd, mach, None, [("WGSCHR", "W", cfg.wing, False)], naca, cfg.ref.s_ref, reynolds_per_m)


def _configuration_zero_lift_drag(rd: NamelistReader, cfg: Layout, mach: float, naca: Mapping[str, str],
                                  reynolds_per_m: float | None,
                                  wing: tuple[float, dict[str, float]] | None) -> tuple[float, dict[str, float]] | None:
    """The configuration's C_D0 and its parts (the body's, 4.2.3.1, then each surface's, 4.1.5.1), the wing's
    ``wing`` (``wing_zero_lift_drag``) among them; None, noted, where a component's is not estimated."""
    if wing is None:
        return None
    body = zero_lift_drag(rd, mach, cfg.body, [], naca, cfg.ref.s_ref, reynolds_per_m)
    tails = zero_lift_drag(rd, mach, None, ([("HTSCHR", "H", cfg.tail, False)] if cfg.tail is not None else [])
                           + ([("VTSCHR", "V", cfg.fin, True)] if cfg.fin is not None else [])
                           + ([("VFSCHR", "F", cfg.ventral, True)] if cfg.ventral is not None else []),
                           naca, cfg.ref.s_ref, reynolds_per_m)
    if body is None or tails is None:
        return None
    parts = {**body[1], **wing[1], **tails[1]}
    return sum(parts.values()), parts


def _drag_due_to_lift_factor(rd: NamelistReader, cfg: Layout, i: int, mach: float, naca: Mapping[str, str],
                             reynolds_per_m: float | None, t: Tables, k_wb: float = 1.0) -> tuple[float, float]:
    """1/(π A e) of the wing's drag due to lift (4.1.5.2, ``drag.span_efficiency``) on its exposed panels' aspect
    ratio and lift slope, from the section's leading-edge radius ($WGSCHR LERI or the NACA card's): (the drag's, the
    rotary derivatives'); on a body the drag's is the vortex lattice's induced drag and the rotary derivatives' still
    4.1.5.2's (DATCOM's SUBRYW takes the wing's own drag polar, WING(1...)); without a radius both the lattice's.
    A cranked wing's (``cranked_methods_apply``) by CDRAG's method for one, on a body with its lift slope times
    ``k_wb``, K_W(B), for the drag's."""
    e = cfg.wing.exposed()
    leri = rd.raw("WGSCHR", "LERI")
    shape = section_shape(naca["W"]) if "W" in naca else None
    radius = leri if isinstance(leri, float) else (shape.le_radius if shape is not None else None)
    per_metre = reynolds_at(rd, mach, reynolds_per_m)
    lattice = float(induced_drag_factor(cfg.wing, mach))
    if radius is None or per_metre is None:
        rd.notes.append("CD: the wing's drag due to lift by the vortex lattice's induced drag (no leading-edge radius, "
                        "$WGSCHR LERI or a NACA card, for DATCOM 4.1.5.2's suction parameter)")
        return lattice, lattice
    slope = m.lift_curve_slope(e.aspect, mach, cfg.wing_slopes[i], e.tan_sweep(0.5))
    if cranked_methods_apply(cfg.wing):  # R' of the two panels, e without the factor 1.1; on a body CDRAG's C_Lα
        outboard = rd.raw("WGSCHR", "LERO")  # and C_L times K_W(B) (datcom.f lines 3463-3472)
        suction = cranked_suction(e, mach, per_metre, (radius, outboard if isinstance(outboard, float) else radius))
        slope *= cranked_lift_ratio(e, m.prandtl_glauert_beta(mach))
        own, on_body = (1.0 / (math.pi * e.aspect * cranked_span_efficiency(slope * k, e.aspect, suction))
                        * cfg.wing.area / e.area for k in (1.0, k_wb))
        t.part("R_suction_W", suction)
        rd.notes.append(CRANKED_DRAG_NOTE)
        return on_body, own
    suction = wing_suction(e, mach, per_metre, radius)
    efficiency = span_efficiency(slope, e.aspect, suction)
    t.part("R_suction_W", suction)
    t.part("e_W", efficiency)
    own = 1.0 / (math.pi * e.aspect * efficiency) * cfg.wing.area / e.area
    if cfg.body is not None:  # DATCOM's wing-body drag polar (its minimum at α = 0 on a cambered wing) is not written
        rd.notes.append("CD: the wing-body's drag due to lift by the vortex lattice's induced drag of the wing along the "
                        "wing-body's C_L (DATCOM's wing-body drag polar is not written); the rotary derivatives take "
                        "the wing's own, DATCOM 4.1.5.2's C_L²/(π A e) on the exposed panels")
        return lattice, own
    rd.notes.append("CD: the wing's drag due to lift C_L²/(π A e) by DATCOM 4.1.5.2 on the exposed panels, e from the "
                    "leading-edge suction parameter of figure 4.1.5.2-53 and the lift slope, with the wing's C_L along "
                    "α; its twist terms (figures 4.1.5.2-42, -48) are not included")
    return own, own


def cranked_increment(cfg: Layout, lift_own: np.ndarray) -> np.ndarray:
    """A cranked wing's drag-due-to-lift increment of figure 4.1.5.2-54 (``drag.cranked_drag_increment``) at each
    C_L on its own area, on that area, nil for a wing of another type."""
    if not cranked_methods_apply(cfg.wing):
        return np.zeros(len(lift_own))
    return cranked_drag_increment(lift_own, cfg.wing.exposed().aspect)


def cranked_drag_on_reference(cfg: Layout, k_wb: float, factor: float, along: Along, alphas: np.ndarray) -> np.ndarray:
    """[on S_ref] A cranked wing's drag due to lift at each α [rad] as CDRAG takes it (datcom.f lines 3650-3662):
    C_L²/(π A e) + ΔC_D,L of figure 4.1.5.2-54 on the exposed panels, C_L their lift times K_W(B) ``k_wb`` on a
    body, ``factor`` 1/(π A e) on the wing's theoretical area."""
    e, s_ref = cfg.wing.exposed(), cfg.ref.s_ref
    lift = k_wb * along.curve(alphas) * s_ref / e.area
    own = factor * e.area / cfg.wing.area * lift ** 2 + cranked_drag_increment(lift, e.aspect)
    out: np.ndarray = own * e.area / s_ref
    return out


def double_delta_drag_on_reference(cfg: Layout, wb: PanelsOnBody, along: Along, alphas: np.ndarray) -> np.ndarray:
    """[on S_ref] A double delta's drag due to lift at each α [rad] (``drag.double_delta_drag``) on the exposed panels'
    lift, times K_W(B) on a body (CDRAG, datcom.f lines 3463-3472)."""
    return (wb.k_panels if cfg.body is not None else 1.0) * double_delta_drag(along.curve(alphas),
                                                                              alphas + cfg.incidences[0])


def drag_at(rd: NamelistReader, cfg: Layout, i: int, mach: float, wb: PanelsOnBody, alphas_rad: tuple[float, ...],
          naca: Mapping[str, str], reynolds_per_m: float | None, t: Tables, along: Along | None,
          wing_cd0: tuple[float, dict[str, float]] | None) -> tuple[float, float] | None:
    """The drag polar: the components' C_D0 (4.1.5.1, 4.2.3.1; the wing's ``wing_cd0``) and the wing's drag due to
    lift (4.1.5.2) along its C_L (``along``: the wing-body's lift and local slope at each α, else linear); the
    wing's own (C_D0, C_Di/C_L²) on its area, for the rotary derivatives (None without a drag estimate; a cranked
    wing's C_Di/C_L² that of ``cranked_drag_on_reference``)."""
    wing, s_ref = cfg.wing, cfg.ref.s_ref
    t.part("alpha_zero_W", cfg.zero_w)
    cd0 = _configuration_zero_lift_drag(rd, cfg, mach, naca, reynolds_per_m, wing_cd0)
    if cd0 is None:
        return None
    if along is None:
        cl_own = wb.lift * (np.array(alphas_rad) - cfg.zero_w) * s_ref / wing.area
        slope_own = np.full(len(alphas_rad), wb.lift * s_ref / wing.area)
    else:
        cl_own, slope_own = np.asarray(along.lift) * s_ref / wing.area, along.slope * s_ref / wing.area
    k_wb = wb.k_panels if cfg.body is not None else 1.0
    k_i, k_own = _drag_due_to_lift_factor(rd, cfg, i, mach, naca, reynolds_per_m, t, k_wb)
    cd_l, cd_l_alpha = k_i * cl_own ** 2, 2.0 * k_i * cl_own * slope_own
    if cranked_methods_apply(wing) and along is not None:  # CDRAG's cranked wing, on the exposed panels' lift
        a, h = np.asarray(alphas_rad), 1e-4
        cd_l = cranked_drag_on_reference(cfg, k_wb, k_i, along, a) * s_ref / wing.area
        cd_l_alpha = (cranked_drag_on_reference(cfg, k_wb, k_i, along, a + h)
                      - cranked_drag_on_reference(cfg, k_wb, k_i, along, a - h)) / (2 * h) * s_ref / wing.area
    if wing.planform_type == 2 and along is not None:  # 4.1.5.2 as DATCOM's CDRAG takes a double delta
        rd.notes.append(DOUBLE_DELTA_DRAG_NOTE)
        a, h = np.asarray(alphas_rad), 1e-4
        cd_l = double_delta_drag_on_reference(cfg, wb, along, a) * s_ref / wing.area
        cd_l_alpha = (double_delta_drag_on_reference(cfg, wb, along, a + h)
                      - double_delta_drag_on_reference(cfg, wb, along, a - h)) / (2 * h) * s_ref / wing.area
    t.drag["CD"].append(tuple(float(x) for x in cd0[0] + cd_l * wing.area / s_ref))
    t.drag["CD_alpha"].append(tuple(float(x) for x in cd_l_alpha * wing.area / s_ref))
    for k, v in (*cd0[1].items(), ("CD0", cd0[0]), ("CDi/CL2_wing", k_i)):
        t.part(k, v)
    # a cranked wing's rotary derivatives take CDRAG's polar, on a body with its lift times K_W(B) (the WING arrays)
    return float(cd0[1]["CD0_W"]) * s_ref / wing.area, k_i if cranked_methods_apply(wing) else k_own


def drag_sections(rd: NamelistReader, machs: tuple[float, ...], t: Tables, sections: dict[str, tuple[str, ...]]) -> None:
    """The drag polar into the answer's tables with its sections and notes, where every Mach has one."""
    if len(t.drag["CD"]) == len(machs):
        t.by_alpha.update(t.drag)
        sections.update({"CD": ("4.1.5.1", "4.1.5.2", "4.2.3.1"), "CD_alpha": ("4.1.5.2",)})
        rd.notes.extend(DRAG_NOTES)
