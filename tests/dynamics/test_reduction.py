"""Forced-oscillation reduction: time histories synthesised from known derivatives and the rig kinematics."""

from __future__ import annotations

import math

import numpy as np
import pytest

from app.dynamics.reduction import ReductionError, reduce_oscillation
from tests.helpers.oscillation import PARTS, synthesise

D = math.pi / 180


def _expected(axis: str, a0: float, k: float) -> dict[str, float]:
    c, s = math.cos(a0 * D), math.sin(a0 * D)
    p = PARTS
    if axis == "pitch":  # Orlik-Rückemann Tables 1-2, SACCON formation CFD eqs 5-7
        return {"Cm_alpha-k2*Cm_qdot": p["Cm_alpha"] - k**2 * p["Cm_qdot"], "Cm_q+Cm_alphadot": p["Cm_q"] + p["Cm_alphadot"],
                "Cl_alpha": p["Cl_alpha"], "Cl_q+Cl_alphadot": p["Cl_q"] + p["Cl_alphadot"],
                "Cn_alpha": p["Cn_alpha"], "Cn_q+Cn_alphadot": p["Cn_q"] + p["Cn_alphadot"]}
    if axis == "yaw":
        return {"-Cn_beta*cos(alpha)": -p["Cn_beta"] * c, "Cn_r-Cn_betadot*cos(alpha)": p["Cn_r"] - p["Cn_betadot"] * c,
                "-Cm_beta*cos(alpha)": -p["Cm_beta"] * c, "Cm_r-Cm_betadot*cos(alpha)": p["Cm_r"] - p["Cm_betadot"] * c,
                "-Cl_beta*cos(alpha)": -p["Cl_beta"] * c, "Cl_r-Cl_betadot*cos(alpha)": p["Cl_r"] - p["Cl_betadot"] * c}
    return {"Cl_beta*sin(alpha)": p["Cl_beta"] * s, "Cl_p+Cl_betadot*sin(alpha)": p["Cl_p"] + p["Cl_betadot"] * s,
            "Cm_beta*sin(alpha)": p["Cm_beta"] * s, "Cm_p+Cm_betadot*sin(alpha)": p["Cm_p"] + p["Cm_betadot"] * s,
            "Cn_beta*sin(alpha)": p["Cn_beta"] * s, "Cn_p+Cn_betadot*sin(alpha)": p["Cn_p"] + p["Cn_betadot"] * s}


@pytest.mark.parametrize("axis", ["pitch", "yaw", "roll"])
@pytest.mark.parametrize("alpha0", [0.0, 13.0, 27.0, 40.0])
def test_round_trip_recovers_the_seed_000_combinations(axis: str, alpha0: float) -> None:
    k, noise, amp = 0.07, 2e-4, 1.0
    t, ang, coefs = synthesise(axis, alpha0, PARTS, k, amp, noise=noise, seed=int(alpha0) + len(axis))
    red = reduce_oscillation(t, ang, coefs, axis, 1.0, reduced_frequency=k)
    got = {d.name: d for d in red.derivatives}
    want = _expected(axis, alpha0, k)
    n = len(t)
    for name, value in want.items():
        d = got[name]
        # least-squares standard error of a sine/cosine amplitude: σ·sqrt(2/N), divided by Θ (and k for out-of-phase)
        se = noise * math.sqrt(2 / n) / (amp * D) / (k if d.kind == "out_of_phase" else 1.0)
        assert abs(d.value - value) < 5 * se + 1e-12, (name, d.value, value, se)
        assert d.uncertainty is not None and d.uncertainty < 10 * se * math.sqrt(6) + 1e-12
    assert red.cycles == 6 and red.frequency_hz == pytest.approx(3.0, rel=1e-6)


def test_seed_001_validation_case() -> None:
    """M 0.147, k 0.0903, Δα = 1° sin(6πt), α0 = 0, Cm_q + Cm_alphadot = −1.20 built in (SACCON formation CFD Table 2)."""
    c, f = 0.479, 3.0
    V = 2 * math.pi * f * c / (2 * 0.0903)
    t, ang, coefs = synthesise("pitch", 0.0, {"Cm_alpha": -0.05, "Cm_q": -0.9, "Cm_alphadot": -0.3}, 0.0903, 1.0, f, cycles=4,
                               noise=1e-5)
    red = reduce_oscillation(t, ang, {"Cm": coefs["Cm"]}, "pitch", c, velocity=V)
    got = {d.name: d.value for d in red.derivatives}
    assert red.k == pytest.approx(0.0903, rel=1e-6)
    assert got["Cm_q+Cm_alphadot"] == pytest.approx(-1.20, abs=5e-3)


