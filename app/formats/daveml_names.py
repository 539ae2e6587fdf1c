"""What a DAVE-ML output is called and in which axes it is stored, from what the file declares (used by
app.formats.import_daveml; docs/formats.md "DAVE-ML").

Names: the S-119 standard name, then the words of the function's name or description, then the varID/name
spelling (``names.canonical``). Axes: the variable's ``axisSystem``, its standard name, the standard outputs it
feeds, or the quantity itself when the two axis systems agree for it; otherwise the import's ``axes`` option.
Pure: the model and its evaluator in, names out.
"""

from __future__ import annotations

from app.dynamics.axes import split_name
from app.formats import daveml, names
from app.formats.daveml_eval import Evaluator


def _axes_matter(name: str) -> bool:
    """Whether body- and stability-axis values of ``name`` differ: rolling and yawing moments and the roll
    and yaw rates rotate with α (app.dynamics.axes); CL, CD are wind-axis and CX, CZ, CN, CA body-axis by
    definition; side force and pitching moment, and derivatives by α, β, q, α̇, controls, are shared."""
    try:
        coef, var = split_name(name)
    except ValueError:
        return True
    return coef in ("Cl", "Cn") or var in ("p", "r", "u")


_NATURAL = {"CL": "stability", "CD": "stability", "CX": "body", "CZ": "body", "CN": "body", "CA": "body"}


_QUALIFIERS = ("uncertain", "uncertainty")  # "Uncertain Cm" written Cm_u: u marks uncertain, not speed


def name_of(var: daveml.Variable | None, vid: str, fn: daveml.Function | None) -> tuple[str | None, str, str]:
    """(canonical name or None, axes the standard name declares or "", why, when the name is not taken).

    The S-119 standard name is taken as declared. Otherwise the varID / name spelling (``names.canonical``)
    is taken unless the function's name or the variable's description declares another coefficient; the
    one exception is a table declared "uncertain X" and spelled ``X_u`` (S-119's own example), which is X.
    A description alone never names a value (``absCl0``, "absolute value of rolling moment coefficient",
    is not Cl)."""
    label = var.name if var is not None else vid
    for spelling in (vid, label):
        std = names.STANDARD_OUTPUTS.get(spelling.lower())
        if std is not None:
            return std[0], std[1], ""
    spelled = names.canonical(vid, label)
    if spelled is None:
        return None, "", ""
    texts = [t for t in ((fn.name if fn is not None else ""), (var.description if var is not None else "")) if t]
    said = {d for d in (names.declared(t) for t in texts) if d is not None and d != spelled}
    if not said:
        return spelled, "", ""
    base = spelled.split("_", 1)[0]
    if said == {base} and spelled.endswith("_u") and any(q in t.lower() for t in texts for q in _QUALIFIERS):
        return base, "", ""
    return None, "", (f"the varID/name spells {spelled} but {' / '.join(repr(t) for t in texts)} declare(s) "
                      f"{', '.join(sorted(said))}: two declarations disagree, so neither is taken")


def _declared(axis_system: str) -> str | None:
    """The axes an S-119 ``axisSystem`` attribute names ("body"…, "stab"…), or None."""
    low = axis_system.lower()
    return "body" if low.startswith("body") else "stability" if low.startswith("stab") else None


def axes_of(ev: Evaluator, vid: str, name: str, std_axes: str, axes_option: str | None) -> tuple[str | None, str]:
    """(axes, how they were found) or (None, why not); ``axes_option`` is the import's ``axes`` option."""
    var = ev.model.variables.get(vid)
    declared = _declared(var.axis_system) if var is not None else None
    if var is not None and declared is not None:
        return declared, f"axisSystem {var.axis_system!r}"
    if std_axes:
        return std_axes, "standard name"
    coef = name.split("_", 1)[0]
    if not _axes_matter(name):
        return _NATURAL.get(coef, "stability"), ""
    fed: set[str] = set()
    for u in ev.users(vid):
        uv = ev.model.variables.get(u)
        std = names.STANDARD_OUTPUTS.get(u.lower()) or (names.STANDARD_OUTPUTS.get(uv.name.lower()) if uv else None)
        if std is not None:
            fed.add(std[1])
        elif uv is not None and (uv_axes := _declared(uv.axis_system)) is not None:
            fed.add(uv_axes)
    if len(fed) == 1:
        axes = fed.pop()
        return axes, f"feeds the model's {axes}-axis standard outputs"
    if axes_option in ("body", "stability"):
        return axes_option, "the axes option"
    return None, "its axes are not declared (no axisSystem, no standard name, feeds no standard output): give axes"
