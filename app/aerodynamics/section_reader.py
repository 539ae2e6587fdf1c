"""The sections of the deck's lifting surfaces for the DATCOM methods (docs/estimation.md, "What is estimated"):
each surface's section lift-curve slope per Mach, its aerodynamic centre and ARCL, its zero lift and zero-lift
moment, from its $xxSCHR namelist or its NACA card, each default noted (the namelists through
``reader.NamelistReader``)."""

from __future__ import annotations

import math
from collections.abc import Mapping

from app.aerodynamics import methods as m
from app.aerodynamics.reader import NamelistReader
from app.aerodynamics.section_shapes import section_shape
from app.aerodynamics.sections import (
    datcom_zero_lift_angle,
    section_centre,
    section_lift_slope,
    zero_lift_angle,
    zero_lift_moment,
)
from app.units import RAD_TO_DEG


def section_slopes(rd: NamelistReader, namelist: str, machs: tuple[float, ...], surface: str,
                   naca: Mapping[str, str], reynolds: tuple[float | None, ...] | None = None) -> tuple[float, ...]:
    """The section lift-curve slope [1/rad] at each Mach: ``CLALPA`` (per degree, one per Mach; the last for
    the rest when fewer are given); else DATCOM 4.1.1.2 on the NACA card's section (``sections.section_lift_slope``,
    at the chord Reynolds number ``reynolds`` of each Mach, 10⁶ where it is None, as Digital DATCOM takes it without
    one); else the empirical mean of NACA sections."""
    given = rd.array(namelist, "CLALPA")
    if given:
        if len(given) < len(machs):
            rd.notes.append(f"${namelist} CLALPA gives {len(given)} value(s) for {len(machs)} Mach numbers: the last "
                            "one used for the rest")
        return tuple(RAD_TO_DEG * given[min(i, len(given) - 1)] for i in range(len(machs)))
    if surface in naca and section_shape(naca[surface]) is not None:
        res = [None if reynolds is None else reynolds[i] for i in range(len(machs))]
        if any(r is None for r in res):
            rd.notes.append(f"{surface} section lift-curve slope at a chord Reynolds number of 10^6 ($FLTCON RNNUB not "
                            "given), as Digital DATCOM takes it without one")
        out = []
        for mach, re_ in zip(machs, res, strict=True):
            slope = section_lift_slope(naca[surface], mach, 1.0e6 if re_ is None else re_)
            assert slope is not None  # the shape is read
            out.append(slope)
        rd.notes.append(f"{surface} section lift-curve slope by DATCOM 4.1.1.2 on the NACA {naca[surface]} section: "
                        "Weber's second-order inviscid slope at the Mach number, figure 4.1.1.2-8A's viscous "
                        "correction on the exposed MAC's Reynolds number, times 1.05")
        return tuple(out)
    rd.notes.append(f"{surface} section lift-curve slope 0.1/deg/β, the empirical mean of NACA sections"
                    + (f" (NACA {naca[surface]} not analysed)" if surface in naca else "")
                    + ": DATCOM 4.1.1.2's section method is not applied (±10 % against DATCOM's own)")
    return tuple(m.section_slope_empirical(mach) for mach in machs)


def surface_arcl(rd: NamelistReader, namelist: str) -> float:
    """A surface's aspect-ratio classification constant, ``namelist`` ARCL held within 3-4 (3.5 by default, datcom.f
    line 3826), as 4.1.3.4 and 4.1.4.2 classify a planform by it."""
    arcl = rd.raw(namelist, "ARCL")
    return min(max(arcl, 3.0), 4.0) if isinstance(arcl, float) else 3.5


def section_centres(rd: NamelistReader, namelist: str, machs: tuple[float, ...], surface: str,
                    naca: Mapping[str, str], reynolds: tuple[float | None, ...] | None = None
                    ) -> tuple[float | None, ...]:
    """The section's aerodynamic centre [x/c] at each Mach, as 4.1.4.2 moves a high-aspect-ratio wing's by it:
    ``XAC`` (one per Mach; the last for the rest) when given; else Digital DATCOM's on the NACA card's section
    (``sections.section_centre``, at the Reynolds numbers ``section_slopes`` takes); else None (the
    quarter chord, as the program takes it without either)."""
    given = rd.array(namelist, "XAC")
    if given:
        return tuple(given[min(i, len(given) - 1)] for i in range(len(machs)))
    if rd.array(namelist, "CLALPA") or surface not in naca:
        return (None,) * len(machs)
    res = [1.0e6 if reynolds is None or reynolds[i] is None else reynolds[i] for i in range(len(machs))]
    both = [section_centre(naca[surface], mach, float(re_ or 1.0e6)) for mach, re_ in zip(machs, res, strict=True)]
    out = tuple(None if b is None else b[0] for b in both)
    if out and out[0] is not None:
        rd.notes.append(f"{surface} section aerodynamic centre at x/c = {out[0]:.4f} by Weber's method on the NACA "
                        f"{naca[surface]} section, as Digital DATCOM computes it (a high-aspect-ratio straight-tapered "
                        "surface's aerodynamic centre moved by it off the MAC's quarter chord, 4.1.4.2)")
    return out


