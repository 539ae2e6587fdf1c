"""Lifting-surface theory by a vortex lattice, for the derivatives whose DATCOM charts plot it (docs/estimation.md,
"The methods" and "The lateral derivatives"): the roll damping of a wing (7.1.2.1's charts of βC_lp/κ against βA/κ,
taper and Λ_β), its rolling moment in sideslip (5.1.2.1's C_lβ/C_L and C_lβ/Γ), its induced drag and the shift of
that drag and of its load in a yaw rate (4.1.5.2's C_Di/C_L², 7.1.3.3's C_nr/C_L², 7.1.3.2's C_lr/C_L), and the
terms of a linear twist (4.1.3.1, 4.1.4.1, 7.1.3.2); the lattice computes the quantities those charts plot.

The mesh (``app.aerodynamics.lattice_mesh``): a flat wing, both halves, its true outline (straight-tapered or
cranked), ``n_span`` strips per half (cosine spacing) by ``n_chord`` chordwise panels, each a horseshoe vortex whose
normal velocity at its three-quarter-chord point cancels the motion's (Katz & Plotkin, docs/references.md);
compressibility by the Prandtl-Glauert transformation, the panel forces of the stretched wing in incompressible
flow being the compressible ones. The lattice's sections are thin-airfoil sections (κ = 1); ``roll_damping`` scales
them as DATCOM's chart parameters do.

Lengths [m], rates non-dimensional (pb/2V, rb/2V); pure numpy, frozen dataclasses out.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from app.aerodynamics.lattice_mesh import Mesh, build_mesh, influence, on_wing, wake
from app.aerodynamics.planform import Panel


@dataclass(frozen=True)
class LatticeResult:
    """Derivatives of a flat wing [1/rad], referred to its own area, mean aerodynamic chord and span; the pitching
    ones about ``x_ref`` (rates non-dimensional: qc̄/2V, pb/2V)."""

    cl_alpha: float
    cm_alpha: float
    cl_q: float
    cm_q: float
    cl_p: float

    def combine(self, other: LatticeResult, f: float, g: float) -> LatticeResult:
        return LatticeResult(*(f * x + g * y for x, y in zip(self.values(), other.values(), strict=True)))

    def values(self) -> tuple[float, ...]:
        return (self.cl_alpha, self.cm_alpha, self.cl_q, self.cm_q, self.cl_p)


def lattice(panel: Panel, mach: float = 0.0, x_ref: float | None = None, n_span: int = 16,
            n_chord: int = 4) -> LatticeResult:
    """The flat wing ``panel`` (its whole planform, both halves) at ``mach``; ``x_ref`` [m] the moment centre
    (default: the apex), in the panel's x (its apex at ``panel.x_apex``)."""
    mesh = build_mesh(panel, mach, n_span, n_chord)
    beta, a, b, cp, y, width = mesh.beta, mesh.a, mesh.b, mesh.ctrl, mesh.y, mesh.width
    matrix = influence(mesh)
    area, span, mac = panel.area, panel.span, panel.mac
    # physical distance aft of the moment centre: β times the stretched one
    ref = 0.0 if x_ref is None else x_ref - panel.x_apex
    x_ctrl = beta * cp[:, 0] - ref
    x_bound = beta * 0.5 * (a[:, 0] + b[:, 0]) - ref
    # unit V: α = 1 rad gives w = -1; a pitch rate qc̄/2V = 1 (q = 2/c̄, nose up) w = -q x; a roll rate pb/2V = 1
    # (p = 2/b, right wing down) w = -p y
    rhs = np.stack([-np.ones(len(y)), -2.0 / mac * x_ctrl, -2.0 * y / span], axis=1)
    gamma = np.linalg.solve(matrix, rhs)
    # panel forces ρVΓΔy (ρ = V = 1): the compressible ones, by the transformation; q∞ = 1/2
    force = gamma * width[:, None]
    lift = force.sum(axis=0) / (0.5 * area)
    moment = -(force * x_bound[:, None]).sum(axis=0) / (0.5 * area * mac)  # nose up
    roll = -(force * y[:, None]).sum(axis=0) / (0.5 * area * span)  # right wing down
    return LatticeResult(cl_alpha=float(lift[0]), cm_alpha=float(moment[0]), cl_q=float(lift[1]),
                         cm_q=float(moment[1]), cl_p=float(roll[2]))


