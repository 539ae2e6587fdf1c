"""A lifting surface's drag due to lift, subsonic (docs/estimation.md, "Drag and zero lift"): DATCOM 4.1.5.2 as
Digital DATCOM's CDRAG computes it, for a straight-tapered surface with the leading-edge suction of figure
4.1.5.2-53 and a linear twist's terms of figures 4.1.5.2-42 and -48, for a cranked one by its own branch, and a
double delta's 0.95 C_L tan α; the surface's leading-edge radius read from its section. Coefficients referred to
the estimate's S; lengths [m], angles [rad]. The zero-lift drag is ``drag``'s."""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from app.aerodynamics import methods as m
from app.aerodynamics.charts import CHARTS, CLAMP, QUADRATIC, chart
from app.aerodynamics.planform import Panel
from app.aerodynamics.reader import NamelistReader
from app.aerodynamics.section_shapes import section_shape
from app.aerodynamics.vortex import induced_drag_factor
from app.aerodynamics.wing_lift import local_slope

# The wing's drag due to lift, DATCOM 4.1.5.2 as Digital DATCOM computes it for a straight-tapered wing (routine
# CDRAG, datcom.f lines 3503-3547): C_D,L = C_L²/(π A e) on the wing's own area, with
# e = 1.1 (C_Lα/A)/(R C_Lα/A + (1 − R) π), C_Lα [1/rad] its linear lift slope and R the leading-edge suction
# parameter of figure 4.1.5.2-53 against the leading-edge Reynolds number R_v and A λ/cos Λ_LE; a linearly twisted
# wing's adds C_L θ c_lα v + (θ c_lα)² w (figures 4.1.5.2-42 and -48, lines 3528-3545: ``twist_factors``).
SUCTION_REYNOLDS_SPLIT = 1.3e5  # R_v up to which figure 53-A's polynomials apply (CDRAG line 3514)


def suction_parameter(rv: float, z: float) -> float:
    """R of figure 4.1.5.2-53: for R_v ≤ 1.3·10⁵ the fifth-degree polynomial in log₁₀ R_v of the curves of A λ/cos Λ_LE
    (``4.1.5.2-53A_poly.csv``, routine FIG53A lines 9467-9502: linear between the curves, the last curve beyond it, at
    least 0), above it the table against A λ/cos Λ_LE (``4.1.5.2-53B_R_suction.csv``, held at its ends)."""
    if rv <= 0.0:
        return 0.0
    if rv > SUCTION_REYNOLDS_SPLIT:
        return chart("4.1.5.2-53B_R_suction")(z)
    lines = [ln for ln in (CHARTS / "4.1.5.2-53A_poly.csv").read_text().splitlines()
             if ln and not ln.startswith("#")][1:]
    curves = [[float(v) for v in ln.split(",")] for ln in lines]
    x = math.log10(rv)

    def poly(c: list[float]) -> float:
        return c[1] * x ** 5 + c[2] * x ** 4 + c[3] * x ** 3 + c[4] * x ** 2 + c[5] * x

    for lo, hi in itertools.pairwise(curves):
        if lo[0] <= z < hi[0]:
            r = poly(lo) + (z - lo[0]) / (hi[0] - lo[0]) * (poly(hi) - poly(lo))
            return max(r, 0.0)
    return max(poly(curves[-1] if z >= curves[-1][0] else curves[0]), 0.0)


def span_efficiency(lift_slope: float, aspect: float, suction: float) -> float:
    """e = 1.1 (C_Lα/A)/(R C_Lα/A + (1 − R) π) of DATCOM 4.1.5.2, C_Lα [1/rad] on the wing's own area."""
    ratio = lift_slope / aspect
    return 1.1 * ratio / (suction * ratio + (1.0 - suction) * math.pi)


def wing_suction(panel: Panel, mach: float, reynolds_per_m: float, le_radius: float) -> float:
    """R of ``suction_parameter`` for ``panel`` at ``mach``: R_v = Re_LER cot Λ_LE √(1 − M² cos² Λ_LE), Re_LER the
    Reynolds number on the leading-edge radius (``le_radius`` [c] times the MAC), with A λ/cos Λ_LE (CDRAG lines
    3503-3507)."""
    tan_le = panel.tan_sweep(0.0)
    cos_le = 1.0 / math.sqrt(1.0 + tan_le * tan_le)
    re_ler = reynolds_per_m * le_radius * panel.mac
    rv = math.inf if abs(tan_le) < 1e-12 else re_ler / abs(tan_le) * math.sqrt(1.0 - (mach * cos_le) ** 2)
    return suction_parameter(rv, panel.aspect * panel.taper / cos_le)


