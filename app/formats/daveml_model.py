"""What a DAVE-ML 2.0 file (ANSI/AIAA S-119) reads into (app.formats.daveml): its variables, its functions (the
tables, unravelled into points), its ``checkData`` static shots, and the model that holds them. Pure: frozen
dataclasses; a MathML calculation and a variable's uncertainty stay the elements they were read from."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, field


@dataclass(frozen=True)
class Variable:
    var_id: str
    name: str
    units: str
    initial: float | None
    description: str
    line: int
    calculation: ET.Element | None = None  # the MathML <math> element of a <calculation>
    axis_system: str = ""  # the axisSystem attribute, as written
    standard: bool = False  # <isStdAIAA/>: the name is an S-119 standard name
    is_input: bool = False
    is_output: bool = False
    min_value: float | None = None
    max_value: float | None = None
    uncertainty: ET.Element | None = None  # a variable-level <uncertainty>, applied to the function writing it


@dataclass(frozen=True)
class Function:
    """A table: ``points[i]`` are the independent values (in ``inputs`` order), ``values[i]`` the output."""

    name: str
    output: str  # varID
    inputs: tuple[str, ...]  # varIDs
    points: tuple[tuple[float, ...], ...]
    values: tuple[float, ...]
    sigma: tuple[float | None, ...]  # 1σ absolute uncertainty per point, None where not given
    line: int
    grid: tuple[tuple[float, ...], ...] | None = None  # a gridded table's breakpoints per input
    extrapolate: tuple[str, ...] = ()  # per input: neither | min | max | both (S-119 independentVarRef)
    interpolate: tuple[str, ...] = ()  # per input: linear (default) | discrete | floor | ceiling | …


@dataclass(frozen=True)
class Signal:
    name: str  # signalName (a variable's name) or varID
    units: str
    value: float
    tol: float | None = None


@dataclass(frozen=True)
class CheckCase:
    """One ``checkData`` static shot: inputs, and the outputs the model must give within their tolerance."""

    name: str
    line: int
    inputs: tuple[Signal, ...]
    outputs: tuple[Signal, ...]


@dataclass(frozen=True)
class Model:
    name: str
    author: str
    created: str
    description: str
    variables: dict[str, Variable]
    functions: tuple[Function, ...]
    check_cases: int = 0
    notes: tuple[str, ...] = field(default_factory=tuple)
    checks: tuple[CheckCase, ...] = ()
