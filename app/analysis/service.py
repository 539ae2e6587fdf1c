"""Modal analysis on request: prepare (``app.analysis.prepare``) → analyse (the pure core, ``app.dynamics``) →
present (``app.analysis.present``). ``modes(request)`` is the notebook entry point; the router and the CLI call
the same function.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from sqlalchemy.orm import Session

from app.analysis.prepare import Prepared, prepare
from app.analysis.present import mode_out, respond
from app.analysis.schemas import ModesRequest, ModesResponse
from app.dynamics import analyse

__all__ = ["Prepared", "analyse_modes", "mode_out", "modes", "prepare", "respond"]


def analyse_modes(db: Session | None, req: ModesRequest) -> ModesResponse:
    prep = prepare(db, req)
    return respond(prep, analyse(prep.model), req.criteria)


def modes(request: Mapping[str, Any] | ModesRequest, db: Session | None = None) -> ModesResponse:
    """Notebook entry point: ``modes({"inline": {...}})`` or ``modes({"stored": {...}})`` → the API's answer."""
    req = request if isinstance(request, ModesRequest) else ModesRequest.model_validate(request)
    return analyse_modes(db, req)
