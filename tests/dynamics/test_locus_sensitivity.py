"""Root loci, sensitivities, Monte-Carlo and time responses against rebuilt models, finite differences and solve_ivp."""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
import pytest
from scipy import integrate

from app.dynamics import Aerodynamics, FlightCondition, MassProperties, ReferenceGeometry, ReferenceMotion, analyse, build_model
from app.dynamics.family import affine_family
from app.dynamics.inputs import ESSENTIAL_DERIVATIVES
from app.dynamics.locus import default_range, root_locus
from app.dynamics.model import LinearModel
from app.dynamics.response import Input, simulate
from app.dynamics.sensitivity import eigen_sensitivities, ranking, term_ratios
from app.dynamics.uncertainty import monte_carlo
from tests.helpers import cases
from tests.helpers.models import sorted_roots


def _btt_parts(n: float = 1.0, alpha: float = cases.BTT_ALPHA_DEG) -> tuple:
    d = dict(cases.BTT_TABLE1A, **cases.BTT_ILLUSTRATIVE_STATIC)
    parts = (MassProperties(**cases.BTT_MASS), ReferenceGeometry(**cases.BTT_REF),
             FlightCondition(cases.BTT_V, cases.BTT_RHO_10KFT, mach=0.8), ReferenceMotion(alpha, load_factor=n))

    def rebuild(values: Mapping[str, float]) -> LinearModel:
        return build_model(*parts, Aerodynamics(dict(values), {"CD": cases.BTT_ILLUSTRATIVE_CD}, "stability"))

    return d, rebuild


NAMES = tuple(dict.fromkeys([*cases.BTT_TABLE1A, *cases.BTT_ILLUSTRATIVE_STATIC, *ESSENTIAL_DERIVATIVES]))


@pytest.mark.parametrize(("name", "n"), [("Cm_q", 1.0), ("Cl_p", 5.0), ("Cm_alphadot", 1.0), ("Cl_q", 5.0)])
def test_every_locus_point_equals_the_rebuilt_model(name: str, n: float) -> None:
    d, rebuild = _btt_parts(n, 5.8 if n > 1 else cases.BTT_ALPHA_DEG)
    fam = affine_family(rebuild, d, [name])
    lo, hi = default_range(name, d.get(name, 0.0))
    values = np.linspace(lo, hi, 201)
    loc = root_locus(fam, name, values, cases.BTT_V)
    for k in (0, 37, 100, 163, 200):
        ref = np.linalg.eigvals(rebuild({**d, name: float(values[k])}).A)
        assert np.allclose(sorted_roots(loc.roots[k]), sorted_roots(ref), rtol=1e-9, atol=1e-9)
    # the nominal point sits on the branches
    k0 = np.abs(values - d.get(name, 0.0)).argmin()
    assert loc.nominal_value == d.get(name, 0.0)
    assert np.allclose(sorted_roots(loc.nominal_roots), sorted_roots(np.linalg.eigvals(rebuild(d).A)), rtol=1e-9)
    assert len(loc.names) == len(values) and k0 >= 0


@pytest.mark.parametrize(("name", "n"), [("Cl_q", 1.0), ("Cn_beta", 5.0), ("Cl_p", 5.0)])
def test_names_along_a_branch_are_the_names_at_each_step(name: str, n: float) -> None:
    """Names are computed on a coarse set of steps and bisected where they change: every step must carry the
    names the classifier gives that step's own eigenvectors, and a change of name must actually occur."""
    from app.dynamics.locus import _align, names_of

    d, rebuild = _btt_parts(n, 5.8 if n > 1 else cases.BTT_ALPHA_DEG)
    fam = affine_family(rebuild, d, [name])
    values = np.linspace(*default_range(name, d.get(name, 0.0)), 301)
    loc = root_locus(fam, name, values, cases.BTT_V)
    direct = []
    for k, v in enumerate(values):
        w, nm = names_of(rebuild({**d, name: float(v)}).A, cases.BTT_V)
        direct.append(tuple(nm[c] for c in _align(loc.roots[k], w)))
    assert list(loc.names) == direct
    assert len(set(direct)) > 1  # the sweep changes some mode's name (AEDC missile sensitivity §4.2.1)


