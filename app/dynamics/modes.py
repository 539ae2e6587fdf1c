"""Eigen-analysis of a linear model: per-mode figures, names from eigenvectors, quartics.

Sources: docs/conventions.md, Linear model and Mode naming.

Per eigenvalue λ = σ ± jω (AEDC missile sensitivity Fig. 5; Delta damping 1953 eqs 7-8): ω_n = |λ|, ζ = −σ/ω_n, P = 2π/ω,
T½ = ln2/(−σ) (σ < 0) or T2 = ln2/σ (σ > 0), C½ = T½/P. One entry per conjugate pair (ω > 0).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import linalg

from app.dynamics.model import LATERAL, LONGITUDINAL, STATES, LinearModel

LN2 = math.log(2.0)
PARTICIPATION_THRESHOLD = 0.9  # docs/conventions.md, Mode naming: a mode is longitudinal or lateral above this share
RATE_TIME = 1.0  # [s] rates are multiplied by this to compare with angles (docs/conventions.md, Mode naming)
SCALED_STATES = ("u/V", "v/V", "w/V", "p", "q", "r", "phi", "theta")

CArray = NDArray[np.complex128]


@dataclass(frozen=True)
class Quartic:
    """Monic characteristic polynomial Aλ⁴ + Bλ³ + Cλ² + Dλ + E of a decoupled block (A = 1) and
    Routh's discriminant R = BCD − AD² − B²E (Delta damping 1953 §4, eqs 5-6): with A..E > 0, stable iff R > 0."""

    block: str
    A: float
    B: float
    C: float
    D: float
    E: float
    routh_discriminant: float

    @property
    def stable_by_routh(self) -> bool:
        return min(self.A, self.B, self.C, self.D, self.E) > 0.0 and self.routh_discriminant > 0.0


@dataclass(frozen=True)
class EigenComponent:
    state: str
    magnitude: float
    phase_deg: float


@dataclass(frozen=True)
class Mode:
    """One real root or one conjugate pair (eigenvalue with ω > 0). Times [s], ω_n [rad/s]."""

    name: str
    eigenvalue: complex
    wn: float
    zeta: float
    period: float | None
    t_half: float | None
    t_double: float | None
    cycles_to_half: float | None
    time_constant: float | None
    longitudinal_participation: float
    aperiodic: bool
    stable: bool
    eigenvector: tuple[EigenComponent, ...]
    resembles: str | None = None  # a coupled mode: the name it gets when the dominant plane decides (share ≥ 0.5)
    roots: tuple[RealRoot, ...] = ()  # an overdamped pair: both real roots (``eigenvalue`` is the slower one)

    @property
    def oscillatory(self) -> bool:
        return self.period is not None

    @property
    def overdamped(self) -> bool:
        return len(self.roots) == 2


@dataclass(frozen=True)
class RealRoot:
    """One real root of an overdamped pair: λ [1/s] and its time constant 1/|λ| [s]."""

    eigenvalue: float
    time_constant: float


@dataclass(frozen=True)
class ModalAnalysis:
    modes: tuple[Mode, ...]
    eigenvalues: tuple[complex, ...]
    decoupled: bool
    quartics: tuple[Quartic, ...]

    @property
    def stable(self) -> bool:
        return all(m.stable for m in self.modes)

    def by_name(self, name: str) -> list[Mode]:
        return [m for m in self.modes if m.name == name]


def figures(lam: complex) -> dict[str, float | None]:
    """ω_n, ζ, period, T½, T2, C½ and time constant of one eigenvalue (AEDC missile sensitivity Fig. 5,
    Delta damping 1953 eq 8)."""
    sigma, omega = lam.real, abs(lam.imag)
    wn = abs(lam)
    zeta = -sigma / wn if wn > 0 else 0.0
    period = 2 * math.pi / omega if omega > 0 else None
    t_half = LN2 / -sigma if sigma < 0 else None
    t_double = LN2 / sigma if sigma > 0 else None
    cycles = t_half / period if (t_half is not None and period is not None) else None
    tau = 1.0 / abs(sigma) if (omega == 0 and sigma != 0) else None
    return {"wn": wn, "zeta": zeta, "period": period, "t_half": t_half, "t_double": t_double,
            "cycles_to_half": cycles, "time_constant": tau}


