"""The static lateral-directional derivatives C_Yβ, C_nβ, C_lβ of a configuration, subsonic, in the linear
range (docs/estimation.md, "The lateral derivatives"), built up as the USAF DATCOM's Section 5 does: the wing
(5.1.1.1, 5.1.2.1, 5.1.3.1), the body and the wing-body (5.2.1.1, 5.2.2.1, 5.2.3.1), the vertical tail in the
sidewash of the wing and body (5.3.1.1, 5.4.1.1), its moments (5.4.2.1, 5.4.3.1), and the horizontal tail as a
wing (5.1.2.1); the vertical panels' yaw damping C_nr (7.4.3.3) and rolling moment due to yaw rate C_lr
(7.4.3.2), and their arms and heights for the rotary derivatives (the estimate takes all five rotary derivatives,
the wing's and the panels', from ``app.aerodynamics.rotary``). Derivatives per radian (of β, of rb/2V), in the
stability axes at each α, referred to S, b of the estimate.

Approximations, each also in an estimate's notes when used:
- the vertical tail's side-force slope is the vortex lattice's of the fin with the horizontal tail
  (``app.aerodynamics.tail_lattice``: 5.3.1.1's horizontal-tail end-plate effect computed) from thin-airfoil
  sections scaled by κ; the body's end-plate effect (5.3.1.1's chart of A_v(B)/A_v) is not included;
- the body's side force is its slender-body normal force turned through 90° (4.2.1.1 with its viscous cut-off at
  x₀, which is what DATCOM prints for a body alone), without 5.2.1.1's factor of the wing's height; its yawing
  moment is the whole body's potential-flow (Munk) moment, which stands for 5.2.3.1's empirical chart of the body
  in a wing-body (Munk, docs/references.md; within 4 % of example 3's wing-body value DATCOM printed from that
  chart, where the body-alone moment with the x₀ cut-off is 25 % short: docs/estimation.md, "Accuracy");
- the sweep term of the wing's C_lβ without 5.1.2.1's compressibility and body factors (K_MΛ, K_f);
- each surface lifts from zero at α = 0 unless its zero-lift angle is given (``alpha_zero``): camber's lift at
  α = 0 is otherwise not in C_lβ and C_nβ.

Pure Python and numpy: frozen dataclasses in and out. Lengths [m], angles [rad].
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from app.aerodynamics import methods as m
from app.aerodynamics.planform import Body, Panel
from app.aerodynamics.tail_lattice import fin_side_force_slope_converged
from app.aerodynamics.vortex import sideslip_converged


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


@dataclass(frozen=True)
class Fin:
    """A vertical tail ($VTPLNF: SSPN its height from the body axis): the planform as DATCOM gives it (one
    panel; ``panel`` holds it with its mirror image), its section lift slope [1/rad] and whether it stands up."""

    panel: Panel
    section_slope: float
    up: bool = True


@dataclass(frozen=True)
class Lateral:
    """C_Yβ, C_nβ, C_lβ [1/rad] at each α of the estimate, the vertical panels' C_nr and C_lr [1/rad per rb/2V]
    (None without one), and the intermediate quantities of the build-up (with each panel's C_Yβ, arm and height:
    CYb_V, l_V, z_V; CYb_VF, l_VF, z_VF)."""

    cy_beta: tuple[float, ...]
    cn_beta: tuple[float, ...]
    cl_beta: tuple[float, ...]
    parts: dict[str, float]
    sections: tuple[str, ...]
    cn_r: tuple[float, ...] | None = None
    cl_r: tuple[float, ...] | None = None


def body_slender(body: Body, k2k1: float, s_ref: float, c_ref: float, x_cg: float) -> tuple[float, float]:
    """(C_Nα, C_mα) [1/rad] of the body alone by slender-body theory, DATCOM 4.2.1.1 and 4.2.2.1: the lift grows
    with dS/dx up to x₀, where the flow stops being potential, x₀/l = 0.378 + 0.527 x₁/l with x₁ the station where
    dS/dx reaches its most negative value (the slope taken over the interval ending at each station; x₀ = l when
    the cross-section never decreases): C_Nα = 2 (k₂ − k₁) S₀/S and C_mα = 2 (k₂ − k₁) [V₀ − S₀ (x₀ − x_m)]/(S c̄),
    V₀ the volume ahead of x₀ and x_m the moment centre (positive: nose up, the body alone is unstable)."""
    xs = np.array(body.x)
    areas = np.array([body.area_at(x) for x in body.x])
    slopes = np.diff(areas) / np.diff(xs)
    length = body.length
    x0 = body.x[-1]
    if slopes.min() < 0.0:
        x1 = float(xs[int(np.argmin(slopes)) + 1]) - body.x[0]
        x0 = body.x[0] + min(length, (0.378 + 0.527 * x1 / length) * length)
    s0, v0 = body.area_at(x0), body.volume_to(x0)
    return 2.0 * k2k1 * s0 / s_ref, 2.0 * k2k1 * (v0 - s0 * (x0 - x_cg)) / (s_ref * c_ref)


@dataclass
class _Sums:
    """The lateral derivatives at each α as the components add to them [1/rad], and what each contributed."""

    alpha: np.ndarray  # [rad]
    s_ref: float  # [m²]
    b_ref: float  # [m]
    cy: np.ndarray = field(init=False)
    cn: np.ndarray = field(init=False)
    cl: np.ndarray = field(init=False)
    cl_r: np.ndarray | None = None
    wing_cl_own: np.ndarray = field(init=False)  # the wing's own lift coefficient on its area
    parts: dict[str, float] = field(default_factory=dict)
    sections: list[str] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.cy, self.cn, self.cl = (np.zeros(self.alpha.shape) for _ in range(3))
        self.wing_cl_own = np.zeros(self.alpha.shape)

    def on_reference(self, p: Panel) -> float:
        """A moment coefficient on ``p``'s own area and span, to the estimate's S and b."""
        return p.area * p.span / (self.s_ref * self.b_ref)


def _wing_terms(wing: Surface, mach: float, x_cg: float, t: _Sums) -> None:
    """The wing: dihedral's side force (5.1.1.1), the rolling moment of sweep and aspect ratio with the lift and of
    the dihedral (5.1.2.1, by the vortex lattice), the yawing moment of the lift's drag (5.1.3.1), and C_lr
    (7.1.3.2) with its twist term."""
    t.sections += ["5.1.1.1", "5.1.2.1", "5.1.3.1"]
    w, parts = wing.panel, t.parts
    wing_scale = t.on_reference(w)
    t.wing_cl_own = wing.lift * (t.alpha - wing.alpha_zero) * t.s_ref / w.area
    slip = sideslip_converged(w, mach)
    parts["Clb/CL_wing"] = slip.per_lift
    parts["Clb/dihedral_wing"] = slip.per_dihedral * wing.kappa
    t.cy = t.cy + m.wing_dihedral_side_force(wing.dihedral) * w.area / t.s_ref
    t.cl = t.cl + (t.wing_cl_own * slip.per_lift + wing.dihedral * slip.per_dihedral * wing.kappa) * wing_scale
    x_bar = (x_cg - w.x_quarter_mac()) / w.mac  # the moment centre aft of the wing's aerodynamic centre [c̄]
    parts["Cnb/CL2_wing"] = m.wing_yaw_stiffness_per_lift_squared(w.aspect, w.tan_sweep(0.25), x_bar)
    t.cn = t.cn + t.wing_cl_own ** 2 * parts["Cnb/CL2_wing"] * wing_scale
    # the wing's C_lr (7.1.3.2) and C_nr (7.1.3.3): app.aerodynamics.rotary


def _tail_terms(tail: Surface, mach: float, with_wing: bool, t: _Sums) -> None:
    """The horizontal tail's rolling moment in sideslip with its lift and dihedral (5.1.2.1)."""
    h = tail.panel
    tail_slip = sideslip_converged(h, mach)
    tail_cl_own = tail.lift * (t.alpha - tail.alpha_zero) * t.s_ref / h.area
    t.cl = t.cl + (tail_cl_own * tail_slip.per_lift + tail.dihedral * tail_slip.per_dihedral * tail.kappa) \
        * t.on_reference(h)
    t.parts["Clb/CL_tail"] = tail_slip.per_lift
    t.sections += [] if with_wing else ["5.1.2.1"]


