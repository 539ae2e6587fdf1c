"""The per-degree upload, shared by the API, CLI and browser tests of suspect values: the Navion's C_nβ
measured per degree (0.0012; Nelson's 0.071 per rad is 0.00124 per degree) uploaded without a units line, so it is
stored as per radian, beside the seeded DATCOM estimate (0.0507 per rad, seed_data/real/Navion.out)."""

from __future__ import annotations

from typing import Any

MEASURED = {"slug": "navion-tunnel", "kind": "measured", "name": "Navion tunnel (C_nβ per degree, no units line)"}
# the α of the seeded DATCOM table (seed_data/real/Navion.out), so the two sources share every point
DATCOM_ALPHAS = (-2.0, 0.0, 1.0, 2.0, 4.0, 8.0, 12.0, 16.0, 20.0)
PER_DEGREE_CN_BETA = 0.0012


def per_degree_csv(value: float = PER_DEGREE_CN_BETA, coefficient: str = "Cn_beta") -> bytes:
    """The upload: long shape, no ``# units`` line, so ``value`` is taken per radian."""
    return ("configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n" + "".join(
        f"navion,{MEASURED['slug']},{coefficient},0.158,{a},0,{value}\n" for a in DATCOM_ALPHAS)).encode()


# the seeded Navion at its DATCOM flight condition (tests/analysis/test_real_aircraft.py)
NAVION_MODEL: dict[str, Any] = {"configuration": "navion", "condition": {"mach": 0.158, "altitude": 609.6},
                                "motion": {"alpha_deg": 0.6, "load_factor": 1}}


def dutch_roll_wn(modes: dict[str, Any]) -> float:
    return float(next(m["wn"] for m in modes["modes"] if m["name"] == "dutch_roll"))
