"""Derivative values and their history.

The full index of a value is (configuration, source, coefficient, Mach, α, β, offset x/y/z,
control deflection, reduced frequency k, amplitude, Reynolds number). Optional index
fields are NULL when not applicable (offset NULL = single vehicle), and one NULL must equal
another in the unique index. PostgreSQL (15+) says so with NULLS NOT DISTINCT on the plain
columns; SQLite treats NULLs as distinct there, so its index folds NULL into a sentinel with
COALESCE (migration 0005). ``keyed`` gives the column as the index stores it, and ``absent``,
``present`` and ``absent_or`` filter in the index's own terms on each engine, so the lookups are
answered from the index (one range scan, ordered by source then α) on both.

The references to configuration, source and batch are checked once per ingest, not by a per-row foreign
key (migration 0004 says why); triggers refuse to delete a referenced configuration, source or batch.
"""

from __future__ import annotations

from datetime import datetime
from typing import Any

from sqlalchemy import (
    BigInteger,
    Boolean,
    CheckConstraint,
    ColumnElement,
    Double,
    ForeignKey,
    Index,
    Integer,
    String,
    func,
    literal_column,
)
from sqlalchemy.ext.compiler import compiles
from sqlalchemy.orm import Mapped, mapped_column
from sqlalchemy.sql.compiler import SQLCompiler
from sqlalchemy.sql.visitors import InternalTraversal

from app.db import Base
from app.timeutil import UtcDateTime, utcnow

# No valid optional index value can equal this (validation bounds every field far inside it).
NULL_SENTINEL_SQL = "-999999999"
NULL_SENTINEL = -999999999.0

OPTIONAL_INDEX = ("offset_x", "offset_y", "offset_z", "delta_deg", "k", "amplitude_deg", "reynolds")
INDEX_FIELDS = ("configuration_id", "source_id", "coefficient", "mach", "alpha_deg", "beta_deg", *OPTIONAL_INDEX)
AXES = ("body", "stability")


class _OnIndex(ColumnElement[Any]):
    """A nullable index column, or a test on it, in the terms the unique index uses on each engine."""

    inherit_cache = True
    _traverse_internals = [  # noqa: RUF012 (SQLAlchemy reads this class attribute for cache keys)
        ("col", InternalTraversal.dp_clauseelement), ("test", InternalTraversal.dp_string),
        ("other", InternalTraversal.dp_clauseelement)]

    def __init__(self, col: Any, test: str, other: Any = None):
        self.col = col
        self.test = test
        self.other = other if other is not None else literal_column(NULL_SENTINEL_SQL)
        self.type = Double() if test == "key" else Boolean()
        self._is_implicitly_boolean = test != "key"  # a comparison already: no "= 1" appended on SQLite


@compiles(_OnIndex)
def _on_index_plain(el: _OnIndex, compiler: SQLCompiler, **kw: Any) -> str:  # NULLS NOT DISTINCT (PostgreSQL)
    col = compiler.process(el.col, **kw)
    if el.test == "key":
        return col
    if el.test == "absent_or":
        return f"({col} IS NULL OR {col} = {compiler.process(el.other, **kw)})"
    return f"{col} IS {'NOT ' if el.test == 'present' else ''}NULL"


@compiles(_OnIndex, "sqlite")
def _on_index_sentinel(el: _OnIndex, compiler: SQLCompiler, **kw: Any) -> str:  # COALESCE sentinel (SQLite)
    key = compiler.process(func.coalesce(el.col, literal_column(NULL_SENTINEL_SQL)), **kw)
    if el.test == "key":
        return key
    if el.test == "absent_or":
        return f"{key} IN ({NULL_SENTINEL_SQL}, {compiler.process(el.other, **kw)})"
    return f"{key} {'!=' if el.test == 'present' else '='} {NULL_SENTINEL_SQL}"


def keyed(col: Any) -> ColumnElement[Any]:
    """The nullable index column as the unique index stores it (the column itself, or its COALESCE)."""
    return _OnIndex(col, "key")


def absent(col: Any) -> ColumnElement[bool]:
    """``col IS NULL``, written so the unique index answers it."""
    return _OnIndex(col, "absent")


def present(col: Any) -> ColumnElement[bool]:
    """``col IS NOT NULL``, written so the unique index answers it."""
    return _OnIndex(col, "present")


def absent_or(col: Any, value: Any) -> ColumnElement[bool]:
    """``col IS NULL OR col = value``."""
    return _OnIndex(col, "absent_or", value)


