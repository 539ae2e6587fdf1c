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
    double_delta_drag,
    reynolds_at,
    span_efficiency,
    wing_suction,
    zero_lift_drag,
)
from app.aerodynamics.estimate_layout import Layout, Tables
from app.aerodynamics.estimate_longitudinal import Along
from app.aerodynamics.reader import NamelistReader
from app.aerodynamics.sections import section_shape
from app.aerodynamics.vortex import induced_drag_factor


def wing_zero_lift_drag(rd: NamelistReader, cfg: Layout, mach: float, naca: Mapping[str, str],
                        reynolds_per_m: float | None, correlated: bool = False) -> tuple[float, dict[str, float]] | None:
    """The wing's C_D0 (4.1.5.1, ``drag.zero_lift_drag``; ``correlated``: with R_LS, as CDRAG) on S at ``mach``;
    None, noted, without its Reynolds number or section thickness."""
    return zero_lift_drag(rd, mach, None, [("WGSCHR", "W", cfg.wing, False)], naca, cfg.ref.s_ref, reynolds_per_m,
                          correlated)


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
                             reynolds_per_m: float | None, t: Tables) -> tuple[float, float]:
    """1/(π A e) of the wing's drag due to lift (4.1.5.2, ``drag.span_efficiency``) on its exposed panels' aspect
    ratio and lift slope, from the section's leading-edge radius ($WGSCHR LERI or the NACA card's): (the drag's, the
    rotary derivatives'); on a body the drag's is the vortex lattice's induced drag and the rotary derivatives' still
    4.1.5.2's (DATCOM's SUBRYW takes the wing's own drag polar, WING(1...)); without a radius both the lattice's."""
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
    suction = wing_suction(e, mach, per_metre, radius)
    # on a body, CDRAG takes the panels' lift and its slope times K_W(B) (figure 4.3.1.2-10A at (b − b_e)/b,
    # datcom.f lines 3462-3471): the drag due to lift of the panels' own C_L is K_W(B)² times theirs alone
    k_wb = m.interference(cfg.wing.body_semiwidth / cfg.wing.semispan)[0] if cfg.body is not None else 1.0
    slope = k_wb * m.lift_curve_slope(e.aspect, mach, cfg.wing_slopes[i], e.tan_sweep(0.5))
    efficiency = span_efficiency(slope, e.aspect, suction)
    t.part("R_suction_W", suction)
    t.part("e_W", efficiency)
    own = k_wb ** 2 / (math.pi * e.aspect * efficiency) * cfg.wing.area / e.area
    if cfg.body is not None:  # DATCOM's wing-body drag polar (its minimum at α = 0 on a cambered wing) is not written
        rd.notes.append("CD: the wing-body's drag due to lift by the vortex lattice's induced drag of the wing along the "
                        "wing-body's C_L (DATCOM's wing-body drag polar is not written); the rotary derivatives take "
                        "the wing's own, DATCOM 4.1.5.2's C_L²/(π A e) on the exposed panels with their lift times K_W(B)")
        return lattice, own
    rd.notes.append("CD: the wing's drag due to lift C_L²/(π A e) by DATCOM 4.1.5.2 on the exposed panels, e from the "
                    "leading-edge suction parameter of figure 4.1.5.2-53 and the lift slope, with the wing's C_L along "
                    "α; its twist terms (figures 4.1.5.2-42, -48) are not included")
    return own, own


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
    wing's own (C_D0, C_Di/C_L²) on its area, for the rotary derivatives (None without a drag estimate)."""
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
    k_i, k_own = _drag_due_to_lift_factor(rd, cfg, i, mach, naca, reynolds_per_m, t)
    cd_l, cd_l_alpha = k_i * cl_own ** 2, 2.0 * k_i * cl_own * slope_own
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
    # the rotary derivatives' polar: the wing's C_D0 as CDRAG computes it, with 4.1.5.1's R_LS (docs/estimation.md)
    own = wing_zero_lift_drag(rd, cfg, mach, naca, reynolds_per_m, correlated=True)
    return float((own or cd0)[1]["CD0_W"]) * s_ref / wing.area, k_own


def drag_sections(rd: NamelistReader, machs: tuple[float, ...], t: Tables, sections: dict[str, tuple[str, ...]]) -> None:
    """The drag polar into the answer's tables with its sections and notes, where every Mach has one."""
    if len(t.drag["CD"]) == len(machs):
        t.by_alpha.update(t.drag)
        sections.update({"CD": ("4.1.5.1", "4.1.5.2", "4.2.3.1"), "CD_alpha": ("4.1.5.2",)})
        rd.notes.extend(DRAG_NOTES)
