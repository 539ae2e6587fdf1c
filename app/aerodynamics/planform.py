"""Straight-tapered planforms and bodies of revolution as the DATCOM methods use them (docs/estimation.md,
"Geometry the methods use").

A planform is given DATCOM's way (``$WGPLNF``, ``$HTPLNF``, ``$VTPLNF``): theoretical root chord at the centreline
``CHRDR``, tip chord ``CHRDTP``, theoretical semispan ``SSPN`` and exposed semispan ``SSPNE`` (from the body side to
the tip), the sweep ``SAVSI`` of the chord line at fraction ``CHSTAT``. The derived quantities are those of the
USAF DATCOM's Section 2.2.2 (planform parameters): taper λ = c_t/c_r, area S = (c_r + c_t) s, span b = 2 s, aspect
ratio A = b²/S, mean aerodynamic chord c̄ = ⅔ c_r (1 + λ + λ²)/(1 + λ), its spanwise station
ȳ = (s/3)(1 + 2λ)/(1 + λ), and the sweep of any other chord line,
tan Λ_n = tan Λ_m − (4/A) (n − m)(1 − λ)/(1 + λ). The exposed panel is the part outboard of the body: its root
chord is the theoretical chord at the body side. Lengths in metres [m], angles in radians [rad].

Pure Python and numpy, like ``app.dynamics``: frozen dataclasses in and out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Crank:
    """The true planform of a cranked wing, one half, from its apex [m]: the break's station from the centreline,
    the leading edge's x and the chord there, and the leading edge's x and the chord at the tip. The vortex lattice
    meshes it; the closed-form methods take the straight-tapered equivalent its ``Panel`` describes."""

    y: float
    le: float
    chord: float
    le_tip: float
    chord_tip: float


@dataclass(frozen=True)
class Panel:
    """A straight-tapered planform (both halves): chords [m], semispans [m] from the centreline, sweep [rad]
    of the chord line at fraction ``sweep_chord`` (0 = leading edge), apex at ``x_apex`` [m] from the body nose
    and ``z`` [m] (DATCOM's XW/ZW, XH/ZH, XV/ZV)."""

    root_chord: float
    tip_chord: float
    semispan: float
    semispan_exposed: float
    sweep: float
    sweep_chord: float
    x_apex: float = 0.0
    z: float = 0.0
    crank: Crank | None = None

    @property
    def taper(self) -> float:
        return self.tip_chord / self.root_chord

    @property
    def area(self) -> float:
        return (self.root_chord + self.tip_chord) * self.semispan

    @property
    def span(self) -> float:
        return 2.0 * self.semispan

    @property
    def aspect(self) -> float:
        return self.span ** 2 / self.area

    @property
    def mac(self) -> float:
        lam = self.taper
        return 2.0 / 3.0 * self.root_chord * (1.0 + lam + lam * lam) / (1.0 + lam)

    @property
    def y_mac(self) -> float:
        """Spanwise station of the mean aerodynamic chord [m] from the panel's own root."""
        lam = self.taper
        return self.semispan / 3.0 * (1.0 + 2.0 * lam) / (1.0 + lam)

    def tan_sweep(self, chord_fraction: float) -> float:
        """tan Λ of the line at ``chord_fraction`` of the chord (DATCOM 2.2.2)."""
        lam = self.taper
        return math.tan(self.sweep) - 4.0 / self.aspect * (chord_fraction - self.sweep_chord) * (1.0 - lam) / (1.0 + lam)

    def x_quarter_mac(self) -> float:
        """x [m] of the quarter-chord point of the mean aerodynamic chord (from the body nose)."""
        return self.x_apex + self.y_mac * self.tan_sweep(0.0) + 0.25 * self.mac

    @property
    def body_semiwidth(self) -> float:
        """Where the exposed panel starts [m]: the theoretical semispan less the exposed one."""
        return self.semispan - self.semispan_exposed

    def outline(self) -> tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]]:
        """The half planform the lattice meshes, piecewise linear: stations y from the centreline [m], and the
        leading edge's x from the apex [m] and the chord [m] there (the true one of a cranked wing)."""
        if self.crank is not None:
            c = self.crank
            return (0.0, c.y, self.semispan), (0.0, c.le, c.le_tip), (self.root_chord, c.chord, c.chord_tip)
        return (0.0, self.semispan), (0.0, self.semispan * self.tan_sweep(0.0)), (self.root_chord, self.tip_chord)

    def chart_scaled(self, k: float, beta: float) -> Panel:
        """The planform of DATCOM's chart parameters (7.1.2.1): its quarter-chord line stretched chordwise by 1/β
        and its chords scaled by k (so that its aspect ratio is A/k and its quarter-chord sweep atan(tan Λ/β))."""
        crank = None
        if self.crank is not None:
            c = self.crank

            def le(x_le: float, chord: float) -> float:
                return (x_le + 0.25 * chord) / beta - 0.25 * k * chord

            crank = Crank(c.y, le(c.le, c.chord) - le(0.0, self.root_chord), k * c.chord,
                          le(c.le_tip, c.chord_tip) - le(0.0, self.root_chord), k * c.chord_tip)
        return Panel(root_chord=self.root_chord * k, tip_chord=self.tip_chord * k, semispan=self.semispan,
                     semispan_exposed=self.semispan, sweep=math.atan(self.tan_sweep(0.25) / beta), sweep_chord=0.25,
                     crank=crank)

    def exposed(self) -> Panel:
        """The panel outboard of the body, with the theoretical chord at the body side as its root and its apex
        moved back along the leading edge."""
        y0 = self.body_semiwidth
        root = self.root_chord - (self.root_chord - self.tip_chord) * y0 / self.semispan
        tan_le = self.tan_sweep(0.0)  # the same leading edge: cutting the panel at y0 leaves its sweep alone
        return Panel(root_chord=root, tip_chord=self.tip_chord, semispan=self.semispan_exposed,
                     semispan_exposed=self.semispan_exposed, sweep=math.atan(tan_le), sweep_chord=0.0,
                     x_apex=self.x_apex + y0 * tan_le, z=self.z)


