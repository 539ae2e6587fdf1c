"""The horizontal tail's lift along α, subsonic, as Digital DATCOM's WBTAIL takes it (docs/estimation.md, "The
methods"): the tail alone's lift table, 4.1.3.3's curve to the maximum of 4.1.3.4 (``wing_lift``) on its exposed
panels, tabulated over the α schedule (HT(21...)) and read at the tail's angle along straight lines between its
points and beyond its ends (TBFUNX, ``wing_lift.read_table``) — α less the downwash ε behind a wing (ALPEF, datcom.f
lines 48177-48179), its incidence's with k (``estimate_moment.incidence_shift``) — times K_H(B) + K_B(H) and q_H/q
(lines 48186-48189).
For a canard configuration, whose "tail" is the main wing, the table is read at α and the canard's vortices add
their lift linearly (the estimate's effective ε times the tail's lift slope; lines 48190-48191). And the tail's drag
in its moment (``tail_drag_moment``, lines 48224-48238).

Pure Python and numpy: lengths [m], angles [rad].
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

from app.aerodynamics import methods as m
from app.aerodynamics.aerodynamic_centre import panels_centre
from app.aerodynamics.buildup import PanelsOnBody
from app.aerodynamics.drag import chord_reynolds, reynolds_at, zero_lift_drag
from app.aerodynamics.estimate_drag import tail_polar
from app.aerodynamics.estimate_layout import Layout
from app.aerodynamics.pitch import TailTerms
from app.aerodynamics.planform import Panel
from app.aerodynamics.reader import NamelistReader
from app.aerodynamics.wing_lift import PanelSection, WingStall, panel_section, read_table, wing_lift, wing_stall

TailLift = Callable[[float, float], float]  # the tail's lift on S_ref (q_H/q not included) at α and ε [rad]


@dataclass(frozen=True)
class TailAlone:
    """The exposed horizontal tail alone (a canard configuration's main wing): its 4.1.3.2 lift slope on its exposed
    area [1/rad], and where its section is known (straight-tapered, Δy and c_lmax from $HTSCHR or the NACA H card)
    the section and 4.1.3.4's maximum its 4.1.3.3 curve rises to; its exposed area over S_ref."""

    slope: float
    section: PanelSection | None
    stall: WingStall | None
    area_ratio: float

    def lift(self, zero: float, alphas: np.ndarray) -> np.ndarray:
        """Its C_L on S_ref at ``alphas`` [rad] from its zero lift ``zero`` [rad]: along 4.1.3.3 to the maximum
        (``wing_lift``), else 4.1.3.2's straight line."""
        own = self.slope * (alphas - zero) if self.stall is None else wing_lift(self.stall, self.slope, zero, alphas)
        return self.area_ratio * own


def tail_alone(rd: NamelistReader, cfg: Layout, tail: Panel, i: int, mach: float, naca: Mapping[str, str],
               zero: float, incidence: float) -> TailAlone:
    """The tail alone's lift curve (``TailAlone``) of its exposed panels at Mach ``mach`` (the case's ``i``-th), its
    zero lift ``zero`` [rad] and incidence ``incidence`` [rad] (4.1.3.4's low-aspect-ratio α_CLmax is in the tail's
    own axes), its section's $HTSCHR DELTAY, CLMAX, XOVC or NACA card (``wing_lift.panel_section``)."""
    clmax, deltay, xovc = rd.array("HTSCHR", "CLMAX"), rd.raw("HTSCHR", "DELTAY"), rd.raw("HTSCHR", "XOVC")
    e = tail.exposed()
    slope = m.lift_curve_slope(e.aspect, mach, cfg.tail_slopes[i], e.tan_sweep(0.5))
    section = panel_section(deltay if isinstance(deltay, float) else None,
                            clmax[min(i, len(clmax) - 1)] if clmax else None, naca.get("H"),
                            chord_reynolds(rd, (mach,), tail)[0], xovc if isinstance(xovc, float) else None
                            ) if tail.planform_type == 1 else None
    stall = None if section is None else wing_stall(
        e.aspect, e.taper, e.tan_sweep(0.0), mach, section.delta_y, section.clmax, slope, zero, cfg.arcl[1],
        (section.x_thickness, incidence))
    return TailAlone(slope, section, stall, e.area / cfg.ref.s_ref)


def tail_lift_curve(rd: NamelistReader, cfg: Layout, tail: Panel, i: int, mach: float, ht: PanelsOnBody,
                    zero: float, incidence: float, naca: Mapping[str, str]) -> TailLift | None:
    """The horizontal tail's lift at α and ε (see the module), its zero lift ``zero`` [rad] in body axes (with its
    incidence's ``incidence`` [rad] shift), the tail's $HTSCHR section (DELTAY, CLMAX, XOVC, or its NACA card);
    None, and its lift stays linear, for a tail not straight-tapered or of unknown section."""
    alone = tail_alone(rd, cfg, tail, i, mach, naca, zero, incidence)
    section = alone.section
    if section is None:
        return None
    # the tail alone's table over the α schedule (HT(21...)), at the tail alone's angles: its incidence's shift
    # (1 − k/K) i_H, ``zero`` less the tail's own zero lift, moves the angles it is read at, not the table's lift
    nodes = np.radians(np.asarray(cfg.schedule, dtype=float)) + (zero - cfg.zero_h)
    table = (ht.k_panels + ht.k_body) * alone.lift(zero, nodes)

    def own(a: float) -> float:
        return float(read_table(nodes, table, np.array([a]))[0])

    rd.notes.append(("the main wing's" if cfg.canard else "the horizontal tail's") + " lift along α: its exposed "
                    f"panels' by DATCOM 4.1.3.3 to the maximum of 4.1.3.4 ({section.source}; Δy "
                    f"{section.delta_y:.2f} % chord) " + ("at α, the canard's vortices' lift linear" if cfg.canard
                                                           else "at α − ε") + ", times K_H(B) + K_B(H) and q_H/q, "
                    "as WBTAIL reads the tail alone's table over the α schedule (linearly between its points)")
    if cfg.canard:
        def behind_canard(alpha: float, eps: float) -> float:
            return own(alpha) - ht.lift * eps

        return behind_canard

    def behind_wing(alpha: float, eps: float) -> float:
        return own(alpha - eps)

    return behind_wing


def tail_drag_moment(rd: NamelistReader, cfg: Layout, i: int, mach: float, naca: Mapping[str, str],
                     reynolds_per_m: float | None, full: TailTerms,
                     alone: tuple[float, ...] | None) -> tuple[tuple[float, ...], float] | None:
    """The horizontal tail's drag in its moment about the moment centre at each α of the schedule, as WBTAIL takes
    it (datcom.f lines 48224-48238, BD(63), BD(64) its arm l and height h): its own drag at q_H/q, D = q_H/q C_D,H
    (``estimate_drag.tail_polar`` read at α − ε; a canard configuration's main wing at α + α0,H, without a
    downwash), D (−l sin α' + h cos α')/c̄; behind a wing its normal force too, q_H/q (C_L,H + C_D,H sin ε)/cos ε in
    place of its lift q_H/q C_L,H (DCLHT, lines 48224-48225), that difference times −(l cos α' + h sin α')/c̄; α' the
    angle the program turns the arm and height through, α − ε behind a wing (ALPA, line 48193), a canard
    configuration's main wing α. The tail's terms ``full`` over the schedule, the tail alone's lift there ``alone``
    (``estimate_lateral.tail_alone_lift``) for its polar; None without its C_D0. With it, the drag's terms of the
    tail's C_mα at the schedule's first α, where WBTAIL's own sum is printed (its WBT(88), lines 48214-48222:
    CDHT and DCDDA, the polar and its slope read at α − ε): q_H/q (1 − dε/dα) [−l (dC_D,H/dα sin α' + C_D,H cos α')
    − h (C_D,H sin α' − dC_D,H/dα cos α')]/c̄; 0 for a canard configuration's main wing."""
    tail = cfg.tail
    if tail is None:
        return None
    cd0 = zero_lift_drag(rd, mach, None, [("HTSCHR", "H", tail, False)], naca, cfg.ref.s_ref, reynolds_per_m,
                         correlated=True)
    if cd0 is None:
        return None
    a = np.radians(np.asarray(cfg.schedule, dtype=float))
    polar = tail_polar(rd, cfg, i, mach, naca, reynolds_at(rd, mach, reynolds_per_m), cd0[0], alone)
    eps = np.zeros(len(a)) if cfg.canard else np.radians(np.asarray(full.epsilon_deg))
    drag = np.asarray(full.q_ratio) * read_table(a, polar.cd, a + polar.section_zero if cfg.canard else a - eps)
    normal = np.asarray(full.cl) * (1.0 / np.cos(eps) - 1.0) + drag * np.tan(eps)
    arm = (panels_centre(tail, mach, cfg.tail_slopes[i], cfg.centres[1][i], cfg.arcl[1]) - cfg.ref.x_cg) / cfg.ref.c_ref
    height = (tail.z - cfg.ref.z_cg) / cfg.ref.c_ref
    turn = a - eps  # behind a wing its arm and height turned through α − ε (ALPA, lines 48193, 48200-48202)
    cm = drag * (-arm * np.sin(turn) + height * np.cos(turn)) - normal * (arm * np.cos(turn) + height * np.sin(turn))
    first = 0.0
    if not cfg.canard:  # the polar and its slope at the first α's α − ε, as TBFUNX reads them (straight segments)
        at, step = turn[:1], 1e-6
        cd = float(read_table(a, polar.cd, at)[0])
        cd_alpha = float(read_table(a, polar.cd, at + step)[0] - read_table(a, polar.cd, at - step)[0]) / (2 * step)
        sa, ca = float(np.sin(at[0])), float(np.cos(at[0]))
        first = full.q_ratio[0] * (1.0 - full.gradient[0]) * (-arm * (cd_alpha * sa + cd * ca)
                                                              - height * (cd * sa - cd_alpha * ca))
    return tuple(float(x) for x in cm), first
