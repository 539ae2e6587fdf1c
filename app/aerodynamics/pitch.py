"""The horizontal tail behind a wing as DATCOM's wing-body-tail build-up takes it, subsonic (docs/estimation.md,
"The methods"): the downwash and dynamic pressure at the tail at each angle of attack (4.4.1,
``app.aerodynamics.downwash``) from the configuration's planforms, and the tail's terms of C_Lα, C_mα (4.5.1.1,
4.5.2.1), C_Lq, C_mq (7.4.1.1, 7.4.1.3) and C_Lα̇, C_mα̇ (7.4.1.4) at each α with them.

Pure Python: frozen dataclasses in and out. Lengths [m], angles of attack [deg] where named so.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from app.aerodynamics import methods as m
from app.aerodynamics.charts import chart
from app.aerodynamics.downwash import Downwash, TailPlace, WakeWing, separates_at_leading_edge
from app.aerodynamics.lateral import body_slender
from app.aerodynamics.planform import Body, Panel
from app.aerodynamics.wing_lift import PanelSection, local_slope, wing_lift, wing_stall


def wake_geometry(wing: Panel, tail: Panel, dihedral: float, k_wb: float, delta_y: float | None,
                  incidences: tuple[float, float] = (0.0, 0.0),
                  hinge: float | None = None) -> tuple[WakeWing, TailPlace]:
    """The wing and tail as 4.4.1's method reads them (``downwash.WakeWing``, ``TailPlace``): the exposed
    panels' aspect ratio, taper, area and mean chord, the theoretical wing's; the flow's separation at the leading
    edge from the section's Δy [% chord] (4.4.1-68A; trailing-edge separation without it); and where the tail is
    in the wing's chord plane, as Digital DATCOM places it (datcom.f lines 13623-13644, DATCOM's A(24) and A(12)):
    the quarter chord of the tail's exposed mean aerodynamic chord, on the tail's chord set at its incidence i_H
    (``incidences`` (i_W, i_H) [rad]; about its hinge at x = ``hinge`` [m], $SYNTHS HINAX, where given, else
    about its apex), from the theoretical root chord's trailing edge of the wing set at i_W, rotated by i_W into
    the wing's chord plane: l₂ along it, h_H normal to it."""
    e = wing.exposed()
    sweep = math.atan(wing.tan_sweep(0.25))
    tan_le = wing.tan_sweep(0.0)
    w = WakeWing(aspect=e.aspect, taper=e.taper, area=e.area, mac=e.mac, taper_theoretical=wing.taper,
                 semispan=wing.semispan, root_chord=wing.root_chord, tip_chord=wing.tip_chord, sweep_c4=sweep,
                 tan_le=tan_le, dihedral=dihedral, k_wb=k_wb, x_le_mac=wing.y_mac * tan_le,
                 leading_edge_separation=delta_y is not None and separates_at_leading_edge(sweep, delta_y))
    i_w, i_h = incidences
    x_h, z_h = tail.x_apex, tail.z
    if hinge is not None:  # the tail turned about its hinge line (lines 13628-13629)
        x_h, z_h = hinge + (x_h - hinge) * math.cos(i_h), z_h + (hinge - x_h) * math.sin(i_h)
    to_quarter = tail.exposed().x_quarter_mac() - tail.x_apex
    dx = x_h + to_quarter * math.cos(i_h) - (wing.x_apex + wing.root_chord * math.cos(i_w))
    dz = z_h - to_quarter * math.sin(i_h) - (wing.z - wing.root_chord * math.sin(i_w))
    l2 = dx * math.cos(i_w) - dz * math.sin(i_w)
    return w, TailPlace(dz * math.cos(i_w) + dx * math.sin(i_w), l2, tail.semispan)


