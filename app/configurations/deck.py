"""Digital DATCOM input decks (for005): namelists, NACA airfoil cards and case-control cards, read with the line and
column of every error (docs/estimation.md, "The input deck").

The card rules are those of the Digital DATCOM user's manual (AFFDL-TR-79-3032, Vol. I, its description of the
input; docs/references.md): a namelist starts with ``$NAME`` and ends at the next ``$``, over as many cards as it needs;
``NAME=value`` sets a scalar, ``NAME(i)=v1,v2,...`` sets an array from element i on; reals are Fortran reals
(``1.``, ``.624E6``, ``1.D0``), logicals ``.TRUE.``/``.FALSE.``; a card with ``*`` in column 1 is a comment, also
inside a namelist. Control cards: ``CASEID`` (the case's title), ``DIM FT|IN|M|CM``, ``DERIV DEG|RAD``, ``DAMP``,
``PART``, ``BUILD``, ``TRIM``, ``DUMP``, ``PLOT``, ``WRITE``, ``SAVE`` (the next case starts from this case's inputs
and overrides only what it gives again) and ``NEXT CASE`` (the case ends). ``NACA`` cards give a surface's section
(``NACA W 4 0012`` or ``NACA-W-4-0012``: surface W, H, V or F, series, designation). Cards are 80 columns:
what stands beyond column 80 is not read (a print file's echo puts DATCOM's own ``** ERROR **`` marks there).

Pure Python (stdlib only), like the numerical core: text in, frozen dataclasses out.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Literal

Value = float | bool

# The input namelists of AFFDL-TR-79-3032 Vol. I; any other $NAME is refused.
NAMELISTS = frozenset({
    "FLTCON", "OPTINS", "SYNTHS", "BODY", "WGPLNF", "WGSCHR", "HTPLNF", "HTSCHR", "VTPLNF", "VTSCHR", "VFPLNF",
    "VFSCHR", "SYMFLP", "ASYFLP", "CONTAB", "PROPWR", "JETPWR", "LARWB", "TRNJET", "HYPEFF", "GRNDEF", "TVTPAN",
    *(f"EXPR{i:02d}" for i in range(1, 10)),
})
CONTROL_WORDS = frozenset({"CASEID", "DIM", "DERIV", "DAMP", "PART", "BUILD", "TRIM", "DUMP", "PLOT", "WRITE", "SAVE",
                           "NEXT", "NAMELIST"})
Dim = Literal["FT", "IN", "M", "CM"]
Deriv = Literal["DEG", "RAD"]


class DeckError(ValueError):
    """A card the reader cannot take: ``line`` and ``column`` are 1-based in the deck's text."""

    def __init__(self, line: int, column: int, message: str) -> None:
        super().__init__(f"line {line}, column {column}: {message}")
        self.line, self.column, self.message = line, column, message


@dataclass(frozen=True)
class Assignment:
    """``name(index)=values`` as written: ``index`` is 1-based (1 for a scalar written without one)."""

    namelist: str
    name: str
    index: int
    values: tuple[Value, ...]
    line: int
    column: int
    indexed: bool = False


@dataclass(frozen=True)
class NacaCard:
    surface: Literal["W", "H", "V", "F"]
    series: str
    designation: str
    line: int


@dataclass(frozen=True)
class Case:
    """One case's inputs as DATCOM reads them: ``namelists`` maps namelist → variable → value (a scalar, or the
    tuple of an array's elements from 1 on), after the previous case's SAVE; ``given`` holds this case's own
    assignments in deck order, with where each was written."""

    number: int
    line: int
    caseid: str | None
    dim: Dim
    deriv: Deriv
    damp: bool
    part: bool
    build: bool
    trim: bool
    save: bool
    namelists: MappingProxyType[str, MappingProxyType[str, Value | tuple[Value, ...]]]
    naca: tuple[NacaCard, ...]
    given: tuple[Assignment, ...] = field(default=())

    def get(self, namelist: str, name: str) -> Value | tuple[Value, ...] | None:
        return self.namelists.get(namelist, MappingProxyType({})).get(name)


@dataclass(frozen=True)
class Deck:
    cases: tuple[Case, ...]


_TOKEN = re.compile(r"""\s*(?:
    (?P<logical>\.(?:TRUE|FALSE|T|F)\.)
  | (?P<number>[+-]?(?:\d+\.?\d*|\.\d+)(?:[EeDd][+-]?\d+)?)
  | (?P<name>[A-Za-z][A-Za-z0-9]*)
  | (?P<punct>[(),=*])
)""", re.X)


@dataclass
class _Chars:
    """A namelist's text with the (line, column) of every character, comment cards left out."""

    text: str = ""
    where: list[tuple[int, int]] = field(default_factory=list)

    def add(self, s: str, line: int, col0: int) -> None:
        self.text += s
        self.where += [(line, col0 + k) for k in range(len(s))]