TWIST_SECTION_SLOPE = 2.0 * math.pi  # c_lα [1/rad] in the twist terms' θ c_lα: CDRAG's 2π θ (line 3539)
TWIST_BELOW, TWIST_ABOVE = (CLAMP, QUADRATIC, CLAMP), (QUADRATIC, QUADRATIC, CLAMP)  # TLIN3X flags 0,2,0 / 2,2,0


def twist_factors(panel: Panel, mach: float) -> tuple[float, float]:
    """v and w of DATCOM 4.1.5.2's drag due to lift of a linearly twisted wing, C_D,L = C_L²/(π A e) + C_L θ c_lα v +
    (θ c_lα)² w on its own area, as Digital DATCOM's CDRAG reads them (datcom.f lines 3528-3541) for ``panel`` at
    ``mach``: v of figure 4.1.5.2-42 (``4.1.5.2-42_twist_v.csv``, D(33)) and β w of figure 4.1.5.2-48
    (``4.1.5.2-48_twist_beta_w.csv``, D(32)), w = (β w)/β, each against atan(tan Λ_c/4 / β) [deg], β A and λ (the
    sweep argument read along the parabola through its last three points past one end, held past the other; β A
    along the parabola past both; λ held). [1], [1]."""
    beta = m.prandtl_glauert_beta(mach)
    x = (math.degrees(math.atan(panel.tan_sweep(0.25) / beta)), beta * panel.aspect, panel.taper)
    v = chart("4.1.5.2-42_twist_v")(*x, below=TWIST_BELOW, above=TWIST_ABOVE)
    beta_w = chart("4.1.5.2-48_twist_beta_w")(*x, below=TWIST_BELOW, above=TWIST_ABOVE)
    return v, beta_w / beta


def twist_drag(lift: Sequence[float] | np.ndarray, twist: float, v: float, w: float) -> np.ndarray:
    """The twist terms of 4.1.5.2's drag due to lift, C_L θ c_lα v + (θ c_lα)² w at each C_L on the wing's own area,
    on that area: θ [rad] the linear twist of the tip to the root (negative for washout), c_lα = 2π [1/rad] as CDRAG
    takes it (line 3539), v and w of ``twist_factors``; nil where θ = 0."""
    t = twist * TWIST_SECTION_SLOPE
    out: np.ndarray = np.asarray(lift, dtype=float) * t * v + t * t * w
    return out


def drag_due_to_lift(lift: Sequence[float] | np.ndarray, aspect: float, efficiency: float) -> np.ndarray:
    """C_D − C_D0 = C_L²/(π A e) at each C_L (on the wing's own area)."""
    out: np.ndarray = np.asarray(lift, dtype=float) ** 2 / (math.pi * aspect * efficiency)
    return out


@dataclass(frozen=True)
class SuctionSlopes:
    """The slopes 7.1.2.1/7.1.2.3's leading-edge-suction factor K is built from, at each α, per radian: of
    C_L tan(α − α0), of C_D − C_D0 and of C_L²/(π A), and K = (dC_Lt − dC_Dl)/(dC_Lt − dC_Li) itself, 1 where
    C_L = 0 (routine SUBRYW, datcom.f lines 29852-29875)."""

    lift_tangent: np.ndarray
    drag_due_to_lift: np.ndarray
    ideal_drag: np.ndarray
    k: np.ndarray


def suction_slopes(alphas: Sequence[float] | np.ndarray, lift: Sequence[float] | np.ndarray,
                   drag: Sequence[float] | np.ndarray, zero_lift_drag: float, alpha_zero: float,
                   aspect: float) -> SuctionSlopes:
    """The wing's ``SuctionSlopes`` along its α schedule [rad] from its C_L and C_D there (on its own area), C_D0 its
    drag at zero lift, α0 [rad] its zero-lift angle and A its theoretical aspect ratio; the slopes are the
    three-point derivatives on the schedule (``wing_lift.local_slope``)."""
    a = np.asarray(alphas, dtype=float)
    cl, cd = np.asarray(lift, dtype=float), np.asarray(drag, dtype=float)
    d_t = local_slope(a, cl * np.tan(a - alpha_zero))
    d_l = local_slope(a, cd - zero_lift_drag)
    d_i = local_slope(a, cl ** 2 / (math.pi * aspect))
    with np.errstate(divide="ignore", invalid="ignore"):
        k = np.where(np.abs(cl) < 1e-12, 1.0, (d_t - d_l) / (d_t - d_i))
    return SuctionSlopes(d_t, d_l, d_i, k)


