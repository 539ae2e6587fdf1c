"""The pieces both build-ups share, the wing's (``app.aerodynamics.estimate``) and the wingless body's
(``app.aerodynamics.body_tail``) (docs/estimation.md, "The methods"): the reference geometry, a surface's exposed
panels on the body, the body's apparent-mass factor, the lift and pitching moment of the lifting parts at each α,
the vertical panels for their rotary terms, and the answer's assembly.

Pure Python and numpy: frozen dataclasses in and out. Lengths [m].
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType
from typing import NamedTuple

import numpy as np

from app.aerodynamics import methods as m
from app.aerodynamics.aerodynamic_centre import ARCL_DEFAULT, carryover_centre, panels_centre
from app.aerodynamics.charts import CLAMP, LINEAR, QUADRATIC, chart
from app.aerodynamics.lateral import Fin
from app.aerodynamics.planform import Body, Panel, cranked_lift_ratio
from app.aerodynamics.reader import NamelistReader
from app.aerodynamics.result import Estimate
from app.aerodynamics.rotary import FinArm
from app.aerodynamics.section_reader import section_moment, zero_lift
from app.aerodynamics.sections import datcom_zero_lift_angle, thickness
from app.aerodynamics.vortex import twist


@dataclass(frozen=True)
class Reference:
    """What the coefficients are referred to: the reference area S [m²], chord c̄ and span b [m], and the moment
    centre (x, z) [m] in the deck's axes."""

    s_ref: float
    c_ref: float
    b_ref: float
    x_cg: float
    z_cg: float


def reference(rd: NamelistReader, wing: Panel | None) -> Reference:
    """The case's ``Reference``: $OPTINS SREF, CBARR, BLREF, for a wing each defaulting (noted) to its theoretical
    area, mean aerodynamic chord and span, required without one; the moment centre $SYNTHS XCG, ZCG (DATCOM's
    default 0, noted)."""
    if wing is not None:
        s_ref = rd.number("OPTINS", "SREF", wing.area / rd.scale ** 2, why="the theoretical wing area",
                          positive=True) * rd.scale ** 2
        c_ref = rd.number("OPTINS", "CBARR", wing.mac / rd.scale, length=True, why="the wing's mean aerodynamic chord",
                          positive=True)
        b_ref = rd.number("OPTINS", "BLREF", wing.span / rd.scale, length=True, why="the wing span", positive=True)
    else:
        why = "required without a wing (there is no wing area or chord to default to)"
        s_ref = rd.number("OPTINS", "SREF", why=why, positive=True) * rd.scale ** 2
        c_ref = rd.number("OPTINS", "CBARR", length=True, why=why, positive=True)
        b_ref = rd.number("OPTINS", "BLREF", length=True, why=why, positive=True)
    return Reference(s_ref, c_ref, b_ref, rd.number("SYNTHS", "XCG", 0.0, length=True, why="DATCOM's default"),
                     rd.number("SYNTHS", "ZCG", 0.0, length=True, why="DATCOM's default"))


class PanelsOnBody(NamedTuple):
    """A lifting surface's exposed panels with the body between them, referred to S_ref: their lift slope
    [1/rad] with the carry-over, the centre of that lift [m], K_W(B) and K_B(W), the exposed panels' own lift
    slope [1/rad] and the centre of the panels' and carry-over's lift alone [m] (``x_ac`` may hold a nose's too)."""

    lift: float
    x_ac: float
    k_panels: float
    k_body: float
    exposed: float
    x_panels: float = 0.0


def body_interference(tau: float) -> tuple[float, float]:
    """(K_W(B), K_B(W)) of 4.3.1.2 at d/b = ``tau`` as Digital DATCOM's WBLIFT reads them, figures 4.3.1.2-10A and
    -10B (its tables, datcom.f lines 47903-47910 and 47963-47970) up to d/b = 0.8; beyond, where the program takes
    the wing along the whole body (figure 4.3.1.2-12C), slender-body theory's (``methods.interference``)."""
    if tau <= 0.0:
        return 1.0, 0.0
    if tau > 0.8:
        return m.interference(tau)
    return chart("4.3.1.2-10A_KWB")(tau), chart("4.3.1.2-10B_KBW")(tau)


