"""The field's spellings of coefficient names mapped to StabDB's canonical names (app.registry).

``Cmq``, ``Cm_q``, ``CMq``… : the coefficient part is matched case-sensitively where case carries meaning
(``Cl`` rolling moment, ``CL`` lift; ``Cn`` yawing moment, ``CN`` normal force), the variable part
case-insensitively from the usual abbreviations (``a``/``alpha``/``alf``, ``b``/``beta``, ``ad``/``adot``,
``de``/``dele``…).
"""

from __future__ import annotations

import re

from app import registry

_COEFS = ("CL", "CD", "Cm", "CX", "CZ", "CN", "CA", "CY", "Cl", "Cn")
_VARS = {
    "alpha": ("a", "alpha", "alf", "alfa", "aoa"),
    "beta": ("b", "beta", "bet"),
    "alphadot": ("ad", "adot", "alphadot", "alfadot", "alpha_dot"),
    "betadot": ("bd", "bdot", "betadot", "beta_dot"),
    "p": ("p", "phat"), "q": ("q", "qhat"), "r": ("r", "rhat"),
    "qdot": ("qdot", "qd"), "u": ("u",), "mach": ("m", "mach"),
    "de": ("de", "dele", "delta_e", "elevator"), "da": ("da", "dela", "delta_a", "aileron"),
    "dr": ("dr", "delr", "delta_r", "rudder"),
}
_VAR_ALIAS = {alias: var for var, aliases in _VARS.items() for alias in aliases}


def canonical(*spellings: str) -> str | None:
    """The first spelling that names a canonical coefficient or derivative, or None."""
    for s in spellings:
        if not s:
            continue
        if s in registry.NAMES:
            return s
        m = re.match(r"^(CL|CD|Cm|CM|CX|CZ|CN|CA|CY|Cl|Cn)_?([A-Za-z_]+)$", s)
        if not m:
            continue
        coef = "Cm" if m.group(1) == "CM" else m.group(1)
        var = _VAR_ALIAS.get(m.group(2).lower().strip("_"))
        if coef in _COEFS and var is not None:
            name = f"{coef}_{var}"
            if name in registry.NAMES:
                return name
    return None


def independent(var_id: str, name: str, units: str) -> tuple[str, float] | None:
    """("alpha_deg" | "beta_deg" | "mach", factor to our units) for an input variable, or None."""
    key = f"{var_id} {name}".lower()
    u = units.strip().lower()
    to_deg = 180.0 / 3.141592653589793 if u in ("rad", "r", "radian", "radians") else 1.0
    if "mach" in key:
        return "mach", 1.0
    if any(k in key for k in ("alpha", "angleofattack", "alf", "aoa")):
        return "alpha_deg", to_deg
    if any(k in key for k in ("beta", "angleofsideslip", "sideslip")):
        return "beta_deg", to_deg
    return None


def per_degree(units: str) -> bool:
    """A derivative variable's units say per degree (``1/deg``, ``/d``, ``per_deg``)."""
    u = units.strip().lower().replace(" ", "")
    return bool(re.search(r"(/|per_?)(deg|d)$", u)) or u in ("1/deg", "deg-1", "perdeg")