def _tokens(chars: _Chars, start: int) -> list[tuple[str, str, int, int]]:
    out = []
    pos = start
    text = chars.text
    while pos < len(text):
        if text[pos].isspace():
            pos += 1
            continue
        m = _TOKEN.match(text, pos)
        if not m or m.end() == pos:
            line, col = chars.where[pos]
            raise DeckError(line, col, f"unexpected {text[pos]!r}")
        kind = m.lastgroup or ""
        begin = m.start(kind)
        line, col = chars.where[begin]
        out.append((kind, m.group(kind).upper(), line, col))
        pos = m.end()
    return out


def _number(tok: str, line: int, col: int) -> float:
    try:
        return float(tok.replace("D", "E"))
    except ValueError as exc:  # pragma: no cover - the token pattern admits only numbers
        raise DeckError(line, col, f"not a number: {tok}") from exc


def _assignments(namelist: str, chars: _Chars, start: int) -> list[Assignment]:
    toks = _tokens(chars, start)
    out: list[Assignment] = []
    i = 0
    while i < len(toks):
        kind, text, line, col = toks[i]
        if kind == "punct" and text == ",":
            i += 1
            continue
        if kind != "name":
            raise DeckError(line, col, f"${namelist}: expected a variable name, found {text!r}")
        name, index, indexed = text, 1, False
        i += 1
        if i < len(toks) and toks[i][1] == "(":
            if i + 2 >= len(toks) or toks[i + 1][0] != "number" or toks[i + 2][1] != ")":
                raise DeckError(toks[i][2], toks[i][3], f"${namelist}: {name}( must be followed by an index and ')'")
            raw = toks[i + 1][1]
            if not re.fullmatch(r"\d+", raw) or int(raw) < 1:
                raise DeckError(toks[i + 1][2], toks[i + 1][3], f"${namelist}: {name}({raw}): the index must be 1, 2, ...")
            index, indexed = int(raw), True
            i += 3
        if i >= len(toks) or toks[i][1] != "=":
            where = toks[i] if i < len(toks) else (kind, text, line, col + len(name))
            raise DeckError(where[2], where[3], f"${namelist}: missing '=' after {name}")
        i += 1
        values: list[Value] = []
        while i < len(toks):
            k2, t2, l2, c2 = toks[i]
            if k2 == "name" and i + 1 < len(toks) and toks[i + 1][1] in ("=", "("):
                break  # the next assignment
            if k2 == "punct" and t2 == ",":
                i += 1
                continue
            if k2 == "number" and i + 2 < len(toks) and toks[i + 1][1] == "*":  # Fortran repeat: n*value
                if not re.fullmatch(r"\d+", t2) or int(t2) < 1:
                    raise DeckError(l2, c2, f"${namelist}: {name}: a repeat count must be 1, 2, ...")
                k3, t3, l3, c3 = toks[i + 2]
                if k3 not in ("number", "logical"):
                    raise DeckError(l3, c3, f"${namelist}: {name}: {t2}* must be followed by a value")
                v = t3 in (".TRUE.", ".T.") if k3 == "logical" else _number(t3, l3, c3)
                values += [v] * int(t2)
                i += 3
                continue
            if k2 == "number":
                values.append(_number(t2, l2, c2))
            elif k2 == "logical":
                values.append(t2 in (".TRUE.", ".T."))
            else:
                raise DeckError(l2, c2, f"${namelist}: {name}: expected a number or .TRUE./.FALSE., found {t2!r}")
            i += 1
        if not values:
            raise DeckError(line, col, f"${namelist}: {name} has no value")
        if len(values) > 1 and not indexed:
            indexed = True  # NAME=a,b,c sets an array from element 1, as NAME(1)=a,b,c
        out.append(Assignment(namelist, name, index, tuple(values), line, col, indexed))
    return out


def _apply(target: dict[str, dict[str, Value | tuple[Value, ...]]], a: Assignment) -> None:
    nl = target.setdefault(a.namelist, {})
    if not a.indexed:
        nl[a.name] = a.values[0]
        return
    old = nl.get(a.name)
    arr: list[Value | None] = list(old) if isinstance(old, tuple) else []
    end = a.index - 1 + len(a.values)
    if len(arr) < end:
        arr += [None] * (end - len(arr))
    arr[a.index - 1:end] = a.values
    if any(v is None for v in arr):
        missing = arr.index(None) + 1
        raise DeckError(a.line, a.column, f"${a.namelist}: {a.name}({a.index}) leaves {a.name}({missing}) unset")
    nl[a.name] = tuple(v for v in arr if v is not None)


_NACA = re.compile(r"NACA[\s-]+([WHVF])[\s-]+([0-9A-Z])[\s-]+(\S+)\s*$", re.I)  # series: one character


CARD_COLUMNS = 80


