"""The vortex lattice's mesh and kernels (docs/estimation.md, "The methods"): a flat planform (its true outline,
``Panel.outline``) divided into strips and chordwise panels, each a horseshoe vortex with its bound leg on the
panel's quarter-chord line and its trailing legs to infinity downstream; the normal velocity its unit vortices
induce at every control point (Biot-Savart for straight segments in the plane, the semi-infinite legs in closed
form). Compressibility by the Prandtl-Glauert transformation: the planform is stretched chordwise by 1/β (Katz &
Plotkin, docs/references.md). ``app.aerodynamics.vortex`` solves it for each motion.

Lengths [m]; pure numpy.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from app.aerodynamics.planform import Panel


class Rays(NamedTuple):
    """From every control point p (n) to every point q of a set (m) in the plane z = 0: p − q and its unit
    vector, (n, m) each; a set's rays serve every segment that starts or ends on it."""

    dx: np.ndarray
    dy: np.ndarray
    ux: np.ndarray
    uy: np.ndarray
    norm: np.ndarray

    def columns(self, index: slice | np.ndarray) -> Rays:
        return Rays(*(f[:, index] for f in self))


def rays(p: np.ndarray, q: np.ndarray) -> Rays:
    dx = p[:, None, 0] - q[None, :, 0]
    dy = p[:, None, 1] - q[None, :, 1]
    norm = np.sqrt(dx * dx + dy * dy)
    return Rays(dx, dy, dx / norm, dy / norm, norm)


