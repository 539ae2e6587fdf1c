"""Straight-tapered planforms and bodies of revolution as the DATCOM methods use them (docs/estimation.md,
"Geometry the methods use").

A planform is given DATCOM's way (``$WGPLNF``, ``$HTPLNF``, ``$VTPLNF``): theoretical root chord at the centreline
``CHRDR``, tip chord ``CHRDTP``, theoretical semispan ``SSPN`` and exposed semispan ``SSPNE`` (from the body side to
the tip), the sweep ``SAVSI`` of the chord line at fraction ``CHSTAT``. The derived quantities are those of the
USAF DATCOM's Section 2.2.2 (planform parameters): taper λ = c_t/c_r, area S = (c_r + c_t) s, span b = 2 s, aspect
ratio A = b²/S, mean aerodynamic chord c̄ = ⅔ c_r (1 + λ + λ²)/(1 + λ), its spanwise station
ȳ = (s/3)(1 + 2λ)/(1 + λ), and the sweep of any other chord line,
tan Λ_n = tan Λ_m − (4/A) (n − m)(1 − λ)/(1 + λ). The exposed panel is the part outboard of the body: its root
chord is the theoretical chord at the body side.

A cranked planform (``SSPNOP``, ``CHRDBP``, ``SAVSO``: DATCOM's TYPE 1 with a break, 2 double-delta, 3 cranked) is two
straight-tapered panels; its quantities are those Digital DATCOM's planform routine computes for it (WTGEOM, datcom.f
lines 49303-49425): the area the sum of the panels', the aspect ratio b²/S, the mean aerodynamic chord and its
station the panels' area-weighted (the true ones), the x of the quarter-MAC the area-weighted quarter-MACs', and the
sweep of each chord line the equivalent one, cos Λ_n = (S_i cos Λ_n,i + S_o cos Λ_n,o)/(S_i + S_o) over the
exposed panels' areas (lines 49356-49376); the taper ratio c_t/c_r (A(118), A(27)). Lengths in metres [m], angles in
radians [rad].

Pure Python and numpy, like ``app.dynamics``: frozen dataclasses in and out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from app.aerodynamics.charts import LINEAR, QUADRATIC, chart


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
    planform_type: int = 1  # DATCOM's TYPE: 1 straight-tapered (with or without a break), 2 double-delta, 3 cranked

    @property
    def taper(self) -> float:
        return self.tip_chord / self.root_chord

    def _halves(self) -> tuple[tuple[float, float, float, float, float], ...]:
        """The straight-tapered panels of one half, from the root out: (y of their inner end [m], its leading
        edge's x from the apex [m], its chord [m], their outer end's y and chord) (one panel without a crank)."""
        if self.crank is None:
            return ((0.0, 0.0, self.root_chord, self.semispan, self.tip_chord),)
        c = self.crank
        return ((0.0, 0.0, self.root_chord, c.y, c.chord), (c.y, c.le, c.chord, self.semispan, c.chord_tip))

    def _le_x(self, y: float) -> float:
        ys, les, _ = self.outline()
        return float(np.interp(y, ys, les))

    def _chord(self, y: float) -> float:
        ys, _, chords = self.outline()
        return float(np.interp(y, ys, chords))

    def _parts(self) -> tuple[tuple[float, float, float, float], ...]:
        """Per panel of one half: its area [m²], its MAC [m], its MAC's station [m] and its MAC's leading-edge x [m]
        (DATCOM 2.2.2 for each straight-tapered panel)."""
        out = []
        for y0, _, c0, y1, c1 in self._halves():
            width = y1 - y0
            y_bar = y0 + width / 3.0 * (c0 + 2.0 * c1) / (c0 + c1)
            out.append((0.5 * (c0 + c1) * width, 2.0 / 3.0 * (c0 * c0 + c0 * c1 + c1 * c1) / (c0 + c1), y_bar,
                        self._le_x(y_bar)))
        return tuple(out)

    @property
    def area(self) -> float:
        if self.crank is not None:
            return 2.0 * sum(p[0] for p in self._parts())
        return (self.root_chord + self.tip_chord) * self.semispan

    @property
    def span(self) -> float:
        return 2.0 * self.semispan

    @property
    def aspect(self) -> float:
        return self.span ** 2 / self.area

    @property
    def mac(self) -> float:
        if self.crank is not None:  # the panels' MACs area-weighted (WTGEOM's A(16), A(122))
            parts = self._parts()
            return sum(p[0] * p[1] for p in parts) / sum(p[0] for p in parts)
        lam = self.taper
        return 2.0 / 3.0 * self.root_chord * (1.0 + lam + lam * lam) / (1.0 + lam)

    @property
    def y_mac(self) -> float:
        """Spanwise station of the mean aerodynamic chord [m] from the panel's own root."""
        if self.crank is not None:  # the panels' stations area-weighted (WTGEOM's A(31), A(136))
            parts = self._parts()
            return sum(p[0] * p[2] for p in parts) / sum(p[0] for p in parts)
        lam = self.taper
        return self.semispan / 3.0 * (1.0 + 2.0 * lam) / (1.0 + lam)

    def tan_sweep(self, chord_fraction: float) -> float:
        """tan Λ of the line at ``chord_fraction`` of the chord (DATCOM 2.2.2); of a cranked planform the
        equivalent one, cos Λ the exposed panels' cos Λ area-weighted (WTGEOM, datcom.f lines 49356-49376; the sign
        that of the area-weighted tan Λ, which the program's arccos leaves positive)."""
        if self.crank is not None:
            return self._equivalent_tan(chord_fraction)
        lam = self.taper
        return math.tan(self.sweep) - 4.0 / self.aspect * (chord_fraction - self.sweep_chord) * (1.0 - lam) / (1.0 + lam)

    def panel_tan_sweeps(self, chord_fraction: float) -> tuple[float, ...]:
        """tan Λ of the line at ``chord_fraction`` of each straight-tapered panel of one half, root out."""
        out = []
        for y0, le0, c0, y1, c1 in self._halves():
            out.append((self._le_x(y1) + chord_fraction * c1 - le0 - chord_fraction * c0) / (y1 - y0))
        return tuple(out)

    def panel_areas_exposed(self) -> tuple[float, ...]:
        """[m²] the exposed part of each panel of one half (outboard of ``body_semiwidth``), root out."""
        y_body = self.body_semiwidth
        out = []
        for y0, _, _, y1, _ in self._halves():
            a, b = max(y0, y_body), y1
            out.append(0.5 * (self._chord(a) + self._chord(b)) * (b - a) if b > a else 0.0)
        return tuple(out)

    def _equivalent_tan(self, chord_fraction: float) -> float:
        tans = self.panel_tan_sweeps(chord_fraction)
        areas = self.panel_areas_exposed()
        cos = sum(a / math.sqrt(1.0 + t * t) for a, t in zip(areas, tans, strict=True)) / sum(areas)
        weighted = sum(a * t for a, t in zip(areas, tans, strict=True))
        return math.copysign(math.sqrt(max(1.0 / (cos * cos) - 1.0, 0.0)), weighted)

    def x_quarter_mac(self) -> float:
        """x [m] of the quarter-chord point of the mean aerodynamic chord (from the body nose); of a cranked planform
        the quarter-MAC plus the panels' MAC leading edges' x area-weighted (WTGEOM's A(161), A(195))."""
        if self.crank is not None:
            parts = self._parts()
            return self.x_apex + sum(p[0] * p[3] for p in parts) / sum(p[0] for p in parts) + 0.25 * self.mac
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
        moved back along the leading edge (of a cranked planform cut inboard of its break: still cranked, at the
        break's distance from the body side; cut outboard of it: the outboard panel's part)."""
        y0 = self.body_semiwidth
        if self.crank is not None:
            return self._exposed_cranked(y0)
        root = self.root_chord - (self.root_chord - self.tip_chord) * y0 / self.semispan
        tan_le = self.tan_sweep(0.0)  # the same leading edge: cutting the panel at y0 leaves its sweep alone
        return Panel(root_chord=root, tip_chord=self.tip_chord, semispan=self.semispan_exposed,
                     semispan_exposed=self.semispan_exposed, sweep=math.atan(tan_le), sweep_chord=0.0,
                     x_apex=self.x_apex + y0 * tan_le, z=self.z, planform_type=self.planform_type)

    def _exposed_cranked(self, y0: float) -> Panel:
        c = self.crank
        assert c is not None
        le0, root = self._le_x(y0), self._chord(y0)
        if y0 < c.y:
            crank: Crank | None = Crank(c.y - y0, c.le - le0, c.chord, c.le_tip - le0, c.chord_tip)
            return Panel(root_chord=root, tip_chord=self.tip_chord, semispan=self.semispan_exposed,
                         semispan_exposed=self.semispan_exposed, sweep=math.atan(self.tan_sweep(0.0)), sweep_chord=0.0,
                         x_apex=self.x_apex + le0, z=self.z, crank=crank, planform_type=self.planform_type)
        tan_le = (c.le_tip - le0) / (self.semispan - y0)
        return Panel(root_chord=root, tip_chord=self.tip_chord, semispan=self.semispan_exposed,
                     semispan_exposed=self.semispan_exposed, sweep=math.atan(tan_le), sweep_chord=0.0,
                     x_apex=self.x_apex + le0, z=self.z, planform_type=self.planform_type)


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


def cranked_lift_ratio(panel: Panel, beta: float) -> float:
    """DATCOM 4.1.3.2's factor on the lift-curve slope of a cranked wing (TYPE=3; 1 for the other types): the
    ratio of figure 4.1.3.2-52 at β·A, A the exposed planform's aspect ratio (WTLIFT, datcom.f lines 49533-49534 and
    49590-49597), on the Helmbold slope of the equivalent planform."""
    if panel.planform_type != 3:
        return 1.0
    return chart("4.1.3.2-52_cranked_CLa_ratio")(beta * panel.aspect)


def double_delta_lift(panel: Panel, beta: float, lift_slope: float, alphas: np.ndarray) -> np.ndarray:
    """C_L of a double-delta wing (TYPE=2) at each of ``alphas`` [rad], the angle of its chord plane (α plus the
    incidence; the section's zero lift is not used), on the area ``lift_slope`` [1/rad] is referred to:
    4.1.3.3's lift of a double-delta planform as Digital DATCOM applies it (LIFTCF, datcom.f lines 17359-17393),

        C_L = sign(α) F(|α|, β tan Λ_LE,i) C_Lα (b_i/b)/A_i = sign(α) F C_Lα (c_r + c_b)/(4 s),

    F of figure 4.1.3.3-56's solid curves (the dashed ones are for Mach 0.7 and above), Λ_LE,i the inboard panel's
    leading-edge sweep, b_i/b the inboard panel's share of the span and A_i its aspect ratio 4 s_i/(c_r + c_b)
    (WTGEOM's A(23)/SSPNE and A(5)), C_Lα 4.1.3.2's (WTLIFT's AOUT(101)); ``panel`` the wing as the method sees it
    (its exposed panels, of root chord c_r, chord c_b at the break, semispan s)."""
    if panel.crank is None or panel.crank.y <= 0.0:
        raise ValueError("a double-delta planform needs its inboard panel")
    tan_le = panel.panel_tan_sweeps(0.0)[0]
    f = chart("4.1.3.3-56_double_delta_lift")
    a = np.degrees(np.asarray(alphas, dtype=float))
    values = np.array([f(abs(x), beta * tan_le, below=(QUADRATIC, QUADRATIC), above=(QUADRATIC, LINEAR)) for x in a])
    out: np.ndarray = np.sign(a) * values * lift_slope * (panel.root_chord + panel.crank.chord) / (4.0 * panel.semispan)
    return out


def cranked_break(panel: Panel) -> float:
    """The angle [deg] of the chord plane at which a cranked wing's lift (TYPE=3) leaves 4.1.3.2's straight line:
    figure 4.1.3.3-57 at cot Λ_LE,i of the inboard panel, continued beyond cot Λ_LE,i = 1 (an inboard sweep under
    45°) along the parabola through its last three points, as Digital DATCOM reads it (LIFTCF, datcom.f lines
    17398-17403). ValueError for an inboard panel not swept back (the figure has no value there)."""
    if panel.crank is None or panel.crank.y <= 0.0:
        raise ValueError("a cranked planform needs its inboard panel")
    tan_le = panel.panel_tan_sweeps(0.0)[0]
    if tan_le <= 0.0:
        raise ValueError("figure 4.1.3.3-57 needs an inboard panel swept back")
    return chart("4.1.3.3-57_cranked_break")(1.0 / tan_le, above=(QUADRATIC,))


def cranked_methods_apply(panel: Panel) -> bool:
    """Whether a surface is estimated by 4.1.3.3's and 4.1.5.2's methods for cranked wings: TYPE=3, two panels, and
    a break of figure 4.1.3.3-57 (``cranked_break``, of its exposed panels) at a positive angle; otherwise its
    straight-tapered equivalent's methods apply."""
    if panel.planform_type != 3 or panel.crank is None:
        return False
    try:
        return cranked_break(panel.exposed()) >= 0.0
    except ValueError:
        return False


def cranked_lift(panel: Panel, beta: float, lift_slope: float, alphas: np.ndarray) -> np.ndarray:
    """C_L of a cranked wing (TYPE=3) at each of ``alphas`` [rad], the angle of its chord plane (α plus the
    incidence; the section's zero lift is not used), on the area ``lift_slope`` [1/rad] is referred to: 4.1.3.3's
    lift of a cranked planform as Digital DATCOM applies it (LIFTCF, datcom.f lines 17395-17446),

        C_L = C_Lα α                                                      for α ≤ α_b,
        C_L = C_Lα α_b + [F(α, β tan Λ_LE,i) − F(α_b, β tan Λ_LE,i)] C_Lα (c_r + c_b)/(4 s)    above,

    α_b of figure 4.1.3.3-57 (``cranked_break``), F figure 4.1.3.3-56's solid curves read as the double delta's
    (``double_delta_lift``; quadratic beyond α's ends and below β tan Λ_LE,i's, linear above it), C_Lα 4.1.3.2's
    (WTLIFT's AOUT(101)); ``panel`` the wing as the method sees it (its exposed panels, of root chord c_r, chord
    c_b at the break, semispan s)."""
    brk, crank = cranked_break(panel), panel.crank
    if crank is None:  # pragma: no cover - cranked_break refused it
        raise ValueError("a cranked planform needs its inboard panel")
    x = panel.panel_tan_sweeps(0.0)[0] * beta
    f = chart("4.1.3.3-56_double_delta_lift")

    def curve(a_deg: float) -> float:
        return f(a_deg, x, below=(QUADRATIC, QUADRATIC), above=(QUADRATIC, LINEAR))

    con = (panel.root_chord + crank.chord) / (4.0 * panel.semispan)
    a = np.degrees(np.asarray(alphas, dtype=float))
    above = math.radians(brk) + con * (np.array([curve(v) for v in a]) - curve(brk))
    out: np.ndarray = lift_slope * np.where(a <= brk, np.radians(a), above)
    return out
