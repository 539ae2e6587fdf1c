"""The side force of a vertical tail in sideslip with the horizontal tail beside it, by a vortex lattice in three
dimensions (docs/estimation.md, "The lateral derivatives"): the lifting-surface problem behind DATCOM 5.3.1.1's
end-plate effect of the horizontal tail on the vertical tail's effective aspect ratio (A_v(HB)/A_v(B) and K_H
there), computed for the geometry at hand instead of read from its charts.

The fin (one panel, from its root at ZV up, or down when it hangs below, to its span SSPN) and the horizontal
tail (both halves, flat, at ZH) are divided into strips (cosine-spaced towards the tips) and chordwise panels,
each with a horseshoe vortex on its quarter-chord line and trailing legs to far downstream along x; the normal
velocity at each three-quarter-chord point is zero with the sideslip's (Katz & Plotkin, docs/references.md). The
sideslip wets only the fin; the horizontal tail carries the antisymmetric load the fin induces on it, which raises
the fin's own load as an end plate does, at the root, the tip or (a cruciform tail) where its plane cuts the
fin. Compressibility by the Prandtl-Glauert stretch of x by 1/β, as in ``app.aerodynamics.vortex``. The body is
not modelled (its end-plate effect is DATCOM 5.3.1.1's A_v(B)/A_v chart, not written here).

Lengths [m]; pure numpy.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import replace

import numpy as np

from app.aerodynamics.planform import Panel

FAR = 1000.0  # trailing legs end this many fin spans downstream


def _segments(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Velocity (n, m, 3) at points ``p`` (n, 3) induced by unit-strength straight vortex segments a→b (m, 3),
    Biot-Savart's law: (r₁ × r₂)/|r₁ × r₂|² r₀·(r₁/|r₁| − r₂/|r₂|)/(4π)."""
    r1 = p[:, None, :] - a[None, :, :]
    r2 = p[:, None, :] - b[None, :, :]
    cross = np.cross(r1, r2)
    c2 = (cross ** 2).sum(axis=2)
    n1 = np.linalg.norm(r1, axis=2)
    n2 = np.linalg.norm(r2, axis=2)
    r0 = (b - a)[None, :, :]
    dot = (r0 * (r1 / n1[..., None] - r2 / n2[..., None])).sum(axis=2)
    with np.errstate(divide="ignore", invalid="ignore"):
        # on a segment's line (sin of the angle between r₁ and r₂ below 1e-9, whatever the length unit): nothing
        k = np.where(c2 > (1e-9 * n1 * n2) ** 2, dot / (4.0 * math.pi * c2), 0.0)
    out: np.ndarray = cross * k[..., None]
    return out


def _cosine(n: int) -> np.ndarray:
    """n + 1 stations from 0 to 1, fine towards both ends (the root, where the surfaces meet, and the tip)."""
    out: np.ndarray = 0.5 * (1.0 - np.cos(np.linspace(0.0, math.pi, n + 1)))
    return out


def _strips(panel: Panel, beta: float, n_span: int, n_chord: int, vertical: bool, up: bool,
            halves: tuple[float, ...], split: float | None = None) -> tuple[list[np.ndarray], ...]:
    """Bound-leg ends, control points and normals of ``panel``'s lattice (stretched x): a fin (``vertical``) in
    the plane y = 0 from its root at z = panel.z, or a flat surface in the plane z = panel.z, one half per sign
    in ``halves``; ``split`` (a fraction of the span) puts a strip edge there, where another surface meets it."""
    tan_le, s = panel.tan_sweep(0.0), panel.semispan
    a_pts, b_pts, ctrl, normal = [], [], [], []
    if split is None:
        stations = _cosine(n_span) * s
    else:  # as many strips below the junction as above it, each part cosine-spaced
        stations = np.concatenate([_cosine(n_span) * split * s, split * s + _cosine(n_span)[1:] * (1 - split) * s])
    for sign in halves:
        for t0, t1 in itertools.pairwise(stations.tolist()):
            tm = 0.5 * (t0 + t1)

            def point(t: float, f: float, sign: float = sign) -> np.ndarray:
                chord = panel.root_chord - (panel.root_chord - panel.tip_chord) * t / s
                x = (panel.x_apex + t * tan_le + f * chord) / beta
                if vertical:
                    return np.array([x, 0.0, panel.z + (t if up else -t)])
                return np.array([x, sign * t, panel.z])

            for j in range(n_chord):
                f0, f1 = j / n_chord, (j + 1) / n_chord
                fq, fc = f0 + 0.25 * (f1 - f0), f0 + 0.75 * (f1 - f0)
                # the bound leg from the inboard end to the outboard one on the right half and the fin
                p0, p1 = point(t0, fq), point(t1, fq)
                a_pts.append(p0 if sign > 0 else p1)
                b_pts.append(p1 if sign > 0 else p0)
                ctrl.append(point(tm, fc))
                normal.append(np.array([0.0, 1.0, 0.0]) if vertical else np.array([0.0, 0.0, 1.0]))
    return a_pts, b_pts, ctrl, normal