def test_branches_do_not_swap_between_the_decoupled_blocks() -> None:
    """Level flight, no cross-coupling: sweeping Cn_r carries the dutch roll across the short period (equal
    inertias, nearly equal frequencies); every root of a branch must stay a root of its own 4×4 block."""
    from app.dynamics.model import LATERAL, LONGITUDINAL

    d, rebuild = _btt_parts()
    fam = affine_family(rebuild, d, ["Cn_r"])
    values = np.linspace(-1000.0, 1000.0, 401)
    loc = root_locus(fam, "Cn_r", values, cases.BTT_V)
    lon_cols = [j for j, z in enumerate(loc.nominal_roots) if loc.nominal_names[j] in ("short_period", "phugoid")]
    assert len(lon_cols) == 4
    for k in range(0, len(values), 10):
        A = rebuild({**d, "Cn_r": float(values[k])}).A
        lon = np.linalg.eigvals(A[np.ix_(LONGITUDINAL, LONGITUDINAL)])
        lat = np.linalg.eigvals(A[np.ix_(LATERAL, LATERAL)])
        for j in range(8):
            ref = lon if j in lon_cols else lat
            assert np.min(np.abs(ref - loc.roots[k, j])) < 1e-8 * max(1.0, abs(loc.roots[k, j]))


def test_neutral_stability_found_by_root_finding() -> None:
    d, rebuild = _btt_parts()
    fam = affine_family(rebuild, d, ["Cm_q"])
    loc = root_locus(fam, "Cm_q", np.linspace(-1000.0, 1000.0, 201), cases.BTT_V)
    neutral = [c for c in loc.crossings if c.kind == "neutral"]
    assert neutral, "the short period goes unstable for positive Cm_q (AEDC missile sensitivity Fig. 6)"
    for c in neutral:
        w = np.linalg.eigvals(rebuild({**d, "Cm_q": c.value}).A)
        assert np.min(np.abs(w.real)) < 1e-8
        assert c.value not in set(np.linspace(-1000.0, 1000.0, 201))  # not a grid point
    sp = [c for c in neutral if c.mode == "short_period"]
    assert sp and sp[0].direction == "destabilising" and sp[0].value > 0


def test_zeta_crossing_of_a_criterion() -> None:
    d, rebuild = _btt_parts()
    fam = affine_family(rebuild, d, ["Cn_r"])
    loc = root_locus(fam, "Cn_r", np.linspace(-1000.0, 1000.0, 201), cases.BTT_V, zeta_target=0.08)
    z = [c for c in loc.crossings if c.kind == "zeta"]
    assert z
    for c in z:
        assert -c.eigenvalue.real / abs(c.eigenvalue) == pytest.approx(0.08, abs=1e-9)


def test_analytical_sensitivities_agree_with_central_differences() -> None:
    d, rebuild = _btt_parts(5.0, 5.8)
    fam = affine_family(rebuild, d, NAMES)
    model = rebuild(d)
    result = analyse(model)
    sens = eigen_sensitivities(fam, model.A, result)
    for s in sens:
        h = 1e-3 * max(1.0, abs(s.value))
        wp = np.linalg.eigvals(rebuild({**d, s.name: s.value + h}).A)
        wm = np.linalg.eigvals(rebuild({**d, s.name: s.value - h}).A)
        for m in s.modes:
            lp = wp[np.argmin(np.abs(wp - m.eigenvalue))]
            lm = wm[np.argmin(np.abs(wm - m.eigenvalue))]
            fd = (lp - lm) / (2 * h)
            assert abs(m.dlambda - fd) <= 1e-5 * max(abs(fd), 1e-3 * abs(m.eigenvalue)), (s.name, m.mode)
    order = ranking(sens)
    assert order["short_period"][0] in ("Cm_alpha", "Cm_q", "Cm_alphadot")
    by = {s.name: s for s in sens}
    assert "short_period" in by["Cm_alpha"].matters_for and "dutch_roll" in by["Cn_beta"].matters_for
    assert "short_period" not in by["CL_q"].matters_for  # AEDC missile sensitivity: C_L_q leaves the modes unchanged


