"""Sources of derivative values, with provenance."""

from __future__ import annotations

from datetime import datetime

from sqlalchemy import CheckConstraint, Double, String, Text
from sqlalchemy.orm import Mapped, mapped_column

from app.db import Base
from app.timeutil import UtcDateTime, utcnow

# The three kinds of docs/conventions.md, Sources, extended by `illustrative` for numbers no paper gives
# (filled in only to make a demonstration complete; never mixed with real data).
SOURCE_KINDS = ("measured", "estimated", "cfd", "illustrative")


class Source(Base):
    __tablename__ = "source"
    __table_args__ = (
        CheckConstraint("kind IN ('measured', 'estimated', 'cfd', 'illustrative')", name="kind_known"),
    )

    id: Mapped[int] = mapped_column(primary_key=True)
    slug: Mapped[str] = mapped_column(String(64), unique=True)
    kind: Mapped[str] = mapped_column(String(16))
    name: Mapped[str] = mapped_column(String(200))
    facility: Mapped[str] = mapped_column(String(200), default="", comment="tunnel, range or code")
    method: Mapped[str] = mapped_column(String(200), default="")
    citation: Mapped[str] = mapped_column(Text, default="")
    date: Mapped[str] = mapped_column(String(32), default="", comment="ISO date or year")
    notes: Mapped[str] = mapped_column(Text, default="")
    default_k: Mapped[float | None] = mapped_column(Double, nullable=True, comment="reduced frequency")
    default_amplitude_deg: Mapped[float | None] = mapped_column(Double, nullable=True)
    default_reynolds: Mapped[float | None] = mapped_column(Double, nullable=True)
    created_at: Mapped[datetime] = mapped_column(UtcDateTime(), default=utcnow)
