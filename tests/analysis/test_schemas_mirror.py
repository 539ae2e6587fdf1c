"""The answers that carry a core dataclass as it is (one concept, one definition): each pydantic model
has exactly the dataclass's fields (and the properties it answers), so a field added to the core cannot be dropped
from the answer, nor one kept in the answer that the core no longer has."""

from __future__ import annotations

import dataclasses

from app.analysis.schemas import QuarticOut, VerdictOut
from app.dynamics.criteria import Verdict
from app.dynamics.modes import Quartic


def _fields(cls: type) -> list[str]:
    return [f.name for f in dataclasses.fields(cls)]


def test_the_verdict_answer_is_the_core_verdict() -> None:
    assert list(VerdictOut.model_fields) == _fields(Verdict)


def test_the_quartic_answer_is_the_core_quartic_and_its_routh_verdict() -> None:
    assert list(QuarticOut.model_fields) == [*_fields(Quartic), "stable_by_routh"]


def test_an_answer_reads_the_core_object_whole() -> None:
    q = Quartic("longitudinal", 1.0, 2.0, 3.0, 4.0, 5.0, 2 * 3 * 4 - 16.0 - 4 * 5.0)
    out = QuarticOut.model_validate(q, from_attributes=True)
    assert out.model_dump() == {**dataclasses.asdict(q), "stable_by_routh": q.stable_by_routh}
    assert out.stable_by_routh is False  # R = 24 − 16 − 20 < 0
    v = Verdict("c", "p", "phugoid", "zeta", 0.1, 1, True, "ζ ≥ 0.04", "s", None, True)
    assert VerdictOut.model_validate(v, from_attributes=True).model_dump() == dataclasses.asdict(v)
