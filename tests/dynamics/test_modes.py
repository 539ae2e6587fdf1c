"""Modes: figures against closed forms, naming properties (hypothesis), AEDC missile sensitivity's missile results, criteria."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from app.dynamics import Aerodynamics, FlightCondition, MassProperties, ReferenceGeometry, ReferenceMotion, analyse, build_model
from app.dynamics.criteria import mil_f_8785c, one_cycle_to_half
from app.dynamics.modes import ModalAnalysis, Mode, _scale_vector, classify, figures
from tests.helpers import cases
from tests.helpers.models import RICH, RICH_COEFS, navion_parts, sorted_roots


def test_figures_closed_form() -> None:
    # AEDC missile sensitivity Fig. 5 / Delta damping 1953 eq 8: C½ = T½/P = (ln2/|σ|)/(2π/ω) = 0.110·ω/|σ|
    f = figures(complex(-0.5, 3.0))
    assert f["wn"] == pytest.approx(math.hypot(0.5, 3.0))
    assert f["zeta"] == pytest.approx(0.5 / math.hypot(0.5, 3.0))
    assert f["period"] == pytest.approx(2 * math.pi / 3.0)
    assert f["t_half"] == pytest.approx(math.log(2) / 0.5)
    assert f["cycles_to_half"] == pytest.approx(0.1103 * 3.0 / 0.5, rel=1e-3)
    assert f["t_double"] is None
    g = figures(complex(0.2, 0.0))
    assert g["t_double"] == pytest.approx(math.log(2) / 0.2)
    assert g["zeta"] == -1.0 and g["period"] is None


derivative_sets = st.fixed_dictionaries({
    "CL_alpha": st.floats(3.0, 6.0), "CD_alpha": st.floats(0.0, 0.5), "Cm_alpha": st.floats(-1.5, -0.2),
    "Cm_q": st.floats(-25.0, -3.0), "Cm_alphadot": st.floats(-8.0, 0.0), "CL_q": st.floats(0.0, 6.0),
    "CY_beta": st.floats(-1.0, -0.2), "Cl_beta": st.floats(-0.15, -0.01), "Cn_beta": st.floats(0.02, 0.2),
    "Cl_p": st.floats(-0.6, -0.2), "Cn_r": st.floats(-0.3, -0.05), "Cl_r": st.floats(0.0, 0.2), "Cn_p": st.floats(-0.1, 0.0),
    "Cm_p": st.floats(-0.3, 0.3), "Cl_q": st.floats(-0.3, 0.3), "Cn_q": st.floats(-0.3, 0.3), "Cm_r": st.floats(-0.3, 0.3),
})


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(d=derivative_sets, alpha=st.floats(-4.0, 16.0), n=st.floats(1.0, 3.0), ixz=st.floats(0.0, 0.1))
def test_properties_of_any_vehicle(d: dict[str, float], alpha: float, n: float, ixz: float) -> None:
    mass, geo, cond = navion_parts()
    mass = MassProperties(mass.mass, mass.Ix, mass.Iy, mass.Iz, ixz * mass.Ix)
    motion = ReferenceMotion(alpha, load_factor=n)
    stab = build_model(mass, geo, cond, motion, Aerodynamics(d, RICH_COEFS, "stability"))
    result = analyse(stab)
    # every root accounted for once: one entry per conjugate pair, with ω > 0
    # (an overdamped pair is one mode listing both its real roots)
    assert sum(len(m.roots) or (1 if m.period is None else 2) for m in result.modes) == 8
    ev = np.asarray(result.eigenvalues)
    assert np.allclose(sorted_roots(ev), sorted_roots(np.conj(ev)), rtol=1e-9, atol=1e-12)
    for m in result.modes:
        if m.overdamped:  # the quadratic (s − λ₁)(s − λ₂) = s² + 2ζω_n s + ω_n²
            l1, l2 = (r.eigenvalue for r in m.roots)
            assert m.wn**2 == pytest.approx(l1 * l2, rel=1e-12) and 2 * m.zeta * m.wn == pytest.approx(-(l1 + l2), rel=1e-12)
            assert abs(m.zeta) >= 1.0 - 1e-12
        else:
            assert -1.0 - 1e-12 <= m.zeta <= 1.0 + 1e-12
        assert m.eigenvalue.imag >= 0.0
        assert 0.0 <= m.longitudinal_participation <= 1.0
    # the same vehicle given in body axes (rotated by hand-independent code path) has the same modes
    from app.dynamics.axes import stability_to_body

    body = build_model(mass, geo, cond, motion, Aerodynamics(stability_to_body(d, math.radians(alpha)), RICH_COEFS, "body"))
    assert np.allclose(sorted_roots(np.linalg.eigvals(body.A)), sorted_roots(ev), rtol=1e-8, atol=1e-10)


@settings(max_examples=40, deadline=None)
@given(d=derivative_sets, seed=st.integers(0, 2**31 - 1))
def test_names_do_not_depend_on_eigen_order_or_vector_scaling(d: dict[str, float], seed: int) -> None:
    mass, geo, cond = navion_parts()
    model = build_model(mass, geo, cond, ReferenceMotion(3.0), Aerodynamics(d, RICH_COEFS, "stability"))
    w, v = np.linalg.eig(model.A)
    keep = [i for i in range(8) if w[i].imag >= 0 or abs(w[i].imag) < 1e-12]
    lams, vecs = w[keep], v[:, keep] * _scale_vector(model.V)[:, None]
    names = classify(lams, vecs)
    rng = np.random.default_rng(seed)
    perm = rng.permutation(len(lams))
    scale = rng.uniform(0.1, 10.0, len(lams)) * np.exp(1j * rng.uniform(0, 2 * math.pi, len(lams)))
    names2 = classify(lams[perm], vecs[:, perm] * scale)
    assert [names[i] for i in perm] == names2


def _btt(overrides: dict[str, float] | None = None, n: float = 1.0, alpha: float | None = None) -> tuple:
    d = dict(cases.BTT_TABLE1A, **cases.BTT_ILLUSTRATIVE_STATIC, **(overrides or {}))
    model = build_model(MassProperties(**cases.BTT_MASS), ReferenceGeometry(**cases.BTT_REF),
                        FlightCondition(cases.BTT_V, cases.BTT_RHO_10KFT, mach=0.8),
                        ReferenceMotion(cases.BTT_ALPHA_DEG if alpha is None else alpha, load_factor=n),
                        Aerodynamics(d, {"CD": cases.BTT_ILLUSTRATIVE_CD}, "stability"))
    return model, analyse(model)


def test_seed003_btt_level_flight_is_decoupled_with_table_values() -> None:
    _, result = _btt()
    assert result.decoupled
    names = sorted(m.name for m in result.modes)
    assert names == ["dutch_roll", "phugoid", "roll", "short_period", "spiral"]
    (sp,) = result.by_name("short_period")
    (dr,) = result.by_name("dutch_roll")
    assert sp.longitudinal_participation == pytest.approx(1.0, abs=1e-12)
    assert dr.longitudinal_participation == pytest.approx(0.0, abs=1e-12)


def test_seed003_cl_q_alone_puts_roll_into_the_short_period_and_cm_p_pitch_into_the_dutch_roll() -> None:
    """One cross-coupling derivative alone couples one way: Cl_q feeds pitch rate into roll, Cm_p roll rate
    into pitch; the eigenvalues of level flight stay those of the separate blocks (block-triangular A)."""
    _, base = _btt()
    for name, driven, pure in (("Cl_q", "short_period", "dutch_roll"), ("Cm_p", "dutch_roll", "short_period")):
        _, one = _btt({name: 100.0})
        assert not one.decoupled
        assert np.allclose(sorted_roots(np.array(one.eigenvalues)), sorted_roots(np.array(base.eigenvalues)), rtol=1e-9)
        def same_root(mode_name: str, result: ModalAnalysis = one) -> Mode:
            (ref,) = base.by_name(mode_name)
            return min(result.modes, key=lambda m: abs(m.eigenvalue - ref.eigenvalue))

        share = same_root(driven).longitudinal_participation
        assert 1e-3 < share < 1 - 1e-3, name  # the driven mode now moves in both planes
        assert min(same_root(pure).longitudinal_participation, 1 - same_root(pure).longitudinal_participation) < 1e-12


def test_seed003_cl_q_with_cm_p_couples_short_period_and_dutch_roll() -> None:
    """AEDC missile sensitivity §4.2.3: with Cl_q and Cm_p nonzero (nominal 100 per rad) the short period and the dutch
    roll become one coupled pair of modes whose roots move with Cm_p; Cm_p = 0 removes it in level flight."""
    _, base = _btt()
    nominal = {"Cl_q": 100.0, "Cn_q": 100.0}
    _, both = _btt(dict(nominal, Cm_p=100.0))
    ev0, ev1 = sorted_roots(np.array(base.eigenvalues)), sorted_roots(np.array(both.eigenvalues))
    assert np.abs(ev1 - ev0).max() > 0.05  # [1/s] the fast roots move
    fast = [m for m in both.modes if m.oscillatory and m.wn > 1.0]
    assert len(fast) == 2 and all(m.name == "coupled" for m in fast)
    assert all(0.1 < m.longitudinal_participation < 0.9 for m in fast)
    _, removed = _btt(dict(nominal, Cm_p=0.0))
    assert np.allclose(sorted_roots(np.array(removed.eigenvalues)), ev0, rtol=1e-9)
    _, turn = _btt(dict(nominal, Cm_p=0.0), n=5.0, alpha=5.8)  # in a turn the inertial terms still couple
    _, turn0 = _btt({}, n=5.0, alpha=5.8)
    assert not turn.decoupled and not turn0.decoupled


def test_seed003_cl_q_variation_leaves_every_mode_essentially_unchanged() -> None:
    """AEDC missile sensitivity conclusion: C_L_q over ±500 per rad changes no mode appreciably."""
    _, base = _btt()
    for value in (-500.0, 500.0):
        _, varied = _btt({"CL_q": value})
        for m0 in base.modes:
            (m1,) = varied.by_name(m0.name)
            assert m1.wn == pytest.approx(m0.wn, rel=0.03, abs=1e-3), m0.name
            assert m1.zeta == pytest.approx(m0.zeta, rel=0.03, abs=1e-3), m0.name


def test_mil_f_8785c_levels_for_the_navion() -> None:
    mass, geo, cond = navion_parts()
    derivs, coefs = cases.navion_nondimensional()
    result = analyse(build_model(mass, geo, cond, ReferenceMotion(0.0), Aerodynamics(derivs, coefs)))
    verdicts = {(v.mode, v.quantity): v for v in mil_f_8785c(result.modes, "I", "B")}
    # short period ζ ≈ 0.69: Level 1 band 0.30-2.00 for category B
    assert verdicts[("short_period", "zeta")].level == 1
    # dutch roll ζ ≈ 0.20, ζω_n ≈ 0.49, ω_n ≈ 2.4: Level 1 for category B (0.08, 0.15, 0.4)
    assert all(verdicts[("dutch_roll", q)].level == 1 for q in ("zeta", "zeta_wn", "wn"))
    # roll τ = 1/8.4 s: Level 1; spiral stable: Level 1
    assert verdicts[("roll", "time_constant")].level == 1
    assert verdicts[("spiral", "t_double")].level == 1
    # phugoid ζ ≈ 0.08 ≥ 0.04: Level 1
    assert verdicts[("phugoid", "zeta")].level == 1
    # category A class I: dutch roll ζω_n 0.49 ≥ 0.35 but ζ 0.20 ≥ 0.19: still level 1; ω_n 2.4 ≥ 1
    a = {(v.mode, v.quantity): v for v in mil_f_8785c(result.modes, "I", "A")}
    assert a[("dutch_roll", "zeta")].level == 1


def test_criteria_levels_degrade_with_damping() -> None:
    mass, geo, cond = navion_parts()
    derivs, coefs = cases.navion_nondimensional()
    weak = dict(derivs, Cn_r=derivs["Cn_r"] * 0.05, Cl_p=derivs["Cl_p"])
    result = analyse(build_model(mass, geo, cond, ReferenceMotion(0.0), Aerodynamics(weak, coefs)))
    (dr,) = result.by_name("dutch_roll")
    v = {(x.mode, x.quantity): x for x in mil_f_8785c(result.modes, "I", "B")}[("dutch_roll", "zeta")]
    expected = 1 if dr.zeta >= 0.08 else 2 if dr.zeta >= 0.02 else 3 if dr.zeta >= 0 else None
    assert v.level == expected and expected != 1
    cyc = {x.mode: x for x in one_cycle_to_half(result.modes)}
    assert cyc["dutch_roll"].passed is (dr.cycles_to_half is not None and dr.cycles_to_half <= 1)


def test_rich_model_names_every_mode() -> None:
    mass, geo, cond = navion_parts()
    result = analyse(build_model(mass, geo, cond, ReferenceMotion(2.0), Aerodynamics(RICH, RICH_COEFS)))
    assert sorted(m.name for m in result.modes) == ["dutch_roll", "phugoid", "roll", "short_period", "spiral"]
