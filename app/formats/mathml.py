"""The MathML-content subset DAVE-ML 2.0 allows in ``<calculation>`` (ANSI/AIAA S-119-2011 §5.5, "MathML
content markup subset"), evaluated on floats. Pure: an ElementTree ``<math>`` element and a variable lookup in,
a float out.

Supported: ``ci`` ``cn`` (including ``type="e-notation"`` with ``<sep/>``), ``apply`` with ``plus minus times
divide quotient rem power root abs min max exp ln log floor ceiling sin cos tan sec csc cot arcsin arccos
arctan`` and the S-119 ``csymbol`` ``atan2``; comparisons ``eq neq gt lt geq leq``, logic ``and or xor not``
(true is 1.0, false 0.0); ``piecewise`` / ``piece`` / ``otherwise``. Angles of the trigonometric functions
are in radians, as MathML defines them. Anything else is refused with its name and line, never guessed.
"""

from __future__ import annotations

import itertools
import math
import xml.etree.ElementTree as ET
from collections.abc import Callable, Sequence

from app.formats.errors import FormatError


class MathError(FormatError):
    """A calculation outside the S-119 subset, or one that cannot be evaluated (division by zero…)."""


def local_name(tag: str) -> str:
    """An element's name without its XML namespace: ``{http://www.w3.org/1998/Math/MathML}apply`` → ``apply``."""
    return tag.rsplit("}", 1)[-1]


def _line(el: ET.Element) -> int | None:
    v = el.get("__line")
    return int(v) if v else None


def _kids(el: ET.Element) -> list[ET.Element]:
    return [c for c in el if local_name(c.tag) not in ("bvar", "annotation", "annotation-xml")]


def _nary(fn: Callable[[float, float], float]) -> Callable[[Sequence[float]], float]:
    def run(args: Sequence[float]) -> float:
        out = args[0]
        for a in args[1:]:
            out = fn(out, a)
        return out
    return run


def _minus(args: Sequence[float]) -> float:
    return -args[0] if len(args) == 1 else args[0] - args[1]


def _chain(cmp: Callable[[float, float], bool]) -> Callable[[Sequence[float]], float]:
    return lambda a: float(all(cmp(x, y) for x, y in itertools.pairwise(a)))


def _atan2(a: Sequence[float]) -> float:
    return math.atan2(a[0], a[1])


_OPS: dict[str, tuple[int, int, Callable[[Sequence[float]], float]]] = {  # name: (min args, max args, fn)
    "plus": (1, 99, _nary(lambda x, y: x + y)), "times": (1, 99, _nary(lambda x, y: x * y)),
    "minus": (1, 2, _minus), "divide": (2, 2, lambda a: a[0] / a[1]),
    "quotient": (2, 2, lambda a: float(math.trunc(a[0] / a[1]))), "rem": (2, 2, lambda a: math.fmod(a[0], a[1])),
    "power": (2, 2, lambda a: a[0] ** a[1]), "abs": (1, 1, lambda a: abs(a[0])),
    "min": (1, 99, min), "max": (1, 99, max), "exp": (1, 1, lambda a: math.exp(a[0])),
    "ln": (1, 1, lambda a: math.log(a[0])), "floor": (1, 1, lambda a: float(math.floor(a[0]))),
    "ceiling": (1, 1, lambda a: float(math.ceil(a[0]))),
    "sin": (1, 1, lambda a: math.sin(a[0])), "cos": (1, 1, lambda a: math.cos(a[0])),
    "tan": (1, 1, lambda a: math.tan(a[0])), "sec": (1, 1, lambda a: 1 / math.cos(a[0])),
    "csc": (1, 1, lambda a: 1 / math.sin(a[0])), "cot": (1, 1, lambda a: 1 / math.tan(a[0])),
    "arcsin": (1, 1, lambda a: math.asin(a[0])), "arccos": (1, 1, lambda a: math.acos(a[0])),
    "arctan": (1, 1, lambda a: math.atan(a[0])), "atan2": (2, 2, _atan2),
    "eq": (2, 99, _chain(lambda x, y: x == y)), "neq": (2, 2, lambda a: float(a[0] != a[1])),
    "gt": (2, 99, _chain(lambda x, y: x > y)), "lt": (2, 99, _chain(lambda x, y: x < y)),
    "geq": (2, 99, _chain(lambda x, y: x >= y)), "leq": (2, 99, _chain(lambda x, y: x <= y)),
    "and": (1, 99, lambda a: float(all(a))), "or": (1, 99, lambda a: float(any(a))),
    "xor": (1, 99, lambda a: float(sum(bool(x) for x in a) % 2 == 1)), "not": (1, 1, lambda a: float(not a[0])),
}