def rate_interference(panel: Panel, on_body: bool) -> float:
    """K_W(B) + K_B(W) of ``panel`` as Digital DATCOM's pitch-rate terms take them: its WBLIFT's WB(2) + WB(3)
    (figure 4.3.1.2-10, ``body_interference``) in the wing-body's (DNPAWB, datcom.f lines 7684-7685, 7726-7727), its
    WBT(1) + WBT(2) in the tail's 7.4.1.x terms (DNPWBT, lines 7806-7814); 1 off a body. The lift's
    ``panels_on_body`` keeps slender-body theory's closed form (``methods.interference``), within 2 % of it."""
    return sum(body_interference(panel.body_semiwidth / panel.semispan)) if on_body else 1.0


def panels_on_body(panel: Panel, slope: float, mach: float, s_ref: float, on_body: bool,
                   section_ac: float | None = None, arcl: float = ARCL_DEFAULT) -> PanelsOnBody:
    """The exposed panels of ``panel`` (section slope ``slope`` [1/rad], aerodynamic centre ``section_ac`` [x/c]
    or None, $xxPLNF ARCL ``arcl``) at ``mach`` (4.1.3.2) and their interference with the body (4.3.1.2; none when
    not ``on_body``): the panels' own lift at their aerodynamic centre (4.1.4.2), the carry-over onto the body at
    its centre (4.3.2.2) (``aerodynamic_centre``)."""
    e = panel.exposed()
    cla_e = m.lift_curve_slope(e.aspect, mach, slope, e.tan_sweep(0.5)) * e.area / s_ref \
        * cranked_lift_ratio(e, m.prandtl_glauert_beta(mach))
    kw, kb = m.interference(panel.body_semiwidth / panel.semispan if on_body else 0.0)
    x_w = panels_centre(panel, mach, slope, section_ac, arcl)
    x_panels = (kw * x_w + kb * carryover_centre(panel, mach)) / (kw + kb) if kb > 0.0 else x_w
    return PanelsOnBody((kw + kb) * cla_e, x_panels, kw, kb, cla_e, x_panels)


class Lifting(NamedTuple):
    """One lifting part of a configuration: its lift slope [1/rad] referred to S_ref (with its carry-over, downwash
    and dynamic-pressure ratio), the angle of attack of its zero lift [rad] and the centre of its lift [m]; and
    ``curve``, its lift at each α where it is not linear (the wing's along 4.1.3.3: ``wing_lift``), else None."""

    slope: float
    alpha_zero: float
    x_ac: float
    curve: tuple[float, ...] | None = None


def lift_and_moment(alphas: Sequence[float], parts: Sequence[Lifting], cm0: float, x_cg: float,
                    c_ref: float, couple: float = 0.0) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """C_L and C_m about x_cg at each α [rad]: C_L = Σ C_L,i (DATCOM 4.5.1.1) and C_m = C_m0 − Σ C_L,i (x_ac,i −
    x_cg)/c̄ + (∂C_m/∂α)_couple α (4.5.2.1), each part's C_L,i its ``curve`` or C_Lα,i (α − α0,i), C_m0 the
    surfaces' zero-lift moments referred to S_ref and c̄, ``couple`` a moment slope without a lift (a body's, whose
    lift may vanish); the vertical offsets of the lifts and the drag's moment are left out."""
    a = np.asarray(alphas)
    lifts = [np.asarray(p.curve) if p.curve is not None else p.slope * (a - p.alpha_zero) for p in parts]
    cl = np.sum(lifts, axis=0)
    cm = cm0 + couple * a - np.sum([lift * (p.x_ac - x_cg) / c_ref for lift, p in zip(lifts, parts, strict=True)],
                                   axis=0)
    return tuple(float(x) for x in cl), tuple(float(x) for x in cm)


class ZeroLift(NamedTuple):
    """A surface at zero lift: the angle of attack of its zero lift [rad] (its section's, its incidence and its
    twist's shift) and its zero-lift moment about its quarter-MAC on its own area and chord, and its twist [rad]."""

    alpha: float
    moment: float
    twist: float