SNAP = 0.03  # a horizontal tail within this fraction of the fin's span of its root or tip is taken as there


def junction(fin: Panel, tail: Panel | None, up: bool = True) -> tuple[Panel | None, float | None, str]:
    """Where the horizontal tail meets the fin: the tail (moved onto the fin's root or tip plane when it lies
    within SNAP of it), the fraction of the fin's span where its plane cuts the fin (None at the root or tip or
    clear of it), and a word for the notes: "root", "tip", "cruciform", "apart" or "none"."""
    if tail is None:
        return None, None, "none"
    direction = 1.0 if up else -1.0
    t = (tail.z - fin.z) * direction / fin.semispan
    if abs(t) <= SNAP:
        return replace(tail, z=fin.z), None, "root"
    if abs(t - 1.0) <= SNAP:
        return replace(tail, z=fin.z + direction * fin.semispan), None, "tip"
    if 0.0 < t < 1.0:
        return tail, t, "cruciform"
    return tail, None, "apart"


def fin_side_force_slope(fin: Panel, tail: Panel | None, mach: float = 0.0, up: bool = True, n_span: int = 8,
                         n_chord: int = 4) -> float:
    """−dC_Y/dβ [1/rad] of the fin ``fin`` (the $VTPLNF planform: SSPN its span from its root) referred to its
    own one-panel area (CHRDR + CHRDTP) SSPN/2, with the horizontal tail ``tail`` (both halves, placed by
    ``junction``) beside it, or alone; thin-airfoil sections (κ = 1)."""
    beta = math.sqrt(1.0 - mach * mach)
    plate, split, _ = junction(fin, tail, up)
    a_pts, b_pts, ctrl, normal = _strips(fin, beta, n_span, n_chord, True, up, (1.0,), split)
    n_fin = len(ctrl)
    if plate is not None:
        more = _strips(plate, beta, n_span, n_chord, False, True, (1.0, -1.0))
        for acc, extra in zip((a_pts, b_pts, ctrl, normal), more, strict=True):
            acc.extend(extra)
    a, b, cp, nrm = (np.array(v) for v in (a_pts, b_pts, ctrl, normal))
    far = np.array([FAR * fin.semispan, 0.0, 0.0])
    vel = _segments(cp, a + far, a) + _segments(cp, a, b) + _segments(cp, b, b + far)
    influence = (vel * nrm[:, None, :]).sum(axis=2)
    # the sideslip β = 1 rad: the stream's normal component −1 on the fin (the wind from the right), 0 elsewhere
    rhs = np.zeros(len(cp))
    rhs[:n_fin] = 1.0
    gamma = np.linalg.solve(influence, rhs)
    # the Kutta-Joukowski side force ρ V∞ × Γ l on the fin's bound legs (ρ = V = 1): −Γ l_z, with q∞ = 1/2
    lz = (b - a)[:n_fin, 2]
    side = float(-(gamma[:n_fin] * lz).sum())
    area = (fin.root_chord + fin.tip_chord) * fin.semispan / 2.0
    return -side / (0.5 * area)


def fin_side_force_slope_converged(fin: Panel, tail: Panel | None, mach: float = 0.0, up: bool = True,
                                   n_span: int = 8, n_chord: int = 4) -> float:
    """``fin_side_force_slope`` extrapolated to an infinitely fine spanwise division (Richardson, from n_span and
    2 n_span strips, as ``app.aerodynamics.vortex.converged``)."""
    return 2.0 * fin_side_force_slope(fin, tail, mach, up, 2 * n_span, n_chord) \
        - fin_side_force_slope(fin, tail, mach, up, n_span, n_chord)
