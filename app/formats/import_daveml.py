"""Import a DAVE-ML 2.0 model (ANSI/AIAA S-119): tables the store can index, build-up outputs sampled on the
model's own breakpoints, every ``checkData`` static shot run first (docs/formats.md "DAVE-ML").

What is stored, per output variable of the model (written by a function or a calculation):

- A table over α, β and Mach only: its points, exactly as printed.
- An output computed from α, β and Mach through other tables and calculations (a build-up, or a table
  over total angle of attack): sampled on the breakpoints the model's own tables give those inputs, inside
  their ranges; said in the notes.
- Anything depending on another input (a control deflection, a body rate, altitude…): not stored, listed.

Names come from what the file declares: the S-119 standard name, then the words of the function's name
or description, then the varID/name spelling (``names.canonical``). Axes come from the variable's
``axisSystem``, its standard name, the standard outputs it feeds, or the quantity itself when the two
axis systems agree for it; otherwise from the ``axes`` option, and without it the output is not stored.
"""

from __future__ import annotations

import hashlib
from itertools import product
from typing import Any

from app.formats import daveml, names
from app.formats.common import (
    LENGTH_UNITS,
    ConfigSpec,
    ImportOptions,
    ImportResult,
    SourceSpec,
    rejected,
    slugify,
    store,
)
from app.formats.daveml_eval import Evaluator, breakpoints_of, run_checks
from app.formats.daveml_names import axes_of, name_of
from app.formats.errors import FormatError, listed
from app.formats.mathml import MathError, local_name
from app.formats.mathml import names as mathml_names

MAX_SAMPLES = 20_000  # points sampled from one model's calculations, at most

_REF_VARS = {"s_ref": ("referencewingarea", "referencearea", "sref", "swing"),
             "b_ref": ("referencewingspan", "lateralreferencelength", "bref", "bwing", "bspan"),
             "c_ref": ("referencewingchord", "longitudinalreferencelength", "cbar", "cref", "cbarw")}


def _ref_from(model: daveml.Model) -> dict[str, float | None]:
    out: dict[str, float | None] = dict.fromkeys(_REF_VARS)
    for v in model.variables.values():
        key = next((k for k, ids in _REF_VARS.items() if v.var_id.lower() in ids or v.name.lower() in ids), None)
        if key is None or v.initial is None:
            continue
        unit = v.units.lower().rstrip("2").replace("^", "").replace("sq", "")
        factor = LENGTH_UNITS.get(unit)
        if factor is None:
            continue
        out[key] = v.initial * (factor ** 2 if key == "s_ref" else factor)
    return out


_AT = {"mach": "Mach", "alpha_deg": "α", "beta_deg": "β"}  # a table without that input is stored at 0 in it


# S-119 standard inputs an output's static part is taken without: the body rates (their terms are the rate
# derivatives' own tables) and the other controls, held at 0; the airspeed, which must then not matter
_RATES = ("bodyangularrate_roll", "bodyangularrate_pitch", "bodyangularrate_yaw")
_HELD_CONTROLS = ("ailerondeflection", "rudderdeflection")
_AIRSPEED = ("trueairspeed",)
_ELEVATOR = ("elevatordeflection",)  # the δ of the store's index (delta_deg) for a longitudinal table
_SPEEDS = (100.0, 1000.0)  # two airspeeds (in the model's units) the static part must not tell apart


class _SpeedDependent(Exception):
    """An output's static part (body rates at 0) still depends on the airspeed."""


def _held_inputs(model: daveml.Model, inputs: list[str]) -> dict[str, float]:
    """The inputs of a standard output held for its static part: body rates and controls other than the
    elevator at 0, the airspeed at the first of ``_SPEEDS`` (checked by ``_static_value`` not to matter)."""
    held: dict[str, float] = {}
    for f in inputs:
        label = model.variables[f].name.strip().lower() if f in model.variables else ""
        if label in _RATES or label in _HELD_CONTROLS:
            held[f] = 0.0
        elif label in _AIRSPEED:
            held[f] = _SPEEDS[0]
    return held


def _input_dimension(model: daveml.Model, f: str) -> tuple[str, float] | str:
    """``names.dimension``, plus the elevator deflection as the store's control deflection δ (delta_deg)."""
    v = model.variables[f]
    if v.name.strip().lower() in _ELEVATOR:
        factor = names.angle_factor(v.units)
        return ("delta_deg", factor) if factor is not None else f"{v.name} has units {v.units!r}, not an angle"
    return names.dimension(f, v.name, v.units)


