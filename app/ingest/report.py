"""What one ingest answers (the CLI, the upload route and the importers give it back as it is). Standard library
only: ``stabdb ingest --server`` rebuilds it from the server's JSON without loading the ingest's own stack."""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Any


@dataclass
class IngestReport:
    status: str  # committed | rejected | dry_run | already_ingested
    file_name: str
    sha256: str
    shape: str
    batch: int | None = None
    rows_total: int = 0
    inserted: int = 0
    replaced: int = 0
    skipped: int = 0
    error_count: int = 0
    errors: list[dict[str, Any]] = field(default_factory=list)
    on_conflict: str = "reject"
    elapsed_s: float = 0.0
    message: str = ""
    # α-sweeps the batch wrote that look per degree or have an unconventional sign (app.derivatives.suspects)
    suspects: list[dict[str, Any]] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return self.status in ("committed", "dry_run", "already_ingested") and self.error_count == 0

    def as_dict(self) -> dict[str, Any]:
        return dict(self.__dict__)

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> IngestReport:
        """The report of a JSON answer (``as_dict``'s keys; others ignored)."""
        return cls(**{f.name: d[f.name] for f in fields(cls) if f.name in d})
