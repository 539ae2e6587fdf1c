"""Configurations (reference geometry) and their mass cases. SI units throughout."""

from __future__ import annotations

from datetime import datetime

from sqlalchemy import JSON, CheckConstraint, Double, ForeignKey, String, Text, UniqueConstraint, func, select
from sqlalchemy.orm import Mapped, column_property, mapped_column, relationship

from app.db import Base
from app.timeutil import UtcDateTime, utcnow


class Configuration(Base):
    __tablename__ = "configuration"
    __table_args__ = (
        CheckConstraint("s_ref > 0", name="s_ref_positive"),
        CheckConstraint("b_ref > 0", name="b_ref_positive"),
        CheckConstraint("c_ref > 0", name="c_ref_positive"),
    )

    id: Mapped[int] = mapped_column(primary_key=True)
    slug: Mapped[str] = mapped_column(String(64), unique=True)
    name: Mapped[str] = mapped_column(String(200))
    vehicle_kind: Mapped[str] = mapped_column(String(32))
    description: Mapped[str] = mapped_column(Text, default="")
    s_ref: Mapped[float] = mapped_column(Double, comment="reference area S [m^2]")
    b_ref: Mapped[float] = mapped_column(Double, comment="lateral reference length b [m]")
    c_ref: Mapped[float] = mapped_column(Double, comment="longitudinal reference length c-bar [m]")
    length: Mapped[float | None] = mapped_column(Double, nullable=True, comment="body length [m]")
    mrp_x: Mapped[float | None] = mapped_column(Double, nullable=True, comment="[m] from datum")
    mrp_y: Mapped[float | None] = mapped_column(Double, nullable=True, comment="[m] from datum")
    mrp_z: Mapped[float | None] = mapped_column(Double, nullable=True, comment="[m] from datum")
    mrp_datum: Mapped[str] = mapped_column(String(200), default="")
    created_at: Mapped[datetime] = mapped_column(UtcDateTime(), default=utcnow)
    updated_at: Mapped[datetime] = mapped_column(UtcDateTime(), default=utcnow, onupdate=utcnow)

    mass_cases: Mapped[list[MassCase]] = relationship(
        back_populates="configuration", cascade="all, delete-orphan", order_by="MassCase.id", lazy="selectin"
    )


class MassCase(Base):
    __tablename__ = "mass_case"
    __table_args__ = (
        UniqueConstraint("configuration_id", "name"),
        CheckConstraint("mass > 0", name="mass_positive"),
        CheckConstraint("ix > 0 AND iy > 0 AND iz > 0", name="inertia_positive"),
    )

    id: Mapped[int] = mapped_column(primary_key=True)
    configuration_id: Mapped[int] = mapped_column(ForeignKey("configuration.id", ondelete="CASCADE"))
    name: Mapped[str] = mapped_column(String(64))
    mass: Mapped[float] = mapped_column(Double, comment="[kg]")
    ix: Mapped[float] = mapped_column(Double, comment="body-axis Ix [kg m^2]")
    iy: Mapped[float] = mapped_column(Double, comment="body-axis Iy [kg m^2]")
    iz: Mapped[float] = mapped_column(Double, comment="body-axis Iz [kg m^2]")
    ixz: Mapped[float] = mapped_column(Double, default=0.0, comment="body-axis Ixz [kg m^2]")
    cg_x: Mapped[float | None] = mapped_column(Double, nullable=True, comment="[m] from the MRP datum")
    cg_y: Mapped[float | None] = mapped_column(Double, nullable=True)
    cg_z: Mapped[float | None] = mapped_column(Double, nullable=True)
    notes: Mapped[str] = mapped_column(Text, default="")

    configuration: Mapped[Configuration] = relationship(back_populates="mass_cases")


class ConfigurationGeometry(Base):
    """A configuration's geometry as DATCOM takes it (its input namelists and NACA cards: docs/estimation.md),
    versioned: every change is a new row with the next version number, none is ever rewritten."""

    __tablename__ = "configuration_geometry"
    __table_args__ = (UniqueConstraint("configuration_id", "version"),)

    id: Mapped[int] = mapped_column(primary_key=True)
    configuration_id: Mapped[int] = mapped_column(ForeignKey("configuration.id", ondelete="CASCADE"))
    version: Mapped[int] = mapped_column()
    document: Mapped[dict[str, object]] = mapped_column(JSON, comment="DatcomGeometry (app/configurations/schemas.py)")
    origin: Mapped[str] = mapped_column(String(300), default="", comment="who or which import wrote it")
    created_at: Mapped[datetime] = mapped_column(UtcDateTime(), default=utcnow)


# The latest geometry version of each configuration, read with it (None: it has none): one subquery, so a list of
# configurations says which can be estimated without a request per configuration.
Configuration.geometry_version = column_property(  # type: ignore[attr-defined]
    select(func.max(ConfigurationGeometry.version))
    .where(ConfigurationGeometry.configuration_id == Configuration.id)
    .correlate_except(ConfigurationGeometry).scalar_subquery())
