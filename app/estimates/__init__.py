"""Estimates on request: DATCOM-method derivatives from a deck or a stored geometry, stored as an estimated source
through the one ingest path (docs/estimation.md, "Estimates on request")."""
