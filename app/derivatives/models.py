"""Derivative values, the α-sweeps they belong to, their history and the ingest batches that wrote them.

The full index of a value is (configuration, source, coefficient, Mach, α, β, offset x/y/z,
control deflection, reduced frequency k, amplitude, Reynolds number). Optional index
fields are NULL when not applicable (offset NULL = single vehicle), and one NULL must equal
another.

Everything but α names a *series*: one α-sweep of one coefficient, the unit a stability engineer reads
(a DATCOM table, a tunnel polar, a JSBSim function of α). ``value_series`` holds each series once, unique over
its twelve fields; ``derivative_value`` is unique over (series, α) (migration 0006). A value keeps its own
copy of the series fields, so every row still reads as a whole; the ingest, the only writer, sets both.
Unique keys on the series fields: PostgreSQL (15+) says one NULL equals another with NULLS NOT DISTINCT on
the plain columns; SQLite treats NULLs as distinct there, so its index folds NULL into a sentinel with
COALESCE. ``keyed`` gives the column as the index stores it, and ``absent``, ``present`` and ``absent_or``
filter in the index's own terms on each engine, so lookups are answered from the index on both.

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
    Text,
    false,
    func,
    literal_column,
)
from sqlalchemy.ext.compiler import compiles
from sqlalchemy.orm import Mapped, mapped_column
from sqlalchemy.sql.compiler import SQLCompiler
from sqlalchemy.sql.visitors import InternalTraversal

from app.db import Base
from app.dynamics.axes import AXIS_SYSTEMS
from app.timeutil import UtcDateTime, utcnow

# No valid optional index value can equal this (validation bounds every field far inside it).
NULL_SENTINEL_SQL = "-999999999"
NULL_SENTINEL = -999999999.0

OPTIONAL_INDEX = ("offset_x", "offset_y", "offset_z", "delta_deg", "k", "amplitude_deg", "reynolds")
# the flight condition of a value: every index field but configuration, source and coefficient
REQUIRED_CONDITION = ("mach", "alpha_deg", "beta_deg")
CONDITION_FIELDS = (*REQUIRED_CONDITION, *OPTIONAL_INDEX)
INDEX_FIELDS = ("configuration_id", "source_id", "coefficient", *CONDITION_FIELDS)
# a series is every index field but α; its unique key in this order (filters lead with the usual constants)
SERIES_KEY = ("configuration_id", "coefficient", "mach", "beta_deg", "offset_x", "offset_y", "offset_z", "source_id",
              "delta_deg", "k", "amplitude_deg", "reynolds")
AXES = AXIS_SYSTEMS


# Ingest batches: every stored value belongs to exactly one.
BATCH_STATUSES = ("committed", "rolled_back")


class IngestBatch(Base):
    __tablename__ = "ingest_batch"
    __table_args__ = (CheckConstraint(f"status IN ({', '.join(repr(s) for s in BATCH_STATUSES)})", name="status_known"),)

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


def _series_key_index(name: str) -> Index:
    return Index(name, *[keyed(literal_column(c)) if c in OPTIONAL_INDEX else c for c in SERIES_KEY],
                 unique=True, postgresql_nulls_not_distinct=True)


class SeriesFields:
    """The fields naming an α-sweep besides configuration and source, as value_series and derivative_value both
    hold them (a value keeps its own copy)."""

    coefficient: Mapped[str] = mapped_column(String(64).with_variant(String(64, collation="C"), "postgresql"),
                                             comment="canonical name (app.registry)")
    mach: Mapped[float] = mapped_column(Double)
    beta_deg: Mapped[float] = mapped_column(Double, comment="sideslip [deg]")
    offset_x: Mapped[float | None] = mapped_column(Double, nullable=True, comment="formation offset; NULL = single vehicle")
    offset_y: Mapped[float | None] = mapped_column(Double, nullable=True)
    offset_z: Mapped[float | None] = mapped_column(Double, nullable=True)
    delta_deg: Mapped[float | None] = mapped_column(Double, nullable=True, comment="control deflection [deg]")
    k: Mapped[float | None] = mapped_column(Double, nullable=True, comment="reduced frequency")
    amplitude_deg: Mapped[float | None] = mapped_column(Double, nullable=True, comment="oscillation amplitude [deg]")
    reynolds: Mapped[float | None] = mapped_column(Double, nullable=True)


class ValueSeries(SeriesFields, Base):
    """One α-sweep: a coefficient from one source for one configuration at one Mach, β, offset, δ, k,
    amplitude and Reynolds number. Rows are created by the ingest as values arrive, and removed with the last
    value (batch rollback) or with their configuration or source (ON DELETE CASCADE: a series without values
    is only an index entry; the delete guards of migration 0004 refuse while values exist)."""

    __tablename__ = "value_series"

    id: Mapped[int] = mapped_column(BigInteger().with_variant(Integer, "sqlite"), primary_key=True)
    configuration_id: Mapped[int] = mapped_column(ForeignKey("configuration.id", ondelete="CASCADE"))
    source_id: Mapped[int] = mapped_column(ForeignKey("source.id", ondelete="CASCADE"))
    # migration 0010: set by the ingest for a table without Mach among its inputs; its mach (0) is then only the
    # key's placeholder, and lookups, curves and interpolation use the series at any Mach
    mach_independent: Mapped[bool] = mapped_column(
        Boolean, default=False, server_default=false(),
        comment="the series holds at every Mach (its mach is only a key value)")

    # AUTOINCREMENT on SQLite: the id of a series removed by a rollback is never given to another
    __table_args__ = (_series_key_index("uq_value_series_key"), {"sqlite_autoincrement": True})


class DerivativeValue(SeriesFields, Base):
    __tablename__ = "derivative_value"

    # BIGINT drawn in blocks of 1,024 on PostgreSQL (migration 0005), unique as the sequence never repeats, and
    # without an index of its own there (0006: nothing looks a value up by id; (series_id, alpha_deg) is the
    # key); SQLite's rowid. The ORM identifies a row by it.
    id: Mapped[int] = mapped_column(BigInteger().with_variant(Integer, "sqlite"), primary_key=True)
    # value_series.id (migration 0006): set by the ingest with the series fields below, no per-row foreign key
    series_id: Mapped[int] = mapped_column(BigInteger().with_variant(Integer, "sqlite"), comment="value_series.id")
    # configuration_id, source_id and batch_id reference their tables without a per-row foreign key
    # (migration 0004): the ingest checks and locks them once per batch, delete triggers guard them
    configuration_id: Mapped[int] = mapped_column(Integer)
    source_id: Mapped[int] = mapped_column(Integer)
    alpha_deg: Mapped[float] = mapped_column(Double, comment="angle of attack [deg]")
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
        # one value per α of a series (migration 0006): 24-byte index entries, appended in order by a bulk load
        Index("uq_derivative_value_point", "series_id", "alpha_deg", unique=True),
    )


# reads join a value to its series on this, and filter on the series' columns where it has them, so its key
# answers the filter (migration 0006)
IN_SERIES = DerivativeValue.series_id == ValueSeries.id


def filter_column(name: str) -> Any:
    """The column to filter an index field on: the series' (``SERIES_KEY``), else the value's (α, axes, ...). The
    table's own column, not the ORM attribute: a cached statement built from annotated attributes is matched to its
    compiled form column by column on every call (docs/benchmarks_history.md, Session 10, "Curves as plain columns")."""
    return (ValueSeries if name in SERIES_KEY else DerivativeValue).__table__.c[name]


class ValueHistory(Base):
    """Every value that was replaced or removed, with its full index: nothing is lost."""

    __tablename__ = "value_history"
    __table_args__ = (CheckConstraint("reason IN ('replaced', 'rolled_back', 'deleted')", name="reason_known"),)

    id: Mapped[int] = mapped_column(primary_key=True)
    value_id: Mapped[int | None] = mapped_column(BigInteger().with_variant(Integer, "sqlite"), index=True,
                                                 comment="derivative_value.id it was")
    series_id: Mapped[int | None] = mapped_column(BigInteger().with_variant(Integer, "sqlite"), nullable=True,
                                                  comment="value_series.id it belonged to (set since migration 0006)")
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


SUSPECT_CHECKS = ("per_degree_vs_source", "per_degree_bounds", "sign")


class SuspectFlag(SeriesFields, Base):
    """One α-sweep an ingest found implausible (app.derivatives.suspects, migration 0009): it looks per degree
    against another source of the same derivative or against a physical bound, or its sign is the one no
    conventional vehicle has. The batch whose values raised it keeps it; it is live while the series still holds
    values of that batch, until a writer marks it reviewed (who and when)."""

    __tablename__ = "suspect_flag"

    id: Mapped[int] = mapped_column(primary_key=True)
    batch_id: Mapped[int] = mapped_column(ForeignKey("ingest_batch.id", ondelete="CASCADE"), index=True,
                                          comment="the batch whose values raised it")
    series_id: Mapped[int] = mapped_column(BigInteger().with_variant(Integer, "sqlite"), index=True,
                                           comment="value_series.id (no foreign key: a rollback removes the series)")
    configuration_id: Mapped[int] = mapped_column(ForeignKey("configuration.id", ondelete="CASCADE"), index=True)
    source_id: Mapped[int] = mapped_column(ForeignKey("source.id", ondelete="CASCADE"))
    check_name: Mapped[str] = mapped_column(String(32), comment="SUSPECT_CHECKS: per_degree_vs_source | "
                                                                 "per_degree_bounds | sign")
    reason: Mapped[str] = mapped_column(String(500))
    ratio: Mapped[float | None] = mapped_column(Double, nullable=True,
                                                comment="other source / this one on the common α (vs_source)")
    other_source_id: Mapped[int | None] = mapped_column(ForeignKey("source.id", ondelete="CASCADE"), nullable=True)
    points: Mapped[int] = mapped_column(Integer, comment="values the check used")
    typical: Mapped[float] = mapped_column(Double, comment="mean |value| of the series [per rad]")
    created_at: Mapped[datetime] = mapped_column(UtcDateTime(), default=utcnow)
    reviewed_by: Mapped[str | None] = mapped_column(String(200), nullable=True)
    reviewed_at: Mapped[datetime | None] = mapped_column(UtcDateTime(), nullable=True)