def surface_zero_lift(rd: NamelistReader, namelist: str, section: str, surface: str, panel: Panel, slope: float,
                      naca: Mapping[str, str], incidence: str) -> ZeroLift:
    """``section_reader.zero_lift`` and 4.1.4.1's A cos²Λ/(A + 2 cos Λ) c_m0 of the exposed panels of ``panel`` ($WGPLNF/$WGSCHR,
    $HTPLNF/$HTSCHR), with a linear twist's terms (``namelist`` TWISTA: 4.1.3.1's Δα0/θ and 4.1.4.1's ΔC_m0/θ, by
    the vortex lattice, ``vortex.twist``)."""
    alpha = zero_lift(rd, section, surface, slope, naca, incidence)
    e = panel.exposed()  # CMALPH's A(7), A(43): the exposed panels' (datcom.f line 4841)
    moment = m.wing_zero_lift_moment(e.aspect, math.atan(e.tan_sweep(0.25)), section_moment(rd, section, surface, naca))
    theta = math.radians(rd.number(namelist, "TWISTA", 0.0, why="no twist"))
    if theta != 0.0:
        terms = twist(panel)
        # the wing's zero lift shifted as the program reads its chart (only from 0.5° of twist, CALCA0 line 2879);
        # a tail's by the lattice still (the chart's moves a canard's main wing's C_Lq away from DATCOM's: its
        # local lift slope at the first α, canard-10, −4 % to −10 %)
        chart_shift = twist_zero_lift(e.taper, e.aspect, math.degrees(math.atan(e.tan_sweep(0.25)))) \
            if abs(math.degrees(theta)) >= 0.5 else 0.0
        alpha += (chart_shift if namelist == "WGPLNF" else terms.zero_lift) * theta
        # the zero-lift moment's, per degree, of the program's modified figure 4.1.4.1-5 at the exposed panels'
        # aspect ratio, quarter-chord sweep and taper (CMALPH, datcom.f lines 4848-4853: C(4))
        moment += chart("4.1.4.1-5_twist_cm0")(e.aspect, math.degrees(math.atan(e.tan_sweep(0.25))), e.taper,
                                               below=(QUADRATIC, QUADRATIC, CLAMP),
                                               above=(QUADRATIC, QUADRATIC, CLAMP)) * math.degrees(theta)
    return ZeroLift(alpha, moment, theta)


_TWIST_TAPERS, _TWIST_ASPECTS = (0.0, 0.5, 1.0), (1.5, 3.5, 6.0, 10.0)  # CALCA0's TR and AR (datcom.f line 2828)


def _bracket(x: float, points: tuple[float, ...]) -> tuple[int, float | None]:
    """The program's bracket of ``x`` in ``points``: the index (1-based) of the first point above it and the fraction
    from the one before, None where it takes the one point alone (within 0.02 of it, below the first, above the
    last: CALCA0's NOINTP tests)."""
    for k, p in enumerate(points, start=1):
        if abs(x - p) < 2e-2:
            return k, None
        if x < p:
            return k, None if k == 1 else (x - points[k - 2]) / (p - points[k - 2])
    return len(points), None


def twist_zero_lift(taper: float, aspect: float, sweep_deg: float) -> float:
    """Δα0/θ of 4.1.3.1, the zero lift's shift per unit linear twist, of the exposed panels (taper, aspect ratio,
    quarter-chord sweep [deg]) as Digital DATCOM's CALCA0 reads its chart (datcom.f lines 2879-2936; the table as
    ``charts/4.1.3.1-twist_alpha0.csv``): each column linear in the sweep; at the taper ratio above (0, 0.5, 1) the
    columns 3k + j − 1 and 3k + j (k the taper's index less one, j the aspect ratio's of 1.5, 3.5, 6, 10) linear in
    the aspect ratio, then at the taper below the same with j held at 3 at most, and linear between the two tapers."""
    column = chart("4.1.3.1-twist_alpha0")
    t_index, t_frac = _bracket(taper, _TWIST_TAPERS)
    a_index, a_frac = _bracket(aspect, _TWIST_ASPECTS)

    def at(offset: int, j: int) -> float:
        upper = column(float(offset + j), sweep_deg)
        return upper if a_frac is None else column(float(offset + j - 1), sweep_deg) + a_frac * (
            upper - column(float(offset + j - 1), sweep_deg))

    high = at(3 * (t_index - 1), a_index)
    return high if t_frac is None else at(3 * (t_index - 2), min(a_index, 3)) + t_frac * (
        high - at(3 * (t_index - 2), min(a_index, 3)))


