"""Forced-oscillation data reduction.

Sources: docs/conventions.md, Forced-oscillation reduction; SACCON formation CFD eqs 5-7; Orlik-Rückemann
Tables 1-2.

A primary angular oscillation θ, ψ or φ = Θ·sin(ωt) about a body axis at (α0, β0); every recorded coefficient
is fitted over whole cycles by least squares as C(t) = C0 + a·sin ωt + b·cos ωt (time shifted so the primary
is a pure sine). In-phase derivative a/Θ, out-of-phase derivative b/(k·Θ) with k = ωℓ/2V (ℓ = c̄ for pitch,
b for yaw and roll), each named by the combination that oscillation measures (Orlik-Rückemann Tables 1 and 2).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import optimize

from app.dynamics.errors import InputError

Array = NDArray[np.float64]

# (primary axis, coefficient) → (in-phase name, out-of-phase name); Orlik-Rückemann Table 2 (direct), Table 1 (cross,
# cross-coupling), SACCON formation CFD eqs 5-7 for pitch (the in-phase pitch term carries −k²·Cm_qdot).
MEASURES: dict[tuple[str, str], tuple[str | None, str | None]] = {
    ("pitch", "Cm"): ("Cm_alpha-k2*Cm_qdot", "Cm_q+Cm_alphadot"),
    ("pitch", "CL"): ("CL_alpha", "CL_q+CL_alphadot"),
    ("pitch", "CZ"): ("CZ_alpha", "CZ_q+CZ_alphadot"),
    ("pitch", "CD"): ("CD_alpha", None),
    ("pitch", "CX"): ("CX_alpha", None),
    ("pitch", "Cn"): ("Cn_alpha", "Cn_q+Cn_alphadot"),
    ("pitch", "Cl"): ("Cl_alpha", "Cl_q+Cl_alphadot"),
    ("pitch", "CY"): ("CY_alpha", None),
    ("yaw", "Cn"): ("-Cn_beta*cos(alpha)", "Cn_r-Cn_betadot*cos(alpha)"),
    ("yaw", "Cm"): ("-Cm_beta*cos(alpha)", "Cm_r-Cm_betadot*cos(alpha)"),
    ("yaw", "Cl"): ("-Cl_beta*cos(alpha)", "Cl_r-Cl_betadot*cos(alpha)"),
    ("yaw", "CY"): (None, "CY_r-CY_betadot*cos(alpha)"),
    ("roll", "Cl"): ("Cl_beta*sin(alpha)", "Cl_p+Cl_betadot*sin(alpha)"),
    ("roll", "Cm"): ("Cm_beta*sin(alpha)", "Cm_p+Cm_betadot*sin(alpha)"),
    ("roll", "Cn"): ("Cn_beta*sin(alpha)", "Cn_p+Cn_betadot*sin(alpha)"),
    ("roll", "CY"): (None, "CY_p+CY_betadot*sin(alpha)"),
}
PRIMARY_COLUMN = {"pitch": "theta", "yaw": "psi", "roll": "phi"}
COEFFICIENT_COLUMNS = ("Cl", "Cm", "Cn", "CL", "CD", "CY", "CX", "CZ")
CYCLE_TOLERANCE = 0.05  # the record must hold a whole number of cycles to within this fraction of one
MIN_FIT_R2 = 0.95  # the primary must be this well explained by a sine at the frequency used


class ReductionError(InputError):
    """The run cannot be reduced as given."""


@dataclass(frozen=True)
class Derivative:
    name: str
    coefficient: str
    kind: str  # in_phase | out_of_phase
    value: float
    uncertainty: float | None  # cycle-to-cycle scatter (sample standard deviation); None with one cycle
    per_cycle: tuple[float, ...]


@dataclass(frozen=True, eq=False)
class Reduction:
    derivatives: tuple[Derivative, ...]
    frequency_hz: float
    omega: float
    k: float
    amplitude: float  # fitted primary amplitude [rad]
    cycles: int
    t_start: float
    t_end: float
    primary_r2: float
    transient_cycles: int  # leading cycles dropped as start-up transient (declared time or detected)
    residual_rms: dict[str, float]
    mean: dict[str, float]  # C0 of every coefficient
    loops: dict[str, dict[str, list[float]]]  # coefficient → {angle_deg, value, fit}
    unnamed: tuple[str, ...]  # fitted terms with no canonical name (reported, not stored)


def _design(t: Array, omega: float) -> Array:
    return np.column_stack([np.ones_like(t), np.sin(omega * t), np.cos(omega * t)])


def _fit(t: Array, y: Array, omega: float) -> tuple[Array, float]:
    X = _design(t, omega)
    coef, *_ = np.linalg.lstsq(X, y, rcond=None)
    resid = y - X @ coef
    return np.asarray(coef, dtype=np.float64), float(np.sqrt(np.mean(resid**2)))


def estimate_frequency(t: Array, x: Array) -> float:
    """ω [rad/s] of the primary: FFT peak refined by least squares on the sine fit."""
    n = len(t)
    if n < 4:  # after a start-up transient longer than the record, nothing is left to find a frequency in
        raise ReductionError("transient_s", f"{n} samples left to estimate the oscillation frequency from: at least "
                             "4 are needed (is the transient longer than the record?)")
    dt = float(np.median(np.diff(t)))
    spec = np.abs(np.fft.rfft((x - x.mean()) * np.hanning(n)))
    freqs = np.fft.rfftfreq(n, dt)
    i = int(np.argmax(spec[1:]) + 1)
    f0 = freqs[i]
    df = freqs[1] if len(freqs) > 1 else f0

    def cost(f: float) -> float:
        return _fit(t, x, 2 * math.pi * f)[1]

    res = optimize.minimize_scalar(cost, bounds=(max(f0 - df, df * 0.25), f0 + df), method="bounded", options={"xatol": 1e-10})
    return 2 * math.pi * float(res.x)


def reduce_oscillation(t: Array, primary: Array, coefficients: Mapping[str, Array], axis: str, ref_length: float,
                       velocity: float | None = None, reduced_frequency: float | None = None,
                       frequency_hz: float | None = None, transient_s: float = 0.0, trim: bool = False,
                       declared_amplitude: float | None = None, detect_transient: bool = True) -> Reduction:
    """Reduce one run. Angles in rad, ``ref_length`` [m] (c̄ for pitch, b for yaw/roll), ``velocity`` [m/s].

    The steps: the record checked (``_checked``), cut to the settled whole cycles (``_settled``), the primary
    fitted, and every coefficient fitted against it (``_fit_coefficient``)."""
    t, x = _checked(t, primary, coefficients, axis)
    keep = t >= t[0] + transient_s
    tb, xb = t[keep], x[keep]
    cb = {k: np.asarray(v, dtype=float)[keep] for k, v in coefficients.items()}
    t, x, coefs, whole, period, omega, dropped = _settled(tb, xb, cb, frequency_hz, trim, detect_transient)
    (_, xs, xc), x_rms = _fit(t, x, omega)
    amp = math.hypot(xs, xc)
    r2 = 1.0 - x_rms**2 / float(np.var(x)) if np.var(x) > 0 else 0.0
    if r2 < MIN_FIT_R2:
        raise ReductionError("frequency_hz", f"the primary angle is not a sine at {omega / (2 * math.pi):.4g} Hz "
                                             f"(the fit explains {100 * r2:.1f} % of it): wrong frequency?")
    phase = math.atan2(xc, xs)  # θ = Θ sin(ωt + phase)
    tau = t + phase / omega
    if reduced_frequency is not None:
        k = reduced_frequency
    elif velocity is not None:
        k = omega * ref_length / (2 * velocity)  # k = ωℓ/2V
    else:
        raise ReductionError("velocity", "give velocity or reduced_frequency")
    derivs: list[Derivative] = []
    unnamed: list[str] = []
    residual: dict[str, float] = {}
    mean: dict[str, float] = {}
    loops: dict[str, dict[str, list[float]]] = {}
    cycle_index = np.floor((t - t[0]) / period + 1e-9).astype(int)
    step = max(1, len(t) // 2000)
    for name, y in coefs.items():
        c0, rms, got, missing, loops[name] = _fit_coefficient(name, y, axis, tau, x, omega, k, amp, cycle_index, whole,
                                                              step)
        residual[name], mean[name] = rms, c0
        derivs += got
        unnamed += missing
    if declared_amplitude is not None and abs(amp - declared_amplitude) > 0.05 * declared_amplitude:
        unnamed.append(f"note: fitted amplitude {math.degrees(amp):.4g}° differs from the declared "
                       f"{math.degrees(declared_amplitude):.4g}°")
    return Reduction(tuple(derivs), omega / (2 * math.pi), omega, k, amp, whole, float(t[0]), float(t[-1]), r2, dropped,
                     residual, mean, loops, tuple(unnamed))


def _checked(t: Array, primary: Array, coefficients: Mapping[str, Array], axis: str) -> tuple[Array, Array]:
    """Time [s] and the primary angle [rad] as float arrays, once the run is one that can be reduced."""
    if axis not in PRIMARY_COLUMN:
        raise ReductionError("primary_axis", "must be pitch, yaw or roll")
    t = np.asarray(t, dtype=float)
    x = np.asarray(primary, dtype=float)
    if len(t) < 8:
        raise ReductionError("file", f"only {len(t)} samples")
    if np.any(np.diff(t) <= 0):
        raise ReductionError("time", "time must increase strictly")
    if float(np.ptp(x)) <= 1e-9 * max(1.0, float(np.abs(x).max())):
        raise ReductionError(PRIMARY_COLUMN[axis], "the primary angle is constant: nothing oscillates")
    if not coefficients:
        raise ReductionError("file", f"no coefficient column (expected any of {', '.join(COEFFICIENT_COLUMNS)})")
    return t, x


def _settled(tb: Array, xb: Array, cb: dict[str, Array], frequency_hz: float | None, trim: bool,
             detect_transient: bool) -> tuple[Array, Array, dict[str, Array], int, float, float, int]:
    """The record after the declared transient cut to its settled whole cycles: time, primary, coefficients, the
    number of cycles, the period [s], ω [rad/s] and the leading cycles dropped as start-up transient."""
    omega = 2 * math.pi * frequency_hz if frequency_hz else estimate_frequency(tb, xb)
    dt = float(np.median(np.diff(tb)))
    start, dropped = float(tb[0]), 0
    # Whole cycles from the start, then any leading cycles that are start-up transient; when the frequency is
    # estimated, it is estimated again on what is kept (a ramped start biases a whole-record estimate) and the
    # record re-cut, until nothing more is dropped (docs/conventions.md "Forced-oscillation reduction").
    for attempt in range(4):
        sel = tb >= start - 0.5 * dt
        t, x, coefs, whole, period = _whole_cycles(tb[sel], xb[sel], {k: v[sel] for k, v in cb.items()}, omega, dt, trim)
        more = _transient_cycles(t, x, coefs, omega, period, whole) if detect_transient and attempt < 3 else 0
        if not more:
            break
        start, dropped = float(t[0]) + more * period, dropped + more
        if not frequency_hz:
            kept = tb >= start - 0.5 * dt
            omega = estimate_frequency(tb[kept], xb[kept])
    return t, x, coefs, whole, period, omega, dropped


def _fit_coefficient(name: str, y: Array, axis: str, tau: Array, x: Array, omega: float, k: float, amp: float,
                     cycle_index: Array, whole: int, step: int,
                     ) -> tuple[float, float, list[Derivative], list[str], dict[str, list[float]]]:
    """One coefficient fitted over the whole record and cycle by cycle (``tau``: time shifted so the primary of
    amplitude ``amp`` [rad] is a pure sine): C0, the fit's rms residual, the named derivatives, the terms with no
    name, and its loop (angle [deg], value and fit, every ``step``-th sample)."""
    (c0, a, b), rms = _fit(tau, y, omega)
    in_name, out_name = MEASURES.get((axis, name), (None, None))
    per_in, per_out = [], []
    for c in range(whole):
        m = cycle_index == c
        if m.sum() >= 4:
            (_, ac, bc), _ = _fit(tau[m], y[m], omega)
            per_in.append(ac / amp)  # in-phase / amplitude (SACCON formation CFD eq 7)
            per_out.append(bc / (k * amp))  # out-of-phase / (k·amplitude) (SACCON formation CFD eq 6)
    derivs: list[Derivative] = []
    unnamed: list[str] = []
    for kind, nm, val, per in (("in_phase", in_name, a / amp, per_in), ("out_of_phase", out_name, b / (k * amp), per_out)):
        if nm is None:
            unnamed.append(f"{name} {kind} ({axis} primary)")
            continue
        unc = float(np.std(per, ddof=1)) if len(per) > 1 else None
        derivs.append(Derivative(nm, name, kind, float(val), unc, tuple(float(p) for p in per)))
    fit_curve = c0 + a * np.sin(omega * tau) + b * np.cos(omega * tau)
    loop = {"angle_deg": np.degrees(x[::step]).tolist(), "value": y[::step].tolist(), "fit": fit_curve[::step].tolist()}
    return float(c0), rms, derivs, unnamed, loop


def _whole_cycles(t: Array, x: Array, coefs: dict[str, Array], omega: float, dt: float, trim: bool,
                  ) -> tuple[Array, Array, dict[str, Array], int, float]:
    """The record cut to a whole number of cycles at ω from its first sample (refused when it is not whole to
    within CYCLE_TOLERANCE, unless ``trim``); returns the cut arrays, the number of cycles and the period [s]."""
    period = 2 * math.pi / omega
    n = float(t[-1] - t[0] + dt) / period
    whole = math.floor(n + CYCLE_TOLERANCE)
    if whole < 1:
        raise ReductionError("file", f"the record holds {n:.2f} cycles at {omega / (2 * math.pi):.4g} Hz: "
                                     "at least one whole cycle is needed")
    if abs(n - round(n)) > CYCLE_TOLERANCE and not trim:
        raise ReductionError("file", f"the record holds {n:.2f} cycles at {omega / (2 * math.pi):.4g} Hz, not a whole number; "
                                     "cut it to whole cycles or ask for trim=true")
    sel = t <= t[0] + whole * period - 0.5 * dt
    return t[sel], x[sel], {k: v[sel] for k, v in coefs.items()}, whole, period


def _transient_cycles(t: Array, x: Array, coefs: Mapping[str, Array], omega: float, period: float, whole: int) -> int:
    """Leading cycles that do not look like the settled oscillation: each cycle's sine/cosine amplitudes of the
    primary and of every coefficient are compared with the median of the later cycles, and a leading cycle is
    dropped while any of them lies more than 6 robust standard deviations away (1.4826·MAD of the later cycles,
    floored at 0.5 % of the signal amplitude and at the scatter the fit residual implies). At least two cycles
    are always kept."""
    if whole < 4:
        return 0
    idx = np.floor((t - t[0]) / period + 1e-9).astype(int)
    signals = [x, *coefs.values()]
    per = np.empty((whole, len(signals), 2))
    for c in range(whole):
        m = idx == c
        for j, y in enumerate(signals):
            (_, a, b), _ = _fit(t[m], y[m], omega)
            per[c, j] = (a, b)
    later = per[whole // 2:]
    med = np.median(later, axis=0)
    scale = 1.4826 * np.median(np.abs(later - med), axis=0)
    floor = 0.005 * np.hypot(med[..., 0], med[..., 1])[..., None]
    # noise floor: a cycle's sine/cosine amplitude scatters by rms·sqrt(2/n) with n samples per cycle
    n_c = max(1, int(np.sum(idx == whole - 1)))
    noise = np.array([_fit(t, y, omega)[1] * math.sqrt(2 / n_c) for y in signals])[:, None]
    tol = 6 * np.maximum(np.maximum(scale, floor), noise) + 1e-15
    dropped = 0
    for c in range(whole - 2):
        if np.all(np.abs(per[c] - med) <= tol):
            break
        dropped += 1
    return dropped
