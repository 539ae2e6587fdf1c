"""The drag step of the estimate of a wing configuration (docs/estimation.md, "Drag and zero lift"), one Mach at
a time, built up as Digital DATCOM's WBDRAG and WBTAIL do (4.3.3.1, 4.5.3.1): the components' C_D0 (4.1.5.1 with
each surface's R_LS, 4.2.3.1, ``app.aerodynamics.drag``; the wing's first, without R_LS, for its wake's q_H/q at the
tail, 4.4.1), the wing's and body's times R_WB on a body; the wing's drag due to lift (4.1.5.2, times K_W(B) on a
body) along its exposed panels' C_L with the body's own drag due to lift (a cambered body's C_N sin(α − α0)), or
4.3.3.2's regression where DATCOM takes it (``wing_body_drag``); the horizontal tail's own polar along the tail
alone's lift, behind the downwash; into the polar C_D and C_D_alpha at each α; the wing's own C_D0 and drag due to
lift for the rotary derivatives.

Pure Python and numpy: frozen dataclasses in and out. Lengths [m], angles [rad].
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import NamedTuple

import numpy as np

from app.aerodynamics import methods as m
from app.aerodynamics.buildup import PanelsOnBody, panels_on_body
from app.aerodynamics.cambered_body import deck_camber
from app.aerodynamics.cambered_body import lift_drag as cambered_lift_drag
from app.aerodynamics.charts import LINEAR, QUADRATIC, chart
from app.aerodynamics.drag import (
    DOUBLE_DELTA_DRAG_NOTE,
    DRAG_NOTES,
    deck_roughness,
    reynolds_at,
    roughness_cutoff,
    skin_friction,
    zero_lift_drag,
)
from app.aerodynamics.estimate_layout import Layout, Tables
from app.aerodynamics.estimate_lift import Along
from app.aerodynamics.lateral import body_slender
from app.aerodynamics.planform import cranked_lift_ratio, cranked_methods_apply
from app.aerodynamics.reader import NamelistReader
from app.aerodynamics.section_shapes import section_shape
from app.aerodynamics.sections import thickness
from app.aerodynamics.wing_body_drag import Section, nose_length, regression_drag, regression_terms
from app.aerodynamics.wing_drag import (
    TWIST_DRAG_NOTE,
    LiftDrag,
    cranked_drag_increment,
    cranked_span_efficiency,
    cranked_suction,
    double_delta_drag,
    leading_edge_radius,
    lift_drag,
    surface_twist,
)
from app.aerodynamics.wing_lift import read_table

CRANKED_DRAG_NOTE = ("CD: the cranked wing's (TYPE=3) drag due to lift by DATCOM 4.1.5.2 as Digital DATCOM's CDRAG "
                     "takes it: C_L²/(π A e) with e = (C_Lα/A)/(R' C_Lα/A + (1 − R') π), R' its two panels' "
                     "suction parameters of figure 4.1.5.2-53 weighted by their spans, plus figure 4.1.5.2-54's "
                     "increment at |C_L|/A")

CAMBERED_DRAG_NOTE = ("CD: the cambered body's drag due to lift in the wing-body its own 4.2.1.2 normal force times "
                      "sin(α − α0), α0 = {:.2f}° (Digital DATCOM's BODOPT and WBDRAG), though its lift and moment there "
                      "are the straight body's")


def wing_zero_lift_drag(rd: NamelistReader, cfg: Layout, mach: float, naca: Mapping[str, str],
                        reynolds_per_m: float | None, correlated: bool = False) -> tuple[float, dict[str, float]] | None:
    """The wing's C_D0 (4.1.5.1, ``drag.zero_lift_drag``; ``correlated``: with R_LS, as CDRAG) on S at ``mach``;
    None, noted, without its Reynolds number or section thickness."""
    return zero_lift_drag(rd, mach, None, [("WGSCHR", "W", cfg.wing, False)], naca, cfg.ref.s_ref, reynolds_per_m,
                          correlated)


def _configuration_zero_lift_drag(rd: NamelistReader, cfg: Layout, mach: float, naca: Mapping[str, str],
                                  reynolds_per_m: float | None,
                                  wing: tuple[float, dict[str, float]] | None) -> tuple[float, dict[str, float]] | None:
    """The configuration's C_D0 and its parts (the body's, 4.2.3.1, then each surface's, 4.1.5.1, with its R_LS as
    CDRAG computes each surface's and WBDRAG and WBTAIL add them: D(20), datcom.f lines 3502, 47864), the
    wing's ``wing`` (``wing_zero_lift_drag``, correlated) among them; None, noted, where a component's is not
    estimated."""
    if wing is None:
        return None
    body = zero_lift_drag(rd, mach, cfg.body, [], naca, cfg.ref.s_ref, reynolds_per_m)
    tails = zero_lift_drag(rd, mach, None, ([("HTSCHR", "H", cfg.tail, False)] if cfg.tail is not None else [])
                           + ([("VTSCHR", "V", cfg.fin, True)] if cfg.fin is not None else [])
                           + ([("VFSCHR", "F", cfg.ventral, True)] if cfg.ventral is not None else []),
                           naca, cfg.ref.s_ref, reynolds_per_m, correlated=True)
    if body is None or tails is None:
        return None
    parts = {**body[1], **wing[1], **tails[1]}
    return sum(parts.values()), parts


def _cranked_factors(rd: NamelistReader, cfg: Layout, mach: float, section_slope: float, per_metre: float | None,
                     radius: float | None, k_wb: float, t: Tables) -> float | None:
    """1/(π A e) on the wing's theoretical area of a cranked wing (``cranked_methods_apply``) as CDRAG computes it
    (datcom.f lines 3614-3662): R' of its two panels' leading-edge radii ($WGSCHR LERI, LERO), e without the straight
    wing's factor 1.1 (``wing_drag.cranked_span_efficiency``), its lift slope the cranked wing's times K_W(B) ``k_wb`` on
    a body. None without a radius or a Reynolds number."""
    if radius is None or per_metre is None:
        return None
    e = cfg.wing.exposed()
    outboard = rd.raw("WGSCHR", "LERO")
    suction = cranked_suction(e, mach, per_metre, (radius, outboard if isinstance(outboard, float) else radius))
    slope = m.lift_curve_slope(e.aspect, mach, section_slope, e.tan_sweep(0.5)) \
        * cranked_lift_ratio(e, m.prandtl_glauert_beta(mach))
    t.part("R_suction_W", suction)
    rd.notes.append(CRANKED_DRAG_NOTE)
    return 1.0 / (math.pi * e.aspect * cranked_span_efficiency(slope * k_wb, e.aspect, suction)) * cfg.wing.area / e.area


def _wing_lift_drag(rd: NamelistReader, cfg: Layout, i: int, mach: float, naca: Mapping[str, str],
                    per_metre: float | None, wb: PanelsOnBody, t: Tables) -> tuple[LiftDrag, float]:
    """The wing's ``LiftDrag`` in the configuration (on a body with K_W(B)) and the same as C_Di/C_L² on the wing's
    area along its own C_L, for the rotary derivatives: DATCOM's SUBRYW takes the wing's CD, WING(1...), which CDRAG
    computes with the K_W(B)-scaled lift, along its CL, WING(21...), which it restores (datcom.f lines 3461-3472,
    3689-3693); noted."""
    radius = leading_edge_radius(rd, "WGSCHR", "W", naca)
    twist = surface_twist(rd, "WGPLNF", cfg.wing)
    config = lift_drag(cfg.wing, cfg.wing_slopes[i], mach, per_metre, radius,
                       wb.k_panels if cfg.body is not None else 1.0, cfg.ref.s_ref, twist)
    if config.suction is None or config.efficiency is None:
        rd.notes.append("CD: the wing's drag due to lift by the vortex lattice's induced drag (no leading-edge radius, "
                        "$WGSCHR LERI or a NACA card, for DATCOM 4.1.5.2's suction parameter)")
    else:
        t.part("R_suction_W", config.suction)
        t.part("e_W", config.efficiency)
        rd.notes.append("CD: the wing's drag due to lift C_L²/(π A e) by DATCOM 4.1.5.2 on the exposed panels, e from "
                        "the leading-edge suction parameter of figure 4.1.5.2-53 and the lift slope, with the exposed "
                        "panels' C_L along α" + (", C_L and slope times K_W(B) on the body as Digital DATCOM's wing-body "
                                                 "polar takes them" if cfg.body is not None else "")
                        + (TWIST_DRAG_NOTE.format(math.degrees(twist)) if twist else ""))
    return config, config.factor * cfg.wing.area / cfg.ref.s_ref


def cranked_increment(cfg: Layout, lift_own: np.ndarray) -> np.ndarray:
    """A cranked wing's drag-due-to-lift increment of figure 4.1.5.2-54 (``wing_drag.cranked_drag_increment``) at each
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
    """[on S_ref] A double delta's drag due to lift at each α [rad] (``wing_drag.double_delta_drag``) on the exposed panels'
    lift, times K_W(B) on a body (CDRAG, datcom.f lines 3463-3472)."""
    return (wb.k_panels if cfg.body is not None else 1.0) * double_delta_drag(along.curve(alphas),
                                                                              alphas + cfg.incidences[0])


