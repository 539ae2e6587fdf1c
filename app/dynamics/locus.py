"""Root loci as one derivative is swept (AEDC missile sensitivity §4): continuous branches, names along them, crossings.

Branches are joined step to step by optimal assignment (Hungarian method on |λᵢ(k) − λⱼ(k+1)|), never by
sorting, so they do not swap at near-crossings. Neutral stability and ζ crossings do not depend on the branches:
they are bracketed on the count of roots that fail the test at each step and located by Brent's method
(``stability_changes``), so the same crossings are found whatever the number of steps.
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import optimize

from app.dynamics.family import AffineFamily
from app.dynamics.matching import Adjacent
from app.dynamics.matching import unambiguous as _unambiguous
from app.dynamics.modes import _scale_vector, _select, classify

CArray = NDArray[np.complex128]
COARSE_NAMED_STEPS = 17  # names along a branch: computed on this many evenly spaced steps, then bisected


@dataclass(frozen=True)
class Crossing:
    value: float
    branch: int
    mode: str
    kind: str  # "neutral" (Re λ = 0) or "zeta" (ζ = target)
    direction: str  # "destabilising" / "stabilising", or "below" / "above" for ζ
    eigenvalue: complex


@dataclass(frozen=True, eq=False)
class Locus:
    derivative: str
    values: NDArray[np.float64]
    roots: CArray  # (n_steps, 8): column j is branch j
    names: tuple[tuple[str, ...], ...]  # per step, per branch
    nominal_value: float
    nominal_roots: CArray
    nominal_names: tuple[str, ...]
    upper: tuple[bool, ...]  # branch is the ω ≥ 0 member of its pair at the nominal value (or real)
    crossings: tuple[Crossing, ...]


def _follow(family: AffineFamily, name: str, a: float, ra: CArray, b: float, rb: CArray, depth: int = 0) -> CArray:
    """Order ``rb`` (roots at b) to continue ``ra`` (ordered roots at a); where a step moves a root by more than
    a third of the gap to its nearest neighbour the interval is bisected (up to 2⁸ sub-steps)."""
    _, cols = optimize.linear_sum_assignment(np.abs(ra[:, None] - rb[None, :]))
    ordered: CArray = np.asarray(rb[cols], dtype=np.complex128)
    gaps = np.abs(ra[:, None] - ra[None, :]) + np.diag(np.full(len(ra), np.inf))
    if depth < 8 and np.any(np.abs(ordered - ra) > gaps.min(axis=1) / 3):
        m = 0.5 * (a + b)
        rm = np.asarray(np.linalg.eigvals(family.sweep(name, np.array([m]))[0]), dtype=np.complex128)
        mid = _follow(family, name, a, ra, m, rm, depth + 1)
        return _follow(family, name, m, mid, b, rb, depth + 1)
    return ordered


def _compose_prefix(perm: NDArray[np.int64]) -> NDArray[np.int64]:
    """Row i: perm[i] ∘ perm[i-1] ∘ … ∘ perm[0] (x ↦ perm[i][…perm[0][x]]), by doubling (Hillis & Steele 1986,
    "Data parallel algorithms", the scan): log₂(m) batched gathers instead of m steps of Python."""
    out = perm.copy()
    d = 1
    while d < len(out):
        out[d:] = np.take_along_axis(out[d:], out[:-d], axis=1)
        d *= 2
    return out


def _track_from(family: AffineFamily, name: str, values: NDArray[np.float64], raw: CArray, v0: float, r0: CArray,
                adjacent: Adjacent | None = None) -> CArray:
    """Order every step's roots into branches, outwards from ``r0`` at ``v0``: an assignment (``_follow``) at the
    first step and after each ambiguous one, and across each run of unambiguous steps the nearest-root
    permutations composed (the order at a step is the permutation of its step applied to the order before)."""
    out = np.empty_like(raw)
    adjacent = adjacent or Adjacent.of(raw)
    k0 = int(np.searchsorted(values, v0))
    for idx in (np.arange(k0, len(values)), np.arange(k0 - 1, -1, -1)):
        if len(idx) == 0:
            continue
        seq = raw[idx]
        if idx[0] == k0:  # outwards up: the pairs (k, k + 1) from k0
            ok, perm = adjacent.forward[0][k0:], adjacent.forward[1][k0:]
        else:  # outwards down: the pairs (k, k − 1) from k0 − 1, the backward matching of (k − 1, k)
            ok, perm = adjacent.backward[0][:k0 - 1][::-1], adjacent.backward[1][:k0 - 1][::-1]
        # runs: a solved step, then the unambiguous steps after it (ok[t - 1]: step t follows step t - 1 by perm)
        starts = [0, *(np.flatnonzero(~ok) + 1).tolist(), len(idx)]
        prev_v, prev = v0, r0
        for s, e in itertools.pairwise(starts):
            k = idx[s]
            cur = _follow(family, name, prev_v, prev, float(values[k]), raw[k])
            out[k] = prev = cur
            if e > s + 1:
                order = np.abs(seq[s][None, :] - cur[:, None]).argmin(axis=1)
                run = np.take_along_axis(seq[s + 1:e], _compose_prefix(perm[s:e - 1])[:, order], axis=1)
                out[idx[s + 1:e]] = run
                prev = run[-1]
            prev_v = float(values[idx[e - 1]])
    return out


def names_of(A: NDArray[np.float64], V: float, eig: tuple[CArray, CArray] | None = None) -> tuple[CArray, list[str]]:
    """Eigenvalues of one state matrix and the mode name of each (a conjugate shares its partner's name)."""
    w, vecs = np.linalg.eig(A) if eig is None else eig
    sel = _select(w, vecs)
    lams = np.array([lam for lam, _ in sel])
    scaled = np.column_stack([vec * _scale_vector(V) for _, vec in sel])
    named = classify(lams, scaled)
    names = []
    for lam in w:
        j = int(np.argmin(np.abs(lams - complex(lam.real, abs(lam.imag)))))
        names.append(named[j][0])
    return w, names


def _align(reference: CArray, roots: CArray) -> NDArray[np.int64]:
    _, cols = optimize.linear_sum_assignment(np.abs(reference[:, None] - roots[None, :]))
    return np.asarray(cols, dtype=np.int64)


def _names_along(A: NDArray[np.float64], roots: CArray, V: float) -> tuple[tuple[str, ...], ...]:
    """Mode names per step and branch. Named on COARSE_NAMED_STEPS evenly spaced steps, then by bisection
    between neighbours whose names differ until they are adjacent steps, so every change of name is placed
    at the exact step; a step between two equally named steps takes their names. (A name that changes and
    changes back between two coarse steps, within 1/16 of the range, is not seen.)"""
    n = len(roots)
    named: dict[int, tuple[str, ...]] = {}

    def name_steps(steps: list[int]) -> None:
        ws, vs = np.linalg.eig(A[steps])  # one batched LAPACK call per round
        for i, k in enumerate(steps):
            w, nm = names_of(A[k], V, (ws[i], vs[i]))
            named[k] = tuple(nm[c] for c in _align(roots[k], w))

    todo = sorted(set(np.linspace(0, n - 1, min(n, COARSE_NAMED_STEPS)).round().astype(int).tolist()))
    while todo:
        name_steps(todo)
        keys = sorted(named)
        todo = [(a + b) // 2 for a, b in itertools.pairwise(keys) if b - a > 1 and named[a] != named[b]]
    keys = sorted(named)
    out: list[tuple[str, ...]] = []
    for a, b in itertools.pairwise(keys):
        out.extend([named[a]] * (b - a))  # equal names at a and b, or b = a + 1
    out.append(named[keys[-1]])
    return tuple(out)


def root_locus(family: AffineFamily, name: str, values: NDArray[np.float64], V: float,
               zeta_target: float | None = None) -> Locus:
    """Sweep ``name`` over ``values`` [per rad], others nominal; V [m/s] scales the eigenvectors for naming."""
    values = np.asarray(values, dtype=float)
    nominal = float(family.nominal[family.index(name)])
    A = family.sweep(name, values)
    raw = np.asarray(np.linalg.eigvals(A), dtype=np.complex128)
    A0 = family.sweep(name, np.array([nominal]))[0]
    w0, names0 = names_of(A0, V)
    # track outwards from the nominal roots, both ways (values must be increasing)
    if np.any(np.diff(values) <= 0):
        raise ValueError("sweep values must be strictly increasing")
    start = np.asarray(w0, dtype=complex)
    adjacent = Adjacent.of(raw)
    roots = _track_from(family, name, values, raw, nominal, start, adjacent)
    names = _names_along(A, roots, V)
    nominal_names = tuple(names0)
    upper = tuple(bool(z.imag >= -1e-12 * max(1.0, abs(z))) for z in start)
    crossings = _crossings(family, name, values, raw, roots, V, zeta_target, adjacent)
    return Locus(name, values, roots, names, nominal, start, nominal_names, upper, tuple(crossings))


ZERO_TOL = 64 * float(np.finfo(float).eps)  # |Re λ| at most this × the sweep's largest |λ| is zero (rounding)
LOCATE_XTOL = 1e-12  # crossings are located to this × max(|lo|, |hi|) of the sweep (the brief asks 1e-9)


@dataclass(frozen=True)
class _Test:
    """One stability test on a step's eigenvalues: ``score`` is continuous in λ and negative where the test fails
    (Re λ > 0 for "neutral", ζ < target for "zeta"); its k-th smallest value over a step's roots is then a
    continuous function of the swept value whose zeros are the crossings."""

    kind: str
    target: float

    def score(self, w: CArray) -> NDArray[np.float64]:
        if self.kind == "neutral":
            return np.asarray(-w.real, dtype=np.float64)
        return np.asarray(-w.real - self.target * np.abs(w), dtype=np.float64)  # ζ − target, times |λ|


def _eigvals(family: AffineFamily, name: str, x: float) -> CArray:
    return np.asarray(np.linalg.eigvals(family.sweep(name, np.array([x]))[0]), dtype=np.complex128)


def _locate(family: AffineFamily, name: str, test: _Test, a: float, b: float, k: int, tol: float,
            xtol: float) -> tuple[float, complex]:
    """Brent's method on the k-th smallest score (0-based) minus ``tol`` between a and b, where it changes sign."""

    def g(x: float) -> float:
        return float(np.sort(test.score(_eigvals(family, name, x)))[k] + tol)

    ga, gb = g(a), g(b)
    if ga * gb < 0:
        x = float(optimize.brentq(g, a, b, xtol=xtol, rtol=4 * np.finfo(float).eps, maxiter=200))
    else:  # the batched and the single eigenvalue solvers round apart at a grid step that is itself the crossing
        x = a if abs(ga) <= abs(gb) else b
    w = _eigvals(family, name, x)
    lam = complex(w[int(np.argsort(test.score(w), kind="stable")[k])])
    return x, complex(lam.real, abs(lam.imag))


def stability_changes(family: AffineFamily, name: str, values: NDArray[np.float64], raw: CArray,
                      zeta_target: float | None = None, adjacent: Adjacent | None = None
                      ) -> list[tuple[str, float, str, complex]]:
    """Every change of stability (Re λ = 0) and of ζ against ``zeta_target`` along a sweep, found from the
    eigenvalues at each step without branch labels: ``(kind, value [per rad], direction, eigenvalue [1/s])``.

    Per step, the roots that fail the test (Re λ > 0; ζ < target) are counted, with |score| up to ZERO_TOL × the
    sweep's largest |λ| taken as zero, and each root is matched to its nearest at the next step (optimal assignment)
    to see whether its own score changes sign. A step where the count changes, or a root's sign does, brackets
    crossings. Where they all go one way the k-th smallest score is a continuous function of the swept value that
    changes sign there, and Brent's method (Brent 1973, ch. 4) locates each zero to LOCATE_XTOL × max(|lo|, |hi|):
    the same point whatever the grid. Where roots cross both ways between two steps the step is bisected until
    they do not (at most MAX_SPLITS times). A root at zero on a grid step that no such change brackets (the sweep
    ends there, or the root touches the axis and returns) is reported at that step, once. A conjugate pair
    crossing together is one crossing; a ζ crossing is reported only for an oscillatory root (a real root through
    the origin is a neutral point). A root that crosses and crosses back between two steps is seen by no grid."""
    n = len(values)
    if n == 0:
        return []
    # a step whose matrix could not be formed brackets nothing
    finite: NDArray[np.bool_] = np.asarray(np.isfinite(raw).all(axis=1), dtype=np.bool_)
    tol = ZERO_TOL * max(float(np.abs(raw[finite]).max(initial=0.0)), float(np.finfo(float).tiny))
    xtol = LOCATE_XTOL * max(abs(float(values[0])), abs(float(values[-1])), float(values[-1] - values[0]))
    tests = [_Test("neutral", 0.0)] + ([_Test("zeta", float(zeta_target))] if zeta_target is not None else [])
    out: list[tuple[str, float, str, complex]] = []
    for test in tests:
        score = test.score(raw)  # (n, 8)
        failing = (score < -tol).sum(axis=1)
        zero = (np.abs(score) <= tol).sum(axis=1)
        found: list[tuple[float, str, complex]] = []
        turned = _sign_changes(raw, score, tol, adjacent)
        bracketed = np.asarray(((failing[:-1] != failing[1:]) | turned) & finite[:-1] & finite[1:], dtype=np.bool_)
        for i in np.nonzero(bracketed)[0]:
            found.extend(_resolve(family, name, test, float(values[i]), raw[i], float(values[i + 1]), raw[i + 1],
                                  tol, xtol, 0))
        for i in np.nonzero(zero > 0)[0]:
            neighbours = [zero[j] for j in (i - 1, i + 1) if 0 <= j < n]
            if all(zero[i] > z for z in neighbours):  # a root on the axis at this step only
                x = float(values[i])
                w = raw[i]
                lam = complex(w[int(np.argmin(np.abs(test.score(w))))])
                j = i + 1 if i + 1 < n else i - 1  # the root's score at a neighbour says which way it goes
                s_j = float(test.score(raw[j])[int(np.argmin(np.abs(raw[j] - lam)))])
                found.append((x, _direction(test, (s_j < 0) == (j > i)), complex(lam.real, abs(lam.imag))))
        found.sort(key=lambda c: c[0])
        for x, direction, lam in found:
            if test.kind == "zeta" and abs(lam.imag) <= tol:
                continue  # a real root through the origin: a neutral point, reported as such
            if any(kind == test.kind and abs(x - y) <= 10 * xtol for kind, y, _, _ in out):
                continue  # the conjugate partner, or the same root found from the grid and from a bracket
            out.append((test.kind, x, direction, lam))
    out.sort(key=lambda c: c[1])
    return out


MAX_SPLITS = 60  # bisections of one step where roots cross both ways (the step shrinks by 2⁻⁶⁰)
MAX_AMBIGUOUS_SPLITS = 24  # ... or where the nearest-root matching is ambiguous (roots about to meet or split)


def _moves(test: _Test, wa: CArray, wb: CArray, tol: float) -> tuple[int, int]:
    """Roots that start failing and roots that stop failing between two steps, each matched to its nearest."""
    _, cols = optimize.linear_sum_assignment(np.abs(wa[:, None] - wb[None, :]))
    sa, sb = test.score(wa), test.score(wb[cols])
    return int(((sa > tol) & (sb < -tol)).sum()), int(((sa < -tol) & (sb > tol)).sum())


def _sign_changes(raw: CArray, score: NDArray[np.float64], tol: float, adjacent: Adjacent | None = None
                  ) -> NDArray[np.bool_]:
    """Per pair of adjacent steps: does some root's score change sign (roots matched to their nearest, by the
    vectorised test where it is unambiguous and by optimal assignment elsewhere)?"""
    if len(raw) < 2:
        return np.zeros(0, dtype=bool)
    ok, perm = adjacent.forward if adjacent is not None else _unambiguous(raw[:-1], raw[1:])
    nxt = np.take_along_axis(score[1:], perm, axis=1)
    out = np.asarray(((score[:-1] > tol) & (nxt < -tol) | (score[:-1] < -tol) & (nxt > tol)).any(axis=1), dtype=bool)
    for i in np.nonzero(~ok)[0]:
        _, cols = optimize.linear_sum_assignment(np.abs(raw[i][:, None] - raw[i + 1][None, :]))
        sa, sb = score[i], score[i + 1][cols]
        out[i] = bool(((sa > tol) & (sb < -tol) | (sa < -tol) & (sb > tol)).any())
    return out


def _resolve(family: AffineFamily, name: str, test: _Test, a: float, wa: CArray, b: float, wb: CArray, tol: float,
             xtol: float, depth: int) -> list[tuple[float, str, complex]]:
    """The crossings between two steps: located where they all go one way, else after bisecting the step."""
    ca, cb = int((test.score(wa) < -tol).sum()), int((test.score(wb) < -tol).sum())
    up, down = _moves(test, wa, wb, tol)
    # the matching is trusted where every root moves by less than a third of the gap to its nearest neighbour
    clear = bool(_unambiguous(wa[None], wb[None])[0][0]) or depth >= MAX_AMBIGUOUS_SPLITS
    if clear and (up == 0 or down == 0) and (ca != cb or up + down == 0):
        found = []
        for k in range(min(ca, cb), max(ca, cb)):  # the (k+1)-th smallest score changes sign between a and b
            x, lam = _locate(family, name, test, a, b, k, tol, xtol)
            found.append((x, _direction(test, cb > ca), lam))
        # the constant term of the characteristic polynomial, det A = Πλ, changes sign exactly when an odd number of
        # real roots pass zero (a conjugate pair contributes |λ|² > 0): if the crossings found disagree, a pair
        # split and a real root crossed inside the step, and the nearest-root matching was fooled; bisect
        real = sum(abs(lam.imag) <= tol for _, _, lam in found)
        flipped = float(np.prod(wa).real) * float(np.prod(wb).real) < 0
        if test.kind != "neutral" or real % 2 == int(flipped) or depth >= MAX_SPLITS or b - a <= xtol:
            return found
    elif depth >= MAX_SPLITS or b - a <= xtol:
        return []
    if ca == cb and up + down == 0 and depth >= MAX_AMBIGUOUS_SPLITS:
        return []
    m = 0.5 * (a + b)
    wm = _eigvals(family, name, m)
    return [*_resolve(family, name, test, a, wa, m, wm, tol, xtol, depth + 1),
            *_resolve(family, name, test, m, wm, b, wb, tol, xtol, depth + 1)]


def _direction(test: _Test, rising: bool) -> str:
    if test.kind == "neutral":
        return "destabilising" if rising else "stabilising"
    return "below" if rising else "above"


def _crossings(family: AffineFamily, name: str, values: NDArray[np.float64], raw: CArray, roots: CArray, V: float,
               zeta_target: float | None, adjacent: Adjacent | None = None) -> list[Crossing]:
    """The stability changes with the nearest branch and the mode name the classifier gives the crossing root."""
    out: list[Crossing] = []
    for kind, x, direction, lam in stability_changes(family, name, values, raw, zeta_target, adjacent):
        k = int(np.clip(np.searchsorted(values, x), 0, len(values) - 1))
        w, nm = names_of(family.sweep(name, np.array([x]))[0], V)
        mode = nm[int(np.argmin(np.abs(w - lam)))]
        branch = int(np.argmin(np.minimum(np.abs(roots[k] - lam), np.abs(roots[k] - lam.conjugate()))))
        out.append(Crossing(x, branch, mode, kind, direction, lam))
    return out


RATE_SPAN_FACTOR = 4.0  # a rate derivative's default sweep: nominal ± 4·|nominal| (the mode shapes change well inside)
RATE_VARIABLES = ("p", "q", "r", "alphadot", "betadot")


def _is_rate(name: str) -> bool:
    return name.partition("_")[2] in RATE_VARIABLES


def rate_scale(nominal: Mapping[str, float]) -> float | None:
    """The largest |value| among a model's rate derivatives: ``default_range``'s scale for a nominal of zero."""
    return max((abs(v) for k, v in nominal.items() if _is_rate(k)), default=0.0) or None


def default_range(name: str, nominal: float, scale: float | None = None) -> tuple[float, float]:
    """The swept range [per rad] when none is asked, from the nominal value (the one rule: the dashboard sends no
    range unless the user types one). A static derivative: nominal ± max(1, 2·|nominal|). A rate derivative:
    nominal ± 4·|nominal|; at a nominal of zero (not stored, or zero in the source) ± 4·``scale``, the largest
    |nominal| among the model's rate derivatives, so a light aircraft (|Cm_q| ~ 10) is swept over tens and a
    missile (|Cm_q| ~ 300) over about a thousand; without a scale, AEDC missile sensitivity's own sweep (§4):
    ±1000 for moment rate derivatives, ±500 for force and cross-coupling ones."""
    coef, _, var = name.partition("_")
    if not _is_rate(name):
        span = max(1.0, 2.0 * abs(nominal))
        return (nominal - span, nominal + span)
    if nominal != 0.0:
        span = RATE_SPAN_FACTOR * abs(nominal)
    elif scale:
        span = RATE_SPAN_FACTOR * abs(scale)
    else:
        cross_coupling = (coef in ("Cl", "Cn", "CY") and var in ("q", "alphadot")) or (coef in ("Cm", "CL", "CD") and var in (
            "p", "r", "betadot"))
        span = 1000.0 if coef in ("Cl", "Cm", "Cn") and not cross_coupling else 500.0
    span = max(span, 1.0)
    return (nominal - span, nominal + span)