def double_delta_drag(lift: np.ndarray, alphas: np.ndarray) -> np.ndarray:
    """The drag due to lift of a double-delta wing (TYPE=2) as Digital DATCOM takes 4.1.5.2 for one (CDRAG, datcom.f
    lines 3674-3684, its factor D(3) = 1 at line 3453): ΔC_D = 0.95 C_L tan α, C_L at each α [rad] of the wing's
    chord plane (α plus the incidence), on the area ``lift`` is referred to."""
    out: np.ndarray = 0.95 * np.asarray(lift, dtype=float) * np.tan(np.asarray(alphas, dtype=float))
    return out


def cranked_suction(panel: Panel, mach: float, reynolds_per_m: float, radii: tuple[float, float]) -> float:
    """R' of a cranked wing (TYPE=3), DATCOM 4.1.5.2 as CDRAG takes it (datcom.f lines 3614-3650): each panel's
    leading-edge suction parameter of figure 4.1.5.2-53 (``suction_parameter``) at its own R_v = Re_LER cot Λ_LE
    √(1 − M² cos² Λ_LE), Re_LER on its leading-edge radius ``radii`` [c] (inboard, outboard) times its own MAC, the
    inboard panel's at A λ/cos Λ_LE = 0 and the outboard's at its own, weighted by the panels' shares of the
    semispan: R' = R_i b_i/b + R_o (1 − b_i/b)."""
    c = panel.crank
    if c is None or not 0.0 < c.y < panel.semispan:
        raise ValueError("a cranked planform needs its two panels")
    spans = (c.y, panel.semispan - c.y)
    chords = ((panel.root_chord, c.chord), (c.chord, c.chord_tip))
    out = []
    for k, (tan_le, (c0, c1), radius) in enumerate(zip(panel.panel_tan_sweeps(0.0), chords, radii, strict=True)):
        cos_le = 1.0 / math.sqrt(1.0 + tan_le * tan_le)
        mac = 2.0 / 3.0 * (c0 * c0 + c0 * c1 + c1 * c1) / (c0 + c1)
        re_ler = reynolds_per_m * radius * mac
        rv = math.inf if abs(tan_le) < 1e-12 else re_ler / abs(tan_le) * math.sqrt(1.0 - (mach * cos_le) ** 2)
        z = 0.0 if k == 0 else 4.0 * spans[1] / (c0 + c1) * (c1 / c0) / cos_le
        out.append(suction_parameter(rv, z))
    share = spans[0] / panel.semispan
    return out[0] * share + out[1] * (1.0 - share)


def cranked_span_efficiency(lift_slope: float, aspect: float, suction: float) -> float:
    """e = (C_Lα/A)/(R' C_Lα/A + (1 − R') π) of a cranked wing (CDRAG line 3654: without the straight-tapered
    wing's factor 1.1), C_Lα [1/rad] on the wing's own area."""
    ratio = lift_slope / aspect
    return ratio / (suction * ratio + (1.0 - suction) * math.pi)


def cranked_drag_increment(lift: Sequence[float] | np.ndarray, aspect: float) -> np.ndarray:
    """ΔC_D,L of figure 4.1.5.2-54, a cranked wing's drag due to lift beyond C_L²/(π A e), at each C_L (on the
    wing's own area) and its aspect ratio A, on that area (CDRAG lines 3652-3662; the chart held at its ends)."""
    f = chart("4.1.5.2-54_cranked_dCDL")
    out: np.ndarray = np.array([f(abs(x) / aspect, aspect) for x in np.asarray(lift, dtype=float)])
    return out


def leading_edge_radius(rd: NamelistReader, schr: str, surface: str, naca: Mapping[str, str]) -> float | None:
    """The section's leading-edge radius [c]: ``schr`` LERI, else the NACA card's section, else None."""
    leri = rd.raw(schr, "LERI")
    shape = section_shape(naca[surface]) if surface in naca else None
    return leri if isinstance(leri, float) else (shape.le_radius if shape is not None else None)


