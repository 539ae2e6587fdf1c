"""Evaluate a DAVE-ML model as S-119 defines it: its tables, its MathML calculations, its limits; run its
``checkData`` static shots; sample an output over the model's own breakpoints. Pure (numpy, scipy, stdlib).

The rules followed (ANSI/AIAA S-119-2011; docs/formats.md "DAVE-ML"):

- A variable's value is, in order: the value given as an input, the output of the function that writes
  it, its ``<calculation>``, its ``initialValue``. ``minValue`` / ``maxValue`` limit it (§5.3).
- Gridded tables are interpolated linearly in every dimension (``interpolate`` ``linear``, the default;
  ``floor``, ``ceiling`` and ``discrete`` (nearest) are also read); outside the breakpoints a dimension is
  held at its end value unless its ``independentVarRef`` says ``extrapolate`` ``min``, ``max`` or ``both``
  (§5.6.2). Ungridded tables are interpolated linearly over the Delaunay triangulation of their points
  (S-119 leaves the method to the implementer: this is an approximation, said here and in the docs), and
  refuse a point outside their hull.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property
from itertools import product

import numpy as np

from app.formats import mathml
from app.formats.daveml import CheckCase, Function, Model, Variable
from app.formats.mathml import MathError


def _bracket(axis: Sequence[float], x: float, extrapolate: str, interpolate: str,
             strict: bool = False) -> tuple[int, float]:
    """(lower index, weight of the upper point) of x on a breakpoint set. ``strict``: refuse an x the table
    would hold at its end value (outside its breakpoints without extrapolation)."""
    n = len(axis)
    lo_ok = extrapolate in ("min", "both")
    hi_ok = extrapolate in ("max", "both")
    if strict and ((x < axis[0] and not lo_ok) or (x > axis[-1] and not hi_ok)):
        raise MathError(None, f"{x:g} is outside the breakpoints {axis[0]:g} … {axis[-1]:g}")
    if n == 1:
        return 0, 0.0
    if x < axis[0] and not lo_ok:
        x = axis[0]
    if x > axis[-1] and not hi_ok:
        x = axis[-1]
    i = int(np.searchsorted(axis, x, side="right")) - 1
    i = min(max(i, 0), n - 2)
    t = (x - axis[i]) / (axis[i + 1] - axis[i])
    if interpolate == "linear":
        return i, t
    if interpolate == "floor":
        return i, 1.0 if t >= 1.0 else 0.0
    if interpolate == "ceiling":
        return i, 0.0 if t <= 0.0 else 1.0
    if interpolate == "discrete":
        return i, 1.0 if t >= 0.5 else 0.0
    raise MathError(None, f"interpolate={interpolate!r} is not evaluated by this store (linear, floor, ceiling, "
                          "discrete are)", "interpolate", interpolate)


def interpolate_gridded(fn: Function, x: Sequence[float], strict: bool = False) -> float:
    assert fn.grid is not None
    shape = [len(a) for a in fn.grid]
    values = np.asarray(fn.values, dtype=float).reshape(shape)  # last breakpoint set fastest (S-119)
    brackets = [_bracket(a, xi, fn.extrapolate[k] if k < len(fn.extrapolate) else "neither",
                         fn.interpolate[k] if k < len(fn.interpolate) else "linear", strict)
                for k, (a, xi) in enumerate(zip(fn.grid, x, strict=True))]
    total = 0.0
    for corner in product((0, 1), repeat=len(brackets)):
        w = 1.0
        idx: list[int] = []
        for (i, t), c in zip(brackets, corner, strict=True):
            w *= t if c else 1.0 - t
            idx.append(min(i + c, values.shape[len(idx)] - 1))
        if w:
            total += w * float(values[tuple(idx)])
    return total


def interpolate_ungridded(fn: Function, x: Sequence[float]) -> float:
    pts = np.asarray(fn.points, dtype=float)
    vals = np.asarray(fn.values, dtype=float)
    target = np.asarray(x, dtype=float)
    hit = np.flatnonzero(np.all(np.isclose(pts, target, rtol=0, atol=1e-12), axis=1))
    if hit.size:
        return float(vals[hit[0]])
    if pts.shape[1] == 1:
        order = np.argsort(pts[:, 0])
        if not pts[order[0], 0] <= target[0] <= pts[order[-1], 0]:
            raise MathError(fn.line, f"function {fn.name!r}: {list(x)} is outside its ungridded points")
        return float(np.interp(target[0], pts[order, 0], vals[order]))
    from scipy.interpolate import LinearNDInterpolator

    out = float(LinearNDInterpolator(pts, vals)(target[None, :])[0])
    if math.isnan(out):
        raise MathError(fn.line, f"function {fn.name!r}: {list(x)} is outside the hull of its ungridded points")
    return out


class Evaluator:
    """One model; ``run(inputs)`` gives a ``value_of(varID)`` for one set of inputs (memoised)."""

    def __init__(self, model: Model) -> None:
        self.model = model
        self.writer: dict[str, Function] = {f.output: f for f in model.functions}
        self.by_name: dict[str, str] = {}
        for v in model.variables.values():
            self.by_name.setdefault(v.name, v.var_id)
            self.by_name.setdefault(v.var_id, v.var_id)

    def var_id(self, signal: str) -> str | None:
        """A checkData signal names a variable by its name (S-119 signalName) or by its varID."""
        return self.by_name.get(signal.strip())

    def run(self, inputs: Mapping[str, float], strict: bool = False) -> Callable[[str], float]:
        memo: dict[str, float] = {}
        busy: set[str] = set()

        def limited(var: Variable | None, x: float) -> float:
            if var is not None and var.min_value is not None:
                x = max(x, var.min_value)
            if var is not None and var.max_value is not None:
                x = min(x, var.max_value)
            return x

        def value_of(vid: str) -> float:
            if vid in memo:
                return memo[vid]
            if vid in busy:
                raise MathError(None, f"variable {vid!r} depends on itself", "varID", vid)
            var = self.model.variables.get(vid)
            busy.add(vid)
            try:
                if vid in inputs:
                    x = float(inputs[vid])
                elif vid in self.writer:
                    fn = self.writer[vid]
                    args = [value_of(i) for i in fn.inputs]
                    x = interpolate_gridded(fn, args, strict) if fn.grid is not None \
                        else interpolate_ungridded(fn, args)
                elif var is not None and var.calculation is not None:
                    x = mathml.evaluate(var.calculation, value_of)
                elif var is not None and var.initial is not None:
                    x = var.initial
                elif var is None:
                    raise MathError(None, f"unknown variable {vid!r}", "varID", vid)
                else:
                    raise MathError(var.line, f"input {vid!r} ({var.name}) has no value: give it", "varID", vid)
            finally:
                busy.discard(vid)
            memo[vid] = limited(var, x)
            return memo[vid]

        return value_of

    def free_inputs(self, vid: str) -> set[str]:
        """The variables with no function, calculation or initial value that ``vid`` depends on."""
        seen: set[str] = set()
        free: set[str] = set()
        stack = [vid]
        while stack:
            v = stack.pop()
            if v in seen:
                continue
            seen.add(v)
            var = self.model.variables.get(v)
            if v in self.writer:
                stack.extend(self.writer[v].inputs)
            elif var is not None and var.calculation is not None:
                stack.extend(mathml.names(var.calculation))
            elif var is None or var.initial is None:
                free.add(v)
        return free

    @cached_property
    def _direct_users(self) -> dict[str, set[str]]:
        """For each variable, the functions' outputs and calculated variables that read it directly."""
        direct: dict[str, set[str]] = {}
        for f in self.model.functions:
            for i in f.inputs:
                direct.setdefault(i, set()).add(f.output)
        for v in self.model.variables.values():
            if v.calculation is not None:
                for i in mathml.names(v.calculation):
                    direct.setdefault(i, set()).add(v.var_id)
        return direct

    def users(self, vid: str) -> set[str]:
        """Every variable whose value depends on ``vid`` (through functions and calculations)."""
        direct = self._direct_users
        out: set[str] = set()
        stack = [vid]
        while stack:
            for u in direct.get(stack.pop(), set()):
                if u not in out:
                    out.add(u)
                    stack.append(u)
        return out


