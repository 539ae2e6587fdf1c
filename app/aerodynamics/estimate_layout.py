"""The layout of a wing configuration as the estimate's build-up reads it (docs/estimation.md, "The methods"): the
surfaces and body ($WGPLNF, $BODY, $HTPLNF, $VTPLNF, $VFPLNF; a canard configuration as DATCOM's convention has it),
the reference geometry and moment centre (``buildup.reference``), each surface's section lift slopes per Mach at
its exposed-MAC Reynolds number and its zero lift and zero-lift moment (4.1.4.1); and ``Tables``, what the steps of
the build-up (``estimate_longitudinal``, ``estimate_lateral``, ``estimate_drag``) gather Mach by Mach.

Pure Python: frozen dataclasses in and out. Lengths [m], angles [rad] unless named in degrees.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import NamedTuple

from app.aerodynamics.buildup import Reference, ZeroLift, apparent_mass, reference, surface_zero_lift
from app.aerodynamics.cambered_body import planform_slopes
from app.aerodynamics.drag import chord_reynolds
from app.aerodynamics.planform import Body, Panel
from app.aerodynamics.reader import (
    NamelistReader,
    Refused,
    body_reference_length,
    planform_method_body,
    ventral_fin,
)
from app.aerodynamics.section_reader import section_centres, section_slopes, surface_arcl

DERIVATIVES = ("CL_alpha", "Cm_alpha", "CL_q", "Cm_q", "CL_alphadot", "Cm_alphadot")
LATERAL = ("CY_beta", "Cn_beta", "Cl_beta")  # varying with α (app/aerodynamics/lateral.py)
ROTARY = ("Cl_p", "CY_p", "Cn_p", "Cn_r", "Cl_r")  # varying with α (app/aerodynamics/rotary.py)


@dataclass(frozen=True)
class Layout:
    """A wing configuration as the build-up reads it: the surfaces and body, the reference geometry [m, m²] and
    moment centre [m], each surface's section lift slopes [1/rad] per Mach and zero lift [rad]."""

    wing: Panel
    body: Body | None
    tail: Panel | None
    fin: Panel | None
    ventral: Panel | None
    ref: Reference
    dihedral: float  # [rad] the wing's
    tail_dihedral: float  # [rad]
    eta: float  # q_H/q
    wing_slopes: tuple[float, ...]
    tail_slopes: tuple[float, ...]
    fin_slopes: tuple[float, ...]
    ventral_slopes: tuple[float, ...]
    fin_up: bool
    at_zero_w: ZeroLift
    zero_h: float
    cm0: float  # the surfaces' zero-lift moments, referred to S and c̄ (4.1.4.1), the tail's at q_H/q = ``eta``
    k2k1: float  # the body's apparent-mass factor (0 without a body)
    schedule: tuple[float, ...] = ()  # [deg] every α of the case (the downwash's table, 4.4.1)
    delta_y: float | None = None  # [% chord] the wing section's Δy ($WGSCHR DELTAY), for 4.4.1-68A
    body_length: float = 0.0  # [m] DATCOM's l_B (``reader.body_reference_length``)
    body_slopes: tuple[float, float] | None = None  # the body's (C_Lα, C_mα) [1/rad] of its 7.2.1.x terms, if not its own
    canard: bool = False  # DATCOM's canard configuration: $WGPLNF the canard, $HTPLNF the main wing behind it
    incidences: tuple[float, float] = (0.0, 0.0)  # [rad] ALIW, ALIH (canard vortices; a double delta's, cranked wing's ALIW)
    wing_reynolds: tuple[float | None, ...] = ()  # the wing's exposed-MAC Reynolds number per Mach (drag.chord_reynolds)
    tail_reynolds: tuple[float | None, ...] = ()  # the horizontal tail's, likewise
    damping_slope: float = 0.0  # [1/rad] c_lα,M=0 of the wing's C_mq at every Mach: the first Mach's slope × β there
    centres: tuple[tuple[float | None, ...], ...] = ((), ())  # the wing's and tail's section x_ac/c per Mach (4.1.4.2)
    arcl: tuple[float, float] = (3.5, 3.5)  # the wing's and tail's ARCL (4.1.4.2's classification)
    cm0_tail: float = 0.0  # the horizontal tail's zero-lift moment on S and c̄ (4.1.4.1), in ``cm0`` at q_H/q = ``eta``
    zero_w_mach0: float | None = None  # [rad] the wing's low-speed zero lift where the Mach number moves ``zero_w``

    @property
    def zero_w(self) -> float:
        return self.at_zero_w.alpha