class LiftDrag(NamedTuple):
    """A lifting surface's drag due to lift as Digital DATCOM's CDRAG takes it (4.1.5.2): C_D,L = ``factor`` C_Le² +
    ``linear`` C_Le + ``constant`` (the last two a twisted surface's terms, ``twist_factors``; nil without twist), C_Le
    its exposed panels' lift on S_ref, C_D,L on S_ref; and the leading-edge suction parameter R and span efficiency e
    (None where the vortex lattice's induced drag stands for it)."""

    factor: float
    suction: float | None
    efficiency: float | None
    linear: float = 0.0
    constant: float = 0.0

    def at(self, lift: Sequence[float] | np.ndarray) -> np.ndarray:
        """C_D,L [on S_ref] at each C_Le [on S_ref]."""
        cl = np.asarray(lift, dtype=float)
        out: np.ndarray = self.factor * cl ** 2 + self.linear * cl + self.constant
        return out

    def slope(self, lift: Sequence[float] | np.ndarray, lift_slope: Sequence[float] | np.ndarray) -> np.ndarray:
        """dC_D,L/dα at each C_Le and its slope dC_Le/dα [1/rad]."""
        out: np.ndarray = (2.0 * self.factor * np.asarray(lift, dtype=float) + self.linear) * np.asarray(lift_slope)
        return out


def lift_drag(panel: Panel, section_slope: float, mach: float, per_metre: float | None, radius: float | None,
              k_body: float, s_ref: float, twist: float = 0.0) -> LiftDrag:
    """``LiftDrag`` of ``panel`` on a body (K_W(B) ``k_body``, 1 without one): C_D,L = (K C_Le)²/(π A_e e) S/S_e on the
    exposed panels (A_e, S_e), e = 1.1 (C_Lα/A)/(R C_Lα/A + (1 − R) π) with C_Lα = K times the exposed panels' own
    4.1.3.2 slope and R of figure 4.1.5.2-53 from the leading-edge radius ``radius`` [c] (``wing_drag.span_efficiency``,
    ``wing_drag.wing_suction``): Digital DATCOM scales the surface's lift and its slope by K_W(B) when a body is present
    (CDRAG, datcom.f lines 3461-3472, 3521-3547). Without a radius or a Reynolds number, the vortex lattice's
    C_Di/C_L² of the theoretical panel (``vortex.induced_drag_factor``) in place of 1/(π A_e e) S/S_e. A linear twist
    ``twist`` θ [rad] adds 4.1.5.2's terms (``twist_factors``, ``twist_drag``) of the exposed panels, on S_ref: K C_Le θ
    c_lα v + (θ c_lα)² w S_e/S, the lift times K as in the first term (CDRAG lines 3538-3545)."""
    e = panel.exposed()
    linear = constant = 0.0
    if twist != 0.0:
        v, w = twist_factors(e, mach)
        t = twist * TWIST_SECTION_SLOPE
        linear, constant = k_body * t * v, t * t * w * e.area / s_ref
    if radius is None or per_metre is None:
        return LiftDrag(k_body ** 2 * float(induced_drag_factor(panel, mach)) * s_ref / panel.area, None, None,
                        linear, constant)
    suction = wing_suction(e, mach, per_metre, radius)
    efficiency = span_efficiency(k_body * m.lift_curve_slope(e.aspect, mach, section_slope, e.tan_sweep(0.5)),
                                 e.aspect, suction)
    return LiftDrag(k_body ** 2 * s_ref / (math.pi * e.aspect * efficiency * e.area), suction, efficiency, linear,
                    constant)


TWIST_DRAG_NOTE = ("; with its linear twist's terms C_L θ c_lα v + (θ c_lα)² w (θ = {:g}°, c_lα = 2π, v and w of figures "
                   "4.1.5.2-42 and -48 on the exposed panels, as CDRAG takes them)")


def surface_twist(rd: NamelistReader, planform: str, panel: Panel) -> float:
    """The linear twist θ [rad] (``planform`` TWISTA, tip to root, negative for washout) that 4.1.5.2's twist terms
    take: a straight-tapered surface's (TYPE 1), as CDRAG adds them only there (datcom.f lines 3528-3545); 0 for a
    cranked or double-delta one, whose drag due to lift the program takes without them."""
    if panel.planform_type != 1:
        return 0.0
    return math.radians(rd.number(planform, "TWISTA", 0.0, why="no twist"))
