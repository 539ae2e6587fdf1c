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
from dataclasses import dataclass, field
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


@dataclass
class _Found:
    """What the outputs of one model give, output by output: the rows (with the lines they come from), what was
    sampled and what was not stored, the notes, the index inputs tables are stored at 0 in, which coefficients
    have a Mach input in some table and which in none, and the sample points left (``MAX_SAMPLES`` at first)."""

    model: daveml.Model
    ev: Evaluator
    notes: list[str]
    budget: int
    rows: list[dict[str, Any]] = field(default_factory=list)
    lines: list[int] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)
    sampled: list[str] = field(default_factory=list)
    implicit: set[str] = field(default_factory=set)
    mach_free: set[str] = field(default_factory=set)  # coefficients whose every table has no Mach input
    mach_dep: set[str] = field(default_factory=set)

    def indexed(self, name: str, given: set[str]) -> None:
        """``name`` is stored over the index inputs ``given``: the others are held at 0, Mach among them or not."""
        self.implicit.update(v for k, v in _AT.items() if k not in given)
        (self.mach_dep if "mach" in given else self.mach_free).add(name)


def _checked(model: daveml.Model, file_name: str, sha: str) -> ImportResult | list[str]:
    """The model's ``checkData`` static shots run through the store's evaluator: the refusal when one fails,
    otherwise the notes (one, when there are shots)."""
    checks = run_checks(model)
    failed = [c for c in checks if not c.passed]
    if failed:
        items = [f"{c.case!r} (line {c.line}): {c.error or c.worst}" for c in failed]
        return rejected("daveml", file_name, sha, failed[0].line,
                        f"{len(failed)} of {len(checks)} checkData static shot(s) fail through the store's evaluator: "
                        + listed(items), "staticShot", failed[0].case)
    return [f"all {len(checks)} checkData static shot(s) pass through the store's evaluator"] if checks else []


def _coefficient(found: _Found, vid: str, var: daveml.Variable | None, fn: daveml.Function | None,
                 opts: ImportOptions) -> tuple[str, str] | None:
    """(canonical name, axes) of an output, or None when it is not stored (and ``found`` says why, when it says)."""
    name, std_axes, why = name_of(var, vid, fn)
    if name is None and why:
        found.skipped.append(f"{vid}: {why}")
        return None
    if name is None:
        if fn is not None or (var is not None and (var.is_output or var.standard)):
            found.skipped.append(f"{vid} ({var.name if var else fn.name if fn else ''}): no canonical coefficient name")
        return None
    axes, how = axes_of(found.ev, vid, name, std_axes, opts.axes)
    if axes is None:
        found.skipped.append(f"{vid} ({name}): {how}")
        return None
    if how and how != "standard name":
        found.notes.append(f"{vid} ({name}) in {axes} axes: {how}")
    return name, axes


def _output(found: _Found, vid: str, opts: ImportOptions, cslug: str, sslug: str) -> None:
    """One output of the model: its table as printed when a function over α, β and Mach writes it, otherwise its
    values sampled from the model's calculations (``_sampled``)."""
    model = found.model
    var = model.variables.get(vid)
    fn = found.ev.writer.get(vid)
    coefficient = _coefficient(found, vid, var, fn, opts)
    if coefficient is None:
        return
    name, axes = coefficient
    out_units = var.units if var is not None else ""
    units = "per_deg" if names.per_degree(out_units) else "per_rad"
    dims = [names.dimension(i, model.variables[i].name, model.variables[i].units) if i in model.variables
            else f"{i!r} is not defined" for i in (fn.inputs if fn is not None else ())]
    base: dict[str, Any] = {"configuration": cslug, "source": sslug, "coefficient": name, "mach": 0.0,
                            "alpha_deg": 0.0, "beta_deg": 0.0, "units": units, "axes": axes}
    if fn is not None and dims and all(not isinstance(d, str) for d in dims):
        _printed(found, fn, [d for d in dims if not isinstance(d, str)], name, base)
    else:
        _sampled(found, vid, var, fn, name, base)


def _printed(found: _Found, fn: daveml.Function, dims: list[tuple[str, float]], name: str,
             base: dict[str, Any]) -> None:
    """A function over α, β and Mach: its points, exactly as printed (with their 1σ where given)."""
    found.indexed(name, {d[0] for d in dims})
    for p, v, s in zip(fn.points, fn.values, fn.sigma, strict=True):
        row = dict(base, value=v)
        for d, x in zip(dims, p, strict=True):
            row[d[0]] = x * d[1]
        if s is not None:
            row["uncertainty"] = s
        found.rows.append(row)
        found.lines.append(fn.line)