def _surfaces(rd: NamelistReader) -> tuple[Panel, Body | None, Panel | None, Panel | None, Panel | None]:
    """The wing, body, horizontal and vertical tails and ventral fin (of a canard configuration, DATCOM's: the canard
    the wing, the main wing the horizontal tail, app/aerodynamics/canard.py); a horizontal surface ahead of the wing
    and smaller than it is refused, naming why."""
    wing = rd.panel("WGPLNF", "XW", "ZW")
    body = rd.body()
    tail = rd.panel("HTPLNF", "XH", "ZH") if rd.has("HTPLNF") else None
    fin = rd.panel("VTPLNF", "XV", "ZV") if rd.has("VTPLNF") else None
    ventral = ventral_fin(rd, fin is not None)
    if tail is not None and tail.x_quarter_mac() < wing.x_quarter_mac():
        raise Refused("SYNTHS", "XH", "the horizontal surface is ahead of the wing: a canard is given as DATCOM's "
                                      "convention has it, the canard as $WGPLNF and the main wing behind it $HTPLNF")
    return wing, body, tail, fin, ventral


def layout(rd: NamelistReader, machs: tuple[float, ...], naca: Mapping[str, str]) -> Layout:
    """The configuration's surfaces, reference geometry ($OPTINS, or the wing's), moment centre ($SYNTHS), section
    slopes (at each surface's exposed-MAC Reynolds number from the deck's RNNUB, ``drag.chord_reynolds``) and zero
    lift, every default assumed noted in the order it is read."""
    wing, body, tail, fin, ventral = _surfaces(rd)
    ref = reference(rd, wing)
    s_ref, c_ref = ref.s_ref, ref.c_ref
    dihedral = math.radians(rd.number("WGPLNF", "DHDADI", 0.0, why="no dihedral"))
    eta = 1.0  # the zero-lift moment's; q_H/q at each α: app/aerodynamics/downwash.py

    def slopes(namelist: str, surface: str, panel: Panel) -> tuple[float, ...]:
        return section_slopes(rd, namelist, machs, surface, naca, chord_reynolds(rd, machs, panel))

    wing_reynolds = chord_reynolds(rd, machs, wing)
    wing_slopes = section_slopes(rd, "WGSCHR", machs, "W", naca, wing_reynolds)
    tail_reynolds = chord_reynolds(rd, machs, tail) if tail is not None else ()
    tail_slopes = section_slopes(rd, "HTSCHR", machs, "H", naca, tail_reynolds) if tail is not None else ()
    fin_slopes = slopes("VTSCHR", "V", fin) if fin is not None else ()
    ventral_slopes = slopes("VFSCHR", "F", ventral) if ventral is not None else ()
    # the angle of attack of each surface's zero lift (section_reader.zero_lift), with the first Mach's section slope
    at_zero_w = surface_zero_lift(rd, "WGPLNF", "WGSCHR", "W", wing, wing_slopes[0], naca, "ALIW")
    at_zero_h = None if tail is None else surface_zero_lift(rd, "HTPLNF", "HTSCHR", "H", tail, tail_slopes[0], naca,
                                                             "ALIH")
    tail_dihedral = math.radians(rd.number("HTPLNF", "DHDADI", 0.0, why="no dihedral")) if tail is not None else 0.0
    # the surfaces' zero-lift moments about their quarter-MAC (4.1.4.1), the exposed panels' referred to S and c̄
    cm0 = at_zero_w.moment * wing.exposed().area * wing.exposed().mac / (s_ref * c_ref)
    cm0_tail = 0.0 if tail is None or at_zero_h is None else \
        at_zero_h.moment * tail.exposed().area * tail.exposed().mac / (s_ref * c_ref)
    cm0 += eta * cm0_tail
    k2k1 = apparent_mass(rd, body) if body is not None else 0.0
    if body is not None:
        rd.notes.append("wing-body moment: the wing alone's normal force on the panels (K_W(B), its incidence's "
                        "k_W(B)) at its centre of pressure (4.1.4.2), the lift carried over onto the body (K_B(W), "
                        "k_B(W)) at its centre (4.3.2.2), K of figures 4.3.1.2-10A/B as the program's tables hold "
                        "them, the body alone's moment (4.2.2.1), as DATCOM's WBCM sums them")
    delta_y = rd.raw("WGSCHR", "DELTAY")
    body_length = 0.0 if body is None else body_reference_length(rd, body)
    # a body given by ZU and ZL: its 7.2.1.x terms on BODOPT's planform slopes (DYNBOD's BODY(101), BODY(121))
    body_slopes = planform_slopes(body, ref.x_cg, s_ref, c_ref) if body is not None and planform_method_body(rd) \
        else None
    canard = tail is not None and tail.area > wing.area  # the larger surface behind: the main wing (DATCOM's canard)
    if canard:
        rd.notes.append("a canard configuration ($HTPLNF larger than $WGPLNF, behind it): the main wing's lift with the "
                        "canard vortices' interference of DATCOM 4.4.1's canard method (at each α, the vortex "
                        "rising with it) in place of a downwash, as its effective dε/dα in the tail methods (4.5.1.1, "
                        "4.5.2.1, 7.4.1.x), its lift and drag at its arm and height in C_m; the main "
                        "wing's C_lp in full (b_W/b_H < 1.5)" + ("" if wing.tip_chord == 0.0 else
                        "; DATCOM gives a canard of non-zero taper no α̇ term of the main wing, the estimate 7.4.1.4's"))
    return Layout(wing, body, tail, fin, ventral, ref, dihedral, tail_dihedral, eta,
                   wing_slopes, tail_slopes, fin_slopes, ventral_slopes, rd.raw("SYNTHS", "VERTUP") is not False,
                   at_zero_w, 0.0 if at_zero_h is None else at_zero_h.alpha, cm0, k2k1,
                   delta_y=delta_y if isinstance(delta_y, float) else None, body_length=body_length,
                   body_slopes=body_slopes, canard=canard,
                   incidences=(math.radians(rd.number("SYNTHS", "ALIW", 0.0, why="DATCOM's default"))
                               if canard or wing.planform_type in (2, 3) else 0.0,
                               math.radians(rd.number("SYNTHS", "ALIH", 0.0, why="DATCOM's default")) if canard else 0.0),
                   wing_reynolds=wing_reynolds, tail_reynolds=tail_reynolds,
                   damping_slope=wing_slopes[0] * math.sqrt(abs(1.0 - machs[0] ** 2)) if machs else 0.0,
                   centres=(section_centres(rd, "WGSCHR", machs, "W", naca, wing_reynolds),
                            () if tail is None else section_centres(rd, "HTSCHR", machs, "H", naca, tail_reynolds)),
                   arcl=(surface_arcl(rd, "WGPLNF"), surface_arcl(rd, "HTPLNF")), cm0_tail=cm0_tail)


