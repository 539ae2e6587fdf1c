"""Ingest batches: every stored value belongs to exactly one."""

from __future__ import annotations

from datetime import datetime

from sqlalchemy import CheckConstraint, Integer, String, Text
from sqlalchemy.orm import Mapped, mapped_column

from app.db import Base
from app.timeutil import UtcDateTime, utcnow

BATCH_STATUSES = ("committed", "rolled_back")


class IngestBatch(Base):
    __tablename__ = "ingest_batch"
    __table_args__ = (CheckConstraint("status IN ('committed', 'rolled_back')", name="status_known"),)

    id: Mapped[int] = mapped_column(primary_key=True)
    file_name: Mapped[str] = mapped_column(String(255))
    sha256: Mapped[str] = mapped_column(String(64), index=True)
    kind: Mapped[str] = mapped_column(String(32), default="csv", comment="csv | api | seed | datcom | ...")
    status: Mapped[str] = mapped_column(String(16), default="committed")
    on_conflict: Mapped[str] = mapped_column(String(16), default="reject")
    rows_total: Mapped[int] = mapped_column(Integer, default=0)
    rows_inserted: Mapped[int] = mapped_column(Integer, default=0)
    rows_replaced: Mapped[int] = mapped_column(Integer, default=0)
    rows_skipped: Mapped[int] = mapped_column(Integer, default=0)
    created_at: Mapped[datetime] = mapped_column(UtcDateTime(), default=utcnow)
    created_by: Mapped[str] = mapped_column(String(200), default="")
    rolled_back_at: Mapped[datetime | None] = mapped_column(UtcDateTime(), nullable=True)
    notes: Mapped[str] = mapped_column(Text, default="")