@dataclass
class _Open:
    """The case being read."""

    line: int = 0
    caseid: str | None = None
    flags: dict[str, bool] = field(default_factory=lambda: dict.fromkeys(("damp", "part", "build", "trim", "save"), False))
    given: list[Assignment] = field(default_factory=list)
    naca: list[NacaCard] = field(default_factory=list)
    touched: bool = False


def parse_deck(text: str) -> Deck:
    """Every case of a for005 deck (``NEXT CASE`` ends one; the last needs none)."""
    lines = [line[:CARD_COLUMNS] for line in text.splitlines()]
    cases: list[Case] = []
    saved: dict[str, dict[str, Value | tuple[Value, ...]]] = {}
    dim: Dim = "FT"
    deriv: Deriv = "DEG"

    cur = _Open()

    def close() -> None:
        nonlocal saved
        if not cur.touched:
            return
        merged = {k: dict(v) for k, v in saved.items()}
        for a in cur.given:
            _apply(merged, a)
        f = cur.flags
        case = Case(number=len(cases) + 1, line=cur.line, caseid=cur.caseid, dim=dim, deriv=deriv, damp=f["damp"],
                    part=f["part"], build=f["build"], trim=f["trim"], save=f["save"],
                    namelists=MappingProxyType({k: MappingProxyType(v) for k, v in merged.items()}),
                    naca=tuple(cur.naca), given=tuple(cur.given))
        cases.append(case)
        saved = merged if case.save else {}

    i = 0
    while i < len(lines):
        raw = lines[i].rstrip()
        n = i + 1
        i += 1
        if not raw.strip() or raw.startswith("*"):
            continue
        body = raw.strip()
        col = raw.index(body[0]) + 1
        if not cur.touched:
            cur.line = n
        if body.startswith("$"):
            m = re.match(r"\$\s*([A-Za-z0-9]+)", body)
            if not m:
                raise DeckError(n, col, "a namelist must start with $NAME")
            name = m.group(1).upper()
            if name not in NAMELISTS:
                raise DeckError(n, col + 1, f"unknown namelist ${name}")
            chars = _Chars()
            rest_start = col - 1 + m.end()
            line_text, line_no, offset = raw[rest_start:], n, rest_start + 1
            while True:
                end = line_text.find("$")
                if end >= 0:
                    chars.add(line_text[:end] + " ", line_no, offset)
                    tail = line_text[end + 1:].strip()
                    if tail:
                        raise DeckError(line_no, offset + end + 1 + line_text[end + 1:].index(tail[0]),
                                        f"text after the end of ${name}: {tail!r}")
                    break
                chars.add(line_text + " ", line_no, offset)
                while i < len(lines) and lines[i].startswith("*"):
                    i += 1  # a comment card inside a namelist
                if i >= len(lines):
                    raise DeckError(n, col, f"${name} is not closed by '$'")
                line_text, line_no, offset = lines[i].rstrip(), i + 1, 1
                i += 1
            cur.given += _assignments(name, chars, 0)
            cur.touched = True
            continue
        words = body.split()
        word = words[0].upper()
        if word.startswith("NACA"):
            m2 = _NACA.match(body)
            if not m2:
                raise DeckError(n, col, f"a NACA card is NACA <W|H|V|F> <series> <designation>, not {body!r}")
            surface: Literal["W", "H", "V", "F"] = m2.group(1).upper()  # type: ignore[assignment]  # the pattern's [WHVF]
            cur.naca.append(NacaCard(surface, m2.group(2).upper(), m2.group(3).upper(), n))
            cur.touched = True
            continue
        if word not in CONTROL_WORDS:
            raise DeckError(n, col, f"unknown card {words[0]!r} (a namelist starts with $, a control card with one of "
                                    f"{', '.join(sorted(CONTROL_WORDS))})")
        cur.touched = True
        arg = words[1].upper() if len(words) > 1 else ""
        if word == "CASEID":
            cur.caseid = body[len("CASEID"):].strip() or None
        elif word == "DIM":
            if arg not in ("FT", "IN", "M", "CM"):
                raise DeckError(n, col + 4, f"DIM takes FT, IN, M or CM, not {arg or 'nothing'!r}")
            dim = arg  # type: ignore[assignment]
        elif word == "DERIV":
            if arg not in ("DEG", "RAD"):
                raise DeckError(n, col + 6, f"DERIV takes DEG or RAD, not {arg or 'nothing'!r}")
            deriv = arg  # type: ignore[assignment]
        elif word == "NEXT":
            if arg != "CASE":
                raise DeckError(n, col, f"expected NEXT CASE, found {body!r}")
            close()
            cur = _Open()
        elif word.lower() in cur.flags:
            cur.flags[word.lower()] = True
    close()
    if not cases:
        raise DeckError(1, 1, "the deck holds no case (no namelist, NACA or control card)")
    return Deck(tuple(cases))
