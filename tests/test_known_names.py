"""The names a request may use and the nearest one to a slip (app/known_names.py)."""

from __future__ import annotations

from typing import Literal

import pytest
from hypothesis import given
from hypothesis import strategies as st
from pydantic import BaseModel, ConfigDict, Field

from app.known_names import known_fields, nearest, unknown_message


class _Inline(BaseModel):
    model_config = ConfigDict(extra="forbid")
    kind: Literal["inline"] = "inline"
    mass: float
    inertia: list[float]


class _Stored(BaseModel):
    model_config = ConfigDict(extra="forbid")
    kind: Literal["stored"] = "stored"
    configuration: str


class _Point(BaseModel):
    model_config = ConfigDict(extra="forbid")
    mach: float
    alpha_deg: float


class _Request(BaseModel):
    model_config = ConfigDict(extra="forbid")
    model: _Inline | _Stored = Field(discriminator="kind")
    points: list[_Point]
    by_name: dict[str, _Point] | None = None


def test_the_nearest_name() -> None:
    assert nearest("unit", ["units", "axes", "x"]) == "units"
    assert nearest("Units", ["units", "u"]) == "units"
    assert nearest("zzqx", ["units", "axes"]) is None
    assert unknown_message("unit", "parameter", ["units", "axes"]) == "unknown parameter; did you mean units?"
    assert unknown_message("zzqx", "parameter", ["b", "a"]) == "unknown parameter (known: a, b)"
    assert unknown_message("zzqx", "parameter", []) == "unknown parameter; this route takes none"


@given(st.sets(st.text(alphabet="abcdefghij_", min_size=1, max_size=12), min_size=1, max_size=20), st.data())
def test_a_known_name_is_its_own_nearest(names: set[str], data: st.DataObject) -> None:
    name = data.draw(st.sampled_from(sorted(names)))
    assert nearest(name, names) == name


def test_known_fields_follow_the_error_location_pydantic_gives() -> None:
    """The locations are pydantic's own: each unknown field's parent location, from a real validation error."""
    from pydantic import ValidationError

    body = {"model": {"kind": "inline", "mass": 1.0, "inertia": [1.0], "masss": 2},
            "points": [{"mach": 0.5, "alpha_deg": 0.0, "alpha": 1}], "by_name": {"a": {"mach": 1, "alpha_deg": 0,
                                                                                        "m": 0}}, "pointz": []}
    with pytest.raises(ValidationError) as exc:
        _Request.model_validate(body)
    extra = {tuple(e["loc"]): e for e in exc.value.errors() if e["type"] == "extra_forbidden"}
    got = {loc[-1]: known_fields(_Request, loc[:-1]) for loc in extra}
    assert got == {"masss": {"kind", "mass", "inertia"}, "alpha": {"mach", "alpha_deg"}, "m": {"mach", "alpha_deg"},
                   "pointz": {"model", "points", "by_name"}}
    assert known_fields(_Request | None, ()) == {"model", "points", "by_name"}
