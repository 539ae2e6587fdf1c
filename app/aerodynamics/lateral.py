"""The static lateral-directional derivatives C_Yβ, C_nβ, C_lβ of a configuration, subsonic, in the linear
range (docs/estimation.md, "The lateral derivatives"), built up as the USAF DATCOM's Section 5 does: the wing
(5.1.1.1, 5.1.2.1, 5.1.3.1), the body and the wing-body (5.2.1.1, 5.2.2.1, 5.2.3.1), the vertical tail in the
sidewash of the wing and body (5.3.1.1, 5.4.1.1), its moments (5.4.2.1, 5.4.3.1), and the horizontal tail as a
wing (5.1.2.1); the vertical panels' side-force slopes, arms and heights for the rotary derivatives (the estimates
take all of those, the wing's and the panels', from ``app.aerodynamics.rotary``). Derivatives per radian (of β),
in the stability axes at each α, referred to S, b of the estimate.

The static derivatives follow Digital DATCOM's own sum (routine SUBLAT): the charts of 5.1.2.1, 5.2.2.1, 5.2.3.1,
5.3.1.1 and 5.4.1.1 (``app.aerodynamics.lateral_static``), the wing-body's C_Yβ and C_nβ without the wing's C_L²
terms (as the program's 5.2.1.1 and 5.2.3.1 sums have them not), the fin's C_nβ with its body-axis arm at every α
and its C_lβ with z_v cos α − l_v sin α.

Approximations, each also in an estimate's notes when used:
- the body's side force is its slender-body normal force turned through 90° (4.2.1.1 with its viscous cut-off at
  x₀; a body alone's follows its lift along α, ``body_tail``), at α = 0; DATCOM takes its body's C_Nα at the first α of the
  schedule; for a body given by ZU and ZL in a wing-body (``planform_body``), 4.2.1.2's potential normal force of
  its planform, the slope Digital DATCOM's asymmetric-body routine gives at every α;
- the horizontal tail's side force and yawing moment with a wing (5.1.1.1 and 5.1.3.1 as a surface alone,
  DATCOM's HT(141), HT(161)) are taken at the case's first α on the tail alone's lift there and at Mach 0, as the
  program takes them; the yawing moment's x̄ from the tail's quarter-MAC, not the program's C_m/C_N of the tail
  (2-6 % further aft on the kept runs); without that lift (``Surface.first``), the side force on 4.1.3.2's straight
  line at the estimate's first α;
- without a Reynolds number the body's yawing moment in a wing-body is the whole body's potential-flow (Munk) moment
  in place of 5.2.3.1's chart (its Reynolds factor K_Rl needs one);
- a cranked wing's (TYPE 3) C_lβ by 5.1.2.1's charts of its two panels as SUBLAT takes them, with no dihedral or
  twist term (the program has none for it); on a body 5.2.2.1's increments as for a straight wing (the program
  refers the dihedral's to S, not to the wing's area);
- a panel hanging down (a ventral fin, a vertical tail with VERTUP=.FALSE.) has its height at Digital DATCOM's
  −(ZV + ȳ) (its SUBLAT passes), not the deck's ZV − ȳ;
  its sidewash takes the horizontal tail's height without its incidence;
- the horizontal tail's C_lβ (a canard's main wing's too) takes the tail alone's lift, its exposed panels' in the
  free stream (``Surface.cl``, the estimate's), as DATCOM's HT(21...); of a tail of low aspect ratio for 4.1.3.4
  linear (DATCOM's low-aspect-ratio lift along α is not written);
- each surface lifts from zero at α = 0 unless its zero-lift angle is given (``alpha_zero``): camber's lift at
  α = 0 is otherwise not in C_lβ.

Pure Python and numpy: frozen dataclasses in and out. Lengths [m], angles [rad].
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from app.aerodynamics import lateral_static as ls
from app.aerodynamics import methods as m
from app.aerodynamics.body_lift import body_slender as body_slender
from app.aerodynamics.body_lift import potential_end as potential_end
from app.aerodynamics.body_lift import station_slopes as station_slopes  # the body's terms, re-exported
from app.aerodynamics.planform import Body, Panel


@dataclass(frozen=True)
class Surface:
    """A lifting surface for the lateral build-up: its planform, its lift slope [1/rad] referred to the
    estimate's S (with the body's carry-over and, for a tail, the downwash and dynamic-pressure ratio), its
    section slope ratio κ = (c_lα)_M/(2π/β), dihedral [rad], the angle of attack [rad] of its zero lift and its
    linear twist [rad] (TWISTA)."""

    panel: Panel
    lift: float
    kappa: float
    dihedral: float = 0.0
    alpha_zero: float = 0.0
    twist: float = 0.0
    incidence: float = 0.0  # [rad] ($SYNTHS ALIW: the wing's height on the body, 5.2.1.1, 5.2.2.1; ALIH: the tail's ZH, 5.3.1.1)
    cl: tuple[float, ...] | None = None  # the surface's C_L on S at each α, when the estimate has it
    # SSPNDD given: (η, Γ_o), the inboard panel's span over the semispan, (SSPN − SSPNDD)/SSPN, and the outboard
    # panel's dihedral [rad] (``dihedral`` the inboard's), for 5.1.2.1's figure 31
    dihedral_break: tuple[float, float] | None = None
    cp_arm: tuple[float, ...] | None = None  # x̄ of 5.1.3.1 at each α as SUBLAT takes it (C_m/C_N/CBARR), a wing
    # alone's or a horizontal tail's
    cl_mach0: tuple[float, ...] | None = None  # its C_L on S at Mach 0 at each α (5.1.1.1's C_L,0), where known
    # a horizontal tail's (α [rad], C_L on S at the Mach number and at Mach 0) at the case's first α, where its side
    # force and yawing moment are taken (without it: its straight line at the estimate's first α, and no C_nβ)
    first: tuple[float, float, float] | None = None
    alpha_zero_mach0: float | None = None  # [rad] its zero lift at Mach 0 where that is not ``alpha_zero``
    kappa_mach0: float | None = None  # its section's c_lα/2π at Mach 0 where the deck gives that slope (CLAMO)


@dataclass(frozen=True)
class Fin:
    """A vertical tail ($VTPLNF: SSPN its height from the body axis): the planform as DATCOM gives it (one
    panel; ``panel`` holds it with its mirror image), its section lift slope [1/rad] and whether it stands up."""

    panel: Panel
    section_slope: float
    up: bool = True


@dataclass(frozen=True)
class Lateral:
    """C_Yβ, C_nβ, C_lβ [1/rad] at each α of the estimate and the intermediate quantities of the build-up (with
    each panel's C_Yβ, arm and height: CYb_V, l_V, z_V; CYb_VF, l_VF, z_VF, from which
    ``app.aerodynamics.rotary.fin_rotary`` takes the panels' rotary terms)."""

    cy_beta: tuple[float, ...]
    cn_beta: tuple[float, ...]
    cl_beta: tuple[float, ...]
    parts: dict[str, float]
    sections: tuple[str, ...]


@dataclass
class _Sums:
    """The lateral derivatives at each α as the components add to them [1/rad], and what each contributed."""

    alpha: np.ndarray  # [rad]
    s_ref: float  # [m²]
    b_ref: float  # [m]
    cy: np.ndarray = field(init=False)
    cn: np.ndarray = field(init=False)
    cl: np.ndarray = field(init=False)
    wing_cl_own: np.ndarray = field(init=False)  # the wing's own lift coefficient on its area
    parts: dict[str, float] = field(default_factory=dict)
    sections: list[str] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.cy, self.cn, self.cl = (np.zeros(self.alpha.shape) for _ in range(3))
        self.wing_cl_own = np.zeros(self.alpha.shape)

    def on_reference(self, p: Panel) -> float:
        """A moment coefficient on ``p``'s own area and span, to the estimate's S and b."""
        return p.area * p.span / (self.s_ref * self.b_ref)


def _lift_on_reference(surface: Surface, t: _Sums) -> np.ndarray:
    """The surface's C_L on S at each α: the estimate's when given, else its slope from its zero lift."""
    if surface.cl is not None:
        return np.array(surface.cl)
    return surface.lift * (t.alpha - surface.alpha_zero)


def _chart_roll(surface: Surface, mach: float, body: bool, t: _Sums, tag: str) -> np.ndarray:
    """5.1.2.1's C_lβ of a surface by its charts on S and b, as SUBLAT sums them (lines 29004-29016, 29071-29073):
    straight-tapered (TYPE 1, with a break its inboard panel's sweep; lateral_static.wing_roll), C_L [(C_lβ/C_L)_Λ K_MΛ
    K_f + (C_lβ/C_L)_A] (b_w/b) + [Γ (C_lβ/Γ) K_MΓ + θ tan Λ_c/4 ΔC_lβ/(θ tan Λ_c/4)] (S_w b_w)/(S b), with a
    dihedral break (SSPNDD) figure 31's dihedral term in place of Γ (C_lβ/Γ) K_MΓ (lateral_static.partial_dihedral_roll,
    lines 28922-28942); cranked (TYPE 3; lateral_static.cranked_roll), C_L (C_lβ/C_L) (b_w/b) of its two panels'
    charts."""
    p, parts = surface.panel, t.parts
    if p.crank is not None and p.planform_type != 1:
        c = ls.cranked_roll(p, mach, surface.kappa, body)
        parts.update({f"Clb/CL_{tag}": c.on_body if body else c.alone, f"Clb/CL_inboard_{tag}": c.per_lift[0],
                      f"Clb/CL_outboard_{tag}": c.per_lift[1]})
        return _lift_on_reference(surface, t) * (c.on_body if body else c.alone) * p.span / t.b_ref
    r = ls.wing_roll(p, mach, body)
    parts.update({f"Clb/CL_sweep_{tag}": r.per_lift_sweep, f"Clb/CL_aspect_{tag}": r.per_lift_aspect,
                  f"K_M_sweep_{tag}": r.k_m_sweep, f"K_f_{tag}": r.k_f, f"Clb/dihedral_{tag}": r.per_dihedral,
                  f"K_M_dihedral_{tag}": r.k_m_dihedral, f"dClb/twist_{tag}": r.per_twist,
                  f"Clb/CL_{tag}": r.per_lift})
    if surface.dihedral_break is not None:  # figure 31 in place of 29 and 30A (SUBLAT lines 28922-28942)
        eta, outboard = surface.dihedral_break
        dihedral, inner, whole = ls.partial_dihedral_roll(p, mach, surface.kappa, eta, surface.dihedral, outboard)
        parts.update({f"Clb_dihedral_break_{tag}": dihedral, f"eta_dihedral_break_{tag}": eta,
                      f"F31_inboard_{tag}": inner, f"F31_tip_{tag}": whole})
    else:
        dihedral = surface.dihedral * r.per_dihedral * r.k_m_dihedral
    fixed = dihedral + surface.twist * r.tan_quarter * r.per_twist
    return (_lift_on_reference(surface, t) * r.per_lift + fixed * p.area / t.s_ref) * p.span / t.b_ref


def _wing_terms(wing: Surface, mach: float, x_cg: float, body: bool, t: _Sums) -> None:
    """The wing: dihedral's side force (5.1.1.1; on a body, 5.2.1.1's), the rolling moment of sweep, aspect ratio,
    dihedral and twist (5.1.2.1's charts), the yawing moment of the lift's drag (5.1.3.1; not in a wing-body's, as
    DATCOM's 5.2.3.1 sum has it not)."""
    t.sections += ["5.1.1.1", "5.1.2.1", "5.1.3.1"]
    w, parts = wing.panel, t.parts
    wing_scale = t.on_reference(w)
    t.wing_cl_own = _lift_on_reference(wing, t) * t.s_ref / w.area  # along 4.1.3.3 where the estimate has it
    if not body:  # a wing alone's at each α along its lift (with a body, the wing-body's 5.2.1.1)
        zero = wing.cl_mach0 or (None,) * len(t.alpha)
        if wing.cl_mach0 is None and (wing.alpha_zero_mach0 is not None or wing.kappa_mach0 is not None):
            shift = 0.0 if wing.alpha_zero_mach0 is None else wing.alpha_zero - wing.alpha_zero_mach0
            zero = ls.lift_at_mach_zero(w, mach, wing.kappa, wing.kappa_mach0, wing.lift, _lift_on_reference(wing, t),
                                        shift)
        t.cy = t.cy + np.array([ls.surface_side_force(w, wing.dihedral, mach, wing.kappa, float(c), z)
                                for c, z in zip(_lift_on_reference(wing, t), zero, strict=True)])
    t.cl = t.cl + _chart_roll(wing, mach, body, t, "wing")
    x_bar = (x_cg - w.x_quarter_mac()) / w.mac  # the moment centre aft of the wing's aerodynamic centre [c̄]
    parts["Cnb/CL2_wing"] = ls.surface_yaw_per_lift_squared(w, x_bar, mach)
    if not body:
        per_lift2 = np.full(t.alpha.shape, parts["Cnb/CL2_wing"])
        if wing.cp_arm is not None:  # SUBLAT's x̄ at each α, C_m/C_N over CBARR (datcom.f lines 28867-28871)
            per_lift2 = np.array([ls.surface_yaw_per_lift_squared(w, x, mach) for x in wing.cp_arm])
        t.cn = t.cn + t.wing_cl_own ** 2 * per_lift2 * wing_scale
    # the wing's C_lr (7.1.3.2) and C_nr (7.1.3.3): app.aerodynamics.rotary


def _tail_terms(tail: Surface, mach: float, wing: Surface | None, t: _Sums) -> None:
    """The horizontal tail's side force with a wing (5.1.1.1 as a surface alone, at the first α, as DATCOM adds
    HT(141) to the wing-body's) and its rolling moment in sideslip with its lift and dihedral (5.1.2.1's charts, as
    a wing alone)."""
    h = tail.panel
    beta = math.sqrt(max(1.0 - mach * mach, 1e-6))
    alone = ls.lift_slope(h.aspect, beta, tail.kappa, h.tan_sweep(0.5)) * h.area / t.s_ref  # on S, in free stream
    if wing is not None:
        # at the case's first α (SUBLAT's J = 1): the tail alone's lift there at the Mach number and at Mach 0
        # (HT(21), and CLMCH0's B(3), datcom.f lines 4122-4150), else its straight line at the estimate's first α
        first, cl_first, cl_first_mach0 = tail.first or (float(t.alpha[0]), None, None)
        if cl_first is None:
            cl_first = alone * (first - tail.alpha_zero)
        t.parts["CYb_H"] = ls.surface_side_force(h, tail.dihedral, mach, tail.kappa, cl_first, cl_first_mach0)
        t.cy = t.cy + t.parts["CYb_H"]
        if tail.first is not None and tail.cp_arm is not None:
            # its yawing moment as a wing alone's (5.1.3.1) on its lift and x̄ at the first α, as SUBLAT's second
            # pass gives HT(161) and the complete configuration's C_nβ adds it there (the Citation's BWHV(161)):
            # (C_nβ/C_L²) C_L² b_h S/(b S_h,exposed), C_L on S (lines 28861-28862: BDAT = 2 SSPN, A(3) the
            # exposed area, as the program refers it)
            per_lift2 = ls.surface_yaw_per_lift_squared(h, tail.cp_arm[0], mach)
            t.parts["Cnb_H"] = per_lift2 * cl_first ** 2 * h.span * t.s_ref / (t.b_ref * h.exposed().area)
            t.cn = t.cn + t.parts["Cnb_H"]
    # the tail alone's lift (its ``cl``, the estimate's: its exposed panels' in the free stream, along 4.1.3.3), as
    # DATCOM adds HT(181...) (HT(21...) its C_L without the downwash) to the wing-body's, a canard's main wing's too;
    # without it, behind a wing 4.1.3.2's straight line in the free stream, a canard's main wing its own lift
    behind = wing is not None and h.area <= wing.panel.area
    free = tail if tail.cl is not None or not behind else replace(
        tail, cl=tuple(float(x) for x in alone * (t.alpha - tail.alpha_zero)))
    t.cl = t.cl + _chart_roll(free, mach, False, t, "tail")
    t.sections += [] if wing is not None else ["5.1.2.1"]


def _body_terms(body: Body, k2k1: float, wing: Surface | None, with_tail: bool, c_ref: float, x_cg: float,
                reynolds_per_m: float | None, depths: tuple[float, ...], planform: bool, t: _Sums) -> None:
    """The body's side force (its own slender-body one, or with ``planform`` 4.2.1.2's planform one, times 5.2.1.1's
    K_i of the wing's height with a wing, and the wing's dihedral term), its yawing moment (5.2.3.1's chart with a
    wing and the Reynolds number, else Munk's with a surface on it, else its own slender-body one) and the wing's
    height and dihedral increments of C_lβ (5.2.2.1)."""
    t.sections += ["5.2.1.1", "5.2.2.1", "5.2.3.1"] if wing is not None else ["5.2.1.1", "5.2.3.1"]
    parts = t.parts
    cn_alpha_b, cm_alpha_b = body_slender(body, k2k1, t.s_ref, c_ref, x_cg)
    parts["CYb_body"] = -cn_alpha_b
    if planform:
        parts["CNa_body_planform"] = ls.planform_body_normal_slope(body, t.s_ref)
        parts["CYb_body"] = -parts["CNa_body_planform"]
    if wing is not None:
        w = wing.panel
        z_w = ls.wing_height_below_axis(w, wing.dihedral, wing.incidence)
        parts["z_w_Ki"] = z_w
        parts["K_i"] = ls.wing_body_side_force_factor(z_w, 2.0 * w.body_semiwidth)
        parts["CYb_WB"] = parts["K_i"] * parts["CYb_body"] + m.wing_dihedral_side_force(wing.dihedral)
        t.cy = t.cy + parts["CYb_WB"]
    else:
        t.cy = t.cy + parts["CYb_body"]
    if wing is not None and reynolds_per_m is not None:
        parts["K_N"] = ls.body_yaw_factor(body, depths, x_cg)
        parts["Cnb_body"] = ls.body_yaw_moment_chart(body, depths, x_cg, reynolds_per_m, t.s_ref, t.b_ref)
    elif wing is not None or with_tail:
        parts["Cnb_body"] = m.body_yaw_moment_munk(k2k1, body.volume_to(body.x[-1]), body.area_at(body.x[-1]),
                                                   body.x[-1] - x_cg, t.s_ref, t.b_ref)
    else:
        parts["Cnb_body"] = -cm_alpha_b * c_ref / t.b_ref
    t.cn = t.cn + parts["Cnb_body"]
    if wing is not None:
        w = wing.panel
        z_root = ls.wing_root_below_axis(w, wing.incidence)
        dihedral_term, height_term = ls.wing_body_roll_increments(w, wing.dihedral, z_root)
        scale = t.on_reference(w)
        # a cranked wing's dihedral increment on S, not on the wing's area (SUBLAT's EPART = STB(13), line 29075)
        cranked = w.crank is not None and w.planform_type != 1
        parts["dClb_wing_height"] = height_term * scale
        parts["dClb_dihedral_body"] = dihedral_term * (w.span / t.b_ref if cranked else scale)
        t.cl = t.cl + parts["dClb_wing_height"] + parts["dClb_dihedral_body"]


def _fin_terms(panels: list[tuple[Fin, str]], wing: Surface | None, body: Body | None, tail: Surface | None,
               mach: float, x_cg: float, z_cg: float, depth: float, t: _Sums) -> None:
    """Each vertical panel's side force (5.3.1.1 with the horizontal tail as its end plate, the body's span factor,
    5.4.1.1's sidewash) and its moments (5.4.2.1, 5.4.3.1) in the stability axes; its C_Yβ, arm and height in
    ``t.parts`` for its rotary terms (``app.aerodynamics.rotary.fin_rotary``)."""
    for f, tag in panels:
        v = f.panel
        sv = v.area / 2.0  # the one panel's area
        # the horizontal tail is the vertical tail's end plate (5.3.1.1); a ventral fin below the body has none
        if tag == "V":
            # 5.3.1.1's charts of the body's and the horizontal tail's end plates, 5.4.1.1's k_v and sidewash
            # (app.aerodynamics.lateral_static.fin_slope)
            slope = ls.fin_slope(v, f.section_slope, mach, tail.panel if tail is not None else None,
                                 wing.panel if wing is not None else None, depth,
                                 ls.wing_root_below_axis(wing.panel, wing.incidence) if wing is not None else 0.0,
                                 tail.incidence if tail is not None else 0.0)
        else:
            # a ventral fin as Digital DATCOM's second pass of SUBLAT takes it (lines 19478-19479): the same charts
            # without an end plate, its sidewash that of the horizontal tail in the wing's place
            h = tail.panel if tail is not None else None
            slope = ls.fin_slope(v, f.section_slope, mach, None, h, depth, -h.z if h is not None else 0.0)
        cla_v, k_v, sidewash = slope.lift_slope, slope.k_v, slope.sidewash
        suffix = "" if tag == "V" else "_VF"
        t.parts.update({f"Av(B)/Av{suffix}": slope.av_b_ratio, f"Av(HB)/Av(B){suffix}": slope.av_hb_ratio,
                        f"K_H_fin{suffix}": slope.k_h, f"Av_eff{suffix}": slope.aspect_eff})
        cy_v = -k_v * cla_v * sidewash * sv / t.s_ref
        names = ("CLa_V", "k_v", "sidewash", "CYb_V") if tag == "V" else ("CLa_VF", "k_VF", "sidewash_VF", "CYb_VF")
        t.parts.update(zip(names, (cla_v, k_v, sidewash, cy_v), strict=True))
        arm = v.x_quarter_mac() - x_cg  # l_v [m], aft
        # z_v [m], up: the panel's MAC at ZV + ȳ standing up, at −(ZV + ȳ) hanging down, as the program puts it
        # (M29O35, datcom.f lines 20167-20169, 20236-20238: STB(12) = −ZCG ± AVT(136), STBH(12) = −ZCG ∓ AVF(136),
        # AVT(136), AVF(136) = ȳ + ZV, ȳ + ZVF by lines 18912-18917): a ventral fin is below the body for a ZVF given
        # positive down (the Citation II's 7.4 ft) and above ZVF's mirror image for one given negative; SUBLAT's C_lβ
        # and CLRDER's rotary terms take that height (ZPF, line 4392)
        height = (v.z + v.y_mac if f.up else -(v.z + v.y_mac)) - z_cg
        t.parts.update({f"l_{tag}": arm, f"z_{tag}": height})  # for the rotary terms (app.aerodynamics.rotary)
        t.cy = t.cy + cy_v
        height_s = height * np.cos(t.alpha) - arm * np.sin(t.alpha)  # the panel's height in the stability axes
        # 5.4.3.1 and 5.4.2.1 as SUBLAT takes them (lines 29128-29130): C_nβ = −C_Yβ,v l_v/b with the body-axis
        # arm at every α, C_lβ = C_Yβ,v (z_v cos α − l_v sin α)/b
        t.cn = t.cn - cy_v * arm / t.b_ref
        t.cl = t.cl + cy_v * height_s / t.b_ref


def lateral(wing: Surface | None, body: Body | None, k2k1: float, tail: Surface | None, fin: Fin | None,
            mach: float, alphas: tuple[float, ...], s_ref: float, b_ref: float, c_ref: float, x_cg: float,
            z_cg: float, ventral: Fin | None = None, reynolds_per_m: float | None = None,
            body_heights: tuple[tuple[float, ...], tuple[float, ...]] | None = None,
            planform_body: bool = False) -> Lateral:
    """The build-up at ``mach`` and the angles of attack ``alphas`` [rad] (see the module); without a wing, a body
    with its tails (the body's yawing moment then its own slender-body one, as DATCOM gives a body alone or with a
    vertical tail, Munk's where a horizontal surface sits on it). A ventral fin ($VFPLNF) is a second vertical
    panel, below the body, without the horizontal tail's end plate or the wing's sidewash. ``planform_body``: the
    body's side force by 4.2.1.2's planform method, as Digital DATCOM takes it for a body given by ZU and ZL ($BODY
    METHOD 1). Component by component: the wing, the horizontal tail, the body, the vertical panels."""
    t = _Sums(np.array(alphas), s_ref, b_ref)
    # the body's depths (ZU − ZL when given) for 5.2.3.1's chart and 5.4.1.1's sidewash
    depths = ls.body_depths(body, *(body_heights or (None, None))) if body is not None else ()
    if wing is not None:
        _wing_terms(wing, mach, x_cg, body is not None, t)
    if tail is not None:
        _tail_terms(tail, mach, wing, t)
    if body is not None:
        _body_terms(body, k2k1, wing, tail is not None, c_ref, x_cg, reynolds_per_m, depths, planform_body, t)
    panels = [(f, tag) for f, tag in ((fin, "V"), (ventral, "VF")) if f is not None]
    if panels:
        t.sections += ["5.3.1.1", "5.4.1.1", "5.4.2.1", "5.4.3.1"]
        _fin_terms(panels, wing, body, tail, mach, x_cg, z_cg, max(depths, default=0.0), t)
    return Lateral(cy_beta=tuple(float(x) for x in t.cy), cn_beta=tuple(float(x) for x in t.cn),
                   cl_beta=tuple(float(x) for x in t.cl), parts=t.parts, sections=tuple(dict.fromkeys(t.sections)))


def lateral_notes(fin: bool, body: bool, end_plate_at: str = "none", wing: bool = True,
                  horizontal: bool = True, reynolds: bool = True, cranked: bool = False,
                  ventral: bool = False, planform_body: bool = False) -> list[str]:
    """The approximations of the lateral build-up that an estimate of this configuration used (see the module)."""
    notes = []
    if wing or horizontal:
        notes.append(f"C_lbeta of the {'wing and horizontal tail' if wing else 'horizontal tail'}: DATCOM 5.1.2.1's "
                     "charts as Digital DATCOM reads them (sweep, aspect ratio, dihedral, twist, K_MΛ, K_MΓ, and "
                     "5.2.2.1's K_f on a body), with the wing's C_L the estimate's (along 4.1.3.3 where noted, as "
                     "DATCOM's sum takes its own)"
                     + ("; the horizontal tail's side force 5.1.1.1's of a surface alone (with Digital DATCOM's "
                        "Mach factor on its dihedral term) at the schedule's first α, added to the wing-body's"
                        if wing and horizontal else "")
                     + ("; the horizontal tail's lift (a canard's main wing's too) the tail alone's, its exposed "
                        "panels' in the free stream along 4.1.3.3 where its section is known and its aspect ratio "
                        "high for 4.1.3.4 (else straight), as DATCOM's HT(21...)"
                        if horizontal else ""))
    if cranked:
        notes.append("C_lbeta of a cranked surface: 5.1.2.1's charts of its inboard and outboard panels as Digital "
                     "DATCOM takes them (with a body K_f on their sweep terms), no dihedral or twist term, as the "
                     "program has none for a cranked planform; a straight-tapered one with a break: the charts at its "
                     "inboard panel's sweep, as the program reads them")
    if body and wing:
        notes.append("body C_Ybeta: " + (
            "4.2.1.2's potential normal force of the body's planform, K_p S_p/S (the body is given by ZU and ZL: "
            "Digital DATCOM's asymmetric-body slope)" if planform_body else
            "the slender-body normal force at α = 0 turned through 90° (DATCOM takes its body's C_Nalpha at the "
            "first α of the schedule)") + " times 5.2.1.1's K_i of the wing's height; the wing's own C_L² terms "
            "of C_Ybeta and C_nbeta left out of the wing-body's, as DATCOM's sum has them")
        if not reynolds:
            notes.append("body C_nbeta: no Reynolds number for 5.2.3.1's K_Rl, so the whole body's potential-flow "
                         "(Munk) moment in place of 5.2.3.1's chart")
    elif body and horizontal:
        notes.append("body C_Ybeta: the slender-body normal force turned through 90° (DATCOM's body alone); body "
                     "C_nbeta: the whole body's potential-flow (Munk) moment (5.2.3.1's chart is a wing-body's)")
    elif body:
        notes.append("body C_Ybeta and C_nbeta: the slender-body normal force and pitching moment turned through 90° "
                     "(DATCOM's body alone); its C_lbeta is zero, a body of revolution")
    if fin:
        notes.append("vertical tail side-force slope by DATCOM 5.3.1.1's charts (the body's and the horizontal tail's "
                     "end plates, A_v(B)/A_v, A_v(HB)/A_v(B), K_H) and 5.4.1.1's k_v and sidewash, as Digital "
                     "DATCOM takes them")
    if ventral:
        notes.append("ventral fin: 5.3.1.1's charts without an end plate and 5.4.1.1's sidewash with the horizontal "
                     "tail in the wing's place (as Digital DATCOM's second SUBLAT pass), the horizontal tail's "
                     "incidence left out of it; its height the program's, −(ZVF + ȳ) (M29O35, datcom.f lines 20236-20238), "
                     "where the deck's geometry puts it at ZVF − ȳ")
    del end_plate_at
    return notes