def mach_zero_lift(rd: NamelistReader, section: str, surface: str, panel: Panel, naca: Mapping[str, str],
                   zero: float, incidence: str, mach: float) -> float:
    """The angle of attack [rad] of a surface's zero lift at ``mach`` from ``zero``, its low-speed one (its section's
    with its twist's shift, less its incidence: ``surface_zero_lift``): of a cambered section (a NACA card's whose
    mean line lifts, or ``section`` CAMBER=.TRUE.) the section's and twist's part times (α0)_M/(α0)_M=0 of figure
    4.1.3.1-5 at M cos Λ_c/4 and the section's t/c (``section`` TOVC, else the card's), as Digital DATCOM's CALCA0
    takes it (B(49) = YAG1 A(134), datcom.f lines 2940-2976); else ``zero``."""
    cambered = rd.raw(section, "CAMBER") is True or (
        surface in naca and abs(datcom_zero_lift_angle(naca[surface]) or 0.0) > 0.0)
    tovc = rd.raw(section, "TOVC")
    t_c = tovc if isinstance(tovc, float) else (thickness(naca[surface]) or (None,))[0] if surface in naca else None
    if not cambered or t_c is None:
        return zero
    i = math.radians(rd.number("SYNTHS", incidence, 0.0, why="DATCOM's default"))
    ratio = chart("4.1.3.1-5_alpha0_mach")(100.0 * t_c, mach / math.sqrt(1.0 + panel.tan_sweep(0.25) ** 2))
    return ratio * (zero + i) - i


def vertical_panels(fin: Panel | None, fin_slopes: tuple[float, ...], fin_up: bool, ventral: Panel | None,
                    ventral_slopes: tuple[float, ...], i: int) -> tuple[Fin | None, Fin | None]:
    """The vertical tail and the ventral fin at the ``i``-th Mach number (their section slopes there), each None where
    the deck has none: the ventral fin hangs opposite the vertical tail (its height STBH(12), M29O35, datcom.f lines
    20236-20238)."""
    return (Fin(fin, fin_slopes[i], fin_up) if fin is not None else None,
            Fin(ventral, ventral_slopes[i], not fin_up) if ventral is not None else None)


def fin_arms(parts: Mapping[str, float]) -> tuple[FinArm, ...]:
    """The vertical panels (the fin V, the ventral fin VF) as the lateral build-up left them in its ``parts``:
    each one's C_Yβ, arm and height (CYb_V, l_V, z_V; ...), for their rotary terms (``rotary.fin_rotary``)."""
    return tuple(FinArm(parts[f"CYb_{tag}"], parts[f"l_{tag}"], parts[f"z_{tag}"], tag == "VF")
                 for tag in ("V", "VF") if f"CYb_{tag}" in parts)


def apparent_mass(rd: NamelistReader, body: Body) -> float:
    """The body's k₂ − k₁ as Digital DATCOM takes it: figure 4.2.1.1-20 (the prolate spheroid's curve,
    ``methods.apparent_mass``, at ten fineness ratios) read linearly between its points, along the parabola of the
    first three below and the line of the last two above, at l/d of the largest cross-section (BODYRT, datcom.f
    lines 2387-2388 and 2450-2461: BD(9)); between the points 0.2-1 % below the spheroid's own, noted."""
    k2k1 = chart("4.2.1.1-20_k2_k1")(body.fineness, below=(QUADRATIC,), above=(LINEAR,))
    rd.notes.append(f"body apparent-mass factor k2-k1 = {k2k1:.4f}: figure 4.2.1.1-20 at fineness "
                    f"{body.fineness:.2f}, read linearly between its points as Digital DATCOM does")
    return k2k1


# What DATCOM's power methods (4.6: propeller and jet) change, which it prints "included in the longitudinal
# stability results": added where estimated (``app.aerodynamics.power``, ``app.aerodynamics.propeller``), else
# withheld. DATCOM's lateral-directional (Section 5) and dynamic (Section 7)
# methods have no power terms.
POWERED = ("CL_alpha", "Cm_alpha", "CL", "Cm", "CD", "CD_alpha")
POWER = {"PROPWR": "propeller", "JETPWR": "jet"}


# Digital DATCOM's jet power adds no drag: its increment is set to zero ("no methods are defined for this change
# in drag", datcom.f lines 16458-16463) and added to the power-off C_D (lines 11656-11662), so the drag polar stands
JET_UNCHANGED = ("CD", "CD_alpha")


@dataclass(frozen=True)
class PowerIncrement:
    """What power adds at one Mach at each α of the answer (``app.aerodynamics.power``): C_L, C_m and their slopes
    [1/rad], the sections of its methods, and C_D and its slope [1/rad] where its drag's change is estimated."""

    cl: tuple[float, ...]
    cm: tuple[float, ...]
    cl_alpha: tuple[float, ...]
    cm_alpha: tuple[float, ...]
    sections: tuple[str, ...] = ()
    withheld: tuple[str, ...] = ()  # what it changes but does not estimate (its notes say why): removed
    cd: tuple[float, ...] = ()
    cd_alpha: tuple[float, ...] = ()


