"""The horizontal tail's lift along α, subsonic, as Digital DATCOM's WBTAIL takes it (docs/estimation.md, "The
methods"): the tail alone's lift table, 4.1.3.3's curve to the maximum of 4.1.3.4 (``wing_lift``) on its exposed
panels, read at the tail's angle — α less the downwash ε behind a wing (ALPEF, datcom.f lines 48177-48179), its
incidence's with k (``estimate_moment.incidence_shift``) — times K_H(B) + K_B(H) and q_H/q (lines 48186-48189).
For a canard configuration, whose "tail" is the main wing, the table is read at α and the canard's vortices add
their lift linearly (the estimate's effective ε times the tail's lift slope; lines 48190-48191).

Pure Python and numpy: lengths [m], angles [rad].
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np

from app.aerodynamics import methods as m
from app.aerodynamics.buildup import PanelsOnBody
from app.aerodynamics.drag import chord_reynolds
from app.aerodynamics.estimate_layout import Layout
from app.aerodynamics.planform import Panel
from app.aerodynamics.reader import NamelistReader
from app.aerodynamics.wing_lift import ARCL_DEFAULT, panel_section, wing_lift, wing_stall

TailLift = Callable[[float, float], float]  # the tail's lift on S_ref (q_H/q not included) at α and ε [rad]


def tail_lift_curve(rd: NamelistReader, cfg: Layout, tail: Panel, i: int, mach: float, ht: PanelsOnBody,
                    zero: float, incidence: float, naca: Mapping[str, str]) -> TailLift | None:
    """The horizontal tail's lift at α and ε (see the module), its zero lift ``zero`` [rad] in body axes (with its
    incidence's ``incidence`` [rad] shift), the tail's $HTSCHR section (DELTAY, CLMAX, XOVC, or its NACA card);
    None, and its lift stays linear, for a tail not straight-tapered or of unknown section."""
    if tail.planform_type != 1:
        return None
    clmax, deltay, xovc = rd.array("HTSCHR", "CLMAX"), rd.raw("HTSCHR", "DELTAY"), rd.raw("HTSCHR", "XOVC")
    section = panel_section(deltay if isinstance(deltay, float) else None,
                            clmax[min(i, len(clmax) - 1)] if clmax else None, naca.get("H"),
                            chord_reynolds(rd, (mach,), tail)[0], xovc if isinstance(xovc, float) else None)
    if section is None:
        return None
    e = tail.exposed()
    slope = m.lift_curve_slope(e.aspect, mach, cfg.tail_slopes[i], e.tan_sweep(0.5))
    arcl = rd.raw("HTPLNF", "ARCL")
    stall = wing_stall(e.aspect, e.taper, e.tan_sweep(0.0), mach, section.delta_y, section.clmax, slope, zero,
                       min(max(arcl, 3.0), 4.0) if isinstance(arcl, float) else ARCL_DEFAULT,
                       (section.x_thickness, incidence))
    scale = (ht.k_panels + ht.k_body) * e.area / cfg.ref.s_ref

    def own(a: float) -> float:
        return scale * float(wing_lift(stall, slope, zero, np.array([a]))[0])

    rd.notes.append(("the main wing's" if cfg.canard else "the horizontal tail's") + " lift along α: its exposed "
                    f"panels' by DATCOM 4.1.3.3 to the maximum of 4.1.3.4 ({section.source}; Δy "
                    f"{section.delta_y:.2f} % chord) " + ("at α, the canard's vortices' lift linear" if cfg.canard
                                                           else "at α − ε") + ", times K_H(B) + K_B(H) and q_H/q, "
                    "as WBTAIL reads the tail alone's table")
    if cfg.canard:
        def behind_canard(alpha: float, eps: float) -> float:
            return own(alpha) - ht.lift * eps

        return behind_canard

    def behind_wing(alpha: float, eps: float) -> float:
        return own(alpha - eps)

    return behind_wing