@dataclass(frozen=True)
class TailTerms:
    """The tail's terms at each α of the linear range [1/rad]: its lift slope C_Lα,H q_H/q (1 − dε/dα) and moment
    slope, C_Lq, C_mq, C_Lα̇, C_mα̇; its C_L and C_m (about the moment centre) from its lift at α − ε; and the
    downwash and dynamic-pressure ratio there."""

    cl_alpha: tuple[float, ...]
    cm_alpha: tuple[float, ...]
    cl_q: tuple[float, ...]
    cm_q: tuple[float, ...]
    cl_alphadot: tuple[float, ...]
    cm_alphadot: tuple[float, ...]
    cl: tuple[float, ...]
    cm: tuple[float, ...]
    gradient: tuple[float, ...]
    epsilon_deg: tuple[float, ...]
    q_ratio: tuple[float, ...]


def tail_rate_slope(tail: Panel, mach: float, section_slope: float, zero_lift: float, incidence: float,
                    section: PanelSection | None, x_t: float | None, schedule_deg: Sequence[float], s_ref: float,
                    arcl: float) -> float | None:
    """The exposed tail's own lift slope [1/rad] on S_ref as DATCOM's 7.4.1.x terms take it (DNPWBT's CLAH =
    HT(101), datcom.f line 7812) where it differs from its 4.1.3.2 slope: for a straight-tapered tail of A ≤ 6/((C1 +
    1) cos Λ_LE), whose printed C_Lα the program leaves at the local slopes of its C_L table (M33O41, lines
    20415-20431; for any other it puts the linear slope back), the local slope at the α schedule's first point
    (``local_slope``, one-sided) of the tail alone's lift along α: 4.1.3.3's nonlinear lift (``wing_lift``) to
    4.1.3.4's maximum (``wing_stall``, of high aspect ratio or low), on its 4.1.3.2 slope from its
    zero lift ``zero_lift`` [rad] (its ``incidence`` [rad] in it). None for the linear slope: another tail, or one whose lift
    along α cannot be had (no section Δy in ``section``; of high aspect ratio no c_lmax, of low aspect ratio no
    thickness station ``x_t``; fewer than three α)."""
    e = tail.exposed()
    tan_le = e.tan_sweep(0.0)
    if (tail.planform_type != 1 or e.crank is not None or section is None or len(schedule_deg) < 3
            or e.aspect > 6.0 * math.sqrt(1.0 + tan_le * tan_le) / (chart("4.1.3.4-24A_C1")(e.taper) + 1.0)):
        return None
    slope = m.lift_curve_slope(e.aspect, mach, section_slope, e.tan_sweep(0.5))
    zero = zero_lift + incidence  # the tail's own angles, from its chord, as LIFTCF takes them (its B(23...), B(49))
    stall = wing_stall(e.aspect, e.taper, tan_le, mach, section.delta_y, section.clmax, slope, zero, arcl,
                       None if x_t is None else (x_t, 0.0))  # ``zero`` has the incidence in it already
    if not stall.along:
        return None
    alphas = np.radians(np.asarray(schedule_deg, dtype=float)) + incidence
    return float(local_slope(alphas, wing_lift(stall, slope, zero, alphas))[0]) * e.area / s_ref


