"""The rotary lateral-directional derivatives of a wing configuration, subsonic, at each α, as Digital DATCOM
computes them (docs/estimation.md, "The rotary derivatives"): the roll damping C_lp (7.1.2.1 with its drag term
and the lift-curve slope at α), the side force and yawing moment due to roll rate C_Yp (7.1.2.1) and C_np
(7.1.2.3), the yaw damping C_nr (7.1.3.3) and the rolling moment due to yaw rate C_lr (7.1.3.2) of the wing; and
the vertical panels' terms (7.4.2.1, 7.4.2.2, 7.4.2.3, 7.4.3.2, 7.4.3.3) from their side-force slope at their arm
and height in the stability axes. Per radian of pb/2V or rb/2V, in the stability axes at each α.

Each wing term is the equation Digital DATCOM's routine SUBRYW (datcom.f lines 29444-29919; C_lr: CLRDER, lines
4308-4498; the fins: SUBWBT, lines 29920-30000, and CLRDER lines 4442-4465) evaluates, on the charts it reads
(``app/aerodynamics/charts/``, each with its routine and lines). The wing's C_L and C_D along α are inputs
(``WingPolar``): the methods follow whatever lift and drag the estimate gives, through their slopes, as DATCOM's
follow its own tables.

Approximations, each also in an estimate's notes when used:
- slopes along α are numerical (second-order differences of the tables the caller gives; the estimate gives the
  polar at each α and ½° either side, a cranked wing's on the α schedule itself; the program's own table
  derivative, TBFUNX, takes its α schedule).

Pure Python and numpy: frozen dataclasses in and out. Lengths [m], angles [rad] unless named [deg].
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from app.aerodynamics.charts import CLAMP, LINEAR, QUADRATIC, chart, columns
from app.aerodynamics.planform import Panel


@dataclass(frozen=True)
class WingPolar:
    """The wing alone along α, on its own (theoretical) area: α [rad], C_L, C_D, the angle of zero lift [rad] and
    C_D at zero lift (None where the estimate has no drag: C_lp's −C_D0/8 is then left out, and C_D holds the
    induced drag alone)."""

    alpha: tuple[float, ...]
    cl: tuple[float, ...]
    cd: tuple[float, ...]
    alpha_zero: float
    cd0: float | None
    slope_ratio: tuple[float, ...] | None = None  # C_Lα(α)/C_Lα at zero lift at each α (None: from the slopes)
    table: bool = False  # the polar is the case's α table: K's slopes at its ends those of the end two points


def table_slope_ratio(alpha: np.ndarray, cl: np.ndarray) -> np.ndarray:
    """C_Lα(α)/C_Lα(α_0) at each α of a C_L table over the case's α schedule, as SUBRYW takes C_lp's lift-slope
    ratio from the wing's table (datcom.f lines 29779-29805, TBFUNX): α_0 where the table's C_L is nil (linear
    between its points, continued along the end two beyond them; the point (α_0, 0) added to a table that does not
    reach it); C_Lα(α_0) the slope of the parabola through the points about α_0 inside the table, that of the end
    two at or beyond its ends; C_Lα at each α the slope of the parabola through it and its neighbours (one-sided at
    the ends)."""
    a, c = np.asarray(alpha, dtype=float), np.asarray(cl, dtype=float)
    if len(a) < 3:
        return np.ones(len(a))
    slopes = np.gradient(c, a, edge_order=2)
    first, last = (c[1] - c[0]) / (a[1] - a[0]), (c[-1] - c[-2]) / (a[-1] - a[-2])
    if c[0] >= 0.0 or abs(c[0]) < 1e-12:
        zero = a[0] - c[0] / first
    elif c[-1] <= 0.0 or abs(c[-1]) < 1e-12:
        zero = a[-1] - c[-1] / last
    else:
        j = max(i for i in range(len(a) - 1) if c[i] <= 0.0)
        zero = a[j] - c[j] * (a[j + 1] - a[j]) / (c[j + 1] - c[j])
    if zero <= a[0] + 1e-9:
        at_zero = first if c[0] <= 1e-12 else c[0] / (a[0] - zero)
    elif zero >= a[-1] - 1e-9:
        at_zero = last if c[-1] >= -1e-12 else c[-1] / (a[-1] - zero)
    else:
        k = max(1, min(int(np.searchsorted(a, zero, side="right")) - 1, len(a) - 2))
        x, y = a[k - 1:k + 2], c[k - 1:k + 2]
        at_zero = float(np.polyval(np.polyder(np.polyfit(x, y, 2)), zero))
    out: np.ndarray = slopes / at_zero
    return out


@dataclass(frozen=True)
class Rotary:
    """C_lp, C_Yp, C_np, C_nr, C_lr at each α [1/rad per pb/2V or rb/2V], referred to S and b; None where not
    estimated; and the intermediate quantities (DATCOM's DUMP DYN names in the docstrings of the functions)."""

    cl_p: tuple[float, ...]
    cy_p: tuple[float, ...]
    cn_p: tuple[float, ...]
    cn_r: tuple[float, ...]
    cl_r: tuple[float, ...]
    parts: dict[str, float]


def rotary_tan_sweep(panel: Panel) -> float:
    """tan Λ_c/4 the rotary derivatives take: of a planform of two panels (TYPE 2, 3, and a straight-tapered one with
    a break, TYPE 1 with SSPNOP) its inboard panel's, as SUBRYW reads WTGEOM's A(64), A(67), A(68) for every
    planform (datcom.f lines 29503-29506; WTGEOM keeps the inboard panel's sweeps in A(58…81), the equivalent
    planform's in A(34…57), lines 49355-49368; CLRDER's C_lr takes the equivalent planform's, A(41)): the B-737's
    (C_Yp/C_L)_M, DUMP DYN(180) 0.19106, is 7.1.2.1-9's at its inboard 29°, not at the equivalent 27.06°; else the
    planform's."""
    return panel.panel_tan_sweeps(0.25)[0] if panel.crank is not None else panel.tan_sweep(0.25)


def slope(alpha: np.ndarray, y: np.ndarray) -> np.ndarray:
    """dy/dα at each tabulated α [per rad]: second-order differences, one-sided at the ends."""
    if len(alpha) < 2:
        return np.zeros_like(y)
    if len(alpha) == 2:
        return np.full_like(y, (y[1] - y[0]) / (alpha[1] - alpha[0]))
    out: np.ndarray = np.gradient(y, alpha, edge_order=2)
    return out


def roll_damping_parameter(beta_aspect_over_kappa: float, sweep_beta_deg: float, taper_exposed: float) -> float:
    """βC_lp/κ at C_L = 0 of 7.1.2.1 [1/rad per pb/2V]: the program's figures 7.1.2.2-20A…D (taper 0, 0.25, 0.5,
    1) at βA/κ and Λ_β = atan(tan Λ_c/4 / β), each chart holding its end values, linear in the exposed taper between
    the charts (INTEP3, datcom.f lines 15275-15343; SUBRYW line 29824; DUMP DYN 70, 71)."""
    charts = ((0.0, "A"), (0.25, "B"), (0.5, "C"), (1.0, "D"))
    taper = min(max(taper_exposed, 0.0), 1.0)
    for (t0, lo), (t1, hi) in itertools.pairwise(charts):
        if taper <= t1:
            y0 = chart(f"7.1.2.2-20{lo}_betaClp_over_kappa")(beta_aspect_over_kappa, sweep_beta_deg)
            y1 = chart(f"7.1.2.2-20{hi}_betaClp_over_kappa")(beta_aspect_over_kappa, sweep_beta_deg)
            return y0 + (y1 - y0) * (taper - t0) / (t1 - t0)
    raise AssertionError("unreachable: the taper is clipped to [0, 1]")


def zero_lift_roll_damping(panel: Panel, mach: float, kappa: float) -> float:
    """(C_lp)_Γ=0 at C_L = 0 of the flat ``panel`` on its own area and span [1/rad per pb/2V]: (βC_lp/κ)(κ/β) with
    βC_lp/κ of ``roll_damping_parameter`` at the theoretical planform's A and the exposed panels' taper, κ =
    (c_lα)_M/(2π/β) (SUBRYW lines 29812-29831; DUMP DYN 176)."""
    beta = math.sqrt(1.0 - mach * mach)
    sweep_beta = math.degrees(math.atan(rotary_tan_sweep(panel) / beta))
    return roll_damping_parameter(beta * panel.aspect / kappa, sweep_beta, panel.exposed().taper) * kappa / beta


def suction_factor(alpha: np.ndarray, cl: np.ndarray, cd: np.ndarray, alpha_zero: float, aspect: float,
                   cd0: float = 0.0, table: bool = False) -> np.ndarray:
    """K of 7.1.2.1 and 7.1.2.3, the part of the leading-edge suction the wing keeps, at each α: from the slopes of
    its C_L tan(α − α0), C_D − C_D0 and C_L²/(πA) along α, K = (d[C_L tan(α−α0)] − d[C_D − C_D0]) /
    (d[C_L tan(α−α0)] − d[C_L²/(πA)]), and K = 1 where C_L = 0 (SUBRYW, lines 29852-29876; DUMP DYN 96…175).
    C_L and C_D on the wing's own area, A its theoretical aspect ratio (A(120)); on the case's α ``table`` the
    slopes at its ends those of its end two points, as TBFUNX's there (flags 1, 1)."""
    def d(y: np.ndarray) -> np.ndarray:
        out = slope(alpha, y)
        if table and len(alpha) > 2:
            out[0] = (y[1] - y[0]) / (alpha[1] - alpha[0])
            out[-1] = (y[-1] - y[-2]) / (alpha[-1] - alpha[-2])
        return out

    d_tan = d(cl * np.tan(alpha - alpha_zero))
    d_drag = d(cd - cd0)
    d_ideal = d(cl ** 2 / (math.pi * aspect))
    den = d_tan - d_ideal
    k = np.ones_like(cl)
    ok = (np.abs(cl) > 1e-12) & (np.abs(den) > 1e-15)
    k[ok] = (d_tan[ok] - d_drag[ok]) / den[ok]
    return k


def mach_factor_side(aspect: float, mach: float, cos_sweep: float) -> float:
    """The Mach correction of (C_Yp/C_L) and (C_np/C_L)'s first factor, 7.1.2.1 and 7.1.2.3:
    (A + 4 cos Λ)(AB + cos Λ) / ((AB + 4 cos Λ)(A + cos Λ)), B = √(1 − M² cos² Λ) (SUBRYW lines 29893-29897)."""
    b = math.sqrt(1.0 - (mach * cos_sweep) ** 2)
    return (aspect + 4.0 * cos_sweep) * (aspect * b + cos_sweep) / ((aspect * b + 4.0 * cos_sweep)
                                                                      * (aspect + cos_sweep))


def side_force_per_lift(aspect: float, sweep_deg: float, taper_exposed: float, mach: float) -> float:
    """(C_Yp/C_L) at C_L = 0 of 7.1.2.1 with its Mach correction [1/rad per pb/2V]: the nomograph of figures
    7.1.2.1-9A (T from A), -9B (U from Λ_c/4 and T), -9C (from the exposed taper and U), SUBRYW lines 29886-29897
    (DUMP DYN 178-180), each held or extrapolated at its ends as those calls' flags say."""
    t = chart("7.1.2.1-9A_CYp_transfer_vs_A")(aspect, below=(LINEAR,))
    u = chart("7.1.2.1-9B_CYp_transfer_vs_sweep")(sweep_deg, t, below=(LINEAR, LINEAR), above=(LINEAR, LINEAR))
    # TLIP2X's flags (0, 0, 1, 1) are both arguments' lower ends, then both upper ones; U's points are listed
    # descending (4.53, −0.963), so a U above 4.53 (a wing swept 70° at its quarter chord) is held there
    per_lift = chart("7.1.2.1-9C_CYp_over_CL")(taper_exposed, u, below=(CLAMP, CLAMP), above=(LINEAR, LINEAR))
    return per_lift * mach_factor_side(aspect, mach, math.cos(math.radians(sweep_deg)))


def yaw_per_lift(aspect: float, sweep: float, xbar: float, mach: float) -> float:
    """(C_np/C_L) of 7.1.2.3 at the Mach number [1/rad per pb/2V]: at M = 0, −[A + 6 (A + cos Λ)(x̄/c̄ tan Λ/A +
    tan²Λ/12)] / (6 (A + 4 cos Λ)); times (A + 4 cos Λ)/(AB + 4 cos Λ) · (AB + ½(AB + cos Λ) tan²Λ)/(A + ½(A +
    cos Λ) tan²Λ), B = √(1 − M² cos² Λ); Λ the quarter-chord sweep, x̄ the moment centre ahead of the wing's
    aerodynamic centre [c̄] (SUBRYW lines 29840-29850, DUMP DYN 92, 93, 46)."""
    c, t = math.cos(sweep), math.tan(sweep)
    b = math.sqrt(1.0 - (mach * c) ** 2)
    at_zero = -(aspect + 6.0 * (aspect + c) * (xbar * t / aspect + t * t / 12.0)) / (6.0 * (aspect + 4.0 * c))
    return (aspect + 4.0 * c) / (aspect * b + 4.0 * c) * (aspect * b + 0.5 * (aspect * b + c) * t * t) \
        / (aspect + 0.5 * (aspect + c) * t * t) * at_zero


def yaw_roll_per_lift(aspect_exposed: float, taper_exposed: float, sweep: float, mach: float) -> float:
    """(C_lr/C_L) of 7.1.3.2 at the Mach number [1/rad per rb/2V]: the zero-Mach nomograph of figure 7.1.3.2-10
    (a scale reading u from A and the taper, then I + S u on the sweep's line, the program's −CLRCLO; CLRDER lines
    4404-4419, 4426) times
    [1 + A(1 − B²)/(2B(AB + 2 cos Λ)) + (AB + 2 cos Λ)/(AB + 4 cos Λ) tan²Λ/8] / [1 + (A + 2 cos Λ)/(A + 4 cos Λ)
    tan²Λ/8], B = √(1 − M² cos² Λ) (lines 4396-4398). DATCOM reads it with the exposed panels' A (A(7)) and taper
    (A(27)); none for a swept-forward wing (line 4416)."""
    if sweep < -1e-9:  # swept forward (an unswept quarter-chord line's rounding is not)
        return 0.0
    u = chart("7.1.3.2-10_Clr_scale")(aspect_exposed, taper_exposed, below=(LINEAR, LINEAR),
                                          above=(LINEAR, LINEAR))
    scales = columns("7.1.3.2-10_Clr_sweep_scales")
    sw = math.degrees(sweep)
    at_zero = _extrapolated(sw, scales["sweep_c4_deg"], scales["intercept_I"]) \
        + _extrapolated(sw, scales["sweep_c4_deg"], scales["slope_S"]) * u
    c, t = math.cos(sweep), math.tan(sweep)
    b = math.sqrt(1.0 - (mach * c) ** 2)
    a, ab = aspect_exposed, aspect_exposed * b
    mach_factor = (1.0 + a * (1.0 - b * b) / (2.0 * b * (ab + 2.0 * c)) + (ab + 2.0 * c) / (ab + 4.0 * c) * t * t / 8.0) \
        / (1.0 + (a + 2.0 * c) / (a + 4.0 * c) * t * t / 8.0)
    return at_zero * mach_factor


def _extrapolated(x: float, xs: tuple[float, ...], ys: tuple[float, ...]) -> float:
    """y at x, linear between the points and along the end interval beyond them."""
    i = int(np.clip(np.searchsorted(xs, x) - 1, 0, len(xs) - 2))
    return ys[i] + (ys[i + 1] - ys[i]) * (x - xs[i]) / (xs[i + 1] - xs[i])


@dataclass(frozen=True)
class WingGeometry:
    """What the wing's rotary methods read of it: the theoretical planform and its exposed panels, the height of the
    wing's root above the moment centre z [m] (DATCOM's ZW − ZCG), dihedral [rad], linear twist θ [deg] (TWISTA),
    the moment centre ahead of the aerodynamic centre x̄ [c̄ of the exposed panels] that (C_np/C_L) and 7.1.3.3's
    charts take (SUBRYW's one XBOCB = −DYN(21) c̄/c̄_e, datcom.f line 29807) and the sweep of those charts."""

    wing: Panel
    z: float
    dihedral: float
    twist_deg: float
    xbar_ac: float  # x̄ of C_np and C_nr [c̄ of the exposed panels]: ahead of the aerodynamic centre at M = 0 (XBOCB)
    sweep_charts: float  # 7.1.3.3's quarter-chord sweep [rad] (A(64): a cranked wing's inboard panel's)


def wing_rotary(g: WingGeometry, polar: WingPolar, roll_damping_zero_lift: float, mach: float, s_ref: float,
                b_ref: float) -> Rotary:
    """The wing's C_lp, C_Yp, C_np, C_nr and C_lr along α (SUBRYW, CLRDER), referred to S and b.
    ``roll_damping_zero_lift`` is (βC_lp/κ)(κ/β) of the flat theoretical wing at zero lift [1/rad] on its own area
    and span (DUMP DYN 176, CLPG)."""
    w, e = g.wing, g.wing.exposed()
    alpha, cl, cd = (np.array(x) for x in (polar.alpha, polar.cl, polar.cd))
    a, sweep = w.aspect, math.atan(rotary_tan_sweep(w))
    own = w.area * w.span ** 2 / (s_ref * b_ref ** 2)  # a moment on the wing's area and span, to S and b
    parts: dict[str, float] = {}
    # 7.1.2.1: C_lp = (βC_lp/κ)(κ/β) Γ-factor C_Lα(α)/C_Lα(α0) + (ΔC_lp/C_L²)_drag C_L² − C_D0/8
    sg = math.sin(g.dihedral)
    zb = g.z / (w.span / 2.0)
    dihedral_factor = 1.0 - 2.0 * zb * sg + 3.0 * zb ** 2 * sg ** 2  # DYN 68
    if polar.slope_ratio is not None:
        ratio = np.asarray(polar.slope_ratio, dtype=float)
    else:
        cla = slope(alpha, cl)
        ratio = cla / float(np.interp(polar.alpha_zero, alpha, cla))
    drag_per_cl2 = chart("7.1.2.2-24_dClp_drag_over_CL2")(math.degrees(sweep), a, below=(LINEAR, LINEAR),
                                                     above=(LINEAR, LINEAR))
    cd0 = polar.cd0 if polar.cd0 is not None else 0.0
    clp_own = roll_damping_zero_lift * dihedral_factor * ratio + drag_per_cl2 * cl ** 2 - cd0 / 8.0
    parts.update({"Clp_dihedral_factor": dihedral_factor, "dClp_drag/CL2_wing": drag_per_cl2,
                  "Clp_wing_zero_lift": roll_damping_zero_lift})
    # K of 7.1.2.1 and 7.1.2.3
    k = suction_factor(alpha, cl, cd, polar.alpha_zero, a, cd0, polar.table)
    # 7.1.2.1: C_Yp = 3 sin Γ (1 − 4 z/b sin Γ)(C_lp)_Γ=0 + K (C_Yp/C_L)_M C_L, on the wing's area and span
    cyp_per_cl = side_force_per_lift(a, math.degrees(sweep), e.taper, mach)
    cyp_own = 3.0 * sg * (1.0 - 2.0 * zb * sg) * roll_damping_zero_lift + k * cyp_per_cl * cl
    parts["CYp/CL_wing"] = cyp_per_cl
    # 7.1.2.3: C_np = −C_lp tan(α − α0)(1 − K) + K (C_np/C_L)_M C_L + (ΔC_np/θ) θ (C_lp as above), (C_np/C_L) at
    # the same x̄ as C_nr's charts, SUBRYW's XBOCB (lines 29807, 29845-29846)
    cnp_per_cl = yaw_per_lift(a, sweep, g.xbar_ac, mach)
    per_twist = chart("7.1.2.3-12_dCnp_dtheta")(e.taper, a, below=(LINEAR, LINEAR), above=(LINEAR, LINEAR))
    cnp_own = (k - 1.0) * clp_own * np.tan(alpha - polar.alpha_zero) + k * cnp_per_cl * cl + per_twist * g.twist_deg
    parts.update({"Cnp/CL_wing": cnp_per_cl, "dCnp/twist_wing": per_twist})
    # 7.1.3.3: C_nr = (C_nr/C_L²) C_L² + (C_nr/C_D0)(C_D − C_L²/(πA))
    sweep_n = math.degrees(g.sweep_charts)
    transfer = chart("7.1.3.3-6_Cnr_transfer")(sweep_n, a, g.xbar_ac, below=(CLAMP, LINEAR, CLAMP),
                                               above=(QUADRATIC, LINEAR, LINEAR))
    cnr_per_cl2 = chart("7.1.3.3-6D_Cnr_over_CL2")(e.taper, transfer, below=(CLAMP, LINEAR), above=(CLAMP, LINEAR))
    cnr_per_cd0 = chart("7.1.3.3-7_Cnr_over_CD0")(abs(sweep_n), a, g.xbar_ac,
                                                 below=(CLAMP, LINEAR, CLAMP), above=(QUADRATIC, LINEAR, LINEAR))
    cn_r = (cnr_per_cl2 * cl ** 2 + cnr_per_cd0 * (cd - cl ** 2 / (math.pi * a))) * own
    parts.update({"Cnr/CL2_wing": cnr_per_cl2, "Cnr/CD0_wing": cnr_per_cd0, "Cnr_transfer_wing": transfer,
                  "xbar_ac_wing": g.xbar_ac})
    # 7.1.3.2: C_lr = C_L (C_lr/C_L)_M + (ΔC_lr/Γ) Γ + (ΔC_lr/θ) θ, as CLRDER sums it on S: the lift term with the
    # wing's C_L on S, the dihedral and twist terms as the charts give them (lines 4396-4434)
    # (CLRDER takes the equivalent planform's quarter-chord sweep, A(41), where SUBRYW takes the inboard panel's)
    sweep_eq = math.atan(e.tan_sweep(0.25))
    clr_per_cl = yaw_roll_per_lift(e.aspect, e.taper, sweep_eq, mach)
    per_dihedral = math.pi * e.aspect * math.sin(sweep_eq) / (12.0 * (e.aspect + 4.0 * math.cos(sweep_eq)))
    clr_per_twist = chart("7.1.3.2-11_dClr_dtheta")(e.aspect, min(e.taper, 0.4))
    cl_r = cl * w.area / s_ref * clr_per_cl + per_dihedral * g.dihedral + clr_per_twist * g.twist_deg
    parts.update({"Clr/CL_wing": clr_per_cl, "dClr/dihedral_wing": per_dihedral, "dClr/twist_wing": clr_per_twist})
    side = w.area * w.span / (s_ref * b_ref)
    return Rotary(tuple(float(x) for x in clp_own * own), tuple(float(x) for x in cyp_own * side),
                  tuple(float(x) for x in cnp_own * own), tuple(float(x) for x in cn_r),
                  tuple(float(x) for x in cl_r), parts)


@dataclass(frozen=True)
class FinArm:
    """A vertical panel's side-force slope (C_Yβ)_V [1/rad] referred to S, its arm l aft of and height z above the
    moment centre [m] in the body axes."""

    cy_beta: float
    arm: float
    height: float
    ventral: bool = False  # a ventral fin ($VFPLNF), whose terms SUBWBT and CLRDER code their own way


def fin_rotary(fins: tuple[FinArm, ...], alpha: tuple[float, ...], b_ref: float) -> dict[str, np.ndarray]:
    """The vertical panels' C_Yp, C_np, C_lp, C_nr, C_lr at each α [1/rad per pb/2V or rb/2V], with z_s = z cos α −
    l sin α, l_s = l cos α + z sin α (SUBWBT lines 29960-29966; CLRDER lines 4442-4462): C_Yp = 2 (z_s − z)/b C_Yβ
    (7.4.2.2), C_np = −2 l_s (z_s − z)/b² C_Yβ (7.4.2.3), C_lp = 2 z_s (z_s − z)/b² C_Yβ (7.4.2.1), C_nr =
    2 l_s²/b² C_Yβ (7.4.3.3), C_lr = −2 l_s z_s/b² C_Yβ (7.4.3.2). A ventral fin's as the program codes them (SUBWBT
    lines 29969-29973, CLRDER lines 4452-4453): C_Yp = (2 z_s − z)/b C_Yβ,F, and C_lp and C_nr with the vertical
    tail's C_Yβ,V in place of its own (its C_np and C_lr with its own)."""
    a = np.array(alpha)
    out = {k: np.zeros(a.shape) for k in ("CY_p", "Cn_p", "Cl_p", "Cn_r", "Cl_r")}
    main = next((f.cy_beta for f in fins if not f.ventral), 0.0)
    for f in fins:
        z_s = f.height * np.cos(a) - f.arm * np.sin(a)
        l_s = f.arm * np.cos(a) + f.height * np.sin(a)
        other = main if f.ventral else f.cy_beta  # the side-force slope the program's C_lp and C_nr take
        out["CY_p"] += ((2.0 * z_s - f.height) if f.ventral else 2.0 * (z_s - f.height)) / b_ref * f.cy_beta
        out["Cn_p"] += -2.0 * l_s * (z_s - f.height) / b_ref ** 2 * f.cy_beta
        out["Cl_p"] += 2.0 * z_s * (z_s - f.height) / b_ref ** 2 * other
        out["Cn_r"] += 2.0 * l_s ** 2 / b_ref ** 2 * other
        out["Cl_r"] += -2.0 * l_s * z_s / b_ref ** 2 * f.cy_beta
    return out


ROTARY_NOTES = (
    "Cl_p, CY_p, Cn_p, Cn_r, Cl_r: Digital DATCOM's equations (SUBRYW, CLRDER, SUBWBT) on its charts 7.1.2.1-9A/B/C, "
    "7.1.2.2-20A-D, 7.1.2.2-24, 7.1.2.3-12, 7.1.3.2-10/-11, 7.1.3.3-6/-7, along the wing's own C_L and C_D; the "
    "wing's C_L linear "
    "in alpha from its zero lift (4.1.3.2's slope) and its C_D the wing's C_D0 (4.1.5.1 with R_LS, as DATCOM's "
    "CDRAG, as the configuration's C_D does) and its drag due to lift, so that the "
    "lift-slope ratio of C_lp is 1 and K of C_Yp/C_np follows the induced-drag factor; slopes along alpha by "
    "second-order differences",
    "Cl_r: the wing's dihedral and twist terms are added on S as DATCOM adds them (not scaled by the wing's area and "
    "span); the vertical panels' rotary terms (7.4.2.1-7.4.2.3, 7.4.3.2, 7.4.3.3) from their side-force slope at "
    "their arm and height in the stability axes; the horizontal tail's C_lp (7.4.2.1) along its own lift as SUBHYW "
    "takes it, with its -C_D0/8 where its C_D0 is estimated; the body's own rotary terms and the horizontal tail's "
    "C_Yp, C_np (zero in DATCOM) are not included",
)