def converged(panel: Panel, mach: float = 0.0, x_ref: float | None = None, n_span: int = 16,
              n_chord: int = 4) -> LatticeResult:
    """The lattice's answer extrapolated to an infinitely fine spanwise division (Richardson, from ``n_span`` and
    2 ``n_span`` strips: the error of the discrete horseshoes falls as 1/n_span). On the Navion's wing it moves
    C_lp from −0.460 (16 strips) and −0.444 (64) to −0.426."""
    coarse = lattice(panel, mach, x_ref, n_span, n_chord)
    fine = lattice(panel, mach, x_ref, 2 * n_span, n_chord)
    return fine.combine(coarse, 2.0, -1.0)


def roll_damping(panel: Panel, mach: float, kappa: float) -> float:
    """C_lp [1/rad per pb/2V] of the flat wing ``panel``, DATCOM 7.1.2.1's way: the lifting-surface roll damping
    of the planform with aspect ratio βA/κ and quarter-chord sweep Λ_β = atan(tan Λ_c/4 / β) (the parameters of
    its chart), times κ/β, with κ = (c_lα)_M / (2π/β) as in 4.1.3.2."""
    beta = math.sqrt(1.0 - mach * mach)
    k = kappa / beta
    return k * converged(panel.chart_scaled(k, beta)).cl_p


@dataclass(frozen=True)
class SideslipResult:
    """The rolling moment of a flat wing in sideslip [1/rad], referred to its own area and span: per unit lift
    coefficient (``per_lift``, C_lβ/C_L: the loading's shift in the skewed stream, sweep and aspect-ratio effects
    together) and per unit dihedral angle (``per_dihedral``, C_lβ/Γ [1/rad²]: each half's angle of attack changed
    by ±βΓ)."""

    per_lift: float
    per_dihedral: float

    def combine(self, other: SideslipResult, f: float, g: float) -> SideslipResult:
        return SideslipResult(f * self.per_lift + g * other.per_lift, f * self.per_dihedral + g * other.per_dihedral)


SIDESLIP_STEP = 0.01  # [rad] the sideslip of the central difference (the answer is linear in it to O(β²))


def sideslip(panel: Panel, mach: float = 0.0, n_span: int = 16, n_chord: int = 4) -> SideslipResult:
    """C_lβ/C_L and C_lβ/Γ of the flat wing ``panel`` at ``mach`` (the quantities DATCOM 5.1.2.1 reads from its
    lifting-surface charts). In sideslip ψ the trailing legs lie along the stream, (cos ψ, −sin ψ) in the
    physical plane (ψ' = atan(β tan ψ) in the stretched one), and each bound leg l carries the Kutta-Joukowski
    force ρ Γ (V∞ × l), whose normal part Γ (l_y cos ψ + l_x sin ψ) gains the sideslip's share on swept legs;
    the trailing legs' run over the wing, bound vorticity too, carries Γ l_x sin ψ. The normal velocity on a flat
    wing does not change with ψ. A positive ψ (the wind from the right) on a
    swept-back wing lifts the right half more: C_lβ < 0. The dihedral term solves the antisymmetric change of
    angle of attack, Δα = ±ψΓ on the right and left halves (the planar approximation of the dihedral)."""
    mesh = build_mesh(panel, mach, n_span, n_chord)
    beta, y, span, area = mesh.beta, mesh.y, panel.span, panel.area
    lx = beta * (mesh.b[:, 0] - mesh.a[:, 0])  # physical chordwise extent of each bound leg [m]
    ly = mesh.b[:, 1] - mesh.a[:, 1]

    def roll(force: np.ndarray) -> float:
        return float(-(force * y).sum() / (0.5 * area * span))

    bound = on_wing(mesh)
    rolls, lifts = [], []
    for psi in (SIDESLIP_STEP, -SIDESLIP_STEP):
        gamma = np.linalg.solve(bound + wake(mesh, math.atan(beta * math.tan(psi))), -np.ones(len(y)))
        force = gamma * (ly * math.cos(psi) + lx * math.sin(psi))
        # the trailing legs' run over the wing, bound to it: from the trailing edge to a (−x), b to it (+x)
        leg_a = -gamma * beta * (mesh.a_te[:, 0] - mesh.a[:, 0]) * math.sin(psi)
        leg_b = gamma * beta * (mesh.b_te[:, 0] - mesh.b[:, 0]) * math.sin(psi)
        legs_roll = float(-((leg_a * mesh.a[:, 1]).sum() + (leg_b * mesh.b[:, 1]).sum()) / (0.5 * area * span))
        rolls.append(roll(force) + legs_roll)
        lifts.append(float(force.sum() / (0.5 * area)))
    per_lift = (rolls[0] - rolls[1]) / (2.0 * SIDESLIP_STEP) / (0.5 * (lifts[0] + lifts[1]))
    gamma = np.linalg.solve(bound + wake(mesh, 0.0), -np.sign(y))
    return SideslipResult(per_lift=per_lift, per_dihedral=roll(gamma * ly))