def _scale_vector(V: float) -> NDArray[np.float64]:
    s = np.ones(8)
    s[:3] = 1.0 / V
    s[3:6] = RATE_TIME
    return s


def _participations(vectors: CArray) -> NDArray[np.float64]:
    """Per column: the longitudinal share of its energy |v|² (at most 1; 0 for a zero column)."""
    energy = np.abs(vectors) ** 2
    totals = energy.sum(axis=0)
    lon = energy[list(LONGITUDINAL)].sum(axis=0)
    return np.where(totals > 0, np.minimum(1.0, lon / np.where(totals > 0, totals, 1.0)), 0.0)


def _is_real(lam: complex) -> bool:
    return abs(lam.imag) <= 1e-9 * max(1.0, abs(lam))


def _select(eigvals: CArray, eigvecs: CArray) -> list[tuple[complex, CArray]]:
    """One representative per conjugate pair (ω > 0) and every real root."""
    out = []
    for i, lam in enumerate(eigvals):
        lam_c = complex(lam)
        if _is_real(lam_c):
            out.append((complex(lam_c.real, 0.0), np.real_if_close(eigvecs[:, i]).astype(np.complex128)))
        elif lam_c.imag > 0:
            out.append((lam_c, eigvecs[:, i]))
    return out


def classify(eigvals: CArray, scaled_vectors: CArray, threshold: float = PARTICIPATION_THRESHOLD) -> list[tuple[str, bool]]:
    """Mode names (docs/conventions.md, Mode naming) for selected eigenvalues and their *scaled* eigenvectors (columns).

    Returns ``(name, aperiodic)`` per eigenvalue. Depends only on the eigenvalues and the direction of each
    eigenvector, never on the order LAPACK returns them in.
    """
    n = len(eigvals)
    names: list[tuple[str, bool]] = [("coupled", False)] * n
    shares = _participations(scaled_vectors).tolist()
    lon = [i for i in range(n) if shares[i] >= threshold]
    lat = [i for i in range(n) if 1.0 - shares[i] >= threshold]

    def roots(i: int) -> int:
        return 1 if _is_real(complex(eigvals[i])) else 2

    # longitudinal: the two fastest roots are the short period, the rest the phugoid
    count = 0
    for i in sorted(lon, key=lambda i: (-abs(eigvals[i]), eigvals[i].real)):
        name = "short_period" if count < 2 else "phugoid"
        names[i] = (name, roots(i) == 1)
        count += roots(i)
    # lateral: complex pairs are dutch roll unless dominated by p and φ with small v and r (roll-spiral)
    pairs = [i for i in lat if roots(i) == 2]
    reals = sorted((i for i in lat if roots(i) == 1), key=lambda i: (-abs(eigvals[i]), eigvals[i].real))

    def yaw_share(i: int) -> float:
        vec = np.abs(scaled_vectors[list(LATERAL), i]) ** 2  # v, p, r, φ
        return float((vec[0] + vec[2]) / vec.sum())

    dutch = [i for i in pairs if yaw_share(i) >= 0.2]
    for i in pairs:
        names[i] = ("dutch_roll", False) if i in dutch else ("roll_spiral", False)
    if pairs and not dutch:  # no pair carries sideslip: the one with most of it is still the dutch roll
        best = max(pairs, key=yaw_share)
        names[best] = ("dutch_roll", False)
    if len(reals) >= 3 and not pairs:  # the dutch roll has split into two real roots (AEDC missile sensitivity §4.2.1)
        names[reals[0]] = ("roll", True)
        names[reals[-1]] = ("spiral", True)
        for i in reals[1:-1]:
            names[i] = ("dutch_roll", True)
    elif len(reals) >= 2:
        names[reals[0]] = ("roll", True)
        names[reals[-1]] = ("spiral", True)
        for i in reals[1:-1]:
            names[i] = ("coupled", True)
    elif len(reals) == 1:
        i = reals[0]
        names[i] = ("roll", True) if abs(eigvals[i]) >= 1.0 else ("spiral", True)
    return names


