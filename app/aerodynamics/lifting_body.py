"""A low-aspect-ratio wing or wing-body combination given by its overall geometry ($LARWB: a lifting body),
subsonic, by DATCOM's correlations for such configurations as Digital DATCOM's routine LOARWB evaluates them
(datcom.f lines 18215-18706; docs/estimation.md, "Low-aspect-ratio wing-bodies"): the normal force of 4.8.1.2, the
axial force of 4.8.2.1 and 4.8.2.2, the centre of pressure of 4.8.3.2, and the lateral derivatives of 5.5.1.1,
5.5.1.2, 5.5.2.1, 5.5.2.2 and 5.5.3.1. Only the sharp leading edge (DELTEP) and sharp nose the example problem has
are carried; a round leading edge (R3LEOB) or nose (ROUNDN) is refused (their figures, 4.8.1.2-12B to -14B,
4.8.3.2-7A, 5.5.1.2-8, 5.5.2.1-8B and 5.5.2.2-12A, are not carried).

With α′ = α − α₀, α₀ = atan(z_b/l) the zero-normal-force angle of a cambered body (lines 18518-18522):

    C_N = C_Nα,0 α′ + 8.21 (C_N,20 − 0.349 C_Nα,0)(Z + 2.81 (1 − Z) α′) α′²,
    C_Nα,0 = (πA/2 + 2 S_F/S) 4/(4 + A) × fig. 12A,  C_N,20 = 2.195 (A + 0.61)/(A + 4) × fig. 13A,  Z fig. 14A,

(α′ in radians, figures at the leading edge's angle δ_e; lines 18524-18550), the axial force

    C_A = C_f S_wet/S − C_pb,0 − ΔC_X,c C_N √(|α′|/20°) − C_pb,0 (C_p20/C_p0 − 1)(α′/20°)²,
    C_pb,0 = fig. 4.8.2.1-7 × P_base S_base/(2 √(π S_base) S),  ΔC_X,c = fig. 4.8.2.2-10 × 0.349 (A + 2)/(A + 4),

(C_f turbulent on the length l; lines 18551-18573), the moment about x_m on S and l,
C_m = 0.0003333 α₀[deg] + (x_m/l − x_cp/c_r) C_N with x_cp/c_r = fig. 4.8.3.2-6B(θ) + 0.102 S_F/S (lines
18575-18596), and C_L = C_N cos α − C_A sin α, C_D = C_A cos α + C_N sin α. The lateral derivatives, per degree as
the program codes them (lines 18608-18686):

    C_Yβ = [K_Yβ,0 + (ΔK_Yβ/C_N²)₂₀ C_N²]/57.3,   C_lβ = (C_N/57.3)[ΔK_l,0 (1 − (α′/20°)²) + K_c ΔK_l,0 (α′/20°)²/
    (1 + 0.152/tan θ)],   C_nβ = [(C_Yβ + 0.006)(x_m − x_p) − 0.006 (x_m − x_w)]/(57.3 b),

K_Yβ,0 of figure 5.5.1.1-6 at S_BS/S, (ΔK_Yβ/C_N²)₂₀ of 5.5.1.2-9, ΔK_l,0 of 5.5.2.1-8A at θ, K_c the sum of
5.5.2.2-12B and -13, x_p the side force's centre (5.5.3.1-6 times the side area's centroid), x_w the wing's
centroid (XCENW), b the base span (BB). The program interpolates its tables of α′ at the schedule's α where
α₀ ≠ 0, which drops the shift; the estimate takes each at α′ = α − α₀, as the method has it, and notes it.

Pure Python and numpy: frozen dataclasses in and out. Lengths [m], areas [m²], angles [rad] unless named.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from app.aerodynamics.buildup import Reference, assemble
from app.aerodynamics.charts import CLAMP, LINEAR, QUADRATIC, chart
from app.aerodynamics.drag import reynolds_at, skin_friction
from app.aerodynamics.reader import NamelistReader, Refused
from app.aerodynamics.result import Estimate
from app.aerodynamics.wing_lift import local_slope

DEG = 180.0 / math.pi
LENGTHS = ("L", "HB", "BB", "XCG", "XCENSB", "XCENW", "PERBAS")
AREAS = ("SREF", "SFRONT", "SWET", "SBASE", "SBS", "SBSLB")
NUMBERS = ("AR", "DELTEP", "THETAD")


@dataclass(frozen=True)
class LiftingBody:
    """$LARWB's geometry in SI: length l, base height and span, moment centre, the side area's and the wing's
    centroids, the base perimeter [m]; reference, frontal, wetted, base, side and forward side areas [m²]; aspect
    ratio, leading-edge angle δ_e and nose half-angle θ [deg]; z_b [m], the camber's offset; whether the base is
    aft of non-lifting surfaces (BLF)."""

    length: float
    base_height: float
    base_span: float
    x_m: float
    x_side: float
    x_wing: float
    base_perimeter: float
    s_ref: float
    s_front: float
    s_wet: float
    s_base: float
    s_side: float
    s_side_front: float
    aspect: float
    delta_e: float
    theta: float
    z_b: float
    base_aft_of_nonlifting: bool


def read_lifting_body(rd: NamelistReader) -> LiftingBody:
    """The $LARWB namelist, refused naming what is missing or what is not carried (a round leading edge or nose)."""
    if rd.raw("LARWB", "R3LEOB") is not None or rd.raw("LARWB", "DELTAL") is not None:
        raise Refused("LARWB", "R3LEOB", "a round leading edge: figures 4.8.1.2-12B, -13B, -14B, 5.5.1.2-8 and "
                      "5.5.2.2-12A are not carried (a sharp one, DELTEP, is)")
    if rd.raw("LARWB", "ROUNDN") is True:
        raise Refused("LARWB", "ROUNDN", "a round nose: figures 4.8.3.2-7A and 5.5.2.1-8B are not carried")
    got: dict[str, float] = {}
    for name in (*LENGTHS, *AREAS, *NUMBERS):
        if not isinstance(rd.raw("LARWB", name), float):
            raise Refused("LARWB", name, "required by the low-aspect-ratio wing-body methods (4.8, 5.5)")
        got[name] = rd.number("LARWB", name, length=name in LENGTHS) * (rd.scale ** 2 if name in AREAS else 1.0)
    return LiftingBody(got["L"], got["HB"], got["BB"], got["XCG"], got["XCENSB"], got["XCENW"], got["PERBAS"],
                       got["SREF"], got["SFRONT"], got["SWET"], got["SBASE"], got["SBS"], got["SBSLB"], got["AR"],
                       got["DELTEP"], got["THETAD"], rd.number("LARWB", "ZB", 0.0, length=True, why="DATCOM's default"),
                       rd.raw("LARWB", "BLF") is True)


def zero_normal_force_angle(lb: LiftingBody) -> float:
    """α₀ = atan(z_b/l) [rad]."""
    return math.atan(lb.z_b / lb.length)


def normal_force(lb: LiftingBody, alpha_p: np.ndarray) -> np.ndarray:
    """C_N at α′ [rad] (4.8.1.2, the module)."""
    cna0 = (math.pi * lb.aspect / 2.0 + 2.0 * lb.s_front / lb.s_ref) * 4.0 / (4.0 + lb.aspect) \
        * chart("4.8.1.2-12A_CNa0_sharp")(lb.delta_e, above=(QUADRATIC,))
    cn20 = 2.195 * (lb.aspect + 0.61) / (lb.aspect + 4.0) * chart("4.8.1.2-13A_CNa20_sharp")(lb.delta_e,
                                                                                            above=(QUADRATIC,))
    z = chart("4.8.1.2-14A_Z_sharp")(lb.delta_e, above=(QUADRATIC,))
    out: np.ndarray = cna0 * alpha_p + 8.21 * (cn20 - 0.349 * cna0) * (z + 2.81 * (1.0 - z) * alpha_p) * alpha_p ** 2
    return out


def axial_force(lb: LiftingBody, mach: float, reynolds_per_m: float, alpha_p: np.ndarray,
                cn: np.ndarray) -> np.ndarray:
    """C_A at α′ [rad] with the normal force ``cn`` there (4.8.2.1, 4.8.2.2, the module)."""
    shape = 2.0 * lb.s_base / (math.pi * lb.length * (lb.base_height + lb.base_span))
    cpb0 = chart("4.8.2.1-7_base_pressure")(shape, above=(QUADRATIC,)) * lb.base_perimeter * lb.s_base \
        / (2.0 * math.sqrt(math.pi * lb.s_base) * lb.s_ref)
    cx0 = -skin_friction(reynolds_per_m * lb.length, mach) * lb.s_wet / lb.s_ref + cpb0
    front = lb.s_front / lb.s_ref
    dcx = chart("4.8.2.2-10_dCX_ratio")(0.0, front, below=(CLAMP, CLAMP), above=(QUADRATIC, QUADRATIC)) \
        * 0.349 * (lb.aspect + 2.0) / (lb.aspect + 4.0)  # a sharp leading edge: 2 r_LE A/(b S_F/S) = 0
    ratio = chart("4.8.2.2-11B_cp20_ratio" if lb.base_aft_of_nonlifting else "4.8.2.2-11A_cp20_ratio")(
        lb.base_span ** 2 / (lb.base_height * math.sqrt(lb.s_base)), below=(QUADRATIC,), above=(QUADRATIC,))
    a20 = np.degrees(alpha_p) / 20.0
    out: np.ndarray = -(cx0 + dcx * cn * np.sqrt(np.abs(a20)) + cpb0 * (ratio - 1.0) * a20 ** 2)
    return out


def pressure_centre(lb: LiftingBody) -> float:
    """x_cp/c_r of the normal force (4.8.3.2: figure 6B at θ and 0.102 S_F/S; a sharp nose)."""
    return chart("4.8.3.2-6B_xcp")(lb.theta, above=(QUADRATIC,)) + 0.1020 * lb.s_front / lb.s_ref


def longitudinal(lb: LiftingBody, mach: float, reynolds_per_m: float,
                 alphas: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(C_N, C_L, C_D, C_m) at each α [rad] (the module), C_m about x_m on S and l."""
    alpha0 = zero_normal_force_angle(lb)
    alpha_p = alphas - alpha0
    cn = normal_force(lb, alpha_p)
    ca = axial_force(lb, mach, reynolds_per_m, alpha_p, cn)
    cm = 0.0003333 * math.degrees(alpha0) + (lb.x_m / lb.length - pressure_centre(lb)) * cn
    return cn, cn * np.cos(alphas) - ca * np.sin(alphas), ca * np.cos(alphas) + cn * np.sin(alphas), cm