_POWER_SUMS = ("CL", "Cm", "CL_alpha", "Cm_alpha")
POWER_OFF_PRINT = ("CL_alpha and Cm_alpha are the slopes of the powered CL and Cm; Digital DATCOM prints its power-off "
                   "slopes beside its powered coefficients (HEADR adds the power increments to CD, CL, Cm only, "
                   "datcom.f lines 11654-11662), so its printed CLA and CMA compare with this deck's without power")


def without_power(rd: NamelistReader, table: dict[str, tuple[tuple[float, ...], ...]],
                  power: Sequence[PowerIncrement] | None = None) -> None:
    """Adds the deck's power increment ``power`` (one per Mach) to ``table``; removes what a deck's power changes
    where it is not estimated (``POWERED``; with jet power, which DATCOM gives no drag, the drag polar stays:
    ``JET_UNCHANGED``), noting it."""
    if power is not None:
        rd.notes.append(POWER_OFF_PRINT)
        for k, sums in zip(_POWER_SUMS, zip(*((p.cl, p.cm, p.cl_alpha, p.cm_alpha) for p in power), strict=True),
                           strict=True):
            if k in table:
                table[k] = tuple(tuple(x + d for x, d in zip(row, inc, strict=True))
                                 for row, inc in zip(table[k], sums, strict=True))
        if all(p.cd for p in power):
            for k, drag in (("CD", [p.cd for p in power]), ("CD_alpha", [p.cd_alpha for p in power])):
                if k in table:
                    table[k] = tuple(tuple(x + d for x, d in zip(row, inc, strict=True))
                                     for row, inc in zip(table[k], drag, strict=True))
        for k in {k for p in power for k in p.withheld}:
            table.pop(k, None)
        return
    for namelist, kind in POWER.items():
        if not rd.has(namelist):
            continue
        changed = tuple(k for k in POWERED if not (namelist == "JETPWR" and k in JET_UNCHANGED))
        for k in changed:
            table.pop(k, None)
        rd.notes.append(f"${namelist} {rd.first(namelist)}: {kind} power effects (DATCOM 4.6) are not estimated "
                        f"for this case, so the longitudinal static results they change ({', '.join(changed)}) are "
                        "not given; the lateral-directional and dynamic derivatives are DATCOM's power-off methods, "
                        "which it applies with power too" + ("; CD and CD_alpha are the power-off polar, to which "
                                                            "DATCOM's jet power adds no drag"
                                                            if namelist == "JETPWR" else ""))


def assemble(rd: NamelistReader, configuration: str, machs: Sequence[float], alphas_deg: tuple[float, ...],
             values: Mapping[str, Sequence[float]], by_alpha: Mapping[str, Sequence[tuple[float, ...]]],
             sections: Mapping[str, tuple[str, ...]], parts: Mapping[str, Sequence[float]],
             ref: Reference, power: Sequence[PowerIncrement] | None = None) -> Estimate:
    """The answer: ``values`` (one per Mach, constant over the α range) and ``by_alpha`` (per Mach, one per α)
    as one table per Mach and α, the sections of each, the parts given, and the reader's notes once each; with
    ``power``, the deck's power increment at each Mach added (``without_power``)."""
    table = {k: tuple(tuple(x for _ in alphas_deg) for x in v) for k, v in values.items()}
    table.update({k: tuple(v) for k, v in by_alpha.items()})
    without_power(rd, table, power)
    more = {k: tuple(x for x in power[0].sections if x != "4.6.4") for k in _POWER_SUMS} if power else {}
    if power and all(p.cd for p in power):  # the propellers' drag change (4.6.4)
        more.update({"CD": ("4.6.4",), "CD_alpha": ("4.6.4",)})
    return Estimate(configuration=configuration, machs=tuple(machs), alphas_deg=alphas_deg,
                    values=MappingProxyType(table),
                    sections=MappingProxyType({k: sections[k] + more.get(k, ()) for k in table}),
                    parts=MappingProxyType({k: tuple(v) for k, v in parts.items() if v}),
                    s_ref=ref.s_ref, b_ref=ref.b_ref, c_ref=ref.c_ref, moment_centre=(ref.x_cg, ref.z_cg),
                    notes=tuple(dict.fromkeys(rd.notes)))
