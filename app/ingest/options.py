"""How one ingest reads its input and what it does on a conflict: the options every entry point (the upload, the
JSON write, the CLI, the importers, the seed) gives the one ingest path."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, get_args

from app.derivatives.models import AXES
from app.errors import Invalid

OnConflict = Literal["reject", "replace", "skip"]
DerivativeUnits = Literal["per_rad", "per_deg"]
AngleUnits = Literal["deg", "rad"]
UNITS: tuple[str, ...] = get_args(DerivativeUnits)
ANGLE_UNITS: tuple[str, ...] = get_args(AngleUnits)
ON_CONFLICT: tuple[str, ...] = get_args(OnConflict)


@dataclass
class IngestOptions:
    configuration: str | None = None
    source: str | None = None
    units: str = "per_rad"
    angle_units: str = "deg"
    axes: str = "body"
    on_conflict: str = "reject"
    dry_run: bool = False
    # coefficients whose series this ingest writes hold at every Mach (migration 0010); "*" = all of them
    mach_independent: tuple[str, ...] = ()

    def with_directives(self, d: dict[str, str]) -> IngestOptions:
        """Options with the file's ``# key = value`` lines filled in where no option was given."""
        return IngestOptions(
            configuration=self.configuration or d.get("configuration"),
            source=self.source or d.get("source"),
            units=d.get("units", self.units) if self.units == "per_rad" else self.units,
            angle_units=d.get("angle_units", self.angle_units) if self.angle_units == "deg" else self.angle_units,
            axes=d.get("axes", self.axes) if self.axes == "body" else self.axes,
            on_conflict=self.on_conflict,
            dry_run=self.dry_run,
            mach_independent=self.mach_independent or (("*",) if d.get("mach") == "independent" else ()),
        )

    def check(self) -> None:
        for name, val, allowed in [("units", self.units, UNITS), ("angle_units", self.angle_units, ANGLE_UNITS),
                                   ("axes", self.axes, AXES), ("on_conflict", self.on_conflict, ON_CONFLICT)]:
            if val not in allowed:
                raise Invalid(f"{name} must be one of {', '.join(allowed)}, not {val!r}",
                              [{"field": name, "value": val, "message": f"one of {', '.join(allowed)}"}])
