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


def canonical(*spellings: str) -> str | None:
    """The first spelling that names a canonical coefficient or derivative (``registry.spelled``), or None."""
    for s in spellings:
        name = registry.spelled(s) if s else None
        if name is not None:
            return name
    return None


# ANSI/AIAA S-119-2011 Annex A standard variable names (lower-cased) → (canonical coefficient, axes).
STANDARD_OUTPUTS: dict[str, tuple[str, str]] = registry.STANDARD_NAMES
# Inputs the store indexes, by exact name or varID (lower-cased, a unit suffix removed): never by substring,
# so totalAlpha / alphaT / alphaDot are not α.
_DIMENSIONS: dict[str, tuple[str, ...]] = {
    "alpha_deg": ("alpha", "alp", "alf", "alfa", "aoa", "angleofattack"),
    "beta_deg": ("beta", "bet", "aos", "sideslip", "angleofsideslip"),
    "mach": ("mach", "xmach", "machnumber", "mach_number", "freestreammach"),
}
_DIM_OF = {alias: dim for dim, aliases in _DIMENSIONS.items() for alias in aliases}
_UNIT_SUFFIX = re.compile(r"(_(deg|d|dg|rad|r)|deg|rad)$")
# S-119 standard names of inputs that are not dimensions of the store: a function over them is not a table
# the store can index (rates enter as derivatives Cm_q…, not as an index).
NOT_DIMENSIONS = {
    "totalangleofattack": "total angle of attack", "bodyangularrate_roll": "body roll rate p",
    "bodyangularrate_pitch": "body pitch rate q", "bodyangularrate_yaw": "body yaw rate r",
    "altitudemsl": "altitude", "altitude": "altitude", "dynamicpressure": "dynamic pressure",
    "trueairspeed": "true airspeed",
}
_ANGLE_UNITS = {"d": 1.0, "deg": 1.0, "degree": 1.0, "degrees": 1.0,
                "r": 180.0 / 3.141592653589793, "rad": 180.0 / 3.141592653589793,
                "radian": 180.0 / 3.141592653589793, "radians": 180.0 / 3.141592653589793}


def angle_factor(units: str) -> float | None:
    """Factor from an angle in ``units`` to degrees, or None when the units are no angle's."""
    return _ANGLE_UNITS.get(units.strip().lower())


def dimension(var_id: str, name: str, units: str) -> tuple[str, float] | str:
    """("alpha_deg" | "beta_deg" | "mach", factor to the store's units) for an input variable, or the reason
    it is not one (a string). Matched on the exact varID or name, never on a part of it."""
    u = units.strip().lower()
    for label in (name, var_id):
        key = label.strip().lower()
        dim = _DIM_OF.get(key) or _DIM_OF.get(_UNIT_SUFFIX.sub("", key))
        if dim is None:
            continue
        if dim == "mach":
            return (dim, 1.0) if u in ("", "nd", "nondimensional", "mach") else \
                f"{label} has units {units!r}; a Mach number has none"
        factor = _ANGLE_UNITS.get(u)
        if factor is None:
            return f"{label} is an angle with units {units!r}: neither degrees nor radians"
        return dim, factor
    known = NOT_DIMENSIONS.get(name.strip().lower()) or NOT_DIMENSIONS.get(var_id.strip().lower())
    what = f"{known}, " if known else ""
    return f"{var_id!r} ({name}: {what}not α, β or Mach)"


_PHRASES = {"coefficient of lift": "CL", "lift coefficient": "CL", "coefficient of drag": "CD",
            "drag coefficient": "CD", "coefficient of pitching moment": "Cm", "pitching moment coefficient": "Cm",
            "pitching-moment coefficient": "Cm", "sideforce coefficient": "CY", "side force coefficient": "CY",
            "side-force coefficient": "CY", "rolling moment coefficient": "Cl", "rolling-moment coefficient": "Cl",
            "yawing moment coefficient": "Cn", "yawing-moment coefficient": "Cn"}


def declared(text: str) -> str | None:
    """The plain coefficient a function name or description declares in words or as a token
    ("Uncertain Cm", "Coefficient of pitching moment with …"), or None when it names none or several."""
    low = " ".join(text.lower().split())
    found = {c for phrase, c in _PHRASES.items() if phrase in low}
    found |= {t for t in re.split(r"[^A-Za-z_]+", text) if t in _COEFS}
    return found.pop() if len(found) == 1 else None


def per_degree(units: str) -> bool:
    """A derivative variable's units say per degree (``1/deg``, ``/d``, ``per_deg``, S-119's ``_deg`` / ``_d``)."""
    u = units.strip().lower().replace(" ", "")
    return bool(re.search(r"(/|per_?|^_)(deg|d)$", u)) or u in ("1/deg", "deg-1", "perdeg")
