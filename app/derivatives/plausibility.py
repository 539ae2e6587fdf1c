"""The plausibility rules a stored sweep is checked against: a lost per-degree factor between two sources, a
damping derivative or lift slope of the wrong sign, a lift slope too small to be per radian. Shared by
``/compare``, ``/quality`` (app/query/) and the ingest's suspect check (app/derivatives/suspects.py);
docs/conventions.md, Suspect values."""

from __future__ import annotations

import math

from app.units import RAD_TO_DEG

DEGREE_RATIO_FACTOR = 1.5  # how far from 57.3 (either way) a ratio still reads as a lost per-degree factor


def near_degree_ratio(r: float, factor: float = DEGREE_RATIO_FACTOR) -> bool:
    """A ratio within a factor ``factor`` of 57.3 or of 1/57.3: the factor a per-degree value stored as per-radian
    leaves (Orlik-Rückemann reports exactly such a lost factor), on top of whatever the two sources honestly
    differ by. An estimate 30 % off a measurement entered per degree gives 42 (the Navion's C_nβ 0.0012
    against DATCOM's 0.0507), which a 10 % band around 57.3 missed; two sound sources are never 57.3/1.5 = 38
    times apart (docs/conventions.md, Suspect values)."""
    if r <= 0.0 or not math.isfinite(r):
        return False
    return abs(abs(math.log(r)) - math.log(RAD_TO_DEG)) < math.log(factor)


# Damping derivatives and the lift slope have one sign on every conventional vehicle: pitch, roll and yaw damping
# oppose the rate (C_mq, C_lp, C_nr < 0, and the pitch-oscillation combination C_mq + C_mα̇ that a tunnel
# measures), and lift grows with α below the stall (C_Lα, C_Nα > 0). Etkin & Reid, Dynamics of Flight (1996),
# §§5.3-5.5 and Table 5.1; a sweep whose values mostly have the other sign is flagged (docs/conventions.md,
# Suspect values).
EXPECTED_SIGN: dict[str, int] = {"Cm_q": -1, "Cl_p": -1, "Cn_r": -1, "Cm_q+Cm_alphadot": -1,
                                 "CL_alpha": 1, "CN_alpha": 1}
# The smallest mean |value| per radian a lift slope has on any lifting vehicle: slender-wing theory gives
# C_Lα = πA/2 (R. T. Jones, NACA Report 835, 1946), over 0.5 for every aspect ratio above 0.32, while 2π per
# radian (thin-aerofoil theory, the most a surface gives) is 0.11 per degree: a lift slope stored per degree
# as per radian falls below this bound.
MIN_MAGNITUDE_PER_RAD: dict[str, float] = {"CL_alpha": 0.5, "CN_alpha": 0.5}


def sign_suspect(coefficient: str, positive: int, negative: int) -> str | None:
    """Why a sweep's sign is suspect (most of its values have the sign opposite to ``EXPECTED_SIGN``), or None."""
    want = EXPECTED_SIGN.get(coefficient)
    if want is None:
        return None
    wrong, right = (negative, positive) if want > 0 else (positive, negative)
    if wrong <= right:
        return None
    return (f"sign: {wrong} of {wrong + right} values are {'negative' if want > 0 else 'positive'}; a conventional "
            f"vehicle has {coefficient} {'> 0' if want > 0 else '< 0'}")


def bounds_suspect(coefficient: str, mean_abs: float) -> str | None:
    """Why a sweep looks per degree against its derivative's physical bound (``MIN_MAGNITUDE_PER_RAD``), or None."""
    bound = MIN_MAGNITUDE_PER_RAD.get(coefficient)
    if bound is None or mean_abs == 0.0 or mean_abs >= bound:
        return None
    return (f"looks per degree: mean |{coefficient}| = {mean_abs:.3g} per rad, below the {bound:g} per rad of any "
            f"lifting vehicle ({mean_abs * RAD_TO_DEG:.3g} per rad if it was given per degree)")
