"""The lateral-directional and rotary steps of the estimate of a wing configuration (docs/estimation.md, "The
lateral derivatives", "The rotary derivatives"), one Mach at a time: C_Yβ, C_nβ, C_lβ at each α
(``app.aerodynamics.lateral``), then C_lp, C_Yp, C_np, C_nr, C_lr along the wing's C_L and C_D
(``app.aerodynamics.rotary``: the wing's, the horizontal tail's C_lp, the vertical panels' terms); and the sections
of these derivatives, with what the configuration lacks left out and noted.

Pure Python and numpy: frozen dataclasses in and out. Lengths [m], angles [rad].
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping

import numpy as np

from app.aerodynamics import methods as m
from app.aerodynamics.aerodynamic_centre import high_aspect, panels_centre
from app.aerodynamics.buildup import PanelsOnBody, fin_arms, vertical_panels
from app.aerodynamics.charts import LINEAR, chart
from app.aerodynamics.estimate_drag import cranked_drag_on_reference, double_delta_drag_on_reference
from app.aerodynamics.estimate_layout import LATERAL, Layout, Tables
from app.aerodynamics.estimate_lift import Along
from app.aerodynamics.lateral import Surface, lateral, lateral_notes
from app.aerodynamics.planform import Panel
from app.aerodynamics.reader import NamelistReader
from app.aerodynamics.rotary import (
    ROTARY_NOTES,
    WingGeometry,
    WingPolar,
    fin_rotary,
    rotary_tan_sweep,
    slope,
    table_slope_ratio,
    wing_rotary,
    zero_lift_roll_damping,
)
from app.aerodynamics.surface_lift import tail_alone
from app.aerodynamics.tail_lattice import junction
from app.aerodynamics.vortex import induced_drag_factor


def tail_alone_lift(rd: NamelistReader, cfg: Layout, i: int, mach: float, naca: Mapping[str, str],
                    alphas_rad: tuple[float, ...]) -> tuple[float, ...] | None:
    """The horizontal tail alone's C_L on S at each α (a canard's main wing's too), as SUBLAT's second pass takes it
    for the tail's C_lβ (HT(21...), DATCOM's tail as a wing alone): its exposed panels' lift in the free stream from
    the tail's zero lift (its incidence included), along 4.1.3.3 up to 4.1.3.4's maximum where its section's Δy and
    c_lmax are known ($HTSCHR DELTAY, CLMAX or the NACA H card), else 4.1.3.2's straight line, as the wing's own
    (``estimate_longitudinal``; DATCOM's WING(21...) of a wing on a body is its exposed panels' lift likewise);
    None without a tail."""
    tail = cfg.tail
    if tail is None:
        return None
    incidence = math.radians(rd.number("SYNTHS", "ALIH", 0.0, why="DATCOM's default"))
    lift = tail_alone(rd, cfg, tail, i, mach, naca, cfg.zero_h, incidence).lift(cfg.zero_h, np.asarray(alphas_rad))
    return tuple(float(x) for x in lift)


def lateral_at(cfg: Layout, i: int, mach: float, wing: Surface, tail: Surface | None, alphas_rad: tuple[float, ...],
             t: Tables, reynolds_per_m: float | None = None,
             body_heights: tuple[tuple[float, ...], tuple[float, ...]] | None = None,
             planform_body: bool = False) -> dict[str, float]:
    """The lateral-directional derivatives at each α (app/aerodynamics/lateral.py) into ``t``."""
    fin, ventral = vertical_panels(cfg.fin, cfg.fin_slopes, cfg.fin_up, cfg.ventral, cfg.ventral_slopes, i)
    ref = cfg.ref
    lat = lateral(wing, cfg.body, cfg.k2k1, tail, fin, mach, alphas_rad, ref.s_ref, ref.b_ref, ref.c_ref, ref.x_cg,
                  ref.z_cg, ventral, reynolds_per_m, body_heights, planform_body)
    for k, v in (("CY_beta", lat.cy_beta), ("Cn_beta", lat.cn_beta), ("Cl_beta", lat.cl_beta)):
        t.by_alpha[k].append(v)
    for k, x in lat.parts.items():
        t.part(k, x)
    t.lateral_sections = lat.sections
    return lat.parts


TailLift = Callable[[tuple[float, ...]], tuple[float, ...] | None]  # ``tail_alone_lift`` at given α [rad]


def _tail_roll_damping(cfg: Layout, i: int, mach: float, alpha: np.ndarray, lift: TailLift | None,
                       cd0: float | None) -> np.ndarray:
    """7.4.2.1's horizontal-tail term of C_lp at each ``alpha`` [rad], 7.1.2.1 on the tail's own arrays as SUBHYW
    evaluates it (datcom.f lines 28125-28330, SUBRYW's C_lp on the tail): its C_lp at zero lift times the local
    slope's ratio C_Lα(α)/C_Lα(α0) along the tail alone's lift (``tail_alone_lift``), plus (ΔC_lp/C_L²)_drag C_L²
    (figure 7.1.2.2-24 at its quarter-chord sweep), at zero lift alone without its lift; and −C_D0/8 of its own
    C_D0 (``cd0``, on S, where the drag estimated it; SUBHYW's CDO, its C_D at zero lift)."""
    tail = cfg.tail
    if tail is None:
        return np.zeros(alpha.shape)
    own = np.full(alpha.shape, zero_lift_roll_damping(tail, mach, m.section_slope_ratio(cfg.tail_slopes[i], mach)))
    along = lift(tuple(float(a) for a in alpha)) if lift is not None else None
    if along is not None:
        cl = np.asarray(along) * cfg.ref.s_ref / tail.area
        cla = slope(alpha, cl)
        per_cl2 = chart("7.1.2.2-24_dClp_drag_over_CL2")(math.degrees(math.atan(rotary_tan_sweep(tail))), tail.aspect,
                                                         below=(LINEAR, LINEAR), above=(LINEAR, LINEAR))
        own = own * cla / float(np.interp(cfg.zero_h, alpha, cla)) + per_cl2 * cl ** 2
    if cd0 is not None:
        own = own - cd0 * cfg.ref.s_ref / tail.area / 8.0
    # 7.4.2.1's ½ only where b_W/b_H >= 1.5 (datcom.f line 12368): a canard's main wing in full
    out: np.ndarray = m.tail_roll_damping(1.0, tail.area / cfg.ref.s_ref, tail.span / cfg.ref.b_ref) * own \
        * (1.0 if cfg.wing.span >= 1.5 * tail.span else 2.0)
    return out


def _centre_ahead_at_mach_zero(cfg: Layout, i: int) -> float:
    """x̄ of 7.1.3.3's charts, DATCOM's XBOCB = −(dC_m/dC_L) c̄/c̄_e: the moment centre ahead of the wing's
    aerodynamic centre at M = 0 in the exposed panels' MAC. The centre is the one routine CMALPO gives DYN(21)
    (datcom.f lines 5240-5383): 4.1.4.2's, with the section's own aerodynamic centre left out, and for a
    straight-tapered wing of high aspect ratio (4.1.3.4's classification) the quarter-MAC of the theoretical
    wing (line 5300, A(161)), not the exposed panels' (as the longitudinal methods' routine CMALPH has it)."""
    wing = cfg.wing
    e = wing.exposed()
    if wing.planform_type == 1 and high_aspect(e, cfg.arcl[0]):
        x_ac = wing.x_quarter_mac()
    else:
        x_ac = panels_centre(wing, 0.0, cfg.wing_slopes[i], None, cfg.arcl[0])
    return (x_ac - cfg.ref.x_cg) / e.mac


def _chart_sweep(wing: Panel) -> float:
    """The quarter-chord sweep [rad] SUBRYW reads 7.1.3.3's charts at (A(64), ``rotary.rotary_tan_sweep``): the
    wing's, and of a cranked or double-delta wing or one with a break its inboard panel's (the program's planform
    routine keeps the
    inboard panel's sweep in A(64), as its print of the inboard panels shows; datcom.f lines 1233-1235)."""
    return math.atan(rotary_tan_sweep(wing))


def _drag_due_to_lift(cfg: Layout, wb: PanelsOnBody, along: Along | None, alpha: np.ndarray, cl: np.ndarray,
                      factor: float) -> np.ndarray:
    """The wing's drag due to lift at each α on its own area for the rotary derivatives: ``factor`` C_L², or along
    a double delta's or cranked wing's lift CDRAG's for them (their C_L times K_W(B) on a body, as the WING arrays
    SUBRYW reads hold it)."""
    to_own = cfg.ref.s_ref / cfg.wing.area
    if along is not None and cfg.wing.planform_type == 2:
        out: np.ndarray = double_delta_drag_on_reference(cfg, wb, along, alpha) * to_own
        return out
    if along is not None and cfg.wing.planform_type == 3:
        k_wb = wb.k_panels if cfg.body is not None else 1.0
        out = cranked_drag_on_reference(cfg, k_wb, factor, along, alpha) * to_own
        return out
    out = factor * cl ** 2
    return out


def rotary_at(cfg: Layout, i: int, mach: float, kappa_w: float, wb: PanelsOnBody, alphas_rad: tuple[float, ...],
            drag: tuple[float, float, float, float] | None, lat_parts: dict[str, float], t: Tables,
            along: Along | None = None, tail_lift: TailLift | None = None) -> None:
    """C_lp, C_Yp, C_np, C_nr, C_lr at each α (app/aerodynamics/rotary.py): the wing's along its C_L and C_D (the
    exposed panels' lift, along 4.1.3.3 where ``along`` knows it, else 4.1.3.2's straight line from the wing's zero
    lift, on the theoretical wing's area, as DATCOM's wing arrays hold it in a wing-body: example 5's DUMP
    DYN(45); its C_D0 and induced drag from ``drag``, (C_D0, C_Di/C_L², a twisted wing's 4.1.5.2 terms linear in C_L
    and constant: ``estimate_drag.drag_at``) on its own area, as CDRAG's WING(1...) holds it), the horizontal tail's
    C_lp, the vertical panels' terms."""
    wing = cfg.wing
    lift = wb.exposed * cfg.ref.s_ref / wing.area
    table = along is not None and wing.planform_type == 3
    if table:  # a cranked wing's polar on the α schedule, its slopes the table's as SUBRYW takes them (its lift
        # breaks near zero angle and at figure 4.1.3.3-56's nodes, where slopes ½° either side are not the table's)
        alpha = np.radians(sorted({round(a, 9) for a in (*cfg.schedule, *(math.degrees(x) for x in alphas_rad))}))
    else:  # the polar at each α and ½° either side of it, so that its slopes along α are there for any schedule
        half = math.radians(0.5)  # (one α included); the derivatives are then taken at the α asked for; rounded,
        # so that one α's ½° above and the next one's ½° below (1e-17 rad apart) are one point, not a slope's noise
        alpha = np.array(sorted({round(a + d, 12) for a in alphas_rad for d in (-half, 0.0, half)}))
    at = [int(np.argmin(np.abs(alpha - a))) for a in alphas_rad]
    cl = lift * (alpha - cfg.zero_w) if along is None else along.curve(alpha) * cfg.ref.s_ref / wing.area
    cd0, k_i, linear, constant = drag if drag is not None else (None, induced_drag_factor(wing, mach), 0.0, 0.0)
    cd = (cd0 or 0.0) + _drag_due_to_lift(cfg, wb, along, alpha, cl, k_i) + linear * cl + constant
    # the zero lift of the polar's C_L: a double delta's or a cranked wing's lift along α (4.1.3.3's,
    # planform.double_delta_lift, cranked_lift) is zero at its chord plane's α = 0, α = −ALIW, whatever its
    # section's zero lift; C_lp's lift-slope ratio from a cranked wing's table
    chord_plane = table or (along is not None and wing.planform_type == 2)
    polar = WingPolar(tuple(float(a) for a in alpha), tuple(cl), tuple(cd),
                      -cfg.incidences[0] if chord_plane else cfg.zero_w, cd0,
                      tuple(float(x) for x in table_slope_ratio(alpha, cl)) if table else None, table)
    t.part("dCD/CL2_wing_polar", k_i * cfg.ref.s_ref / wing.area)  # the polar's drag due to lift, C_D and C_L on S
    t.part("CD0_wing_polar", (cd0 or 0.0) * wing.area / cfg.ref.s_ref)  # its C_D0, on S
    geometry = WingGeometry(wing, wing.z - cfg.ref.z_cg, cfg.dihedral, math.degrees(cfg.at_zero_w.twist),
                            _centre_ahead_at_mach_zero(cfg, i), _chart_sweep(wing))
    r = wing_rotary(geometry, polar, zero_lift_roll_damping(wing, mach, kappa_w), mach, cfg.ref.s_ref, cfg.ref.b_ref)
    f = fin_rotary(fin_arms(lat_parts), alphas_rad, cfg.ref.b_ref)
    tail_cd0 = t.parts.get("CD0_H", [])  # the tail's C_D0 on S at this Mach, where the drag estimated it
    tail = _tail_roll_damping(cfg, i, mach, alpha, tail_lift, tail_cd0[i] if len(tail_cd0) == i + 1 else None)[at]
    values = {"Cl_p": np.array(r.cl_p)[at] + tail + f["Cl_p"], "CY_p": np.array(r.cy_p)[at] + f["CY_p"],
              "Cn_p": np.array(r.cn_p)[at] + f["Cn_p"], "Cl_r": np.array(r.cl_r)[at] + f["Cl_r"],
              "Cn_r": np.array(r.cn_r)[at] + f["Cn_r"]}
    for k, v in values.items():
        t.by_alpha[k].append(tuple(float(x) for x in v))
    for k, x in r.parts.items():
        t.part(k, x)
    t.part("Clp_tail", float(tail[0]))  # at the first α


def lateral_sections(rd: NamelistReader, cfg: Layout, t: Tables, sections: dict[str, tuple[str, ...]]) -> None:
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
    cranked = cfg.wing.crank is not None or (cfg.tail is not None and cfg.tail.crank is not None)
    rd.notes.extend(lateral_notes(fin is not None, cfg.body is not None,
                                  junction(fin, cfg.tail, cfg.fin_up)[2] if fin is not None else "none",
                                  horizontal=cfg.tail is not None, reynolds="K_N" in t.parts, cranked=cranked,
                                  ventral=cfg.ventral is not None, planform_body="CNa_body_planform" in t.parts))
