"""A body alone or with its tails and no wing (a missile's body and fins, DATCOM's body-alone and body-tail
configurations), subsonic, in the linear range (docs/estimation.md, "Bodies and their tails"): the body by
slender-body theory with its viscous cut-off (DATCOM 4.2.1.1, 4.2.2.1), a horizontal tail on it as a wing on a
body (4.1.3.2, 4.3.1.2) without downwash, its pitch-rate terms (7.4.1.1, 7.4.1.3), and the lateral build-up of
``app.aerodynamics.lateral`` without a wing. Called by ``app.aerodynamics.estimate.estimate`` for a deck without
``$WGPLNF``.

Pure Python and numpy: frozen dataclasses out. Lengths [m].
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from app.aerodynamics import methods as m
from app.aerodynamics.buildup import (
    Lifting,
    apparent_mass,
    assemble,
    lift_and_moment,
    panels_on_body,
    surface_zero_lift,
)
from app.aerodynamics.lateral import Fin, Surface, body_slender, lateral, lateral_notes
from app.aerodynamics.reader import NamelistReader, Refused, section_slopes, ventral_fin
from app.aerodynamics.result import Estimate
from app.aerodynamics.tail_lattice import junction


def estimate_body_tail(rd: NamelistReader, machs: tuple[float, ...], linear: tuple[float, ...],
                       naca: Mapping[str, str]) -> Estimate:
    """The estimate of a case whose deck has a $BODY and no $WGPLNF (``rd`` its namelists, refusals already
    checked), at ``machs`` and the angles of attack ``linear`` [deg] of the linear range."""
    body = rd.body()
    if body is None:
        raise Refused("WGPLNF", None, "neither a wing nor a body: nothing to estimate")
    tail = rd.panel("HTPLNF", "XH", "ZH") if rd.has("HTPLNF") else None
    fin = rd.panel("VTPLNF", "XV", "ZV") if rd.has("VTPLNF") else None
    ventral = ventral_fin(rd, fin is not None)
    why = "required without a wing (there is no wing area or chord to default to)"
    s_ref = rd.number("OPTINS", "SREF", why=why, positive=True) * rd.scale ** 2
    c_ref = rd.number("OPTINS", "CBARR", length=True, why=why, positive=True)
    b_ref = rd.number("OPTINS", "BLREF", length=True, why=why, positive=True)
    x_cg = rd.number("SYNTHS", "XCG", 0.0, length=True, why="DATCOM's default")
    z_cg = rd.number("SYNTHS", "ZCG", 0.0, length=True, why="DATCOM's default")
    tail_slopes = section_slopes(rd, "HTSCHR", machs, "H", naca) if tail is not None else ()
    fin_slopes = section_slopes(rd, "VTSCHR", machs, "V", naca) if fin is not None else ()
    ventral_slopes = section_slopes(rd, "VFSCHR", machs, "F", naca) if ventral is not None else ()
    fin_up = rd.raw("SYNTHS", "VERTUP") is not False
    tail_dihedral = math.radians(rd.number("HTPLNF", "DHDADI", 0.0, why="no dihedral")) if tail is not None else 0.0
    k2k1 = apparent_mass(rd, body)
    cn_alpha_b, cm_alpha_b = body_slender(body, k2k1, s_ref, c_ref, x_cg)
    alphas_rad = tuple(math.radians(a) for a in linear)
    values: dict[str, list[float]] = {"CL_alpha": [], "Cm_alpha": []}
    if tail is not None:
        values.update({"CL_q": [], "Cm_q": []})
    by_alpha: dict[str, list[tuple[float, ...]]] = {"CY_beta": [], "Cn_beta": [], "Cl_beta": []}
    if fin is not None:
        by_alpha["Cn_r"] = []
        by_alpha["Cl_r"] = []
    parts: dict[str, list[float]] = {"CNa_body": [], "Cma_body": []}
    sections: dict[str, tuple[str, ...]] = {"CL_alpha": ("4.2.1.1",), "Cm_alpha": ("4.2.2.1",)}
    lateral_sections: tuple[str, ...] = ()
    zero_h, cm0 = 0.0, 0.0
    if tail is not None:  # the tail's zero lift and zero-lift moment (4.1.4.1), referred to S and c̄
        at_zero = surface_zero_lift(rd, "HTPLNF", "HTSCHR", "H", tail, tail_slopes[0], naca, "ALIH")
        zero_h, cm0 = at_zero.alpha, at_zero.moment * tail.area * tail.mac / (s_ref * c_ref)
    coefficients: dict[str, list[tuple[float, ...]]] = {"CL": [], "Cm": []}
    for i, mach in enumerate(machs):
        cl_alpha, cm_alpha = cn_alpha_b, cm_alpha_b
        lifting = [Lifting(cn_alpha_b, 0.0, x_cg)]  # the body's lift, its moment a couple (below)
        parts["CNa_body"].append(cn_alpha_b)
        parts["Cma_body"].append(cm_alpha_b)
        horizontal = None
        if tail is not None:
            # the tail's exposed panels on the body (4.1.3.2, 4.3.1.2) in the free stream: no wing, no downwash
            ht = panels_on_body(tail, tail_slopes[i], mach, s_ref, True)
            cla_h, kh, kb = ht.lift, ht.k_panels, ht.k_body
            arm = (ht.x_ac - x_cg) / c_ref
            cl_alpha += cla_h
            cm_alpha -= cla_h * arm
            values["CL_q"].append(m.tail_pitch_rate_lift(cla_h, 1.0, arm))
            values["Cm_q"].append(m.tail_pitch_damping(cla_h, 1.0, arm))
            for k, v in (("CLa_H", cla_h), ("K_H(B)", kh), ("K_B(H)", kb)):
                parts.setdefault(k, []).append(v)
            horizontal = Surface(tail, cla_h, m.section_slope_ratio(tail_slopes[i], mach), tail_dihedral, zero_h)
            lifting.append(Lifting(cla_h, zero_h, ht.x_ac))
        for k, coefficient in zip(("CL", "Cm"), lift_and_moment(alphas_rad, lifting, cm0, x_cg, c_ref, cm_alpha_b),
                                  strict=True):
            coefficients[k].append(coefficient)
        values["CL_alpha"].append(cl_alpha)
        values["Cm_alpha"].append(cm_alpha)
        lat = lateral(None, body, k2k1, horizontal, Fin(fin, fin_slopes[i], fin_up) if fin is not None else None,
                      mach, alphas_rad, s_ref, b_ref, c_ref, x_cg, z_cg,
                      Fin(ventral, ventral_slopes[i], False) if ventral is not None else None)
        for k, t in (("CY_beta", lat.cy_beta), ("Cn_beta", lat.cn_beta), ("Cl_beta", lat.cl_beta),
                     ("Cn_r", lat.cn_r), ("Cl_r", lat.cl_r)):
            if t is not None and k in by_alpha:
                by_alpha[k].append(t)
        for k, v in lat.parts.items():
            parts.setdefault(k, []).append(v)
        lateral_sections = lat.sections
    if tail is not None:
        sections = {"CL_alpha": ("4.2.1.1", "4.1.3.2", "4.3.1.2"), "Cm_alpha": ("4.2.2.1", "4.1.3.2", "4.3.1.2"),
                    "CL_q": ("7.4.1.1",), "Cm_q": ("7.4.1.3",)}
        rd.notes.append("no wing: the horizontal tail in the free stream (no downwash), q_H/q = 1; CL_q and Cm_q are its "
                        "terms (7.4.1.1, 7.4.1.3) without the body's own (7.2.1.1, 7.2.1.2)")
    rd.notes.append("no wing: CL_alphadot, Cm_alphadot and Cl_p are not estimated" + (
        ", nor CL_q and Cm_q (the body's own pitch-rate terms, 7.2.1.1 and 7.2.1.2, are not implemented)"
        if tail is None else ""))
    rd.notes.append("body alone: C_Nalpha and C_malpha by slender-body theory to x0 (DATCOM 4.2.1.1, 4.2.2.1), the "
                    "viscous cross-flow lift that grows with α² (4.2.1.2) not included")
    for name in by_alpha:
        sections[name] = lateral_sections
    by_alpha.update(coefficients)
    sections["CL"], sections["Cm"] = sections["CL_alpha"], sections["Cm_alpha"] + (("4.1.4.1",) if tail else ())
    rd.notes.append("CL and Cm: linear in α, the body's from zero at α = 0" + (
        ", the horizontal tail's from its zero lift (its section's and its incidence) with its zero-lift moment "
        "(DATCOM 4.1.4.1 without its twist and Mach terms)" if tail is not None else "")
        + "; the vertical offsets of the lifts and the drag's moment are not included")
    if "Cn_r" in by_alpha:
        sections["Cn_r"] = ("5.3.1.1", "7.4.3.3")
        sections["Cl_r"] = ("5.3.1.1", "7.4.3.2")
        rd.notes.append("Cn_r and Cl_r: the vertical tail's terms (DATCOM 7.4.3.3, 7.4.3.2); the body's are not "
                        "included")
    rd.notes.extend(lateral_notes(fin is not None, True, junction(fin, tail, fin_up)[2] if fin is not None else "none",
                                  wing=False, horizontal=tail is not None))
    config = "BODY" + ("-VERTICAL TAIL" if fin is not None else "") + ("-HORIZONTAL TAIL" if tail is not None else "") \
        + ("-VENTRAL FIN" if ventral is not None else "")
    if config == "BODY":
        config = "BODY ALONE"
    return assemble(rd, config, machs, linear, values, by_alpha, sections, parts, s_ref, b_ref, c_ref, (x_cg, z_cg))
