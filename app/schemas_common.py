"""Pydantic pieces shared by several domains."""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

SLUG_PATTERN = r"^[a-z0-9][a-z0-9-]{0,63}$"
Slug = Annotated[str, Field(pattern=SLUG_PATTERN, description="lower-case, URL-safe identifier", examples=["saccon"])]
# Request-body numbers: strict, so a JSON true/false is refused instead of read as 1/0
Num = Annotated[float, Field(strict=True, allow_inf_nan=False)]
Positive = Annotated[float, Field(gt=0, allow_inf_nan=False, strict=True)]
Finite = Annotated[float, Field(allow_inf_nan=False, strict=True)]
# A derivative, coefficient or σ as a request may give it: finite and well inside what a solve can carry
# (|value| ≤ 1e6 per rad, or per the dimensional unit), so nothing can overflow inside the model.
DerivativeValue = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=-1e6, le=1e6)]
MAX_DERIVATIVES = 500  # entries in one derivative map or list of a request