def _number(el: ET.Element) -> float:
    parts = [(el.text or "").strip()] + [(c.tail or "").strip() for c in el if local_name(c.tag) == "sep"]
    try:
        if el.get("type") == "e-notation" and len(parts) == 2:
            return float(parts[0]) * 10.0 ** float(parts[1])  # type: ignore[no-any-return]
        return float(parts[0])
    except ValueError as exc:
        raise MathError(_line(el), f"<cn> {''.join(parts)!r} is not a number", "cn", "".join(parts)) from exc


def _operator(el: ET.Element) -> str:
    name = local_name(el.tag)
    if name == "csymbol":
        url = el.get("definitionURL", "")
        name = url.rsplit("#", 1)[-1] if "#" in url else (el.text or "").strip()
    return name


def evaluate(el: ET.Element, value_of: Callable[[str], float]) -> float:
    """The value of one MathML content element; ``value_of(varID)`` gives each ``<ci>``."""
    tag = local_name(el.tag)
    if tag == "math":
        kids = _kids(el)
        if len(kids) != 1:
            raise MathError(_line(el), f"<math> holds {len(kids)} expressions; a calculation has one")
        return evaluate(kids[0], value_of)
    if tag == "ci":
        return value_of((el.text or "").strip())
    if tag == "cn":
        return _number(el)
    if tag == "piecewise":
        for piece in _kids(el):
            kind = local_name(piece.tag)
            parts = _kids(piece)
            if kind == "piece" and len(parts) == 2:
                if evaluate(parts[1], value_of):
                    return evaluate(parts[0], value_of)
            elif kind == "otherwise" and len(parts) == 1:
                return evaluate(parts[0], value_of)
            else:
                raise MathError(_line(piece), f"<{kind}> inside <piecewise> is not piece(value, condition) or otherwise")
        raise MathError(_line(el), "no <piece> condition holds and there is no <otherwise>")
    if tag == "apply":
        kids = _kids(el)
        if not kids:
            raise MathError(_line(el), "empty <apply>")
        if len(kids) == 1 and local_name(kids[0].tag) in ("piecewise", "apply", "ci", "cn"):
            return evaluate(kids[0], value_of)  # <apply><piecewise>…</piecewise></apply>, as S-119 files write it
        op = _operator(kids[0])
        spec = _OPS.get(op)
        if spec is None:
            raise MathError(_line(kids[0]), f"MathML operator {op!r} is outside the S-119 subset this store evaluates",
                            "apply", op)
        args = [evaluate(k, value_of) for k in kids[1:]]
        lo, hi, fn = spec
        if not lo <= len(args) <= hi:
            raise MathError(_line(el), f"<{op}/> applied to {len(args)} operand(s)", "apply", op)
        try:
            out = fn(args)
        except (ZeroDivisionError, ValueError, OverflowError) as exc:
            raise MathError(_line(el), f"<{op}/> of {args}: {exc}", "apply", op) from exc
        return float(out)
    raise MathError(_line(el), f"MathML element <{tag}> is outside the S-119 subset this store evaluates", tag)


def names(el: ET.Element) -> set[str]:
    """Every ``<ci>`` varID the expression refers to."""
    return {(c.text or "").strip() for c in el.iter() if local_name(c.tag) == "ci"}
