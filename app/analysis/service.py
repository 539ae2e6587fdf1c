"""Modal analysis on request: prepare (``app.analysis.prepare``) → analyse (the pure core, ``app.dynamics``) →
present (``app.analysis.present``). ``modes(request)`` is the one entry point: the router, the CLI and a notebook
call the same function (each study in ``app.analysis.studies`` likewise: ``root_locus``, ``sensitivity``,
``uncertainty``, ``response``, each ``(request, db=None)``).
"""

from __future__ import annotations

from sqlalchemy.orm import Session

from app.analysis.prepare import Prepared, Request, as_request, prepare
from app.analysis.present import mode_out, respond
from app.analysis.schemas import ModesRequest, ModesResponse
from app.dynamics import analyse

__all__ = ["Prepared", "mode_out", "modes", "prepare", "respond"]


def modes(request: Request | ModesRequest, db: Session | None = None) -> ModesResponse:
    """``modes({"inline": {...}})`` or ``modes({"stored": {...}})`` → the answer of POST /api/v1/analysis/modes
    (``db``: a session to read a stored model with; without one a stored model opens its own)."""
    req = as_request(request, ModesRequest)
    prep = prepare(db, req)
    return respond(prep, analyse(prep.model), req.criteria)