def segments_w(r1: Rays, r2: Rays, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Normal (z) velocity at the control points induced by unit-strength vortex segments a→b (m, 2) in their
    plane, by Biot-Savart's law for a straight segment (in the plane the cross product r₁×r₂ has its z component
    only): r₀·(r₁/|r₁| − r₂/|r₂|)/(4π (r₁×r₂)_z), with the rays ``r1`` to the a's and ``r2`` to the b's: (n, m)."""
    cz = r1.dx * r2.dy - r1.dy * r2.dx
    r0x = (b[:, 0] - a[:, 0])[None, :]
    r0y = (b[:, 1] - a[:, 1])[None, :]
    dot = r0x * (r1.ux - r2.ux) + r0y * (r1.uy - r2.uy)
    with np.errstate(divide="ignore", invalid="ignore"):
        # on a segment's line (sin of the angle between r₁ and r₂ below 1e-9, whatever the length unit): nothing
        out: np.ndarray = np.where(np.abs(cz) > 1e-9 * r1.norm * r2.norm, dot / (4.0 * math.pi * cz), 0.0)
    return out


def semi_infinite_w(r: Rays, ex: float, ey: float) -> np.ndarray:
    """Normal velocity at the control points of unit vortices from each point of a set (the rays ``r`` to it)
    to infinity along the unit vector (ex, ey): the segment's law as its far end recedes, r₂/|r₂| → −e,
    −(1 + e·r₁/|r₁|)/(4π (r₁×e)_z); nothing on the line."""
    cz = r.dx * ey - r.dy * ex
    with np.errstate(divide="ignore", invalid="ignore"):
        out: np.ndarray = np.where(np.abs(cz) > 1e-9 * r.norm, -(1.0 + ex * r.ux + ey * r.uy) / (4.0 * math.pi * cz),
                                   0.0)
    return out


class Mesh(NamedTuple):
    """The lattice of a flat wing, chordwise stretched by 1/β: bound legs a→b, the trailing edge behind each of
    their ends, and control points (stretched x, y) [m], strip widths and control-point stations y [m], and β."""

    a: np.ndarray
    b: np.ndarray
    a_te: np.ndarray
    b_te: np.ndarray
    ctrl: np.ndarray
    width: np.ndarray
    y: np.ndarray
    beta: float
    rays_a: Rays
    rays_b: Rays
    rays_a_te: Rays
    rays_b_te: Rays
    rays_te: Rays  # to the trailing edge at each strip edge (n, strips + 1)
    strip: np.ndarray  # each unknown's strip


def build_mesh(panel: Panel, mach: float, n_span: int, n_chord: int) -> Mesh:
    beta = math.sqrt(1.0 - mach * mach)
    s = panel.semispan
    # spanwise edges, cosine-spaced (fine at the tips), both halves
    half = s * (1.0 - np.cos(np.linspace(0.0, math.pi / 2.0, n_span + 1)))
    edges = np.concatenate([-half[::-1], half[1:]])

    y0, y1 = edges[:-1, None], edges[1:, None]  # each strip's edges, one row per strip
    ym = 0.5 * (y0 + y1)
    f0 = np.arange(n_chord)[None, :] / n_chord  # each chordwise panel's leading edge, one column per panel
    f1 = (np.arange(n_chord)[None, :] + 1) / n_chord
    fq, fc = f0 + 0.25 * (f1 - f0), f0 + 0.75 * (f1 - f0)  # its quarter- and three-quarter-chord points
    ones = np.ones_like(f0)

    ys, les, chords = panel.outline()

    def le(y: np.ndarray) -> np.ndarray:
        out: np.ndarray = np.interp(np.abs(y), ys, les) / beta  # leading edge from the apex, stretched by 1/β
        return out

    def chord(y: np.ndarray) -> np.ndarray:
        out: np.ndarray = np.interp(np.abs(y), ys, chords) / beta
        return out

    def points(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """(rows × panels, 2): row-major, the order of the unknowns."""
        return np.stack([x.ravel(), (y * ones).ravel()], axis=1)

    ctrl = points(le(ym) + fc * chord(ym), ym)
    # the bound legs' ends at every strip edge: the a ends of strip k are its edge k, the b ends edge k + 1, so one
    # set of points and of rays to it serves both (slices, no copies)
    ye = edges[:, None]
    ends = points(le(ye) + fq * chord(ye), ye)
    bound = rays(ctrl, ends)
    m = len(edges) - 1
    a_ends, b_ends = slice(0, m * n_chord), slice(n_chord, None)
    te = np.stack([le(edges) + chord(edges), edges], axis=1)
    rays_te = rays(ctrl, te)
    strip = np.repeat(np.arange(m), n_chord)
    return Mesh(ends[a_ends], ends[b_ends], te[strip], te[strip + 1], ctrl, ((y1 - y0) * ones).ravel(),
                (ym * ones).ravel(), beta, bound.columns(a_ends), bound.columns(b_ends), rays_te.columns(strip),
                rays_te.columns(strip + 1), rays_te, strip)


def on_wing(mesh: Mesh) -> np.ndarray:
    """Normal velocity at every control point of the part of unit horseshoes on the wing: the trailing legs'
    run from the trailing edge to a, the bound leg a→b, and b to the trailing edge."""
    a, b, ra, rb = mesh.a, mesh.b, mesh.rays_a, mesh.rays_b
    out: np.ndarray = (segments_w(mesh.rays_a_te, ra, mesh.a_te, a) + segments_w(ra, rb, a, b)
                       + segments_w(rb, mesh.rays_b_te, b, mesh.b_te))
    return out


def wake(mesh: Mesh, skew: float) -> np.ndarray:
    """Normal velocity at every control point of the trailing legs from the trailing edge to infinity downstream,
    along (cos ψ, −sin ψ), ψ = ``skew``: the b leg runs out from the trailing edge, the a leg in to it."""
    edge = semi_infinite_w(mesh.rays_te, math.cos(skew), -math.sin(skew))  # one leg from each strip edge
    out: np.ndarray = edge[:, mesh.strip + 1] - edge[:, mesh.strip]
    return out


def influence(mesh: Mesh, skew: float = 0.0) -> np.ndarray:
    """The whole horseshoes' normal velocity at every control point: ``on_wing`` and ``wake`` at ``skew``."""
    out: np.ndarray = on_wing(mesh) + wake(mesh, skew)
    return out
