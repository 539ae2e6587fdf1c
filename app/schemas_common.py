"""Pydantic pieces shared by several domains."""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import BeforeValidator, Field

SLUG_PATTERN = r"^[a-z0-9][a-z0-9-]{0,63}$"
Slug = Annotated[str, Field(pattern=SLUG_PATTERN, description="lower-case, URL-safe identifier", examples=["saccon"])]
# Request-body numbers: strict, so a JSON true/false is refused instead of read as 1/0
Num = Annotated[float, Field(strict=True, allow_inf_nan=False)]
Positive = Annotated[float, Field(gt=0, allow_inf_nan=False, strict=True)]
Finite = Annotated[float, Field(allow_inf_nan=False, strict=True)]
# A derivative, coefficient or σ as a request may give it: finite and well inside what a solve can carry
# (|value| ≤ 1e6 per rad, or per the dimensional unit), so nothing can overflow inside the model.
DerivativeNumber = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=-1e6, le=1e6)]
MAX_DERIVATIVES = 500  # entries in one derivative map or list of a request



def _form_bool(value: Any) -> Any:
    """A form field's boolean as the schema says it: true or false (any case), never 0, 1, yes or on."""
    if isinstance(value, bool):
        return value
    if isinstance(value, str) and value.strip().lower() in ("true", "false"):
        return value.strip().lower() == "true"
    raise ValueError("give true or false")


FormBool = Annotated[bool, BeforeValidator(_form_bool)]