def _static_value(ev: Evaluator, vid: str, point: dict[str, float], held: dict[str, float]) -> float:
    """The output at ``point`` with the held inputs; with an airspeed among them, the same at both ``_SPEEDS``."""
    value = ev.run({**point, **held}, strict=True)(vid)
    speeds = [f for f, x in held.items() if x == _SPEEDS[0]]
    if speeds and ev.run({**point, **held, **dict.fromkeys(speeds, _SPEEDS[1])}, strict=True)(vid) != value:
        raise _SpeedDependent(vid)
    return value


def _grid(model: daveml.Model, ev: Evaluator, f: str) -> list[float]:
    """The breakpoints of ``f``: those of the tables over it, and the values of ``f`` at which a variable
    computed from ``f`` alone (|β|, say) meets the breakpoints of its own tables (tried at ±b, kept when exact)."""
    vals = set(breakpoints_of(model, f))
    for v in model.variables.values():
        if v.calculation is None or v.var_id in ev.writer or mathml_names(v.calculation) != {f}:
            continue
        for b in breakpoints_of(model, v.var_id):
            for x in (b, -b):
                try:
                    if ev.run({f: x})(v.var_id) == b:
                        vals.add(x)
                except MathError:
                    continue
    return sorted(vals)


def import_daveml(data: bytes, file_name: str, opts: ImportOptions, created_by: str = "") -> ImportResult:
    sha = hashlib.sha256(data).hexdigest()
    try:
        model = daveml.parse(data)
    except FormatError as exc:
        return rejected("daveml", file_name, sha, exc.line, exc.message, exc.column, exc.value)
    notes: list[str] = []
    checks = run_checks(model)
    failed = [c for c in checks if not c.passed]
    if failed:
        items = [f"{c.case!r} (line {c.line}): {c.error or c.worst}" for c in failed]
        return rejected("daveml", file_name, sha, failed[0].line,
                        f"{len(failed)} of {len(checks)} checkData static shot(s) fail through the store's evaluator: "
                        + listed(items), "staticShot", failed[0].case)
    if checks:
        notes.append(f"all {len(checks)} checkData static shot(s) pass through the store's evaluator")
    ev = Evaluator(model)
    ref = _ref_from(model)
    title = model.name or file_name
    cslug = opts.configuration or slugify(title)
    sslug = opts.source or slugify(f"daveml-{title}")
    rows: list[dict[str, Any]] = []
    lines: list[int] = []
    skipped: list[str] = []
    sampled: list[str] = []
    outputs = [f.output for f in model.functions] + [v.var_id for v in model.variables.values()
                                                      if v.calculation is not None and v.var_id not in ev.writer]
    budget = MAX_SAMPLES
    implicit: set[str] = set()
    mach_free: set[str] = set()  # coefficients whose every table has no Mach input: they hold at any Mach
    mach_dep: set[str] = set()
    for vid in dict.fromkeys(outputs):
        var = model.variables.get(vid)
        fn = ev.writer.get(vid)
        name, std_axes, why = name_of(var, vid, fn)
        if name is None and why:
            skipped.append(f"{vid}: {why}")
            continue
        if name is None:
            if fn is not None or (var is not None and (var.is_output or var.standard)):
                skipped.append(f"{vid} ({var.name if var else fn.name if fn else ''}): no canonical coefficient name")
            continue
        axes, how = axes_of(ev, vid, name, std_axes, opts.axes)
        if axes is None:
            skipped.append(f"{vid} ({name}): {how}")
            continue
        if how and how != "standard name":
            notes.append(f"{vid} ({name}) in {axes} axes: {how}")
        out_units = var.units if var is not None else ""
        units = "per_deg" if names.per_degree(out_units) else "per_rad"
        dims = [names.dimension(i, model.variables[i].name, model.variables[i].units) if i in model.variables
                else f"{i!r} is not defined" for i in (fn.inputs if fn is not None else ())]
        base: dict[str, Any] = {"configuration": cslug, "source": sslug, "coefficient": name, "mach": 0.0,
                                "alpha_deg": 0.0, "beta_deg": 0.0, "units": units, "axes": axes}
        if fn is not None and dims and all(not isinstance(d, str) for d in dims):
            given = {d[0] for d in dims if not isinstance(d, str)}
            implicit.update(v for k, v in _AT.items() if k not in given)
            (mach_dep if "mach" in given else mach_free).add(name)
            for p, v, s in zip(fn.points, fn.values, fn.sigma, strict=True):  # the table as printed
                row = dict(base, value=v)
                for d, x in zip(dims, p, strict=True):
                    assert not isinstance(d, str)
                    row[d[0]] = x * d[1]
                if s is not None:
                    row["uncertainty"] = s
                rows.append(row)
                lines.append(fn.line)
            continue
        every = sorted(ev.free_inputs(vid))
        held = _held_inputs(model, every) if var is not None and var.standard else {}
        free = [f for f in every if f not in held]
        free_dims = {f: _input_dimension(model, f) for f in free if f in model.variables}
        other = [str(d) for f, d in free_dims.items() if isinstance(d, str)] + \
            [f"{f!r} is not defined" for f in free if f not in model.variables]
        if not free:
            why = (f" once {', '.join(model.variables[f].name for f in sorted(held))} are held (its static part)"
                   if held else "")
            skipped.append(f"{vid} ({name}): a constant{why}, not a table over α, β or Mach")
            continue
        if other:
            skipped.append(f"{vid} ({name}) depends on {', '.join(other)}")
            continue
        grids = {f: _grid(model, ev, f) for f in free}
        if any(not g for g in grids.values()):
            skipped.append(f"{vid} ({name}): no table of the model gives breakpoints for "
                           + ", ".join(f for f, g in grids.items() if not g))
            continue
        n, start = 0, len(rows)
        for combo in product(*(grids[f] for f in free)):
            if budget <= 0:
                break
            budget -= 1
            try:
                value = _static_value(ev, vid, dict(zip(free, combo, strict=True)), held)
            except MathError:
                continue  # outside a table's breakpoints (the model would clamp) or undefined there
            except _SpeedDependent:
                n = -1
                break
            row = dict(base, value=value)
            for f, x in zip(free, combo, strict=True):
                d = free_dims[f]
                assert not isinstance(d, str)
                row[d[0]] = x * d[1]
            rows.append(row)
            lines.append(var.line if var is not None else fn.line if fn is not None else 0)
            n += 1
        if n < 0:
            del rows[start:], lines[start:]
            skipped.append(f"{vid} ({name}) depends on the airspeed with the body rates at zero")
            continue
        if n:
            given = {d[0] for d in free_dims.values() if not isinstance(d, str)}
            implicit.update(v for k, v in _AT.items() if k not in given)
            (mach_dep if "mach" in given else mach_free).add(name)
            sampled.append(f"{vid} ({name}) at {n} point(s) over {' × '.join(free)}"
                           + (f", its static part ({', '.join(sorted(held))} held: body rates and other controls at 0, "
                              "the airspeed checked not to matter)" if held else ""))
        else:
            skipped.append(f"{vid} ({name}): no sample point inside the model's tables")
    independent = tuple(sorted(mach_free - mach_dep))
    implicit.discard("Mach")
    if independent:
        notes.append(f"Mach-independent (no table of theirs has Mach as an input): {', '.join(independent)}; stored "
                     "once and used at every Mach")
    if implicit:
        where = "; ".join(f"tables without {d} as an input are stored at {d} = 0" for d in sorted(implicit))
        notes.append(f"{where} (the index needs a value, and the model gives the same number at any): a lookup at "
                     "another value there clamps to it only with extrapolate='nearest'")
    if sampled:
        notes.append("sampled from the model's calculations on its own breakpoints (not printed in the file as "
                     "a table): " + listed(sampled))
    if skipped:
        notes.append("not stored: " + listed(skipped))
    consts = [f"{v.var_id} = {v.initial}" for v in model.variables.values() if v.initial is not None
              and v.calculation is None and v.var_id not in ev.writer and names.canonical(v.var_id, v.name)]
    if consts:
        notes.append("constant outputs not stored (no table over α, β or Mach): " + listed(consts))
    correlated = [f"{v.var_id}" for v in model.variables.values() if v.uncertainty is not None
                  and any(local_name(c.tag) in ("correlatesWith", "correlation") for c in v.uncertainty.iter())]
    asym = [v.var_id for v in model.variables.values() if v.uncertainty is not None
            and len({(b.text or "").strip() for b in v.uncertainty.iter() if local_name(b.tag) == "bounds"}) > 1]
    if asym:
        notes.append("asymmetric uniform bounds: each value keeps the 1σ of its interval (width/√12); the interval's "
                     "centre is not the tabulated value and is not stored: " + ", ".join(asym))
    if correlated:
        notes.append("correlated uncertainty (each value keeps its own 1σ; the correlation is not a stored "
                     "quantity): " + ", ".join(correlated))
    configs = [ConfigSpec(slug=cslug, name=title, s_ref=ref["s_ref"], b_ref=ref["b_ref"], c_ref=ref["c_ref"],
                          description=f"created by importing {file_name} (DAVE-ML)")]
    sources = [SourceSpec(slug=sslug, kind=opts.kind or "estimated", name=f"DAVE-ML: {title}",
                          facility=model.author, method="DAVE-ML model", citation=file_name,
                          notes="; ".join([model.description[:1500], *notes])[:4000])]
    return store("daveml", file_name, sha, rows, lines, configs, sources, opts, notes, created_by, independent)