@dataclass(frozen=True)
class Body:
    """A body (DATCOM ``$BODY``): stations x [m] from the nose, its half-widths r [m] there and, when the deck gives
    them, its cross-section areas [m²] (``S``; otherwise those of a body of revolution, π r²). The areas are what
    slender-body theory's lift and moment take (DATCOM 4.2.1.1), the half-widths what the panels meet."""

    x: tuple[float, ...]
    r: tuple[float, ...]
    s: tuple[float, ...] | None = None
    p: tuple[float, ...] | None = None  # [m] perimeters (``P``), when the deck gives them

    @property
    def length(self) -> float:
        return self.x[-1] - self.x[0]

    @property
    def max_diameter(self) -> float:
        """[m] the diameter of the largest cross-section's equivalent circle (the body's own for one of revolution)."""
        if self.s is not None:
            return 2.0 * math.sqrt(max(self.s) / math.pi)
        return 2.0 * max(self.r)

    @property
    def fineness(self) -> float:
        return self.length / self.max_diameter

    def area_at(self, x: float) -> float:
        """Cross-section area [m²] at station ``x`` (linear between the areas given, or in radius)."""
        if self.s is not None:
            return float(np.interp(x, self.x, self.s))
        r = float(np.interp(x, self.x, self.r))
        return math.pi * r * r

    def radius_at(self, x: float) -> float:
        return float(np.interp(x, self.x, self.r))

    def volume_to(self, x_end: float) -> float:
        """Volume [m³] from the nose to ``x_end`` (trapezoids of the cross-section areas at the stations)."""
        xs = [x for x in self.x if x < x_end] + [x_end]
        areas = [self.area_at(x) for x in xs]
        return float(np.trapezoid(areas, xs)) if len(xs) > 1 else 0.0

    @property
    def wetted_area(self) -> float:
        """[m²] the body's surface, the integral of its perimeters (those given, or 2πr) along its length."""
        perimeters = self.p if self.p is not None else tuple(2.0 * math.pi * r for r in self.r)
        return float(np.trapezoid(perimeters, self.x))

    @property
    def max_area(self) -> float:
        return max(self.area_at(x) for x in self.x)
