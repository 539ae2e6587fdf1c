"""Monte-Carlo propagation of derivative uncertainty to the modes, as one batched eigenproblem.

Samples d ~ N(d0, Σ) (independent unless correlations are given) enter the exact affine family, so each
sample costs one batched solve and eigvals; sample roots are matched to the nominal roots by assignment.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import optimize

from app.dynamics.criteria import REQUIREMENTS
from app.dynamics.family import AffineFamily
from app.dynamics.modes import LN2, ModalAnalysis

QUANTILES = (0.05, 0.25, 0.5, 0.75, 0.95)


@dataclass(frozen=True, eq=False)
class ModeCloud:
    mode: str
    nominal: complex
    samples: NDArray[np.complex128]  # (n,)
    quantiles: dict[str, tuple[float, ...]]  # wn, zeta, t_half, t_double at QUANTILES
    p_unstable: float
    p_fails_one_cycle: float | None
    p_fails_level1: float | None


@dataclass(frozen=True, eq=False)
class UncertaintyResult:
    n: int
    sigma: dict[str, float]
    clouds: tuple[ModeCloud, ...]


def _match(nominal: NDArray[np.complex128], roots: NDArray[np.complex128]) -> NDArray[np.complex128]:
    out = np.empty_like(roots)
    for s in range(len(roots)):
        _, cols = optimize.linear_sum_assignment(np.abs(nominal[:, None] - roots[s][None, :]))
        out[s] = roots[s][cols]
    return out


def _level1_fail(mode: str, lam: NDArray[np.complex128], vehicle_class: str, category: str) -> NDArray[np.bool_] | None:
    sigma, wn = lam.real, np.abs(lam)
    zeta = np.where(wn > 0, -sigma / np.where(wn > 0, wn, 1.0), 0.0)
    quantity = {"zeta": zeta, "wn": wn, "zeta_wn": zeta * wn,
                "time_constant": np.where(sigma < 0, 1.0 / np.where(sigma < 0, -sigma, 1.0), np.inf),
                "t_double": np.where(sigma > 0, LN2 / np.where(sigma > 0, sigma, 1.0), np.inf)}
    fails = None
    for req in REQUIREMENTS:
        if req.mode != mode or vehicle_class not in req.classes or category not in req.categories:
            continue
        if req.quantity not in quantity:  # CAP (§3.2.2.1.1) needs n/α, which the samples do not carry
            continue
        band = next((b for b in req.bands if b.level == 1), None)
        if band is None:
            continue
        x = quantity[band.quantity or req.quantity]
        bad = np.zeros(len(lam), dtype=bool)
        if band.lo is not None:
            bad |= x < band.lo
        if band.hi is not None:
            bad |= x > band.hi
        fails = bad if fails is None else (fails | bad)
    return fails


def monte_carlo(family: AffineFamily, analysis: ModalAnalysis, sigma: Mapping[str, float], n: int = 2000, seed: int = 0,
                correlations: Mapping[tuple[str, str], float] | None = None, vehicle_class: str | None = None,
                category: str | None = None) -> UncertaintyResult:
    """Per-mode clouds of the eigenvalues for derivative 1-σ values ``sigma`` (names of ``family``)."""
    names = family.names
    s = np.array([sigma.get(nm, 0.0) for nm in names], dtype=float)
    cov = np.diag(s**2)
    for (a, b), rho in (correlations or {}).items():
        i, j = names.index(a), names.index(b)
        cov[i, j] = cov[j, i] = rho * s[i] * s[j]
    rng = np.random.default_rng(seed)
    if np.any(s > 0):
        # eigen-decomposition rather than Cholesky: a covariance with zero-σ entries is only semi-definite
        evals, evecs = np.linalg.eigh(cov)
        if evals.min() < -1e-12 * max(1.0, evals.max()):
            raise ValueError("the correlations do not form a valid (positive semi-definite) covariance")
        root = evecs * np.sqrt(np.clip(evals, 0.0, None))
        deltas = rng.standard_normal((n, len(names))) @ root.T
    else:
        deltas = np.zeros((n, len(names)))
    A, _ = family.matrices(deltas)
    roots = np.asarray(np.linalg.eigvals(A), dtype=np.complex128)
    E0inv_F0 = np.linalg.solve(family.E, family.F)
    nominal = np.asarray(np.linalg.eigvals(E0inv_F0), dtype=np.complex128)
    matched = _match(nominal, roots)
    clouds = []
    with np.errstate(invalid="ignore", divide="ignore"):
        clouds = _clouds(analysis, nominal, matched, vehicle_class, category)
    return UncertaintyResult(n, {nm: float(v) for nm, v in zip(names, s, strict=True)}, tuple(clouds))


def _clouds(analysis: ModalAnalysis, nominal: NDArray[np.complex128], matched: NDArray[np.complex128],
            vehicle_class: str | None, category: str | None) -> list[ModeCloud]:
    clouds = []
    for mode in analysis.modes:
        j = int(np.argmin(np.abs(nominal - mode.eigenvalue)))
        lam = matched[:, j]
        if mode.eigenvalue.imag > 0:
            lam = np.where(lam.imag < 0, lam.conj(), lam)
        wn = np.abs(lam)
        zeta = np.where(wn > 0, -lam.real / np.where(wn > 0, wn, 1.0), 0.0)
        t_half = np.where(lam.real < 0, LN2 / np.where(lam.real < 0, -lam.real, 1.0), np.inf)
        t_double = np.where(lam.real > 0, LN2 / np.where(lam.real > 0, lam.real, 1.0), np.inf)
        q = {k: tuple(float(np.quantile(v, p)) for p in QUANTILES) for k, v in
             (("wn", wn), ("zeta", zeta), ("t_half", t_half), ("t_double", t_double))}
        osc = np.abs(lam.imag) > 1e-9 * np.maximum(1.0, wn)
        cycles = np.where(osc & (lam.real < 0), t_half * np.abs(lam.imag) / (2 * math.pi), np.inf)
        p_cycle = float(np.mean(cycles > 1.0)) if mode.oscillatory else None
        lvl = _level1_fail(mode.name, lam, vehicle_class, category) if vehicle_class and category else None
        clouds.append(ModeCloud(mode.name, mode.eigenvalue, lam, q, float(np.mean(lam.real > 0)), p_cycle,
                                None if lvl is None else float(np.mean(lvl))))
    return clouds