def _body_terms(body: Body, k2k1: float, wing: Surface | None, with_tail: bool, c_ref: float, x_cg: float,
                t: _Sums) -> None:
    """The body's side force and yawing moment (5.2.1.1, 5.2.3.1: Munk's with a surface on it, else its own
    slender-body one) and the wing's height and dihedral increments on it (5.2.2.1)."""
    t.sections += ["5.2.1.1", "5.2.2.1", "5.2.3.1"] if wing is not None else ["5.2.1.1", "5.2.3.1"]
    parts = t.parts
    cn_alpha_b, cm_alpha_b = body_slender(body, k2k1, t.s_ref, c_ref, x_cg)
    parts["CYb_body"] = -cn_alpha_b
    if wing is not None or with_tail:
        parts["Cnb_body"] = m.body_yaw_moment_munk(k2k1, body.volume_to(body.x[-1]), body.area_at(body.x[-1]),
                                                   body.x[-1] - x_cg, t.s_ref, t.b_ref)
    else:
        parts["Cnb_body"] = -cm_alpha_b * c_ref / t.b_ref
    t.cy = t.cy + parts["CYb_body"]
    t.cn = t.cn + parts["Cnb_body"]
    if wing is not None:
        w = wing.panel
        exposed = w.exposed()
        x_root = exposed.x_apex + 0.25 * exposed.root_chord
        d_root = 2.0 * body.radius_at(x_root)
        wing_scale = t.on_reference(w)
        parts["dClb_wing_height"] = m.wing_height_roll(w.aspect, -w.z / w.span, d_root / w.span) * wing_scale
        parts["dClb/dihedral_body"] = m.wing_body_dihedral_increment(w.aspect, d_root / w.span)
        t.cl = t.cl + parts["dClb_wing_height"] + wing.dihedral * parts["dClb/dihedral_body"] * wing_scale