def lateral_derivatives(lb: LiftingBody, alphas: np.ndarray, cn: np.ndarray) -> tuple[np.ndarray, ...]:
    """(C_Yβ, C_nβ, C_lβ) [1/rad] at each α [rad] with the normal force ``cn`` there (5.5, the module)."""
    side = lb.s_side / lb.s_ref
    ky0 = chart("5.5.1.1-6_KYb0")(side, above=(QUADRATIC,))
    dky = chart("5.5.1.2-9_dKYb_sharp")(lb.delta_e, side, above=(LINEAR, LINEAR))
    x_p = chart("5.5.3.1-6_xcp_side")(lb.s_side_front / lb.s_side) * lb.x_side
    dkl = chart("5.5.2.1-8A_dClb_nose")(lb.theta, below=(QUADRATIC,), above=(QUADRATIC,))
    k_c = chart("5.5.2.2-12B_KClb_sharp")(lb.delta_e, above=(QUADRATIC,)) + chart("5.5.2.2-13_dKClb")(side)
    a20 = (np.degrees(alphas - zero_normal_force_angle(lb)) / 20.0) ** 2
    cy_deg = (ky0 + dky * cn ** 2) / DEG
    cn_deg = ((cy_deg + 0.006) * (lb.x_m - x_p) - 0.006 * (lb.x_m - lb.x_wing)) / (DEG * lb.base_span)
    cl_deg = cn / DEG * (dkl * (1.0 - a20) + k_c * dkl / (1.0 + 0.152 / math.tan(math.radians(lb.theta))) * a20)
    return cy_deg * DEG, cn_deg * DEG, cl_deg * DEG