class TailLift(NamedTuple):
    """The horizontal tail in the build-up at one Mach, as the power terms (4.6) read it: its C_L on S_ref, the
    downwash ε [deg] and q_H/q at it at each α of the answer, and its own lift slope at the first α [1/rad] on S_ref
    (DATCOM's HT(101): ``pitch.tail_rate_slope``, else the exposed panels' 4.1.3.2 slope)."""

    cl: tuple[float, ...]
    epsilon_deg: tuple[float, ...]
    q_ratio: tuple[float, ...]
    slope: float
    along: tuple[tuple[float, ...], ...] = ()  # C_L, ε [deg], q_H/q at each α of the layout's schedule (4.6)


@dataclass
class Tables:
    """What the build-up gathers Mach by Mach: derivatives constant in α, those varying with it, the drag polar,
    C_L and C_m, and the intermediate quantities (``parts``)."""

    values: dict[str, list[float]] = field(default_factory=lambda: {d: [] for d in DERIVATIVES})
    by_alpha: dict[str, list[tuple[float, ...]]] = field(default_factory=lambda: {d: [] for d in LATERAL + ROTARY})
    drag: dict[str, list[tuple[float, ...]]] = field(default_factory=lambda: {"CD": [], "CD_alpha": []})
    coefficients: dict[str, list[tuple[float, ...]]] = field(default_factory=lambda: {"CL": [], "Cm": []})
    lateral_sections: tuple[str, ...] = ()
    schedule: tuple[float, ...] = ()  # [rad] the whole α schedule, the linear range's α among it (wing_lift)
    linear: tuple[float, ...] = ()  # [deg] the α the answer is given at
    parts: dict[str, list[float]] = field(default_factory=lambda: {k: [] for k in (
        "CLa_WB", "xac_WB", "K_W(B)", "K_B(W)", "CLa_H", "K_H(B)", "K_B(H)", "deps_dalpha", "CLa_W_exposed",
    )})

    per_alpha: dict[str, tuple[float, ...]] = field(default_factory=dict)  # this Mach's terms varying with α
    tail_lift: list[TailLift] = field(default_factory=list)  # per Mach, for the power terms (4.6)
    wing_lift: list[tuple[float, ...]] = field(default_factory=list)  # per Mach, the exposed panels' C_L (4.6)
    # at each α of the layout's schedule
    wing_drag: list[tuple[float, tuple[float, ...]]] = field(default_factory=list)  # per Mach, the wing's flat-plate
    # C_f and its own drag due to lift on S_ref at each α of the schedule, as CDRAG's D(10), D(36…) (4.6.4)

    def part(self, name: str, value: float) -> None:
        self.parts.setdefault(name, []).append(value)