@dataclass(frozen=True)
class CheckResult:
    case: str
    line: int
    passed: bool
    compared: int  # outputs compared
    worst: str  # the output furthest outside (or nearest to) its tolerance: "name: got x, file y, tol t"
    error: str = ""  # why the shot could not be evaluated


def run_checks(model: Model) -> list[CheckResult]:
    ev = Evaluator(model)
    out: list[CheckResult] = []
    for case in model.checks:
        out.append(_run_one(ev, case))
    return out


def _run_one(ev: Evaluator, case: CheckCase) -> CheckResult:
    inputs: dict[str, float] = {}
    for s in case.inputs:
        vid = ev.var_id(s.name)
        if vid is None:
            return CheckResult(case.name, case.line, False, 0, "", f"input signal {s.name!r} names no variable")
        inputs[vid] = s.value
    value_of = ev.run(inputs)
    worst, worst_ratio, compared = "", -1.0, 0
    for s in case.outputs:
        vid = ev.var_id(s.name)
        if vid is None:
            return CheckResult(case.name, case.line, False, compared, worst, f"output signal {s.name!r} names no variable")
        try:
            got = value_of(vid)
        except MathError as exc:
            return CheckResult(case.name, case.line, False, compared, worst, f"{s.name}: {exc.message}")
        tol = s.tol if s.tol is not None else 1e-6 * max(1.0, abs(s.value))
        ratio = abs(got - s.value) / tol if tol > 0 else (0.0 if got == s.value else math.inf)
        compared += 1
        if ratio > worst_ratio:
            worst_ratio, worst = ratio, f"{s.name}: model {got:.10g}, file {s.value:.10g}, tolerance {tol:g}"
    return CheckResult(case.name, case.line, worst_ratio <= 1.0, compared, worst)


def breakpoints_of(model: Model, vid: str) -> list[float]:
    """Every breakpoint of every table that takes ``vid`` directly as an input: the model's own grid for it."""
    vals: set[float] = set()
    for f in model.functions:
        if f.grid is None:
            vals.update(p[k] for p in f.points for k, i in enumerate(f.inputs) if i == vid)
            continue
        for axis, i in zip(f.grid, f.inputs, strict=True):
            if i == vid:
                vals.update(axis)
    return sorted(vals)