class DerivativeValue(Base):
    __tablename__ = "derivative_value"

    # BIGINT drawn in blocks of 1,024 on PostgreSQL (migration 0005); SQLite's rowid
    id: Mapped[int] = mapped_column(BigInteger().with_variant(Integer, "sqlite"), primary_key=True)
    # configuration_id, source_id and batch_id reference their tables without a per-row foreign key
    # (migration 0004): the ingest checks and locks them once per batch, delete triggers guard them
    configuration_id: Mapped[int] = mapped_column(Integer)
    source_id: Mapped[int] = mapped_column(Integer)
    coefficient: Mapped[str] = mapped_column(String(64).with_variant(String(64, collation="C"), "postgresql"),
                                             comment="canonical name (app.registry)")
    mach: Mapped[float] = mapped_column(Double)
    alpha_deg: Mapped[float] = mapped_column(Double, comment="angle of attack [deg]")
    beta_deg: Mapped[float] = mapped_column(Double, comment="sideslip [deg]")
    offset_x: Mapped[float | None] = mapped_column(Double, nullable=True, comment="formation offset; NULL = single vehicle")
    offset_y: Mapped[float | None] = mapped_column(Double, nullable=True)
    offset_z: Mapped[float | None] = mapped_column(Double, nullable=True)
    delta_deg: Mapped[float | None] = mapped_column(Double, nullable=True, comment="control deflection [deg]")
    k: Mapped[float | None] = mapped_column(Double, nullable=True, comment="reduced frequency")
    amplitude_deg: Mapped[float | None] = mapped_column(Double, nullable=True, comment="oscillation amplitude [deg]")
    reynolds: Mapped[float | None] = mapped_column(Double, nullable=True)
    axes: Mapped[str] = mapped_column(String(16), default="body")
    value: Mapped[float] = mapped_column(Double, comment="per radian (derivatives) or absolute")
    uncertainty: Mapped[float | None] = mapped_column(Double, nullable=True, comment="1-sigma, same units")
    batch_id: Mapped[int] = mapped_column(Integer)
    updated_at: Mapped[datetime] = mapped_column(UtcDateTime(), default=utcnow)

    __table_args__ = (
        Index("ix_derivative_value_batch_id", "batch_id", postgresql_using="brin"),
        CheckConstraint("alpha_deg >= -180 AND alpha_deg <= 180", name="alpha_range"),
        CheckConstraint("beta_deg >= -90 AND beta_deg <= 90", name="beta_range"),
        CheckConstraint("mach >= 0 AND mach <= 50", name="mach_range"),
        CheckConstraint("axes IN ('body', 'stability')", name="axes_known"),
        Index(
            "uq_derivative_value_index",
            "configuration_id",
            "coefficient",
            "mach",
            "beta_deg",
            keyed(literal_column("offset_x")),
            keyed(literal_column("offset_y")),
            keyed(literal_column("offset_z")),
            "source_id",
            "alpha_deg",
            keyed(literal_column("delta_deg")),
            keyed(literal_column("k")),
            keyed(literal_column("amplitude_deg")),
            keyed(literal_column("reynolds")),
            unique=True,
            postgresql_nulls_not_distinct=True,
        ),
    )


class ValueHistory(Base):
    """Every value that was replaced or removed, with its full index: nothing is lost."""

    __tablename__ = "value_history"
    __table_args__ = (CheckConstraint("reason IN ('replaced', 'rolled_back', 'deleted')", name="reason_known"),)

    id: Mapped[int] = mapped_column(primary_key=True)
    value_id: Mapped[int | None] = mapped_column(BigInteger().with_variant(Integer, "sqlite"), index=True,
                                                 comment="derivative_value.id it was")
    configuration_id: Mapped[int] = mapped_column(ForeignKey("configuration.id", ondelete="RESTRICT"))
    source_id: Mapped[int] = mapped_column(ForeignKey("source.id", ondelete="RESTRICT"))
    coefficient: Mapped[str] = mapped_column(String(64))
    mach: Mapped[float] = mapped_column(Double)
    alpha_deg: Mapped[float] = mapped_column(Double)
    beta_deg: Mapped[float] = mapped_column(Double)
    offset_x: Mapped[float | None] = mapped_column(Double, nullable=True)
    offset_y: Mapped[float | None] = mapped_column(Double, nullable=True)
    offset_z: Mapped[float | None] = mapped_column(Double, nullable=True)
    delta_deg: Mapped[float | None] = mapped_column(Double, nullable=True)
    k: Mapped[float | None] = mapped_column(Double, nullable=True)
    amplitude_deg: Mapped[float | None] = mapped_column(Double, nullable=True)
    reynolds: Mapped[float | None] = mapped_column(Double, nullable=True)
    axes: Mapped[str] = mapped_column(String(16))
    value: Mapped[float] = mapped_column(Double)
    uncertainty: Mapped[float | None] = mapped_column(Double, nullable=True)
    batch_id: Mapped[int] = mapped_column(ForeignKey("ingest_batch.id", ondelete="RESTRICT"), index=True,
                                          comment="batch that had written the old value")
    replaced_by_batch_id: Mapped[int | None] = mapped_column(
        ForeignKey("ingest_batch.id", ondelete="RESTRICT"), nullable=True, index=True
    )
    reason: Mapped[str] = mapped_column(String(16))
    recorded_at: Mapped[datetime] = mapped_column(UtcDateTime(), default=utcnow)
