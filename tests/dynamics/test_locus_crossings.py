"""Stability changes along a sweep, found by the mathematics and not by the grid: property
tests over random physically valid airplanes, against the eigenvalues of every step and against closed forms."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from hypothesis import HealthCheck, Phase, example, given, settings
from hypothesis import strategies as st

from app.dynamics import Aerodynamics, MassProperties, ReferenceMotion, build_model
from app.dynamics.family import AffineFamily, affine_family
from app.dynamics.locus import stability_changes
from app.dynamics.model import LinearModel
from tests.helpers.models import RICH_COEFS, navion_parts

# a light airplane's derivatives [per rad], each drawn from a physically valid range (statically stable,
# damped, the signs a conventional airplane has); the sweep then takes one of them wherever it likes
AIRPLANES = st.fixed_dictionaries({
    "CL_alpha": st.floats(3.0, 6.0), "CD_alpha": st.floats(0.0, 0.5), "Cm_alpha": st.floats(-1.5, -0.2),
    "Cm_q": st.floats(-25.0, -3.0), "Cm_alphadot": st.floats(-8.0, 0.0), "CL_q": st.floats(0.0, 6.0),
    "CY_beta": st.floats(-1.0, -0.2), "Cl_beta": st.floats(-0.15, -0.01), "Cn_beta": st.floats(0.02, 0.2),
    "Cl_p": st.floats(-0.6, -0.2), "Cn_r": st.floats(-0.3, -0.05), "Cl_r": st.floats(0.0, 0.2),
    "Cn_p": st.floats(-0.1, 0.0),
})
SWEPT = ("Cm_alpha", "Cm_q", "Cm_alphadot", "Cn_beta", "Cl_beta", "Cn_r", "Cl_p", "Cl_r", "CL_alpha")
EXAMPLES = 40
PHASES = (Phase.explicit, Phase.reuse, Phase.generate, Phase.shrink)  # no 'explain': minutes of reruns


def _family(d: Mapping[str, float], alpha: float, n: float, name: str) -> AffineFamily:
    mass, geo, cond = navion_parts()
    parts = (MassProperties(mass.mass, mass.Ix, mass.Iy, mass.Iz, 0.0), geo, cond, ReferenceMotion(alpha, load_factor=n))

    def rebuild(values: Mapping[str, float]) -> LinearModel:
        return build_model(*parts, Aerodynamics(dict(values), RICH_COEFS, "stability"))

    return affine_family(rebuild, d, [name])


def _sweep(fam: AffineFamily, name: str, lo: float, hi: float, steps: int) -> tuple[np.ndarray, np.ndarray]:
    values = np.linspace(lo, hi, steps)
    return values, np.asarray(np.linalg.eigvals(fam.sweep(name, values)), dtype=np.complex128)


def _neutral(fam: AffineFamily, name: str, values: np.ndarray, raw: np.ndarray) -> list[float]:
    return [x for kind, x, _, _ in stability_changes(fam, name, values, raw) if kind == "neutral"]


cases_ = st.tuples(AIRPLANES, st.floats(-2.0, 10.0), st.floats(1.0, 2.5), st.sampled_from(SWEPT),
                   st.floats(0.2, 4.0), st.floats(0.2, 4.0))


@settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.too_slow],
          phases=PHASES)
@given(case=cases_, steps=st.integers(2, 10_000))
@example(case=({"CL_alpha": 4.4, "CD_alpha": 0.1, "Cm_alpha": -0.7, "Cm_q": -10.0, "Cm_alphadot": -4.0, "CL_q": 3.0,
                "CY_beta": -0.5, "Cl_beta": -0.07, "Cn_beta": 0.07, "Cl_p": -0.4, "Cn_r": -0.1, "Cl_r": 0.1,
                "Cn_p": -0.03}, 0.0, 1.0, "Cm_alpha", 1.0, 2.0), steps=2)
@example(case=({"CL_alpha": 4.4, "CD_alpha": 0.1, "Cm_alpha": -0.7, "Cm_q": -10.0, "Cm_alphadot": -4.0, "CL_q": 3.0,
                "CY_beta": -0.5, "Cl_beta": -0.07, "Cn_beta": 0.07, "Cl_p": -0.4, "Cn_r": -0.1, "Cl_r": 0.1,
                "Cn_p": -0.03}, 0.0, 1.0, "Cn_beta", 3.0, 1.0), steps=10_000)
def test_every_sign_change_of_the_largest_real_part_has_a_neutral_point(
        case: tuple[dict[str, float], float, float, str, float, float], steps: int) -> None:
    """Between adjacent steps where max Re λ changes sign (computed here from each step's own eigenvalues), a
    neutral point is reported, and at it some eigenvalue of the rebuilt model has Re λ = 0."""
    d, alpha, n, name, below, above = case
    fam = _family(d, alpha, n, name)
    span = max(1.0, abs(d[name]))
    lo, hi = d[name] - below * span, d[name] + above * span
    values, raw = _sweep(fam, name, lo, hi, steps)
    points = _neutral(fam, name, values, raw)
    top = raw.real.max(axis=1)
    scale = max(abs(lo), abs(hi))
    for k in np.nonzero(np.sign(top[:-1]) * np.sign(top[1:]) < 0)[0]:
        a, b = values[k], values[k + 1]
        assert any(a - 1e-9 * scale <= x <= b + 1e-9 * scale for x in points), (case, steps, k, a, b, points)
    for x in points:  # each reported point is on the axis: an eigenvalue there has Re λ = 0 (to rounding)
        w = np.linalg.eigvals(fam.sweep(name, np.array([x]))[0])
        assert np.abs(w.real).min() <= 1e-9 * max(1.0, np.abs(w).max())
    # ζ crossings: at each, an oscillatory root has ζ = target. Every change between adjacent steps of the number of
    # roots with ζ < target (a real root: ζ = ±1) has a ζ crossing inside, or a real root through the origin
    target = 0.3
    changes = stability_changes(fam, name, values, raw, target)
    zc = [(x, lam) for kind, x, _, lam in changes if kind == "zeta"]
    origin = [x for kind, x, _, lam in changes if kind == "neutral" and lam.imag == 0]
    for x, lam in zc:
        w = np.linalg.eigvals(fam.sweep(name, np.array([x]))[0])
        osc = w[np.abs(w.imag) > 1e-6 * np.abs(w)]
        assert np.abs(-osc.real / np.abs(osc) - target).min() <= 1e-9 and lam.imag > 0
    below = (-raw.real < target * np.abs(raw)).sum(axis=1)
    for k in np.nonzero(below[:-1] != below[1:])[0]:
        a, b = values[k], values[k + 1]
        assert any(a - 1e-9 * scale <= x <= b + 1e-9 * scale for x in [*(x for x, _ in zc), *origin]), \
            (str(case), steps, k, a, b, changes)


@settings(max_examples=EXAMPLES // 2, deadline=None, suppress_health_check=[HealthCheck.too_slow],
          phases=PHASES)
@given(case=cases_)
def test_57_and_1000_steps_report_the_same_neutral_points(case: tuple[dict[str, float], float, float, str, float,
                                                                        float]) -> None:
    d, alpha, n, name, below, above = case
    fam = _family(d, alpha, n, name)
    span = max(1.0, abs(d[name]))
    lo, hi = d[name] - below * span, d[name] + above * span
    coarse = _neutral(fam, name, *_sweep(fam, name, lo, hi, 57))
    fine = _neutral(fam, name, *_sweep(fam, name, lo, hi, 1000))
    assert len(coarse) == len(fine), (case, coarse, fine)
    assert np.allclose(coarse, fine, rtol=0.0, atol=1e-9 * max(abs(lo), abs(hi)))


def _navion_cm_alpha() -> AffineFamily:
    """Nelson's Navion with no C_mu: the longitudinal quartic's constant term is proportional to C_mα (Nelson 1998
    §4.3; Delta damping 1953 eq 5, E), so a real root is exactly zero at C_mα = 0."""
    from tests.helpers import cases

    derivs, coefs = cases.navion_nondimensional()
    mass, geo, cond = navion_parts()

    def rebuild(values: Mapping[str, float]) -> LinearModel:
        return build_model(mass, geo, cond, ReferenceMotion(0.0), Aerodynamics(dict(values), coefs, "stability"))

    return affine_family(rebuild, derivs, ["Cm_alpha"])


def test_the_static_boundary_at_any_step_count_and_at_either_end() -> None:
    fam = _navion_cm_alpha()
    for steps in (2, 57, 101, 201, 401, 1000, 10_000):
        points = _neutral(fam, "Cm_alpha", *_sweep(fam, "Cm_alpha", -2.0, 0.5, steps))
        assert len(points) == 1 and abs(points[0]) <= 1e-9 * 2.0, (steps, points)
    for lo, hi in ((-2.0, 0.0), (0.0, 0.5)):  # the root on the axis at a grid step that ends the sweep: once
        values, raw = _sweep(fam, "Cm_alpha", lo, hi, 57)
        changes = [c for c in stability_changes(fam, "Cm_alpha", values, raw) if c[0] == "neutral"]
        assert [c[1] for c in changes] == [0.0] and changes[0][2] == "destabilising"
    values, raw = _sweep(fam, "Cm_alpha", -2.0, -0.1, 57)  # no boundary inside: nothing
    assert _neutral(fam, "Cm_alpha", values, raw) == []