def test_term_ratios_seed_000() -> None:
    d = {"Cl_q": 0.4, "Cl_alphadot": 0.1, "Cl_r": 0.2, "Cl_betadot": -0.05, "Cm_r": 0.3, "Cm_q": -10.0, "Cm_alphadot": -2.0,
         "Cn_q": -0.2, "Cn_r": -0.3}
    a, b, c = math.radians(20), 0.206, 0.0744  # Orlik-Rückemann model: b/c̄ = 2.77
    r13, r14, r15 = (t.value for t in term_ratios(d, a, b, c))
    assert r13 == pytest.approx((c / b) * 0.5 / (0.2 + 0.05 * math.cos(a)))
    assert r14 == pytest.approx((b / c) * 0.3 / -12.0)
    assert r15 == pytest.approx((c / b) * -0.2 / -0.3)


def test_monte_carlo_zero_uncertainty_is_nominal_and_small_spread_is_first_order() -> None:
    d, rebuild = _btt_parts()
    names = ("Cm_q", "Cm_alpha", "Cn_r")
    fam = affine_family(rebuild, d, names)
    model = rebuild(d)
    result = analyse(model)
    zero = monte_carlo(fam, result, {}, n=50)
    for cloud in zero.clouds:
        assert np.allclose(cloud.samples, cloud.nominal, rtol=1e-12, atol=1e-12)
        assert cloud.p_unstable == (1.0 if cloud.nominal.real > 0 else 0.0)
    sigma = {"Cm_q": 2.0, "Cm_alpha": 0.05, "Cn_r": 0.5}
    mc = monte_carlo(fam, result, sigma, n=4000, seed=3)
    sens = {s.name: s for s in eigen_sensitivities(fam, model.A, result)}
    for cloud in mc.clouds:
        if cloud.mode not in ("short_period", "dutch_roll"):
            continue
        first_order = math.sqrt(sum((next(m for m in sens[n].modes if m.mode == cloud.mode).dlambda.real * sigma[n]) ** 2
                                    for n in names))
        spread = float(np.std(cloud.samples.real))
        assert spread == pytest.approx(first_order, rel=0.08)


def test_time_response_matches_solve_ivp_and_decays_at_the_eigenvalue_rate() -> None:
    d, rebuild = _btt_parts()
    d = {**d, "Cm_de": -20.0, "CL_de": 2.0}
    model = rebuild(d)
    inp = Input("de", "doublet", math.radians(1.0), 0.2)
    resp = simulate(model, 3.0, 0.001, inp)

    def rhs(t: float, x: np.ndarray) -> np.ndarray:
        u = np.zeros(3)
        u[0] = float(inp.signal(np.array([t]))[0])
        return model.A @ x + model.B @ u

    sol = integrate.solve_ivp(rhs, (0.0, 3.0), np.zeros(8), t_eval=resp.t, rtol=1e-11, atol=1e-13, max_step=0.0005,
                              method="DOP853")
    scale = np.abs(sol.y.T).max(axis=0) + 1e-30
    assert np.max(np.abs(resp.x - sol.y.T) / scale) < 1e-6
    # a short-period initial condition decays as exp(σt)
    sp = next(m for m in analyse(model).modes if m.name == "short_period")
    w, v = np.linalg.eig(model.A)
    i = int(np.argmin(np.abs(w - sp.eigenvalue)))
    x0 = np.real(v[:, i]) * 0.01
    free = simulate(model, 2.0, 0.002, None, x0)
    q = free.x[:, 4]
    peaks = [k for k in range(1, len(q) - 1) if abs(q[k]) >= abs(q[k - 1]) and abs(q[k]) >= abs(q[k + 1]) and abs(q[k]) > 1e-12]
    t_p, a_p = free.t[peaks], np.abs(q[peaks])
    rate = np.polyfit(t_p, np.log(a_p), 1)[0]
    assert rate == pytest.approx(sp.eigenvalue.real, rel=0.02)