def _charpoly4(M: NDArray[np.float64]) -> list[float]:
    """Characteristic polynomial [1, c1, c2, c3, c4] of a square matrix (Faddeev-LeVerrier recursion)."""
    n = M.shape[0]
    coeffs = [1.0]
    Mk = np.zeros_like(M)
    eye = np.eye(n)
    for k in range(1, n + 1):
        Mk = M @ Mk + coeffs[-1] * eye
        coeffs.append(float(-np.trace(M @ Mk) / k))
    return coeffs


def _quartics(A: NDArray[np.float64]) -> tuple[bool, tuple[Quartic, ...]]:
    lon, lat = list(LONGITUDINAL), list(LATERAL)
    scale = max(1.0, float(np.abs(A).max()))
    off = max(float(np.abs(A[np.ix_(lon, lat)]).max()), float(np.abs(A[np.ix_(lat, lon)]).max()))
    if off > 1e-12 * scale:
        return False, ()
    out = []
    for block, idx in (("longitudinal", lon), ("lateral", lat)):
        a, b, c, d, e = _charpoly4(A[np.ix_(idx, idx)])
        out.append(Quartic(block, a, b, c, d, e, b * c * d - a * d * d - b * b * e))  # Delta damping 1953 Routh R
    return True, tuple(out)


def analyse(model: LinearModel, threshold: float = PARTICIPATION_THRESHOLD) -> ModalAnalysis:
    """Eigenvalues, named modes, participation, eigenvectors and (if decoupled) the quartics."""
    eigvals, eigvecs = linalg.eig(model.A)
    selected = _select(eigvals, eigvecs)
    scale = _scale_vector(model.V)
    scaled = np.column_stack([vec * scale for _, vec in selected]) if selected else np.zeros((8, 0), complex)
    lams = np.array([lam for lam, _ in selected])
    names = classify(lams, scaled, threshold)
    loose = classify(lams, scaled, 0.5 + 1e-12)
    modes = []
    for k, (lam, _) in enumerate(selected):
        vec = scaled[:, k]
        j = int(np.argmax(np.abs(vec)))
        vec = vec / vec[j]  # largest scaled component = 1 at phase 0
        f = figures(lam)
        name, aperiodic = names[k]
        mags, phases = np.abs(vec).tolist(), np.degrees(np.angle(vec)).tolist()
        comps = tuple(EigenComponent(SCALED_STATES[i], mags[i], phases[i]) for i in range(len(STATES)))
        modes.append(Mode(name=name, eigenvalue=lam, wn=float(f["wn"] or 0.0), zeta=float(f["zeta"] or 0.0),
                          period=f["period"], t_half=f["t_half"], t_double=f["t_double"],
                          cycles_to_half=f["cycles_to_half"], time_constant=f["time_constant"],
                          longitudinal_participation=float(_participations(vec[:, None])[0]), aperiodic=aperiodic and name in (
                              "short_period", "phugoid", "dutch_roll"),
                          stable=lam.real < 0, eigenvector=comps,
                          resembles=loose[k][0] if name == "coupled" and loose[k][0] != "coupled" else None))
    modes = _overdamped_pairs(modes)
    order = {"short_period": 0, "phugoid": 1, "dutch_roll": 2, "roll": 3, "spiral": 4, "roll_spiral": 5, "coupled": 6}
    modes.sort(key=lambda m: (order[m.name], -m.wn))
    decoupled, quartics = _quartics(model.A)
    return ModalAnalysis(modes=tuple(modes), eigenvalues=tuple(complex(x) for x in eigvals), decoupled=decoupled,
                         quartics=quartics)


