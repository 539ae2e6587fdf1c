"""Eigenvalue sensitivities from left and right eigenvectors and Orlik-Rückemann's term ratios (eqs 13-15).

Sources: docs/conventions.md, Linear model.

∂λ/∂d = wᴴ(∂A/∂d)v / (wᴴv) with ∂A/∂d = E⁻¹(∂F/∂d − ∂E/∂d·A) for the implicit model E·ẋ = F·x.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from scipy import linalg

from app.dynamics.family import AffineFamily
from app.dynamics.modes import ModalAnalysis

RELATIVE_THRESHOLD = 0.01  # a derivative "matters" for a mode when its test change moves ω_n (or a real root) by ≥ 1 %
ZETA_THRESHOLD = 0.005  # … or the damping ratio of an oscillatory mode by ≥ 0.005
TEST_FRACTION = 0.1  # test change: 10 % of the derivative, or 1 per rad where it is zero (AEDC missile sensitivity started at 1)


@dataclass(frozen=True)
class ModeSensitivity:
    mode: str
    eigenvalue: complex
    dlambda: complex  # ∂λ/∂d [1/s per 1/rad]
    dwn: float  # ∂ω_n/∂d
    dzeta: float  # ∂ζ/∂d
    shift: float  # first-order relative change of ω_n (|Δσ|/|σ| for a real root) for the test change δ
    dzeta_test: float  # first-order change of ζ for the test change δ (0 for a real root)


@dataclass(frozen=True)
class DerivativeSensitivity:
    name: str
    value: float
    delta: float
    modes: tuple[ModeSensitivity, ...]
    matters_for: tuple[str, ...]

    @property
    def verdict(self) -> str:
        return "negligible" if not self.matters_for else "matters for " + ", ".join(self.matters_for)


def eigen_sensitivities(family: AffineFamily, A: np.ndarray, analysis: ModalAnalysis) -> list[DerivativeSensitivity]:
    """∂λ/∂d for every mode of ``analysis`` and every derivative of ``family``."""
    w, vl, vr = linalg.eig(A, left=True, right=True)
    dA = family.dA(A)
    out = []
    for k, name in enumerate(family.names):
        value = float(family.nominal[k])
        delta = TEST_FRACTION * abs(value) if value != 0.0 else 1.0
        per_mode = []
        for mode in analysis.modes:
            i = int(np.argmin(np.abs(w - mode.eigenvalue)))
            num = vl[:, i].conj() @ dA[k] @ vr[:, i]
            den = vl[:, i].conj() @ vr[:, i]
            dl = complex(num / den)
            lam = mode.eigenvalue
            if lam.imag < 0:
                dl = dl.conjugate()
            wn = abs(lam)
            dwn = (lam.real * dl.real + lam.imag * dl.imag) / wn if wn > 0 else abs(dl)
            dzeta = (-dl.real * wn + lam.real * dwn) / wn**2 if wn > 0 else 0.0
            if lam.imag == 0.0:  # a real root: ζ = ±1 does not move
                dzeta = 0.0
            shift = abs(dwn) * delta / wn if wn > 0 else math.inf
            per_mode.append(ModeSensitivity(mode.name, lam, dl, dwn, dzeta, shift, abs(dzeta) * delta))
        matters = tuple(dict.fromkeys(m.mode for m in per_mode
                                      if m.shift >= RELATIVE_THRESHOLD or m.dzeta_test >= ZETA_THRESHOLD))
        out.append(DerivativeSensitivity(name, value, delta, tuple(per_mode), matters))
    return out


def ranking(sens: Sequence[DerivativeSensitivity]) -> dict[str, list[str]]:
    """Per mode: derivatives ordered by the change their test change causes (largest of the ω_n and ζ measures)."""
    table: dict[str, list[tuple[float, str]]] = {}
    for s in sens:
        for m in s.modes:
            table.setdefault(m.mode, []).append((max(m.shift / RELATIVE_THRESHOLD, m.dzeta_test / ZETA_THRESHOLD), s.name))
    return {mode: [n for _, n in sorted(rows, key=lambda r: -r[0])] for mode, rows in table.items()}


@dataclass(frozen=True)
class TermRatio:
    equation: str
    expression: str
    rate_ratio: str
    r_over_q: float
    value: float | None


def term_ratios(d: Mapping[str, float], alpha0: float, b: float, c: float, r_over_q: float = 1.0,
                label: str = "r/q = 1 (Orlik-Rückemann)") -> list[TermRatio]:
    """Orlik-Rückemann eqs 13-15: size of each dynamic cross-coupling term against the traditional term in its equation."""
    ca = math.cos(alpha0)

    def g(n: str) -> float:
        return d.get(n, 0.0)

    def ratio(num: float, den: float) -> float | None:
        return None if den == 0.0 else num / den

    q_over_r = 1.0 / r_over_q if r_over_q != 0 else math.inf
    e13 = ratio((c / b) * q_over_r * (g("Cl_q") + g("Cl_alphadot")), g("Cl_r") - g("Cl_betadot") * ca)  # Orlik-Rückemann eq 13
    e14 = ratio((b / c) * r_over_q * (g("Cm_r") - g("Cm_betadot") * ca), g("Cm_q") + g("Cm_alphadot"))  # Orlik-Rückemann eq 14
    e15 = ratio((c / b) * q_over_r * (g("Cn_q") + g("Cn_alphadot")), g("Cn_r") - g("Cn_betadot") * ca)  # Orlik-Rückemann eq 15
    return [
        TermRatio("Orlik-Rückemann eq 13", "(c̄q/br)(Cl_q + Cl_alphadot)/(Cl_r − Cl_betadot cos α0)", label, r_over_q, e13),
        TermRatio("Orlik-Rückemann eq 14", "(br/c̄q)(Cm_r − Cm_betadot cos α0)/(Cm_q + Cm_alphadot)", label, r_over_q, e14),
        TermRatio("Orlik-Rückemann eq 15", "(c̄q/br)(Cn_q + Cn_alphadot)/(Cn_r − Cn_betadot cos α0)", label, r_over_q, e15),
    ]
