"""Reference vehicles for the numerical-core tests, with where every number comes from.

NAVION: Nelson, *Flight Stability and Automatic Control* (2nd ed., 1998), North American Navion at sea
level, 176 ft/s: dimensional stability-axis derivatives of the ch. 4 (longitudinal) and ch. 5 (lateral)
worked examples and the eigenvalues published there:
    short period −2.51 ± 2.59i, phugoid −0.017 ± 0.213i [1/s];
    roll −8.435, spiral −0.0088, dutch roll −0.487 ± 2.335i [1/s].
Mass and geometry as in the same book: W 2750 lb, Ix 1048, Iy 3000, Iz 3530 slug·ft², S 184 ft²,
b 33.4 ft, c̄ 5.7 ft (the contract example of the modes endpoint is this airplane in SI).

BTT: AEDC missile sensitivity's bank-to-turn missile, Table 3 mass/geometry and Table 1a (M 0.8, 10,000 ft, 1 g,
α 1.5°) dynamic derivatives; the static derivatives are *illustrative* (AEDC missile sensitivity does not print
them): CL_alpha chosen so that 1-g trim at M 0.8 / 10,000 ft ISA gives the tabulated α = 1.5°,
the others typical of a slender finned missile. Same numbers as seed_data/seed003_btt_illustrative_static.csv.
"""

from __future__ import annotations

import math

FT = 0.3048
SLUG = 14.59390294
SLUG_FT2 = SLUG * FT * FT
G_US = 32.174

NAVION_MASS = {"mass": 2750 / G_US * SLUG, "Ix": 1048 * SLUG_FT2, "Iy": 3000 * SLUG_FT2, "Iz": 3530 * SLUG_FT2, "Ixz": 0.0}
NAVION_REF = {"S": 184 * FT**2, "b": 33.4 * FT, "c": 5.7 * FT}
NAVION_V = 176 * FT
NAVION_RHO = 0.002377 * SLUG / FT**3
# dimensional derivatives as Nelson prints them (US units: ft, s)
NAVION_DIM_US = {
    "Xu": -0.045, "Xw": 0.036, "Zu": -0.369, "Zw": -2.02, "Mu": 0.0, "Mw": -0.05, "Mwdot": -0.0051, "Mq": -2.05,
    "Ybeta": -45.72, "Lbeta": -15.982, "Lp": -8.402, "Lr": 2.193, "Nbeta": 4.495, "Np": -0.3498, "Nr": -0.7605,
}
NAVION_PUBLISHED = {
    "short_period": complex(-2.51, 2.59),
    "phugoid": complex(-0.017, 0.213),
    "dutch_roll": complex(-0.487, 2.335),
    "roll": complex(-8.435, 0.0),
    "spiral": complex(-0.0088, 0.0),
}


def navion_dimensional_si() -> dict[str, float]:
    """Nelson's US-unit values in SI: a per-foot derivative (Mw, Mwdot) becomes per metre, Ybeta ft/s² → m/s²."""
    out = dict(NAVION_DIM_US)
    out["Mw"] = NAVION_DIM_US["Mw"] / FT
    out["Mwdot"] = NAVION_DIM_US["Mwdot"] / FT
    out["Ybeta"] = NAVION_DIM_US["Ybeta"] * FT
    return out


def navion_nondimensional() -> tuple[dict[str, float], dict[str, float]]:
    """The same airplane as non-dimensional derivatives: Nelson's dimensional values inverted through
    the textbook relations (docs/conventions.md, Dimensional derivatives) at his q̄, so that both input
    forms describe one airplane.
    (Nelson's own coefficient table rounds differently by up to 2 %.)"""
    d = navion_dimensional_si()
    m, ix, iy, iz = NAVION_MASS["mass"], NAVION_MASS["Ix"], NAVION_MASS["Iy"], NAVION_MASS["Iz"]
    S, b, c = NAVION_REF["S"], NAVION_REF["b"], NAVION_REF["c"]
    U = NAVION_V
    Q = 0.5 * NAVION_RHO * U**2 * S
    cd = -d["Xu"] * m * U / (2 * Q)
    cl = -d["Zu"] * m * U / (2 * Q)
    coefs = {"CL": cl, "CD": cd}
    derivs = {
        "CD_alpha": cl - d["Xw"] * m * U / Q,
        "CL_alpha": -d["Zw"] * m * U / Q - cd,
        "Cm_alpha": d["Mw"] * U * iy / (Q * c),
        "Cm_alphadot": d["Mwdot"] * U * iy / (Q * c) * (2 * U / c),
        "Cm_q": d["Mq"] * iy / (Q * c) * (2 * U / c),
        "CY_beta": d["Ybeta"] * m / Q,
        "Cl_beta": d["Lbeta"] * ix / (Q * b),
        "Cl_p": d["Lp"] * ix / (Q * b) * (2 * U / b),
        "Cl_r": d["Lr"] * ix / (Q * b) * (2 * U / b),
        "Cn_beta": d["Nbeta"] * iz / (Q * b),
        "Cn_p": d["Np"] * iz / (Q * b) * (2 * U / b),
        "Cn_r": d["Nr"] * iz / (Q * b) * (2 * U / b),
    }
    return derivs, coefs


# AEDC missile sensitivity Table 3 (US units) and Table 1a trim values, M 0.8, 10,000 ft, 1 g
BTT_MASS = {"mass": 5.75 * SLUG, "Ix": 0.34 * SLUG_FT2, "Iy": 34.1 * SLUG_FT2, "Iz": 34.15 * SLUG_FT2, "Ixz": 0.0}
BTT_REF = {"S": 0.458 * FT**2, "b": 0.7633 * FT, "c": 0.7633 * FT}
BTT_RHO_10KFT = 0.904637  # ISA 3048 m [kg/m³]
BTT_A_10KFT = 328.584  # ISA speed of sound at 3048 m [m/s]
BTT_V = 0.8 * BTT_A_10KFT
BTT_ALPHA_DEG = 1.5
BTT_TABLE1A = {
    "Cm_q": -264.9, "Cm_alphadot": 0.0, "Cm_p": 0.0, "Cm_r": 0.0, "CL_q": 137.4, "CL_alphadot": 0.0,
    "Cn_r": -66.3, "Cn_p": -1.0, "Cn_q": 0.0, "Cl_r": 13.4, "Cl_p": -62.6, "Cl_q": 0.0, "CY_r": 0.3, "CY_p": -0.7,
}
_QS = 0.5 * BTT_RHO_10KFT * BTT_V**2 * BTT_REF["S"]
_CL_TRIM = BTT_MASS["mass"] * 9.80665 / _QS
BTT_ILLUSTRATIVE_STATIC = {
    "CL_alpha": round(_CL_TRIM / math.radians(BTT_ALPHA_DEG), 1),
    "CD_alpha": 0.0,
    "Cm_alpha": -10.0,
    "CY_beta": -23.6,
    "Cn_beta": 10.0,
    "Cl_beta": -0.1,
}
BTT_ILLUSTRATIVE_CD = 0.4
