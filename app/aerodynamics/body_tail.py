"""A body alone or with its tails and no wing (a missile's body and fins, DATCOM's body-alone and body-tail
configurations), subsonic, in the linear range (docs/estimation.md, "Bodies and their tails"): the body by
slender-body theory with its viscous cut-off (DATCOM 4.2.1.1, 4.2.2.1), alone with 4.2.1.2's viscous cross-flow
along α (``body_lift``), a horizontal tail on it as a wing on a
body (4.1.3.2, 4.3.1.2) without downwash, its pitch-rate terms (7.4.1.1, 7.4.1.3), and the lateral build-up of
``app.aerodynamics.lateral`` without a wing. Called by ``app.aerodynamics.estimate.estimate`` for a deck without
``$WGPLNF``.

Pure Python and numpy: frozen dataclasses out. Lengths [m].
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from app.aerodynamics import methods as m
from app.aerodynamics.body_lift import body_slender, crossflow
from app.aerodynamics.buildup import (
    Lifting,
    Reference,
    apparent_mass,
    assemble,
    fin_arms,
    lift_and_moment,
    panels_on_body,
    reference,
    surface_zero_lift,
    vertical_panels,
)
from app.aerodynamics.cambered_body import CamberedBody, cambered_lift, deck_camber, linear_slopes, planform_slopes
from app.aerodynamics.drag import zero_lift_drag
from app.aerodynamics.lateral import Surface, lateral, lateral_notes
from app.aerodynamics.pitch import body_pitch
from app.aerodynamics.planform import Body, Panel
from app.aerodynamics.reader import (
    CAMBER_NOT_USED,
    NamelistReader,
    Refused,
    body_reference_length,
    planform_method_body,
    ventral_fin,
)
from app.aerodynamics.result import Estimate
from app.aerodynamics.rotary import fin_rotary
from app.aerodynamics.section_reader import section_slopes
from app.aerodynamics.tail_lattice import junction
from app.aerodynamics.wing_lift import local_slope


@dataclass(frozen=True)
class _BodyLayout:
    """A wingless configuration as the build-up reads it: the body, its tails, the reference geometry [m, m²] (the
    deck's, required) and moment centre [m], section slopes per Mach [1/rad] and the body's slender-body slopes."""

    body: Body
    tail: Panel | None
    fin: Panel | None
    ventral: Panel | None
    ref: Reference
    tail_slopes: tuple[float, ...]
    fin_slopes: tuple[float, ...]
    ventral_slopes: tuple[float, ...]
    fin_up: bool
    tail_dihedral: float  # [rad]
    k2k1: float
    cn_alpha_b: float  # [1/rad] the body's C_Nα (4.2.1.1)
    cm_alpha_b: float  # [1/rad] the body's C_mα (4.2.2.1)
    zero_h: float  # [rad] the tail's zero lift
    cm0: float  # the tail's zero-lift moment (4.1.4.1), referred to S and c̄
    body_pitch: tuple[float, float, float, float]  # the body's C_Lq, C_mq, C_Lα̇, C_mα̇ (7.2.1.1-7.2.1.3) [1/rad]
    camber: CamberedBody | None = None  # a cambered body alone's 4.2.1.2 terms (ZU/ZL, METHOD 1)


def _body_layout(rd: NamelistReader, machs: tuple[float, ...], naca: Mapping[str, str]) -> _BodyLayout:
    """The body and its tails, every default assumed noted in the order it is read; no body is refused."""
    body = rd.body()
    if body is None:
        raise Refused("WGPLNF", None, "neither a wing nor a body: nothing to estimate")
    tail = rd.panel("HTPLNF", "XH", "ZH") if rd.has("HTPLNF") else None
    fin = rd.panel("VTPLNF", "XV", "ZV") if rd.has("VTPLNF") else None
    ventral = ventral_fin(rd, fin is not None)
    ref = reference(rd, None)
    s_ref, c_ref, x_cg = ref.s_ref, ref.c_ref, ref.x_cg
    tail_slopes = section_slopes(rd, "HTSCHR", machs, "H", naca) if tail is not None else ()
    fin_slopes = section_slopes(rd, "VTSCHR", machs, "V", naca) if fin is not None else ()
    ventral_slopes = section_slopes(rd, "VFSCHR", machs, "F", naca) if ventral is not None else ()
    fin_up = rd.raw("SYNTHS", "VERTUP") is not False
    tail_dihedral = math.radians(rd.number("HTPLNF", "DHDADI", 0.0, why="no dihedral")) if tail is not None else 0.0
    k2k1 = apparent_mass(rd, body)
    cn_alpha_b, cm_alpha_b = body_slender(body, k2k1, s_ref, c_ref, x_cg, program_moment=True)
    zero_h, cm0 = 0.0, 0.0
    if tail is not None:  # the tail's zero lift and zero-lift moment (4.1.4.1), referred to S and c̄
        at_zero = surface_zero_lift(rd, "HTPLNF", "HTSCHR", "H", tail, tail_slopes[0], naca, "ALIH")
        zero_h, cm0 = at_zero.alpha, at_zero.moment * tail.area * tail.mac / (s_ref * c_ref)
    slopes = planform_slopes(body, x_cg, s_ref, c_ref) if planform_method_body(rd) else None  # BODOPT's, for ZU/ZL
    return _BodyLayout(body, tail, fin, ventral, ref, tail_slopes, fin_slopes,
                       ventral_slopes, fin_up, tail_dihedral, k2k1, cn_alpha_b, cm_alpha_b, zero_h, cm0,
                       body_pitch(body, body_reference_length(rd, body), k2k1, s_ref, c_ref, x_cg, program_moment=True,
                                  slopes=slopes),
                       body_camber(rd, body, ref) if tail is None and fin is None and ventral is None else None)


def body_camber(rd: NamelistReader, body: Body, ref: Reference) -> CamberedBody | None:
    """A body alone's 4.2.1.2 terms of its camber and planform (``cambered_body.deck_camber``: where the deck gives
    ZU and ZL and METHOD 1, Digital DATCOM's BODOPT; else None, the body of revolution); its camber
    used."""
    camber = deck_camber(rd, body, ref.x_cg, ref.s_ref, ref.c_ref)
    if camber is not None and CAMBER_NOT_USED in rd.notes:
        rd.notes.remove(CAMBER_NOT_USED)
    return camber


@dataclass
class _BodyTables:
    """What the build-up gathers Mach by Mach (the configuration decides which derivatives there are)."""

    values: dict[str, list[float]]
    by_alpha: dict[str, list[tuple[float, ...]]]
    parts: dict[str, list[float]] = field(default_factory=lambda: {"CNa_body": [], "Cma_body": []})
    coefficients: dict[str, list[tuple[float, ...]]] = field(default_factory=lambda: {"CL": [], "Cm": []})
    lateral_sections: tuple[str, ...] = ()
    cd0: tuple[float, ...] = ()  # the body's C_D0 at each Mach, where its camber's lift takes it (0 without)
    camber_drag: list[np.ndarray] = field(default_factory=list)  # the cambered body's C_D along the schedule
    schedule: tuple[float, ...] = ()  # [rad] the case's whole α schedule (the body alone's slopes along it)


def _body_tail_at(cfg: _BodyLayout, i: int, mach: float, alphas_rad: tuple[float, ...], t: _BodyTables) -> None:
    """Every derivative at one Mach: the body's slender-body slopes, the horizontal tail on it in the free stream,
    C_L and C_m, and the lateral derivatives (app/aerodynamics/lateral.py without a wing)."""
    tail = cfg.tail
    cl_alpha, cm_alpha = cfg.cn_alpha_b, cfg.cm_alpha_b
    lifting = [Lifting(cfg.cn_alpha_b, 0.0, cfg.ref.x_cg)]  # the body's lift, its moment a couple (below)
    t.parts["CNa_body"].append(cfg.cn_alpha_b)
    t.parts["Cma_body"].append(cfg.cm_alpha_b)
    horizontal = None
    if tail is not None:
        # the tail's exposed panels on the body (4.1.3.2, 4.3.1.2) in the free stream: no wing, no downwash
        ht = panels_on_body(tail, cfg.tail_slopes[i], mach, cfg.ref.s_ref, True)
        cla_h, kh, kb = ht.lift, ht.k_panels, ht.k_body
        arm = (ht.x_ac - cfg.ref.x_cg) / cfg.ref.c_ref
        cl_alpha += cla_h
        cm_alpha -= cla_h * arm
        t.values["CL_q"].append(m.tail_pitch_rate_lift(cla_h, 1.0, arm) + cfg.body_pitch[0])
        t.values["Cm_q"].append(m.tail_pitch_damping(cla_h, 1.0, arm) + cfg.body_pitch[1])
        for k, v in (("CLa_H", cla_h), ("K_H(B)", kh), ("K_B(H)", kb)):
            t.parts.setdefault(k, []).append(v)
        horizontal = Surface(tail, cla_h, m.section_slope_ratio(cfg.tail_slopes[i], mach), cfg.tail_dihedral,
                             cfg.zero_h)
        lifting.append(Lifting(cla_h, cfg.zero_h, ht.x_ac))
    for k, coefficient in zip(("CL", "Cm"), lift_and_moment(alphas_rad, lifting, cfg.cm0, cfg.ref.x_cg, cfg.ref.c_ref,
                                                            cfg.cm_alpha_b), strict=True):
        t.coefficients[k].append(coefficient)
    t.values["CL_alpha"].append(cl_alpha)
    t.values["Cm_alpha"].append(cm_alpha)
    if tail is None:  # the body alone: its four pitch terms (with a tail, DATCOM gives no α̇ terms)
        for k, v in zip(("CL_q", "Cm_q", "CL_alphadot", "Cm_alphadot"), cfg.body_pitch, strict=True):
            t.values[k].append(v)
    fin, ventral = vertical_panels(cfg.fin, cfg.fin_slopes, cfg.fin_up, cfg.ventral, cfg.ventral_slopes, i)
    lat = lateral(None, cfg.body, cfg.k2k1, horizontal, fin, mach, alphas_rad, cfg.ref.s_ref, cfg.ref.b_ref, cfg.ref.c_ref,
                  cfg.ref.x_cg, cfg.ref.z_cg, ventral)
    rotary = fin_rotary(fin_arms(lat.parts), alphas_rad, cfg.ref.b_ref)  # the vertical panels' C_nr, C_lr
    for k, got in (("CY_beta", lat.cy_beta), ("Cn_beta", lat.cn_beta), ("Cl_beta", lat.cl_beta),
                   ("Cn_r", tuple(float(x) for x in rotary["Cn_r"])), ("Cl_r", tuple(float(x) for x in rotary["Cl_r"]))):
        if k in t.by_alpha and (fin is not None or k not in ("Cn_r", "Cl_r")):
            t.by_alpha[k].append(got)
    for k, v in lat.parts.items():
        t.parts.setdefault(k, []).append(v)
    t.lateral_sections = lat.sections
    if tail is None and fin is None and ventral is None:
        _body_alone_along(cfg, mach, alphas_rad, t)


def _body_alone_along(cfg: _BodyLayout, mach: float, alphas_rad: tuple[float, ...], t: _BodyTables) -> None:
    """The body alone along α as Digital DATCOM prints it (BODYRT and M06O06, datcom.f lines 2526-2554 and
    19085-19093): its C_L and C_m the slender-body terms plus 4.2.1.2's viscous cross-flow (``body_lift``) over the
    whole α schedule, C_Lα and C_mα their local slopes there (the linear ones at its first α), C_Yβ = −C_Lα and
    C_nβ = −(c̄/b) C_mα at each α (the body turned through 90°), C_lβ nil; and C_lr nil, an axisymmetric body
    about its own axis having no rolling moment (DATCOM prints zero), when the moment centre is on that axis."""
    ref, sched = cfg.ref, np.asarray(t.schedule)
    if cfg.camber is not None:  # 4.2.1.2's cambered body (BODOPT), with its own linear slopes at the first α
        cl, cm, cd = cambered_lift(cfg.camber, sched, t.cd0[len(t.coefficients["CL"]) - 1] if t.cd0 else 0.0,
                                   ref.s_ref, ref.c_ref)
        t.camber_drag.append(cd)
        first = linear_slopes(cfg.camber, ref.s_ref, ref.c_ref)
    else:
        dcn, dcm = crossflow(cfg.body, mach, sched, ref.s_ref, ref.c_ref, ref.x_cg)
        cl, cm = cfg.cn_alpha_b * sched + dcn, cfg.cm_alpha_b * sched + dcm
        first = (cfg.cn_alpha_b, cfg.cm_alpha_b)
    cla, cma = local_slope(sched, cl, first[0]), local_slope(sched, cm, first[1])
    at = [int(np.argmin(np.abs(sched - a))) for a in alphas_rad]
    for k, v in (("CL", cl), ("Cm", cm)):
        t.coefficients[k][-1] = tuple(float(v[j]) for j in at)
    for k, v in (("CL_alpha", cla), ("Cm_alpha", cma)):
        t.by_alpha.setdefault(k, []).append(tuple(float(v[j]) for j in at))
    for k, v in (("CY_beta", -cla), ("Cn_beta", -cma * ref.c_ref / ref.b_ref), ("Cl_beta", 0.0 * cla)):
        t.by_alpha[k][-1] = tuple(float(v[j]) for j in at)
    if ref.z_cg == 0.0:
        t.by_alpha.setdefault("Cl_r", []).append(tuple(0.0 for _ in at))


def _body_tail_sections(rd: NamelistReader, cfg: _BodyLayout, t: _BodyTables) -> tuple[str, dict[str, tuple[str, ...]]]:
    """The configuration's name as DATCOM prints it and the sections of every derivative; what is not estimated,
    noted."""
    tail, fin = cfg.tail, cfg.fin
    sections: dict[str, tuple[str, ...]] = {"CL_alpha": ("4.2.1.1",), "Cm_alpha": ("4.2.2.1",)}
    if tail is not None:
        sections = {"CL_alpha": ("4.2.1.1", "4.1.3.2", "4.3.1.2"), "Cm_alpha": ("4.2.2.1", "4.1.3.2", "4.3.1.2"),
                    "CL_q": ("7.2.1.1", "7.4.1.1"), "Cm_q": ("7.2.1.2", "7.4.1.3")}
        rd.notes.append("no wing: the horizontal tail in the free stream (no downwash), q_H/q = 1; CL_q and Cm_q are its "
                        "terms (7.4.1.1, 7.4.1.3) and the body's (7.2.1.1, 7.2.1.2)")
    else:
        sections.update({"CL_q": ("7.2.1.1",), "Cm_q": ("7.2.1.2",), "CL_alphadot": ("7.2.1.3",),
                         "Cm_alphadot": ("7.2.1.3",)})
    rd.notes.append("no wing: Cl_p is not estimated" + (", nor CL_alphadot and Cm_alphadot (DATCOM gives none for a "
                                                        "body with a tail)" if tail is not None else ""))
    rd.notes.append("the body's CL_q, Cm_q" + (", CL_alphadot, Cm_alphadot" if tail is None else "") + ": Digital "
                    "DATCOM's equations of 7.2.1.1-7.2.1.3 (app/aerodynamics/methods.py, body_pitch_terms) from its "
                    "slender-body C_Nalpha and C_malpha")
    alone = tail is None and fin is None and cfg.ventral is None
    if cfg.camber is not None:
        sections = {**sections, "CL_alpha": ("4.2.1.2",), "Cm_alpha": ("4.2.1.2",)}
        rd.notes.append(f"cambered body alone: DATCOM 4.2.1.2's method for bodies of arbitrary planform and camber "
                        f"as Digital DATCOM's BODOPT (app/aerodynamics/cambered_body.py): zero lift at α0 = "
                        f"{math.degrees(cfg.camber.alpha_zero):.2f}° from its camber line, the planform's potential "
                        f"normal force (K_p = {cfg.camber.k_p:.3f}) and its vortex term above α_v = "
                        f"{math.degrees(cfg.camber.alpha_vortex):.1f}°, C_m0 from the camber; CL_alpha and Cm_alpha "
                        "the local slopes along the whole α schedule (the linear ones at its first α), CY_beta and "
                        "Cn_beta those turned through 90° at each α")
    elif alone:
        sections = {**sections, "CL_alpha": ("4.2.1.1", "4.2.1.2"), "Cm_alpha": ("4.2.2.1", "4.2.1.2")}
        rd.notes.append("body alone: C_L and C_m by slender-body theory to x0 (DATCOM 4.2.1.1, 4.2.2.1) plus the "
                        "viscous cross-flow behind x0 (4.2.1.2: eta and c_dc of figures 4.2.1.2-35A/B) along the whole "
                        "α schedule, as Digital DATCOM's BODYRT (its normal force taken for the lift); CL_alpha and "
                        "Cm_alpha their local slopes along it (the linear ones at its first α), CY_beta and Cn_beta "
                        "those turned through 90° at each α")
    else:
        rd.notes.append("body: C_Nalpha and C_malpha by slender-body theory to x0 (DATCOM 4.2.1.1, 4.2.2.1), the "
                        "viscous cross-flow lift that grows with α² (4.2.1.2) not included")
    for name in t.by_alpha:
        if name not in ("CL_alpha", "Cm_alpha"):  # the lateral ones (the body alone's slopes are along α too)
            sections[name] = t.lateral_sections
    t.by_alpha.update(t.coefficients)
    sections["CL"], sections["Cm"] = sections["CL_alpha"], sections["Cm_alpha"] + (("4.1.4.1",) if tail else ())
    if not alone:
        rd.notes.append("CL and Cm: linear in α, the body's from zero at α = 0" + (
            ", the horizontal tail's from its zero lift (its section's and its incidence) with its zero-lift moment "
            "(DATCOM 4.1.4.1 without its twist and Mach terms)" if tail is not None else "")
            + "; the vertical offsets of the lifts and the drag's moment are not included")
    if alone and "Cl_r" in t.by_alpha:
        sections["Cl_r"] = ("7.1.3.2",)
        rd.notes.append("Cl_r of the body alone: nil, an axisymmetric body yawing about its own axis having no "
                        "rolling moment (DATCOM has no body term and prints zero)")
    elif alone:
        rd.notes.append("Cl_r of the body alone not estimated: the moment centre is off the body's axis (ZCG), "
                        "where its side force due to yaw rate, not estimated, has an arm")
    if "Cn_r" in t.by_alpha:
        sections["Cn_r"] = ("5.3.1.1", "7.4.3.3")
        sections["Cl_r"] = ("5.3.1.1", "7.4.3.2")
        rd.notes.append("Cn_r and Cl_r: the vertical tail's terms (DATCOM 7.4.3.3, 7.4.3.2); the body's are not "
                        "included")
    rd.notes.extend(lateral_notes(fin is not None, True, junction(fin, tail, cfg.fin_up)[2] if fin is not None
                                  else "none", wing=False, horizontal=tail is not None))
    config = "BODY" + ("-VERTICAL TAIL" if fin is not None else "") + ("-HORIZONTAL TAIL" if tail is not None else "") \
        + ("-VENTRAL FIN" if cfg.ventral is not None else "")
    return ("BODY ALONE" if config == "BODY" else config), sections


def _body_drag(rd: NamelistReader, cfg: _BodyLayout, machs: tuple[float, ...], alphas_rad: tuple[float, ...],
               naca: Mapping[str, str], reynolds_per_m: tuple[float, ...] | None, t: _BodyTables,
               sections: dict[str, tuple[str, ...]]) -> None:
    """A body alone's C_D at each α: 4.2.3.1's C_D0 (app.aerodynamics.drag) as the axial force C_A = C_D0 cos² α,
    which Digital DATCOM's body prints (C_A 0.022 at α = 0 to 0.021 at 12° for C_D0 = 0.022), with the normal force
    that gives the estimate's C_L: C_D = C_N sin α + C_A cos α = C_L tan α + C_D0 cos α. Not given, and noted by
    the drag's own look-up, when the deck has no Reynolds number and the caller gave none."""
    drag: list[tuple[float, ...]] = []
    for i, mach in enumerate(machs):
        got = zero_lift_drag(rd, mach, cfg.body, [], naca, cfg.ref.s_ref, reynolds_per_m[i] if reynolds_per_m else None)
        if got is None:
            return
        cd0, parts = got
        for k, v in parts.items():
            t.parts.setdefault(k, []).append(v)
        if cfg.camber is not None:  # the program's C_N sin(α − α0) + C_D0 (cambered_body), taken with the lift
            at = [int(np.argmin(np.abs(np.asarray(t.schedule) - a))) for a in alphas_rad]
            drag.append(tuple(float(t.camber_drag[i][j]) for j in at))
            continue
        drag.append(tuple(float(cl * math.tan(a) + cd0 * math.cos(a))
                          for cl, a in zip(t.coefficients["CL"][i], alphas_rad, strict=True)))
    t.by_alpha["CD"] = drag
    sections["CD"] = ("4.2.3.1",) + (("4.2.1.2",) if cfg.camber is not None else ())
    rd.notes.append("CD of the body alone: 4.2.3.1's C_D0 (skin friction, pressure and base, the base at least 0.3 "
                    "of the largest cross-section as Digital DATCOM takes it) " + (
                        "with the cambered body's normal force as Digital DATCOM's BODOPT adds it: C_D = C_N sin(α − "
                        "α0) + C_D0" if cfg.camber is not None else "as the axial force C_D0 cos² α, with the normal "
                        "force of the estimate's C_L: C_D = C_L tan α + C_D0 cos α"))


def estimate_body_tail(rd: NamelistReader, machs: tuple[float, ...], linear: tuple[float, ...],
                       naca: Mapping[str, str], reynolds_per_m: tuple[float, ...] | None = None,
                       schedule: tuple[float, ...] = ()) -> Estimate:
    """The estimate of a case whose deck has a $BODY and no $WGPLNF (``rd`` its namelists, refusals already
    checked), at ``machs`` and the angles of attack ``linear`` [deg] of the linear range, the body alone's slopes
    along the whole α ``schedule`` [deg] (``linear`` where not given): the layout, each Mach, then the sections each
    derivative comes from."""
    cfg = _body_layout(rd, machs, naca)
    alphas_rad = tuple(math.radians(a) for a in linear)
    values: dict[str, list[float]] = {"CL_alpha": [], "Cm_alpha": [], "CL_q": [], "Cm_q": []}
    if cfg.tail is None:
        values.update({"CL_alphadot": [], "Cm_alphadot": []})
    by_alpha: dict[str, list[tuple[float, ...]]] = {"CY_beta": [], "Cn_beta": [], "Cl_beta": []}
    if cfg.fin is not None:
        by_alpha["Cn_r"] = []
        by_alpha["Cl_r"] = []
    t = _BodyTables(values, by_alpha, schedule=tuple(math.radians(a) for a in sorted(set(schedule) | set(linear))))
    if cfg.camber is not None:  # its C_D0 enters the program's lift, C_L = (C_N − C_D sin α)/cos α
        drag = [zero_lift_drag(rd, mach, cfg.body, [], naca, cfg.ref.s_ref,
                               reynolds_per_m[i] if reynolds_per_m else None) for i, mach in enumerate(machs)]
        t.cd0 = tuple(d[0] if d is not None else 0.0 for d in drag)
        if any(d is None for d in drag):
            rd.notes.append("the cambered body's C_D0 taken as 0 in its lift, C_L = (C_N − C_D sin α)/cos α: no "
                            "Reynolds number for 4.2.3.1")
    for i, mach in enumerate(machs):
        _body_tail_at(cfg, i, mach, alphas_rad, t)
    config, sections = _body_tail_sections(rd, cfg, t)
    if cfg.tail is None and cfg.fin is None and cfg.ventral is None:
        _body_drag(rd, cfg, machs, alphas_rad, naca, reynolds_per_m, t, sections)
    return assemble(rd, config, machs, linear, t.values, t.by_alpha, sections, t.parts, cfg.ref)