def wing_body_interference(cfg: Layout, mach: float, per_metre: float | None) -> float:
    """R_WB of DATCOM 4.3.3.1 (figure 4.3.3.1-37, ``4.3.3.1-37_R_WB.csv``) against Mach and the Reynolds number on the
    body's length, which multiplies the wing's and the body's friction and pressure C_D0 of a wing-body (WBDRAG,
    datcom.f lines 47862-47865: read linearly, along the parabola through the first three Mach numbers below 0.25
    and the first three Reynolds numbers below 3·10⁶, along the last two above 7·10⁸); 1 without a body or a Reynolds
    number."""
    if cfg.body is None or per_metre is None:
        return 1.0
    return chart("4.3.3.1-37_R_WB")(mach, per_metre * cfg.body.length, below=(QUADRATIC, QUADRATIC),
                                    above=(QUADRATIC, LINEAR))


def _with_slope(f: Callable[[np.ndarray], np.ndarray], a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``f`` at each α [rad] of ``a`` and its slope there by central differences over ±10⁻⁴ rad."""
    h = 1e-4
    return f(a), (f(a + h) - f(a - h)) / (2 * h)


def _exposed_lift(cfg: Layout, wb: PanelsOnBody, along: Along | None, a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The wing's exposed panels' C_L on S_ref at each α [rad] and its slope: along 4.1.3.3 where known (``along``),
    else 4.1.3.2's line from the wing's zero lift."""
    if along is None:
        return wb.exposed * (a - cfg.zero_w), np.full(len(a), wb.exposed)
    h = 1e-4
    return along.curve(a), (along.curve(a + h) - along.curve(a - h)) / (2.0 * h)


def _body_lift_drag(rd: NamelistReader, cfg: Layout, a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The body's drag due to lift in the wing-body and its slope, the body alone's C_D less its C_D0 as Digital
    DATCOM's WBDRAG adds it (BD(J+214), datcom.f line 47871): of a cambered body (ZU, ZL with METHOD 1) its 4.2.1.2
    normal force C_N sin(α − α₀) (``cambered_body.lift_drag``, BODOPT line 2151), noted; else C_N,B sin α with its
    slender-body C_N,B = C_Nα,B α (4.2.1.1, ``lateral.body_slender``); none without a body."""
    if cfg.body is None:
        return np.zeros(len(a)), np.zeros(len(a))
    camber = deck_camber(rd, cfg.body, cfg.ref.x_cg, cfg.ref.s_ref, cfg.ref.c_ref)
    if camber is not None:
        rd.notes.append(CAMBERED_DRAG_NOTE.format(math.degrees(camber.alpha_zero)))
        s_ref = cfg.ref.s_ref
        return _with_slope(lambda x: cambered_lift_drag(camber, x, s_ref), a)
    cn_alpha = body_slender(cfg.body, cfg.k2k1, cfg.ref.s_ref, cfg.ref.c_ref, cfg.ref.x_cg)[0]
    return cn_alpha * a * np.sin(a), cn_alpha * (np.sin(a) + a * np.cos(a))


class TailPolar(NamedTuple):
    """The horizontal tail alone's polar as WBTAIL tabulates it over the α schedule [rad] (``schedule``): its
    exposed panels' lift ``cl`` on S_ref from the tail's zero lift in body axes, its incidence in it (the
    tail alone at α + i_H: HT(1...), HT(21...) of the program's dump, zero at α = α0,H − i_H), and its drag ``cd``
    on S_ref (C_D0,H and 4.1.5.2's drag due to lift ``lift_drag``, with K_H(B)); ``section_zero`` its section's
    zero lift α0,H [rad] (BHT(49))."""

    schedule: np.ndarray
    cl: np.ndarray
    cd: np.ndarray
    lift_drag: LiftDrag
    section_zero: float


def tail_polar(rd: NamelistReader, cfg: Layout, i: int, mach: float, naca: Mapping[str, str], per_metre: float | None,
               cd0_h: float, lift: tuple[float, ...] | None = None) -> TailPolar:
    """The horizontal tail alone's polar over the α schedule (``TailPolar``), at the ``i``-th Mach ``mach``, its C_D0
    ``cd0_h``; its lift there ``lift`` where given (the tail alone's along 4.1.3.3, ``estimate_lateral.tail_alone_lift``:
    HT(21...), which the program's tail-alone drag squares; both the drag's ``tail_drag`` and the moment's
    ``surface_lift.tail_drag_moment`` give it), else linear."""
    assert cfg.tail is not None
    on_body = cfg.body is not None
    ht = panels_on_body(cfg.tail, cfg.tail_slopes[i], mach, cfg.ref.s_ref, on_body, cfg.centres[1][i], cfg.arcl[1])
    ld = lift_drag(cfg.tail, cfg.tail_slopes[i], mach, per_metre, leading_edge_radius(rd, "HTSCHR", "H", naca),
                   ht.k_panels if on_body else 1.0, cfg.ref.s_ref, surface_twist(rd, "HTPLNF", cfg.tail))
    alih = rd.raw("SYNTHS", "ALIH")
    schedule = np.radians(np.asarray(cfg.schedule, dtype=float))
    cl_table = ht.exposed * (schedule - cfg.zero_h) if lift is None else np.asarray(lift)
    return TailPolar(schedule, cl_table, cd0_h + ld.at(cl_table), ld,
                     cfg.zero_h + math.radians(alih if isinstance(alih, float) else 0.0))


def tail_drag(rd: NamelistReader, cfg: Layout, i: int, mach: float, naca: Mapping[str, str], per_metre: float | None,
              a: np.ndarray, t: Tables, cd0_h: float, record: bool = True,
              q_ratio: tuple[float, ...] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The horizontal tail's C_D on S_ref at each α [rad] and its slope, as Digital DATCOM adds it to the wing-body
    (4.5.3.1; WBTAIL, datcom.f lines 48114-48125 and 48248-48256): its own polar C_D,H = C_D0,H + C_D,L,H
    (``tail_polar``) at its angle α_H, and its lift C_L,H tilted by the downwash, both at the dynamic pressure behind
    the wing: q_H/q (C_D,H cos ε + C_L,H sin ε), C_L,H its exposed panels' lift on S_ref, the tail alone's at α + i_H
    (HT(21...): along 4.1.3.3 to 4.1.3.4's maximum where its section is known, the longitudinal step's
    ``tail_alone_lift`` in ``t``, else linear) tabulated against α and read at α_H = α − ε (WBTAIL's ALPAT against
    its ANG, lines 48119-48122: both shifted by i_H − α0,H); its slope the table's. A canard configuration's main
    wing (DATCOM's $HTPLNF there) is read without a downwash (ε = 0) at α + α0,H: WBTAIL looks its table, tabulated
    against α + i_H − α0,H, up at α + i_H. The tail alone's polar is DATCOM's table over the α schedule, read
    linearly between its points and beyond its ends (along the last two): a canard configuration's main wing of much
    camber is read below the schedule's first α, where the line carries on down. Zero without a horizontal tail.
    ``record``: its parts and note into ``t`` and the notes (not for the moment's look-up, ``estimate_longitudinal``,
    which gives q_H/q at each α, ``q_ratio``)."""
    if cfg.tail is None:
        return np.zeros(len(a)), np.zeros(len(a))
    # its lift the tail alone's over the schedule (HT(21...), ``estimate_lateral.tail_alone_lift``, which the
    # longitudinal step leaves in ``t``): 4.1.3.3's curve to 4.1.3.4's maximum where its section is known
    polar = tail_polar(rd, cfg, i, mach, naca, per_metre, cd0_h, t.per_alpha.get("tail_alone_lift"))
    ld = polar.lift_drag
    n = len(a)
    q = np.asarray(q_ratio if q_ratio is not None else t.per_alpha.get("tail_q_ratio", (1.0,) * n))
    if cfg.canard:
        eps, g = np.zeros(n), np.zeros(n)
        x, dx = a + polar.section_zero, np.ones(n)
    else:
        eps = np.radians(t.per_alpha.get("tail_epsilon_deg", (0.0,) * n))
        g = np.asarray(t.per_alpha.get("tail_gradient", (0.0,) * n))
        x, dx = a - eps, 1.0 - g
    # the tail alone's polar on the α schedule, read as WBTAIL's TBFUNX reads it: linear between its points and
    # beyond its ends along the last two (datcom.f lines 48119-48125)
    schedule, h = polar.schedule, 1e-5
    cl = read_table(schedule, polar.cl, x)
    cla = (read_table(schedule, polar.cl, x + h) - read_table(schedule, polar.cl, x - h)) / (2 * h) * dx
    cd_h = read_table(schedule, polar.cd, x)
    cd_h_alpha = (read_table(schedule, polar.cd, x + h) - read_table(schedule, polar.cd, x - h)) / (2 * h) * dx
    cd = q * (cd_h * np.cos(eps) + cl * np.sin(eps))
    cd_alpha = q * (cd_h_alpha * np.cos(eps) - cd_h * g * np.sin(eps) + cla * np.sin(eps) + cl * g * np.cos(eps))
    if not record:
        return cd, cd_alpha
    t.part("CDL/CLe2_H", ld.factor)
    if ld.suction is not None:
        t.part("R_suction_H", ld.suction)
    rd.notes.append("CD: the horizontal tail's polar (its C_D0 and 4.1.5.2's drag due to lift on its exposed panels, "
                    + ("with its linear twist's terms (figures 4.1.5.2-42, -48), " if ld.linear or ld.constant else "")
                    + ("e from its leading-edge suction" if ld.suction is not None else
                       "the vortex lattice's induced drag: no $HTSCHR LERI or NACA card")
                    + (", at α + α0,H without downwash, as Digital DATCOM reads a canard configuration's main wing"
                       if cfg.canard else ", at α − ε with its lift tilted by ε, times q_H/q")
                    + ", added to the wing-body's (DATCOM 4.5.3.1 as WBTAIL builds it up); no interference drag")
    return cd, cd_alpha


REGRESSION_NOTE = ("CD: the wing-body's drag due to lift by DATCOM 4.3.3.2's regression of test data (Digital DATCOM's "
                   "WBCD, WBCDL), which the program takes in place of its build-up for a straight-tapered wing on a body "
                   "within the data's range: symmetric about alpha = 0 whatever the camber; the section's design lift "
                   "coefficient taken as 0, as DATCOM leaves it; the wing's 4.1.5.2 drag due to lift noted is then the "
                   "rotary derivatives' only (DATCOM's SUBRYW takes the wing's own polar)")


def _regression_terms(rd: NamelistReader, cfg: Layout, naca: Mapping[str, str],
                      per_metre: float | None) -> tuple[float, ...] | None:
    """The wing-body's terms of 4.3.3.2's regression (``wing_body_drag.regression_terms``), or None where it does not
    apply: no body or Reynolds number, a section whose thickness or leading-edge radius is not known, or a wing or
    body outside the data's range."""
    if cfg.body is None or per_metre is None:
        return None
    tovc = rd.raw("WGSCHR", "TOVC")
    t_c = tovc if isinstance(tovc, float) else (thickness(naca["W"]) or (None, 0.0))[0] if "W" in naca else None
    radius = leading_edge_radius(rd, "WGSCHR", "W", naca)
    if t_c is None or radius is None:
        return None
    shape = section_shape(naca["W"]) if "W" in naca else None
    camber = float(np.max(shape.camber)) if shape is not None else 0.0
    bln = rd.raw("BODY", "BLN")
    tr = rd.raw("FLTCON", "TR")
    section = Section(t_c, radius, camber, 0.0, rd.number("WGPLNF", "TWISTA", 0.0, why="no twist"))
    nose = nose_length(cfg.body, rd.number("BODY", "BLN", length=True) if isinstance(bln, float) else None)
    return regression_terms(cfg.wing, cfg.body, section, nose, per_metre, tr if isinstance(tr, float) else 0.0)


def drag_at(rd: NamelistReader, cfg: Layout, i: int, mach: float, wb: PanelsOnBody, alphas_rad: tuple[float, ...],
          naca: Mapping[str, str], reynolds_per_m: float | None, t: Tables, along: Along | None,
          wing_cd0: tuple[float, dict[str, float]] | None) -> tuple[float, float, float, float] | None:
    """The drag polar as Digital DATCOM builds it up (4.5.3.1; WBDRAG and WBTAIL): the wing-body's C_D0 (4.1.5.1
    with R_LS, 4.2.3.1; None where ``wing_cd0`` is), the wing's drag due to lift (4.1.5.2) along its exposed panels'
    C_L and the body's own drag due to lift, the vertical panels' C_D0, and the horizontal tail's polar behind the
    downwash
    (``tail_drag``); the wing's own (C_D0, C_Di/C_L², and a twisted wing's terms of 4.1.5.2, C_Di = C_Di/C_L² C_L² +
    linear C_L + constant) on its area, for the rotary derivatives (None without a drag estimate)."""
    wing, s_ref = cfg.wing, cfg.ref.s_ref
    t.part("alpha_zero_W", cfg.zero_w)
    # the wing's C_D0 with its R_LS, as CDRAG computes it for the polar (D(20)) and the rotary derivatives (B(46));
    # ``wing_cd0``, without it, is the one the wake's q_H/q takes (4.4.1, estimate_longitudinal) and says whether
    # the drag is estimated at all
    own = wing_zero_lift_drag(rd, cfg, mach, naca, reynolds_per_m, correlated=True) if wing_cd0 is not None else None
    cd0 = _configuration_zero_lift_drag(rd, cfg, mach, naca, reynolds_per_m, own)
    if cd0 is None:
        return None
    per_metre = reynolds_at(rd, mach, reynolds_per_m)
    a = np.asarray(alphas_rad, dtype=float)
    k_wb = wb.k_panels if cfg.body is not None else 1.0
    cranked = None if along is None or not cranked_methods_apply(wing) else _cranked_factors(
        rd, cfg, mach, cfg.wing_slopes[i], per_metre, leading_edge_radius(rd, "WGSCHR", "W", naca), k_wb, t)
    if cranked is not None:  # CDRAG's cranked wing on the exposed panels' lift; the rotary derivatives take its
        # polar, its lift times K_W(B) (the WING arrays)
        assert along is not None
        curve = along
        cd_l, cd_l_alpha = _with_slope(lambda x: cranked_drag_on_reference(cfg, k_wb, cranked, curve, x), a)
        k_own, straight, twist_own = cranked, None, (0.0, 0.0)
    else:
        lift_w, k_own = _wing_lift_drag(rd, cfg, i, mach, naca, per_metre, wb, t)
        cl_e, cl_e_alpha = _exposed_lift(cfg, wb, along, a)
        cd_l, cd_l_alpha = lift_w.at(cl_e), lift_w.slope(cl_e, cl_e_alpha)
        straight = lift_w.factor
        twist_own = (lift_w.linear, lift_w.constant * s_ref / wing.area)  # on the wing's area, along its C_L
        if lift_w.linear or lift_w.constant:  # 4.1.5.2's twist terms, C_D,L = factor C_Le² + linear C_Le + constant
            t.part("CDL_twist_linear_W", lift_w.linear)
            t.part("CDL_twist_zero_W", lift_w.constant)
        if wing.planform_type == 1 and per_metre is not None:  # CDRAG's for the propellers' drag change (4.6.4)
            mac = wing.exposed().mac
            cf = skin_friction(min(per_metre * mac, roughness_cutoff(mac, deck_roughness(rd), mach)), mach)
            on = _exposed_lift(cfg, wb, along, np.radians(cfg.schedule))[0]
            t.wing_drag.append((cf, tuple(float(x) for x in lift_w.at(on))))
    if wing.planform_type == 2 and along is not None:  # 4.1.5.2 as DATCOM's CDRAG takes a double delta
        rd.notes.append(DOUBLE_DELTA_DRAG_NOTE)
        dd = along
        cd_l, cd_l_alpha = _with_slope(lambda x: double_delta_drag_on_reference(cfg, wb, dd, x), a)
    regression = _regression_terms(rd, cfg, naca, per_metre)
    if regression is not None:  # 4.3.3.2's regression in place of the wing's and the body's drag due to lift
        terms = regression
        (cd_l, cd_l_alpha), body_l, body_l_alpha = _with_slope(lambda x: regression_drag(terms, x), a), \
            np.zeros(len(a)), np.zeros(len(a))
        t.part("CDL_regression_WB", 1.0)
        rd.notes.append(REGRESSION_NOTE)
    else:
        body_l, body_l_alpha = _body_lift_drag(rd, cfg, a)
    tail = tail_drag(rd, cfg, i, mach, naca, per_metre, a, t, cd0[1].get("CD0_H", 0.0))
    r_wb = wing_body_interference(cfg, mach, per_metre)
    parts = cd0[1]
    zero = cd0[0] - parts.get("CD0_H", 0.0) + (r_wb - 1.0) * (  # the tail's C_D0 is in its polar, behind the wing
        parts["CD0_W"] + parts.get("CD0_body_friction", 0.0) + parts.get("CD0_body_pressure", 0.0))
    if cfg.body is not None:
        t.part("R_WB", r_wb)
    # the wing-body's own C_D and dC_D/dα [1/rad] (BW(1...), BD(95...)), for WBTAIL's C_mα at the first α
    t.per_alpha["CD_WB"] = tuple(float(x) for x in zero + cd_l + body_l)
    t.per_alpha["CD_alpha_WB"] = tuple(float(x) for x in cd_l_alpha + body_l_alpha)
    t.drag["CD"].append(tuple(float(x) for x in zero + cd_l + body_l + tail[0]))
    t.drag["CD_alpha"].append(tuple(float(x) for x in cd_l_alpha + body_l_alpha + tail[1]))
    for k, v in (*cd0[1].items(), ("CD0", cd0[0]), *((("CDL/CLe2_W", straight),) if straight is not None else ())):
        t.part(k, v)
    return float(cd0[1]["CD0_W"]) * s_ref / wing.area, k_own, *twist_own  # the rotary derivatives' polar's


def drag_sections(rd: NamelistReader, machs: tuple[float, ...], t: Tables, sections: dict[str, tuple[str, ...]]) -> None:
    """The drag polar into the answer's tables with its sections and notes, where every Mach has one."""
    if len(t.drag["CD"]) == len(machs):
        t.by_alpha.update(t.drag)
        body = (("4.3.3.1",) if t.parts.get("R_WB") else ()) + (("4.3.3.2",) if t.parts.get("CDL_regression_WB") else ())
        tail = ("4.5.3.1",) if t.parts.get("CDL/CLe2_H") else ()
        sections.update({"CD": ("4.1.5.1", "4.1.5.2", "4.2.3.1", *body, *tail), "CD_alpha": ("4.1.5.2", *tail)})
        rd.notes.extend(DRAG_NOTES)