def tail_terms(flow: Downwash, alphas_deg: Sequence[float], tail_lift_slope: float, arm_over_c: float,
               tail_zero_lift: float, height_over_c: float | None = None,
               lift: Callable[[float, float], float] | None = None, rate_slope: float | None = None,
               rate_q: float | None = None, downwash_axes: bool = False) -> TailTerms:
    """The tail's terms at each α of ``alphas_deg`` (a subset of the downwash's schedule), its lift slope referred
    to S_ref with its carry-over [1/rad], its aerodynamic centre aft of the moment centre over c̄ and the α of its
    zero lift [rad]:
    C_Lα,H = C_Lα,H q_H/q (1 − dε/dα) (4.5.1.1; DATCOM's wing-body-tail lift slope, WBTAIL), C_mα,H = −C_Lα,H l_H/c̄
    (4.5.2.1), C_Lq, C_mq (7.4.1.1, 7.4.1.3) and C_Lα̇, C_mα̇ (7.4.1.4) with dε/dα and q_H/q at each α, and
    C_L,H = C_Lα,H q_H/q (α − ε − α0,H). Given the tail's height above the moment centre over c̄, ``height_over_c``,
    its lift acts at its arm and height in body axes as WBTAIL takes it (datcom.f lines 48205-48240, the tail's
    drag left out: ``surface_lift.tail_drag_moment``): C_m,H = −C_L,H (l cos α + h sin α)/c̄ and C_mα,H =
    −[(C_Lα,H cos α − C_L,H' sin α) l + (C_Lα,H sin α + C_L,H' cos α) h] q_H/q (1 − dε/dα)/c̄, C_L,H' its lift
    without q_H/q; with ``downwash_axes``
    the arm and height turned through α − ε in place of α, as WBTAIL turns a tail behind a wing (its ALPA, SA, CA,
    datcom.f lines 48193 and 48200-48202; a canard configuration's main wing through α). The 7.4.1.x terms take
    ``rate_slope`` [1/rad, on S_ref, with the carry-over] where given (``tail_rate_slope``'s), else the lift slope;
    C_Lq and C_mq the q_H/q ``rate_q`` where given (DATCOM prints DNPWBT's value at the case's first α only, its
    q_H/q there, datcom.f lines 7866-7867), else each α's."""
    at = [_nearest(flow.alphas_deg, a) for a in alphas_deg]
    eta = [flow.q_ratio[i] for i in at]
    deps = [flow.gradient[i] for i in at]
    eps = [math.radians(flow.epsilon_deg[i]) for i in at]
    cla = tuple(tail_lift_slope * q * (1.0 - g) for q, g in zip(eta, deps, strict=True))
    cl = tuple(q * (lift(math.radians(a), e) if lift is not None else tail_lift_slope * (math.radians(a) - e - tail_zero_lift))
               for q, a, e in zip(eta, alphas_deg, eps, strict=True))
    cm_alpha = tuple(-c * arm_over_c for c in cla)
    cm = tuple(-c * arm_over_c for c in cl)
    if height_over_c is not None:
        h, arm = height_over_c, arm_over_c
        a = [math.radians(x) - (e if downwash_axes else 0.0) for x, e in zip(alphas_deg, eps, strict=True)]
        cm = tuple(-c * (arm * math.cos(x) + h * math.sin(x)) for c, x in zip(cl, a, strict=True))
        cm_alpha = tuple(
            -((tail_lift_slope * math.cos(x) - c / q * math.sin(x)) * arm
              + (tail_lift_slope * math.sin(x) + c / q * math.cos(x)) * h) * q * (1.0 - g)
            for c, x, q, g in zip(cl, a, eta, deps, strict=True))
    rate = tail_lift_slope if rate_slope is None else rate_slope
    return TailTerms(
        cl_alpha=cla, cm_alpha=cm_alpha,
        cl_q=tuple(m.tail_pitch_rate_lift(rate, q if rate_q is None else rate_q, arm_over_c) for q in eta),
        cm_q=tuple(m.tail_pitch_damping(rate, q if rate_q is None else rate_q, arm_over_c) for q in eta),
        cl_alphadot=tuple(m.tail_alphadot_lift(rate, q, g, arm_over_c) for q, g in zip(eta, deps, strict=True)),
        cm_alphadot=tuple(m.tail_alphadot_moment(rate, q, g, arm_over_c) for q, g in zip(eta, deps, strict=True)),
        cl=cl, cm=cm, gradient=tuple(deps),
        epsilon_deg=tuple(flow.epsilon_deg[i] for i in at), q_ratio=tuple(eta))


def _nearest(values: Sequence[float], x: float) -> int:
    return min(range(len(values)), key=lambda j: abs(values[j] - x))


def wing_lift_table(schedule_deg: Sequence[float], lift_slope: float, alpha_zero: float) -> tuple[float, ...]:
    """The exposed wing's C_L at each α [deg] of the schedule, linear: C_Lα,e (α − α0), its slope [1/rad] referred
    to S_ref and α0 [rad] (where the wing's nonlinear lift, 4.1.3.3, is not estimated)."""
    return tuple(lift_slope * (math.radians(a) - alpha_zero) for a in schedule_deg)


