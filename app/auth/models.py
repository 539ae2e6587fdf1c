"""API keys: stored as SHA-256 hashes of high-entropy random tokens (the key itself is shown once)."""

from __future__ import annotations

from datetime import datetime

from sqlalchemy import CheckConstraint, String
from sqlalchemy.orm import Mapped, mapped_column

from app.db import Base
from app.timeutil import UtcDateTime, utcnow

ROLES = ("reader", "writer", "admin")


class ApiKey(Base):
    __tablename__ = "api_key"
    __table_args__ = (CheckConstraint("role IN ('reader', 'writer', 'admin')", name="role_known"),)

    id: Mapped[int] = mapped_column(primary_key=True)
    name: Mapped[str] = mapped_column(String(100), default="")
    role: Mapped[str] = mapped_column(String(16))
    prefix: Mapped[str] = mapped_column(String(16), comment="first characters of the key, to recognise it")
    key_hash: Mapped[str] = mapped_column(String(64), unique=True, comment="sha256 of the whole key, hex")
    created_at: Mapped[datetime] = mapped_column(UtcDateTime(), default=utcnow)
    revoked_at: Mapped[datetime | None] = mapped_column(UtcDateTime(), nullable=True)