def _sampled(found: _Found, vid: str, var: daveml.Variable | None, fn: daveml.Function | None, name: str,
             base: dict[str, Any]) -> None:
    """An output computed from α, β and Mach: sampled on the breakpoints the model's tables give those inputs
    (a standard output's static part: body rates and other controls held), or why not."""
    model = found.model
    every = sorted(found.ev.free_inputs(vid))
    held = _held_inputs(model, every) if var is not None and var.standard else {}
    free = [f for f in every if f not in held]
    free_dims = {f: _input_dimension(model, f) for f in free if f in model.variables}
    other = [str(d) for f, d in free_dims.items() if isinstance(d, str)] + \
        [f"{f!r} is not defined" for f in free if f not in model.variables]
    if not free:
        why = (f" once {', '.join(model.variables[f].name for f in sorted(held))} are held (its static part)"
               if held else "")
        found.skipped.append(f"{vid} ({name}): a constant{why}, not a table over α, β or Mach")
        return
    if other:
        found.skipped.append(f"{vid} ({name}) depends on {', '.join(other)}")
        return
    grids = {f: _grid(model, found.ev, f) for f in free}
    if any(not g for g in grids.values()):
        found.skipped.append(f"{vid} ({name}): no table of the model gives breakpoints for "
                             + ", ".join(f for f, g in grids.items() if not g))
        return
    dims = {f: d for f, d in free_dims.items() if not isinstance(d, str)}
    line = var.line if var is not None else fn.line if fn is not None else 0
    n = _sample_points(found, vid, [(f, grids[f], dims[f]) for f in free], held, base, line)
    if n < 0:
        found.skipped.append(f"{vid} ({name}) depends on the airspeed with the body rates at zero")
    elif n:
        found.indexed(name, {d[0] for d in dims.values()})
        found.sampled.append(f"{vid} ({name}) at {n} point(s) over {' × '.join(free)}"
                             + (f", its static part ({', '.join(sorted(held))} held: body rates and other controls "
                                "at 0, the airspeed checked not to matter)" if held else ""))
    else:
        found.skipped.append(f"{vid} ({name}): no sample point inside the model's tables")


def _sample_points(found: _Found, vid: str, free: list[tuple[str, list[float], tuple[str, float]]],
                   held: dict[str, float], base: dict[str, Any], line: int) -> int:
    """Rows of ``vid`` at every combination of the free inputs' grids, while the sample budget lasts (a point
    where the model is undefined or would clamp is left out): how many, or -1 (and no row) when the output
    depends on the airspeed."""
    n, start = 0, len(found.rows)
    for combo in product(*(g for _f, g, _d in free)):
        if found.budget <= 0:
            break
        found.budget -= 1
        try:
            value = _static_value(found.ev, vid, {f: x for (f, _g, _d), x in zip(free, combo, strict=True)}, held)
        except MathError:
            continue  # outside a table's breakpoints (the model would clamp) or undefined there
        except _SpeedDependent:
            del found.rows[start:], found.lines[start:]
            return -1
        row = dict(base, value=value)
        for (_f, _g, d), x in zip(free, combo, strict=True):
            row[d[0]] = x * d[1]
        found.rows.append(row)
        found.lines.append(line)
        n += 1
    return n


def _closing_notes(found: _Found) -> tuple[str, ...]:
    """The notes on the model as a whole (appended to ``found.notes``); the Mach-independent coefficients."""
    model, notes = found.model, found.notes
    independent = tuple(sorted(found.mach_free - found.mach_dep))
    found.implicit.discard("Mach")
    if independent:
        notes.append(f"Mach-independent (no table of theirs has Mach as an input): {', '.join(independent)}; stored "
                     "once and used at every Mach")
    if found.implicit:
        where = "; ".join(f"tables without {d} as an input are stored at {d} = 0" for d in sorted(found.implicit))
        notes.append(f"{where} (the index needs a value, and the model gives the same number at any): a lookup at "
                     "another value there clamps to it only with extrapolate='nearest'")
    if found.sampled:
        notes.append("sampled from the model's calculations on its own breakpoints (not printed in the file as "
                     "a table): " + listed(found.sampled))
    if found.skipped:
        notes.append("not stored: " + listed(found.skipped))
    consts = [f"{v.var_id} = {v.initial}" for v in model.variables.values() if v.initial is not None
              and v.calculation is None and v.var_id not in found.ev.writer and names.canonical(v.var_id, v.name)]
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
    return independent


def import_daveml(data: bytes, file_name: str, opts: ImportOptions, created_by: str = "") -> ImportResult:
    sha = hashlib.sha256(data).hexdigest()
    try:
        model = daveml.parse(data)
    except FormatError as exc:
        return rejected("daveml", file_name, sha, exc.line, exc.message, exc.column, exc.value)
    checked = _checked(model, file_name, sha)
    if isinstance(checked, ImportResult):
        return checked
    found = _Found(model, Evaluator(model), checked, MAX_SAMPLES)
    ref = _ref_from(model)
    title = model.name or file_name
    cslug = opts.configuration or slugify(title)
    sslug = opts.source or slugify(f"daveml-{title}")
    outputs = [f.output for f in model.functions] + [v.var_id for v in model.variables.values()
                                                      if v.calculation is not None and v.var_id not in found.ev.writer]
    for vid in dict.fromkeys(outputs):
        _output(found, vid, opts, cslug, sslug)
    independent = _closing_notes(found)
    configs = [ConfigSpec(slug=cslug, name=title, s_ref=ref["s_ref"], b_ref=ref["b_ref"], c_ref=ref["c_ref"],
                          description=f"created by importing {file_name} (DAVE-ML)")]
    sources = [SourceSpec(slug=sslug, kind=opts.kind or "estimated", name=f"DAVE-ML: {title}",
                          facility=model.author, method="DAVE-ML model", citation=file_name,
                          notes="; ".join([model.description[:1500], *found.notes])[:4000])]
    return store("daveml", file_name, sha, found.rows, found.lines, configs, sources, opts, found.notes, created_by,
                 independent)
