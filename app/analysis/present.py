"""Presenting a modal analysis: the pure core's results as the API's answer (mode table, verdicts, the
derivatives used and their provenance)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from app.analysis.prepare import Prepared
from app.analysis.schemas import (
    Complex,
    CriteriaIn,
    EigenComponentOut,
    ModeOut,
    ModesResponse,
    QuarticOut,
    RealRootOut,
    TrimOut,
    VerdictOut,
)
from app.dynamics import (
    ModalAnalysis,
)
from app.dynamics.criteria import mil_f_8785c, one_cycle_to_half
from app.dynamics.modes import involved

STATE_UNITS = ["m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s", "rad", "rad"]  # of the state vector u v w p q r φ θ


def mode_out(m: Any, assumed: tuple[str, ...] = ()) -> ModeOut:
    hits = involved(m, assumed) if assumed else []
    warnings = [f"assumed zero and involved in this mode: {', '.join(hits)}"] if hits else []
    return ModeOut(name=m.name, eigenvalue=Complex(re=m.eigenvalue.real, im=m.eigenvalue.imag), wn=m.wn, zeta=m.zeta,
                   warnings=warnings, period=m.period, t_half=m.t_half, t_double=m.t_double, cycles_to_half=m.cycles_to_half,
                   time_constant=m.time_constant, longitudinal_participation=m.longitudinal_participation,
                   aperiodic=m.aperiodic, stable=m.stable, resembles=m.resembles, overdamped=m.overdamped,
                   roots=[RealRootOut(re=r.eigenvalue, time_constant=r.time_constant) for r in m.roots],
                   eigenvector=[EigenComponentOut(state=c.state, magnitude=c.magnitude, phase_deg=c.phase_deg)
                                for c in m.eigenvector])


def _finite(x: float | None) -> float | None:
    return None if (x is None or not math.isfinite(x)) else x


def respond(prep: Prepared, result: ModalAnalysis, criteria: CriteriaIn | None) -> ModesResponse:
    model, cond = prep.model, prep.cond
    verdicts = one_cycle_to_half(result.modes)
    if criteria is not None:
        verdicts = mil_f_8785c(result.modes, criteria.vehicle_class, criteria.category, prep.n_alpha) + verdicts
    t = model.trim
    return ModesResponse(
        modes=[mode_out(m, prep.assumed) for m in result.modes],
        eigenvalues=[Complex(re=z.real, im=z.imag) for z in result.eigenvalues],
        states=list(model.states), state_units=STATE_UNITS, state_axes=model.axes,
        state_matrix=np.asarray(model.A).tolist(), control_matrix=np.asarray(model.B).tolist(), controls=list(model.controls),
        decoupled=result.decoupled,
        quartics=[QuarticOut.model_validate(q, from_attributes=True) for q in result.quartics],
        trim=TrimOut(V=cond.V, rho=cond.rho, mach=cond.mach, qbar=t.qbar, alpha_deg=math.degrees(t.alpha),
                     theta_deg=math.degrees(t.theta), phi_deg=math.degrees(t.phi), turn_rate_deg_s=math.degrees(t.turn_rate),
                     P0=t.P0, Q0=t.Q0, R0=t.R0, CL=_finite(t.CL), CD=_finite(t.CD)),
        derivatives_used=prep.used, assumed_zero=list(dict.fromkeys([*prep.assumed, *model.assumed_zero])),
        not_used=list(model.not_used),
        criteria=[VerdictOut.model_validate(v, from_attributes=True) for v in verdicts],
        warnings=prep.warnings,
    )