def body_pitch(body: Body, length: float, k2k1: float, s_ref: float, c_ref: float,
               x_cg: float, program_moment: bool = False,
               slopes: tuple[float, float] | None = None) -> tuple[float, float, float, float]:
    """The body's (C_Lq, C_mq, C_Lα̇, C_mα̇) [1/rad] on S and c̄ (7.2.1.1-7.2.1.3, ``methods.body_pitch_terms``) with
    its C_Lα and C_mα about the moment centre ``slopes`` [1/rad] where given (a body given by ZU and ZL: BODOPT's,
    ``cambered_body.planform_slopes``), else its slender-body ones (4.2.1.1, 4.2.2.1: ``lateral.body_slender``), its
    volume and the volume's centroid by trapezoids over the deck's stations (DYNBOD, datcom.f lines 8940-8945),
    lengths from its nose; ``length`` DATCOM's l_B [m] (``reader.body_reference_length``)."""
    lift, moment = slopes or body_slender(body, k2k1, s_ref, c_ref, x_cg, program_moment)
    xs = [x - body.x[0] for x in body.x]
    areas = [body.area_at(x) for x in body.x]
    volume = sum(0.5 * (xs[j] - xs[j - 1]) * (areas[j] + areas[j - 1]) for j in range(1, len(xs)))
    first = sum(0.5 * (xs[j] - xs[j - 1]) * (areas[j] * xs[j] + areas[j - 1] * xs[j - 1]) for j in range(1, len(xs)))
    return m.body_pitch_terms(lift, moment, length, x_cg - body.x[0], volume, first / volume, body.max_area,
                              areas[-1], s_ref, c_ref)


def wing_body_moment(schedule: np.ndarray, normal_moment: np.ndarray, couple: float, cm0: float,
                     first: float | None, extra: np.ndarray | float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """The wing-body's C_m about the moment centre at each α [rad] of the schedule, and its local slope
    dC_m/dα [1/rad] there as Digital DATCOM prints its C_mα column (``wing_lift.local_slope``; at the first α
    ``first`` where given): the moment of the panels' and carry-over's normal force ``normal_moment``
    (``estimate_moment``: −C_N (x_cp − x_cg)/c̄ with the carry-over's, as WBCM sums them), with the body alone's moment
    slope ``couple`` (4.2.2.1), the zero-lift moments ``cm0`` (4.1.4.1) and the moments ``extra`` at each α (the
    body's cross-flow's, 4.2.1.2, and the wing's axial force C_A,W at its height):
    C_m = C_m0 + (C_mα)_B α + ΔC_m,B + ΔC_m,N + C_A,W (z_W − z_cg)/c̄ (routines CMALPH, datcom.f lines 4961-4963 and
    5083-5084, and WBCM, lines 47667-47701)."""
    cm = cm0 + couple * schedule + normal_moment + extra
    return cm, local_slope(schedule, cm, first)


def first_alpha_wing_body_slope(alpha: float, cm_alpha: float, cl_alpha: float, cl: float, cd: float,
                                cd_alpha: float, height_over_c: float) -> float:
    """The wing-body's share [1/rad] of the C_mα Digital DATCOM prints for a wing-body-tail configuration at the
    case's first α [rad], WBTAIL's APART − BPART (datcom.f lines 48205-48209, summed with the tail's WBT(88) at
    line 48227, which M10O12 keeps at the first α, line 19254): the wing-body's normal-force slope at its arm
    C_mα/C_Lα (``cm_alpha``, ``cl_alpha`` the wing-body's own at that α [1/rad]) less its axial force's at the
    height of the wing's aerodynamic centre above the moment centre (``height_over_c``, BD(70)/c̄), with its C_L,
    C_D and dC_D/dα [1/rad] there:

        (C_mα/C_Lα) [(dC_D/dα − C_L) sin α + (C_Lα + C_D) cos α] − (z/c̄) [(C_Lα + C_D) sin α + (C_L − dC_D/dα) cos α].
    """
    s, c = math.sin(alpha), math.cos(alpha)
    return (cm_alpha / cl_alpha * ((cd_alpha - cl) * s + (cl_alpha + cd) * c)
            - height_over_c * ((cl_alpha + cd) * s + (cl - cd_alpha) * c))