def sideslip_converged(panel: Panel, mach: float = 0.0, n_span: int = 8, n_chord: int = 4) -> SideslipResult:
    """``sideslip`` extrapolated to an infinitely fine spanwise division, as ``converged``; from 8 and 16 strips
    per half it is within 1.5 % of the extrapolation from 16 and 32 on the wings of the Navion and of DATCOM's
    example 3, at a quarter of the time."""
    return sideslip(panel, mach, 2 * n_span, n_chord).combine(sideslip(panel, mach, n_span, n_chord), 2.0, -1.0)


def _trefftz(mesh: Mesh, n_chord: int, gamma: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The far wake of the lattice's load ``gamma`` (Trefftz plane): each spanwise strip's circulation (its
    chordwise panels' sum), the wake's downwash at the strip's middle (two-dimensional vortices at the strip
    edges, each the jump of the circulation there), the strips' middles and widths. Half that downwash is the
    lifting-line downwash at the wing, and ½ ρ Γ w its local induced drag."""
    strips = gamma.reshape(-1, n_chord).sum(axis=1)
    ya, yb = mesh.a[::n_chord, 1], mesh.b[::n_chord, 1]
    ym, dy = 0.5 * (ya + yb), yb - ya
    w: np.ndarray = (strips[None, :] / (2.0 * math.pi)
                     * (1.0 / (ym[:, None] - ya[None, :]) - 1.0 / (ym[:, None] - yb[None, :]))).sum(axis=1)
    return strips, w, ym, dy


class InducedDrag(NamedTuple):
    """The induced drag of a flat wing in the Trefftz plane, on its own area and span: C_Di/C_L² and the yawing
    moment its shift with a yaw rate gives, C_nr/C_L² [1/rad per rb/2V]; and the rolling moment of that shifted
    load, C_lr/C_L [1/rad per rb/2V]."""

    per_lift_squared: float
    yaw_damping_per_lift_squared: float
    yaw_roll_per_lift: float


def _extrapolated(one: Callable[[int], tuple[float, ...]], n_span: int) -> tuple[float, ...]:
    """``one``'s answers from ``n_span`` and 2 ``n_span`` strips extrapolated to an infinitely fine spanwise
    division (Richardson, the error falling as 1/n_span: ``converged``)."""
    fine, coarse = one(2 * n_span), one(n_span)
    return tuple(2.0 * f - c for f, c in zip(fine, coarse, strict=True))


def _x_from_ac(mesh: Mesh, panel: Panel) -> np.ndarray:
    """Each bound leg's middle aft of the panel's quarter-MAC [m] (physical: β times the stretched)."""
    out: np.ndarray = mesh.beta * 0.5 * (mesh.a[:, 0] + mesh.b[:, 0]) - (panel.x_quarter_mac() - panel.x_apex)
    return out


def _yaw_roll(mesh: Mesh, panel: Panel, gamma: np.ndarray, dgamma: np.ndarray) -> float:
    """The rolling moment [per rb/2V, on the panel's area and span] of the load ``gamma`` in a yaw rate, its
    circulation shifted by ``dgamma`` (the solve of the normal velocity's change (2y/b) × each panel's angle):
    each bound leg's lift Γ (u l_y − v l_x) in the stream u = V − r y, v = r (x − x_ac) to first order in r, the
    circulation's shift, the airspeed's, and the lateral stream's on the swept leg."""
    lx = mesh.beta * (mesh.b[:, 0] - mesh.a[:, 0])
    dlift = (dgamma - gamma * 2.0 * mesh.y / panel.span) * mesh.width \
        - gamma * 2.0 * _x_from_ac(mesh, panel) / panel.span * lx
    return float(-(dlift * mesh.y).sum() / (0.5 * panel.area * panel.span))


@functools.lru_cache(maxsize=256)
def induced_drag(panel: Panel, mach: float = 0.0, n_span: int = 8, n_chord: int = 4) -> InducedDrag:
    """The flat wing ``panel``'s induced drag from the lattice's load in the Trefftz plane, and its shift in yaw.

    C_Di/C_L² is the lifting-surface quantity DATCOM 4.1.5.2 reads from charts (1/(πA) for the elliptic loading).
    C_nr/C_L² is the part of DATCOM 7.1.3.3's wing C_nr that its chart of C_nr/C_L² plots: a yaw rate r (nose
    right) changes the local airspeed to V − r y, so the normal velocity of the stream at α falls on the right half
    and rises on the left (the load shifts left); each strip's induced drag ½ ρ Γ w (w the Trefftz-plane downwash)
    then shifts with it, and the yawing moment is Σ y d_i.

    C_lr/C_L is the quantity DATCOM 7.1.3.2 reads from its chart (C_lr/C_L at zero lift and Mach number) against
    aspect ratio, taper and sweep: the same shifted load's rolling moment, each bound leg's lift ρ (V − r y) Γ
    changed by its circulation's shift, by the airspeed and, on a swept leg, by the lateral stream r (x − x_ac)
    about the wing's aerodynamic centre (the chart is the planform's, whatever the moment centre); the trailing
    legs are the free wake of a lifting line and carry no force (with the lateral stream's force on their run over
    the wing the value for DATCOM's example 5 comes out 22 % higher, without it within 1 % of what DATCOM printed;
    docs/estimation.md, "The lateral derivatives").

    All three extrapolated to an infinitely fine spanwise division from ``n_span`` and 2 ``n_span`` strips, as
    ``converged``; one lattice serves them all (and a wing asked again, for its drag after its C_nr, is not solved
    again)."""

    def one(n: int) -> tuple[float, float, float]:
        mesh = build_mesh(panel, mach, n, n_chord)
        matrix = influence(mesh)
        # α = 1 rad, and a yaw rate rb/2V = 1: the stream's normal velocity −(1 − 2y/b) per unit α
        gamma0, dgamma = np.linalg.solve(matrix, np.stack([-np.ones(len(mesh.y)), 2.0 * mesh.y / panel.span],
                                                          axis=1)).T  # one factorisation for both
        g0, w0, ym, dy = _trefftz(mesh, n_chord, gamma0)
        dg, dw, _, _ = _trefftz(mesh, n_chord, dgamma)
        if not (g0 * w0 * dy).sum() > 0.0:
            raise ArithmeticError("the lattice's induced drag is not positive")  # the downwash's sign convention
        lift = float((g0 * dy).sum() / (0.5 * panel.area))
        drag = float((0.5 * g0 * w0 * dy).sum() / (0.5 * panel.area))
        ddrag = 0.5 * (dg * w0 + g0 * dw) * dy
        roll = _yaw_roll(mesh, panel, gamma0, dgamma)
        return (drag / lift ** 2, float((ym * ddrag).sum() / (0.5 * panel.area * panel.span)) / lift ** 2,
                roll / lift)

    return InducedDrag(*_extrapolated(one, n_span))


def induced_drag_factor(panel: Panel, mach: float = 0.0, n_span: int = 8, n_chord: int = 4) -> float:
    """C_Di/C_L² of the flat wing ``panel`` (its own area): ``induced_drag``'s."""
    return induced_drag(panel, mach, n_span, n_chord).per_lift_squared


def yaw_damping_per_lift_squared(panel: Panel, mach: float = 0.0, n_span: int = 8, n_chord: int = 4) -> float:
    """C_nr/C_L² [1/rad per rb/2V] of the flat wing ``panel`` from its induced drag, on its own area and span:
    ``induced_drag``'s."""
    return induced_drag(panel, mach, n_span, n_chord).yaw_damping_per_lift_squared


def yaw_roll_per_lift(panel: Panel, n_span: int = 8, n_chord: int = 4) -> float:
    """(C_lr/C_L) at zero lift and Mach number [1/rad per rb/2V] of the flat wing ``panel``, on its own area and
    span: ``induced_drag``'s, in incompressible flow (DATCOM 7.1.3.2 corrects its chart for the Mach number)."""
    return induced_drag(panel, 0.0, n_span, n_chord).yaw_roll_per_lift


class Twist(NamedTuple):
    """What a linear twist θ (DATCOM's TWISTA: the incidence growing from the exposed root to θ at the tips) does to
    a flat wing, per radian of θ, on its own area, chord and span: the shift of its zero-lift angle Δα0/θ, its
    zero-lift pitching moment about the quarter-MAC ΔC_m0/θ, and the rolling moment of its zero-lift load in a yaw
    rate ΔC_lr/θ [per rb/2V]."""

    zero_lift: float
    moment: float
    yaw_roll: float


@functools.lru_cache(maxsize=64)
def twist(panel: Panel, n_span: int = 8, n_chord: int = 4) -> Twist:
    """The twist terms of DATCOM 4.1.3.1 (Δα0/θ), 4.1.4.1 (ΔC_m0/θ) and 7.1.3.2 (ΔC_lr/θ), which DATCOM reads from
    charts of lifting-surface results, computed by the lattice in incompressible flow: the loads of a unit α and
    of a unit twist, Γ_α and Γ_θ; the twisted wing lifts nothing at α = −(C_Lθ/C_Lα) θ, where its load is
    Γ_θ − (C_Lθ/C_Lα) Γ_α, whose moment about the quarter-MAC is the zero-lift moment and whose rolling moment in a
    yaw rate (``_yaw_roll``) the twist's C_lr. Extrapolated from ``n_span`` and 2 ``n_span`` strips, as
    ``converged``."""

    def one(n: int) -> tuple[float, float, float]:
        mesh = build_mesh(panel, 0.0, n, n_chord)
        matrix = influence(mesh)
        # the twist's incidence at each panel, per unit θ: none inboard of the exposed root, θ at the tip
        y0 = panel.body_semiwidth
        angle = np.clip((np.abs(mesh.y) - y0) / (panel.semispan - y0), 0.0, 1.0)
        gamma_a = np.linalg.solve(matrix, -np.ones(len(mesh.y)))
        gamma_t = np.linalg.solve(matrix, -angle)
        ratio = float((gamma_t * mesh.width).sum() / (gamma_a * mesh.width).sum())  # C_Lθ/C_Lα
        gamma0, angle0 = gamma_t - ratio * gamma_a, angle - ratio
        moment = float(-(gamma0 * mesh.width * _x_from_ac(mesh, panel)).sum() / (0.5 * panel.area * panel.mac))
        dgamma = np.linalg.solve(matrix, 2.0 * mesh.y / panel.span * angle0)
        return -ratio, moment, _yaw_roll(mesh, panel, gamma0, dgamma)

    return Twist(*_extrapolated(one, n_span))