def _fin_terms(panels: list[tuple[Fin, str]], wing: Surface | None, body: Body | None, tail: Surface | None,
               mach: float, x_cg: float, z_cg: float, t: _Sums) -> tuple[np.ndarray, np.ndarray]:
    """Each vertical panel's side force (5.3.1.1 with the horizontal tail as its end plate, the body's span factor,
    5.4.1.1's sidewash) and its moments (5.4.2.1, 5.4.3.1) in the stability axes; their C_nr and C_lr (7.4.3.3,
    7.4.3.2)."""
    fins_cn_r, fins_cl_r = np.zeros(t.alpha.shape), np.zeros(t.alpha.shape)
    depth = body.max_diameter if body is not None else 0.0
    for f, tag in panels:
        v = f.panel
        sv = v.area / 2.0  # the one panel's area
        # the horizontal tail is the vertical tail's end plate (5.3.1.1); a ventral fin below the body has none
        horizontal = tail.panel if tail is not None and tag == "V" else None
        cla_v = m.section_slope_ratio(f.section_slope, mach) \
            * fin_side_force_slope_converged(v, horizontal, mach, f.up, n_span=4)
        r1 = body.radius_at(v.x_apex + 0.25 * v.root_chord) if body is not None else 0.0
        k_v = m.fin_span_factor(v.semispan / (2.0 * r1)) if r1 > 0.0 else 1.0
        # 5.4.1.1's sidewash is the wing-body's at a vertical tail above it; a fin without a wing ahead of it, or
        # a ventral fin, is taken in the free stream
        w = wing.panel if wing is not None else None
        sidewash = 1.0 if w is None or tag == "VF" else m.sidewash(
            sv / t.s_ref, 1.0 / math.sqrt(1.0 + w.tan_sweep(0.25) ** 2), -w.z / depth if depth > 0.0 else 0.0,
            w.aspect)
        cy_v = -k_v * cla_v * sidewash * sv / t.s_ref
        names = ("CLa_V", "k_v", "sidewash", "CYb_V") if tag == "V" else ("CLa_VF", "k_VF", "sidewash_VF", "CYb_VF")
        t.parts.update(zip(names, (cla_v, k_v, sidewash, cy_v), strict=True))
        arm = v.x_quarter_mac() - x_cg  # l_v [m], aft
        height = (v.z + (v.y_mac if f.up else -v.y_mac)) - z_cg  # z_v [m], up
        t.parts.update({f"l_{tag}": arm, f"z_{tag}": height})  # for the rotary terms (app.aerodynamics.rotary)
        t.cy = t.cy + cy_v
        arm_s = arm * np.cos(t.alpha) + height * np.sin(t.alpha)  # the panel's arm in the stability axes
        height_s = height * np.cos(t.alpha) - arm * np.sin(t.alpha)
        t.cn = t.cn - cy_v * arm_s / t.b_ref
        t.cl = t.cl + cy_v * height_s / t.b_ref
        # 7.4.3.3's and 7.4.3.2's fin terms
        fins_cn_r = fins_cn_r + m.tail_yaw_damping(cy_v, arm_s / t.b_ref)
        fins_cl_r = fins_cl_r + m.tail_yaw_roll(cy_v, arm_s / t.b_ref, height_s / t.b_ref)
    return fins_cn_r, fins_cl_r


