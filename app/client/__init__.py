"""The StabDB Python client (httpx, pandas, pyarrow; xarray for tables): ``from app.client import Client``."""

from app.client.client import Client, Modes, StabDBError

__all__ = ["Client", "Modes", "StabDBError"]
