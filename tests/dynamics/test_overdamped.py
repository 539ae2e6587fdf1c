"""Overdamped pairs reported as their quadratic: Nelson's Navion with M_q scaled until the short
period splits into two real roots, against the eigenvalues of the longitudinal block computed here."""

from __future__ import annotations

import math

import numpy as np
import pytest

from app.dynamics import DimensionalDerivatives, FlightCondition, MassProperties, ReferenceMotion, analyse
from app.dynamics.criteria import mil_f_8785c
from app.dynamics.model import LONGITUDINAL, LinearModel, build_model_dimensional
from tests.helpers import cases


def _navion(**changes: float) -> LinearModel:
    """Nelson's Navion, dimensional, with some derivatives multiplied (``Mq=6.0``) or set (``Mw=0.5``, float)."""
    dim = cases.navion_dimensional_si()
    for k, v in changes.items():
        dim[k] = dim[k] * v if k == "Mq" else v
    return build_model_dimensional(MassProperties(**cases.NAVION_MASS), FlightCondition(cases.NAVION_V, cases.NAVION_RHO),
                                   ReferenceMotion(0.0), DimensionalDerivatives(dim))


@pytest.mark.parametrize(("factor", "level_b"), [(6.0, 1), (30.0, 3)])
def test_a_split_short_period_is_one_mode_with_its_quadratic(factor: float, level_b: int) -> None:
    model = _navion(Mq=factor)
    lon = np.linalg.eigvals(model.A[np.ix_(list(LONGITUDINAL), list(LONGITUDINAL))])
    real = sorted((z.real for z in lon if abs(z.imag) < 1e-9), key=abs)
    assert len(real) == 2 and all(x < 0 for x in real)  # the short period has split; the phugoid is still a pair
    l_slow, l_fast = real
    wn = math.sqrt(l_slow * l_fast)  # (s − λ₁)(s − λ₂) = s² + 2ζω_n s + ω_n²
    zeta = -(l_slow + l_fast) / (2 * wn)
    result = analyse(model)
    (sp,) = result.by_name("short_period")
    assert sp.overdamped and sp.aperiodic and sp.stable and sp.period is None
    assert sp.wn == pytest.approx(wn, rel=1e-9) and sp.zeta == pytest.approx(zeta, rel=1e-9) and sp.zeta > 1
    assert [r.eigenvalue for r in sp.roots] == pytest.approx([l_fast, l_slow], rel=1e-9)
    assert [r.time_constant for r in sp.roots] == pytest.approx([-1 / l_fast, -1 / l_slow], rel=1e-9)
    assert sp.eigenvalue.real == pytest.approx(l_slow, rel=1e-9) and sp.t_half == pytest.approx(math.log(2) / -l_slow)
    # MIL-F-8785C Table IV, Category B: Level 1 0.30 ≤ ζ ≤ 2.00, Level 2 0.20 ≤ ζ ≤ 2.00, Level 3 ζ ≥ 0.15
    (v,) = [v for v in mil_f_8785c(result.modes, "I", "B") if v.mode == "short_period"]
    assert v.value == pytest.approx(zeta) and v.level == (1 if zeta <= 2.0 else 3) == level_b
    # every root still accounted for once
    assert sum(len(m.roots) or (1 if m.period is None else 2) for m in result.modes) == 8


def test_a_pair_either_side_of_zero_stays_two_real_roots() -> None:
    """Statically unstable (M_w > 0, strongly): λ₁λ₂ < 0 has no real ω_n, so no quadratic and no ζ level."""
    result = analyse(_navion(Mw=0.5))
    sp = result.by_name("short_period")
    assert len(sp) == 2 and not any(m.overdamped for m in sp) and {m.stable for m in sp} == {True, False}
    for v in mil_f_8785c(result.modes, "I", "B"):
        if v.mode == "short_period":
            assert v.level is None and v.value is None and "not a damped oscillation" in v.sentence