def mach_zero_section_slope(rd: NamelistReader, namelist: str) -> float | None:
    """[1/rad] The section's lift-curve slope at Mach 0, ``CLAMO`` [1/deg], where given (the slope the program's
    Mach-0 lift, CLMCH0, takes for 5.1.1.1's C_L,0); else None."""
    clamo = rd.raw(namelist, "CLAMO")
    return RAD_TO_DEG * clamo if isinstance(clamo, float) and clamo > 0.0 else None


def mach_zero_lift_shift(rd: NamelistReader, namelist: str, section_slope: float) -> float:
    """[rad] How far the surface's zero lift at Mach 0 lies from the one ``zero_lift`` gives with ``section_slope``
    (the first Mach number's): where the section is given by its design lift, α_i − c_li/c_lα, and ``CLAMO`` (its
    slope at Mach 0 [1/deg]) too, the program's Mach-0 lift (CLMCH0, for 5.1.1.1's C_L,0) takes that slope in c_lα:
    example 2's straight wing, ALPHAI 0.123°, CLI 0.127, CLALPA 0.1335 and CLAMO 0.105, has its zero lift at
    −0.828° at Mach 0.6 (A(134)) and at −1.0865° at Mach 0 (A(126)). 0 otherwise (ALPHAO given, no CLI or no
    CLAMO)."""
    cli, slope0 = rd.raw(namelist, "CLI"), mach_zero_section_slope(rd, namelist)
    if isinstance(rd.raw(namelist, "ALPHAO"), float) or not isinstance(cli, float) or slope0 is None:
        return 0.0
    return cli / section_slope - cli / slope0


def zero_lift(rd: NamelistReader, namelist: str, surface: str, section_slope: float, naca: Mapping[str, str],
              incidence: str) -> float:
    """The angle of attack [rad] of a surface's zero lift: its section's, less its incidence (``incidence``,
    e.g. $SYNTHS ALIW). The section's is ``ALPHAO`` when given; else α_i − c_li/c_lα from its ideal angle and
    design lift coefficient (``ALPHAI``, ``CLI``) when given; else Weber's method on the NACA card's section as
    DATCOM computes it (``sections.datcom_zero_lift_angle``), or thin-airfoil theory on its mean
    line (app/aerodynamics/sections.py); else zero, noted."""
    alpha0 = rd.raw(namelist, "ALPHAO")
    cli = rd.raw(namelist, "CLI")
    if isinstance(alpha0, float):
        section = math.radians(alpha0)
    elif isinstance(cli, float):
        alphai = rd.raw(namelist, "ALPHAI")
        section = (math.radians(alphai) if isinstance(alphai, float) else 0.0) - cli / section_slope
    elif surface in naca and (weber := datcom_zero_lift_angle(naca[surface])) is not None:
        section = weber
        rd.notes.append(f"{surface} section zero-lift angle {math.degrees(weber):.2f}° by Weber's method on the NACA "
                        f"{naca[surface]} section, as Digital DATCOM computes it (thickness and camber)")
    elif surface in naca and (thin := zero_lift_angle(naca[surface])) is not None:
        section = thin
        rd.notes.append(f"{surface} section zero-lift angle {math.degrees(thin):.2f}° by thin-airfoil theory on the "
                        f"NACA {naca[surface]} mean line")
    else:
        section = 0.0
        rd.notes.append(f"${namelist} ALPHAO not given (nor CLI, nor a NACA mean line read): the {surface} surface "
                        "taken to lift from zero at zero incidence (camber's lift not in CL, C_lβ, C_nβ, C_nr, C_D)")
    return section - math.radians(rd.number("SYNTHS", incidence, 0.0, why="DATCOM's default"))


def section_moment(rd: NamelistReader, namelist: str, surface: str, naca: Mapping[str, str]) -> float:
    """The section's zero-lift pitching moment about its quarter chord, c_m0 (nose up positive): ``CMO`` when
    given; else Weber's on the NACA card's section as Digital DATCOM computes it (``sections.section_centre``), or
    thin-airfoil theory on its mean line (app/aerodynamics/sections.py); else zero, noted."""
    given = rd.raw(namelist, "CMO")
    if isinstance(given, float):
        return given
    if surface in naca and (weber := section_centre(naca[surface], 0.0, 1.0e6)) is not None:
        rd.notes.append(f"{surface} section zero-lift moment c_m0 = {weber[1]:.4f} by Weber's method on the NACA "
                        f"{naca[surface]} section at Mach 0, as Digital DATCOM computes it")
        return weber[1]
    if surface in naca and (thin := zero_lift_moment(naca[surface])) is not None:
        rd.notes.append(f"{surface} section zero-lift moment c_m0 = {thin:.4f} by thin-airfoil theory on the NACA "
                        f"{naca[surface]} mean line")
        return thin
    rd.notes.append(f"${namelist} CMO not given (nor a NACA mean line read): the {surface} section's zero-lift "
                    "moment taken as zero")
    return 0.0