def lateral(wing: Surface | None, body: Body | None, k2k1: float, tail: Surface | None, fin: Fin | None,
            mach: float, alphas: tuple[float, ...], s_ref: float, b_ref: float, c_ref: float, x_cg: float,
            z_cg: float, ventral: Fin | None = None) -> Lateral:
    """The build-up at ``mach`` and the angles of attack ``alphas`` [rad] (see the module); without a wing, a body
    with its tails (the body's yawing moment then its own slender-body one, as DATCOM gives a body alone or with a
    vertical tail, Munk's where a horizontal surface sits on it). A ventral fin ($VFPLNF) is a second vertical
    panel, below the body, without the horizontal tail's end plate or the wing's sidewash. Component by
    component: the wing, the horizontal tail, the body, the vertical panels."""
    t = _Sums(np.array(alphas), s_ref, b_ref)
    if wing is not None:
        _wing_terms(wing, mach, x_cg, t)
    if tail is not None:
        _tail_terms(tail, mach, wing is not None, t)
    if body is not None:
        _body_terms(body, k2k1, wing, tail is not None, c_ref, x_cg, t)
    panels = [(f, tag) for f, tag in ((fin, "V"), (ventral, "VF")) if f is not None]
    cn_r = None
    if panels:
        t.sections += ["5.3.1.1", "5.4.1.1", "5.4.2.1", "5.4.3.1"]
        cn_r, fins_cl_r = _fin_terms(panels, wing, body, tail, mach, x_cg, z_cg, t)
        t.cl_r = fins_cl_r if t.cl_r is None else t.cl_r + fins_cl_r
    return Lateral(cy_beta=tuple(float(x) for x in t.cy), cn_beta=tuple(float(x) for x in t.cn),
                   cl_beta=tuple(float(x) for x in t.cl), parts=t.parts, sections=tuple(dict.fromkeys(t.sections)),
                   cn_r=None if cn_r is None else tuple(float(x) for x in cn_r),
                   cl_r=None if t.cl_r is None else tuple(float(x) for x in t.cl_r))


def lateral_notes(fin: bool, body: bool, end_plate_at: str = "none", wing: bool = True,
                  horizontal: bool = True) -> list[str]:
    """The approximations of the lateral build-up that an estimate of this configuration used (see the module)."""
    notes = []
    if wing or horizontal:
        notes.append(f"C_lbeta of the {'wing and horizontal tail' if wing else 'horizontal tail'}: sweep, aspect ratio "
                     "and dihedral by a vortex lattice in sideslip (the lifting-surface theory DATCOM 5.1.2.1's charts "
                     "plot); 5.1.2.1's compressibility and body factors of the sweep term (K_MΛ, K_f) are not applied")
    if body and (wing or horizontal):
        notes.append("body C_Ybeta: the slender-body normal force turned through 90° (DATCOM's body alone), without "
                     "5.2.1.1's wing-height factor; body C_nbeta: the whole body's potential-flow (Munk) moment in "
                     "place of 5.2.3.1's empirical chart")
    elif body:
        notes.append("body C_Ybeta and C_nbeta: the slender-body normal force and pitching moment turned through 90° "
                     "(DATCOM's body alone); its C_lbeta is zero, a body of revolution")
    if fin:
        where = {"root": "with the horizontal tail at its root", "tip": "with the horizontal tail at its tip",
                 "cruciform": "with the horizontal tail crossing it", "apart": "with the horizontal tail clear of it",
                 "none": "alone"}[end_plate_at]
        notes.append(f"vertical tail side-force slope by a vortex lattice of the fin {where} (the lifting-surface "
                     "problem of DATCOM 5.3.1.1's horizontal-tail factor); the body's end-plate effect (5.3.1.1's "
                     "A_v(B)/A_v chart) is not included")
    return notes
