"""The wing-body's pitching moment along α, a step of the estimate (app/aerodynamics/estimate.py): the exposed
panels' lift at their aerodynamic centre (4.1.4.2), its centre of pressure moving along α on a low-aspect-ratio
wing (4.1.4.3), the body alone's moment (4.2.2.1) and the zero-lift moment (4.1.4.1) with its Mach factor, summed
as Digital DATCOM's WBCM sums them (docs/estimation.md, "The methods")."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping

import numpy as np

from app.aerodynamics.buildup import PanelsOnBody
from app.aerodynamics.charts import chart
from app.aerodynamics.estimate_layout import Layout, Tables
from app.aerodynamics.pitch import wing_body_moment
from app.aerodynamics.reader import NamelistReader
from app.aerodynamics.wing_lift import panel_section
from app.aerodynamics.wing_moment import nonlinear_range, pressure_shift


def _pressure_shift(rd: NamelistReader, cfg: Layout, i: int, mach: float, naca: Mapping[str, str],
                    wing_alphas: np.ndarray) -> np.ndarray | float:
    """How far aft of its aerodynamic centre 4.1.4.3 moves the exposed wing's centre of pressure at each of its own
    angles ``wing_alphas`` [rad], over c̄ (``wing_moment``); 0 outside its range or where the wing's α_CLmax (4.1.3.4,
    high aspect ratio, its section's Δy and c_lmax known) is not."""
    e = cfg.wing.exposed()
    if not nonlinear_range(e):
        return 0.0
    clmax, deltay = rd.array("WGSCHR", "CLMAX"), rd.raw("WGSCHR", "DELTAY")
    section = panel_section(deltay if isinstance(deltay, float) else None,
                            clmax[min(i, len(clmax) - 1)] if clmax else None, naca.get("W"),
                            cfg.wing_reynolds[i])
    if section is None:
        rd.notes.append("Cm linear in the wing's normal force: DATCOM 4.1.4.3's centre of pressure along α needs the "
                        "wing section's Δy ($WGSCHR DELTAY or a NACA card read)")
        return 0.0
    zero = cfg.zero_w + math.radians(rd.number("SYNTHS", "ALIW", 0.0, why="DATCOM's default"))  # the wing's own
    rd.notes.append("Cm of a low-aspect-ratio wing: its centre of pressure moved along α by DATCOM 4.1.4.3, with the "
                    "wing's α_CLmax by 4.1.3.4 (its high- or low-aspect-ratio method on the exposed planform; of a "
                    "cranked one its straight-tapered equivalent's)")
    return pressure_shift(cfg.wing, mach, cfg.wing_slopes[i], section, cfg.centres[0][i], cfg.arcl[0], zero,
                          cfg.ref.c_ref, wing_alphas)


def wing_body_moment_at(rd: NamelistReader, cfg: Layout, wb: PanelsOnBody,
                        curve: Callable[[np.ndarray], np.ndarray] | None, d: dict[str, float], t: Tables, i: int,
                        mach: float, naca: Mapping[str, str]) -> tuple[np.ndarray, np.ndarray]:
    """The wing-body's C_m and C_mα at each α of the whole schedule (``pitch.wing_body_moment``): the panels' lift
    along 4.1.3.3 where ``curve`` gives it (the exposed panels' lift on S_ref at any α [rad]), else linear, with the
    body alone's moment."""
    schedule = np.radians(cfg.schedule)  # the whole schedule (a single α with its neighbours ± 1°)
    k_sum = wb.k_panels + wb.k_body
    panels = k_sum * (curve(schedule) if curve is not None else wb.exposed * (schedule - cfg.zero_w))
    incidence = math.radians(rd.number("SYNTHS", "ALIW", 0.0, why="DATCOM's default"))
    arm = (wb.x_panels - cfg.ref.x_cg) / cfg.ref.c_ref \
        + _pressure_shift(rd, cfg, i, mach, naca, schedule + incidence) * wb.k_panels / k_sum
    return wing_body_moment(schedule, panels, incidence, arm,
                            t.parts["Cma_body"][-1] if cfg.body is not None else 0.0,
                            cfg.cm0 * chart("4.1.4.1-6_cm0_mach")(mach),  # 4.1.4.1's Mach factor
                            d["Cm_alpha"] if cfg.body is None else None)