def test_degrees_and_radians_and_phase_offsets_agree() -> None:
    t, ang, coefs = synthesise("yaw", 20.0, PARTS, 0.05)
    a = {d.name: d.value for d in reduce_oscillation(t, ang, coefs, "yaw", 1.0, reduced_frequency=0.05).derivatives}
    # the same run started a quarter period later: the fit re-phases to the primary
    shift = 50
    b = {d.name: d.value for d in reduce_oscillation(t[shift:shift + 1000] - t[shift], ang[shift:shift + 1000],
                                                     {c: v[shift:shift + 1000] for c, v in coefs.items()}, "yaw", 1.0,
                                                     reduced_frequency=0.05).derivatives}
    for name in a:
        assert b[name] == pytest.approx(a[name], rel=1e-6, abs=1e-9)


@pytest.mark.parametrize(
    ("mutate", "field"),
    [
        (lambda t, a, c: (t[:-130], a[:-130], {k: v[:-130] for k, v in c.items()}), "file"),  # 5.35 cycles
        (lambda t, a, c: (t, np.zeros_like(a), c), "phi"),
        (lambda t, a, c: (t, a, {}), "file"),
    ],
)
def test_bad_runs_are_refused(mutate: object, field: str) -> None:
    t, ang, coefs = synthesise("roll", 10.0, PARTS, 0.05)
    tt, aa, cc = mutate(t, ang, coefs)  # type: ignore[operator]
    with pytest.raises(ReductionError) as err:
        reduce_oscillation(tt, aa, cc, "roll", 1.0, reduced_frequency=0.05)
    assert err.value.field == field
    with pytest.raises(ReductionError) as err:
        reduce_oscillation(t, ang, coefs, "roll", 1.0, reduced_frequency=0.05, frequency_hz=4.0)  # wrong frequency
    assert err.value.field == "frequency_hz"
    trimmed = reduce_oscillation(t[:-130], ang[:-130], {k: v[:-130] for k, v in coefs.items()}, "roll", 1.0,
                                 reduced_frequency=0.05, trim=True)
    assert trimmed.cycles == 5


def test_start_up_transient_is_detected_and_dropped() -> None:
    k = 0.06
    t, ang, coefs = synthesise("pitch", 10.0, PARTS, k, cycles=8, noise=1e-5)
    w = 2 * math.pi * 3.0
    # the rig spins up: the first 1.5 cycles carry a decaying extra response that is not the settled oscillation
    bump = 0.02 * np.exp(-t / 0.25) * np.sin(2.3 * w * t)
    dirty = {**coefs, "Cm": coefs["Cm"] + bump}
    red = reduce_oscillation(t, ang, dirty, "pitch", 1.0, reduced_frequency=k)
    assert red.transient_cycles >= 1 and red.cycles == 8 - red.transient_cycles
    got = {d.name: d.value for d in red.derivatives}
    want = _expected("pitch", 10.0, k)
    assert got["Cm_q+Cm_alphadot"] == pytest.approx(want["Cm_q+Cm_alphadot"], rel=2e-3)
    clean = reduce_oscillation(t, ang, coefs, "pitch", 1.0, reduced_frequency=k)
    assert clean.transient_cycles == 0 and clean.cycles == 8
    kept_all = reduce_oscillation(t, ang, dirty, "pitch", 1.0, reduced_frequency=k, detect_transient=False)
    assert abs({d.name: d.value for d in kept_all.derivatives}["Cm_q+Cm_alphadot"] - want["Cm_q+Cm_alphadot"]) > \
        abs(got["Cm_q+Cm_alphadot"] - want["Cm_q+Cm_alphadot"])


@pytest.mark.parametrize("noise", [0.0, 1e-4])
def test_frequency_is_estimated_after_a_ramped_start(noise: float) -> None:
    """A 3.000 Hz pitch run whose motion and response ramp up linearly over the first two cycles (a rig spinning
    up), no frequency given: the estimate over the whole record is biased (3.0027 Hz before this was fixed);
    estimated again on the kept cycles it is 3.000 Hz, and the derivatives come out to the noise level."""
    k, f = 0.09, 3.0
    t, ang, out = synthesise("pitch", 5.0, PARTS, k, f=f, cycles=10, noise=noise, seed=3)
    ramp = np.clip(t * f / 2.0, 0.0, 1.0)
    ang = ang * ramp
    out = {c: (v - 0.01) * ramp + 0.01 if c == "Cm" else v * ramp for c, v in out.items()}
    red = reduce_oscillation(t, ang, out, "pitch", 0.5, reduced_frequency=k)
    assert red.frequency_hz == pytest.approx(f, abs=5e-5)
    assert red.transient_cycles == 2 and red.cycles == 8
    got = {d.name: d for d in red.derivatives}
    for name, value in _expected("pitch", 5.0, k).items():
        d = got[name]
        # the noise level: the cycle-to-cycle scatter of the estimate over the square root of the cycles used
        level = 4 * (d.uncertainty or 0.0) / math.sqrt(red.cycles) + 1e-9
        assert abs(d.value - value) <= level, (name, d.value, value, level)
