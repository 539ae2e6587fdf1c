"""StabDB: a store, query API and analysis service for stability derivatives."""

__version__ = "0.1.0"