def estimate_lifting_body(rd: NamelistReader, machs: tuple[float, ...], linear: tuple[float, ...],
                          schedule: tuple[float, ...], reynolds_per_m: tuple[float, ...] | None) -> Estimate:
    """The estimate of a case whose deck has a $LARWB (and no other component): at ``machs`` and the angles of
    attack ``linear`` [deg], C_Lα and C_mα the local slopes of C_L and C_m along the whole ``schedule`` [deg] (as
    M14O16 takes them, lines 19391-19399), referred to $LARWB's SREF, its length l (longitudinal) and base span BB
    (lateral), about its XCG."""
    others = [n for n in ("WGPLNF", "BODY", "HTPLNF", "VTPLNF", "VFPLNF") if rd.has(n)]
    if others:
        raise Refused(others[0], None, "with $LARWB: a low-aspect-ratio wing-body with other components is not "
                      "implemented")
    lb = read_lifting_body(rd)
    sched = np.radians(sorted(set(schedule) | set(linear)))
    at = [int(np.argmin(np.abs(sched - math.radians(a)))) for a in linear]
    names = ("CL_alpha", "Cm_alpha", "CY_beta", "Cn_beta", "Cl_beta", "CL", "Cm", "CD")
    by_alpha: dict[str, list[tuple[float, ...]]] = {k: [] for k in names}
    for i, mach in enumerate(machs):
        re = reynolds_at(rd, mach, reynolds_per_m[i] if reynolds_per_m else None)
        if re is None:
            raise Refused("FLTCON", "RNNUB", "the low-aspect-ratio wing-body's axial force (4.8.2.1), and so its "
                          "lift, needs the Reynolds number (RNNUB, or an altitude)")
        cn, cl, cd, cm = longitudinal(lb, mach, re, sched)
        cy, cnb, clb = lateral_derivatives(lb, sched, cn)
        for k, v in zip(names, (local_slope(sched, cl), local_slope(sched, cm), cy, cnb, clb, cl, cm, cd),
                        strict=True):
            by_alpha[k].append(tuple(float(v[j]) for j in at))
    sections = {"CL_alpha": ("4.8.1.2", "4.8.2.1", "4.8.2.2"), "Cm_alpha": ("4.8.1.2", "4.8.3.2"),
                "CY_beta": ("5.5.1.1", "5.5.1.2"), "Cn_beta": ("5.5.1.1", "5.5.1.2", "5.5.3.1"),
                "Cl_beta": ("5.5.2.1", "5.5.2.2"), "CL": ("4.8.1.2", "4.8.2.1", "4.8.2.2"),
                "Cm": ("4.8.1.2", "4.8.3.2"), "CD": ("4.8.1.2", "4.8.2.1", "4.8.2.2")}
    rd.notes.append("low-aspect-ratio wing-body ($LARWB): DATCOM 4.8.1.2, 4.8.2.1-4.8.2.2 and 4.8.3.2's correlations "
                    "for the normal force, axial force and centre of pressure, and 5.5's for C_Ybeta, C_nbeta, C_lbeta, "
                    "as Digital DATCOM's LOARWB codes them (app/aerodynamics/lifting_body.py; a sharp leading edge "
                    "and nose); referred to its SREF, length L and base span BB, about its XCG; skin friction "
                    "turbulent on L without a roughness cut-off; CL_alpha and Cm_alpha the local slopes along the "
                    "whole α schedule")
    if lb.z_b != 0.0:
        rd.notes.append("$LARWB ZB: each coefficient taken at α - α0 as 4.8.1.2 has it (Digital DATCOM interpolates "
                        "its tables of α - α0 at α, which drops the shift)")
    ref = Reference(lb.s_ref, lb.length, lb.base_span, lb.x_m, 0.0)
    return assemble(rd, "LOW ASPECT RATIO WING-BODY", machs, linear, {}, by_alpha, sections, {}, ref)