OSCILLATORY_NAMES = ("short_period", "phugoid", "dutch_roll")


def _overdamped_pairs(modes: list[Mode]) -> list[Mode]:
    """A named oscillatory mode that has split into two real roots λ₁, λ₂ of one sign becomes one mode: the
    quadratic (s − λ₁)(s − λ₂) = s² + 2ζω_n s + ω_n², so ω_n = √(λ₁λ₂) and ζ = −(λ₁ + λ₂)/(2√(λ₁λ₂)), |ζ| ≥ 1
    (docs/conventions.md, Overdamped pairs; Nelson 1998 §4.3 for the quadratic of the short period). Its
    eigenvalue, eigenvector and T½ / T2 are those of the slower root, which the response shows last; both roots are
    listed with their time constants. A pair with a root either side of zero (λ₁λ₂ < 0) has no real ω_n and stays
    two real roots."""
    out = [m for m in modes if not (m.name in OSCILLATORY_NAMES and m.aperiodic)]
    for name in OSCILLATORY_NAMES:
        reals = [m for m in modes if m.name == name and m.aperiodic]
        l1, l2 = (m.eigenvalue.real for m in reals) if len(reals) == 2 else (0.0, 0.0)
        if len(reals) != 2 or not l1 * l2 > 0:
            out.extend(reals)
            continue
        slow, fast = sorted(reals, key=lambda m: abs(m.eigenvalue.real))
        wn = math.sqrt(l1 * l2)
        roots = tuple(RealRoot(m.eigenvalue.real, 1.0 / abs(m.eigenvalue.real)) for m in (fast, slow))
        rising = max(l1, l2)
        out.append(Mode(name=name, eigenvalue=slow.eigenvalue, wn=wn, zeta=-(l1 + l2) / (2.0 * wn), period=None,
                        t_half=LN2 / -slow.eigenvalue.real if rising < 0 else None,
                        t_double=LN2 / rising if rising > 0 else None, cycles_to_half=None, time_constant=None,
                        longitudinal_participation=slow.longitudinal_participation, aperiodic=True,
                        stable=rising < 0, eigenvector=slow.eigenvector, roots=roots))
    return out


# Which state an equation drives and which state a variable is: a derivative C_{row}_{var} (or a dimensional
# X_u-style name) connects the two (docs/conventions.md "No silent zeros").
INVOLVEMENT = 0.05  # a mode involves a derivative when both its states carry ≥ 5 % of the largest scaled component
_ROW_STATE = {"CL": "w", "CZ": "w", "CN": "w", "CD": "u", "CX": "u", "CA": "u", "CY": "v", "Cl": "p", "Cm": "q",
              "Cn": "r", "X": "u", "Y": "v", "Z": "w", "L": "p", "M": "q", "N": "r"}
_VAR_STATE = {"u": "u", "mach": "u", "alpha": "w", "alphadot": "w", "beta": "v", "betadot": "v", "p": "p", "q": "q",
              "r": "r", "v": "v", "w": "w", "udot": "u", "wdot": "w"}


def derivative_states(name: str) -> tuple[str, str] | None:
    """(state of the equation, state of the variable) of a derivative; None for control or unknown names."""
    row, sep, var = name.partition("_")
    if not sep:  # dimensional: first letter is the force or moment, the rest the variable
        row, var = name[:1], name[1:]
    if row not in _ROW_STATE or var not in _VAR_STATE:
        return None
    return _ROW_STATE[row], _VAR_STATE[var]


def involved(mode: Mode, names: Iterable[str], threshold: float = INVOLVEMENT) -> list[str]:
    """The derivatives among ``names`` whose two states both carry at least ``threshold`` of the mode's largest
    scaled eigenvector component (the vector is normalised so that component is 1)."""
    mags = {STATES[i]: c.magnitude for i, c in enumerate(mode.eigenvector)}
    out = []
    for n in names:
        states = derivative_states(n)
        if states is not None and all(mags.get(s, 0.0) >= threshold for s in states):
            out.append(n)
    return out
