"""Every table, imported in one place so Alembic and tests see the whole schema."""

from app.auth.models import ApiKey
from app.configurations.models import Configuration, ConfigurationGeometry, MassCase
from app.db import Base
from app.derivatives.models import DerivativeValue, IngestBatch, SuspectFlag, ValueHistory, ValueSeries
from app.sources.models import Source
from app.store_version import StoreVersion

metadata = Base.metadata

__all__ = [
    "ApiKey", "Configuration", "ConfigurationGeometry", "DerivativeValue", "IngestBatch", "MassCase",
    "Source", "StoreVersion", "SuspectFlag", "ValueHistory", "ValueSeries", "metadata",
]
