"""pyarrow's first array without its look for pandas: for the CLI's ingest and the server's ingest processes,
which build arrays from the first chunk on and never hand pyarrow a pandas object."""

from __future__ import annotations


class _NoPandas:
    """A meta-path finder that refuses ``import pandas`` while it is installed (``arrow_without_pandas``)."""

    @staticmethod
    def find_spec(name: str, path: object = None, target: object = None) -> None:
        if name == "pandas" or name.startswith("pandas."):
            raise ImportError("pandas is not loaded by this command")


def arrow_without_pandas() -> None:
    """Let pyarrow's first array look for pandas and find none.

    pyarrow imports pandas, when it is installed, the first time it builds any array or scalar, only to recognise
    pandas objects handed to it (paid by the ingest's first chunk: docs/benchmarks_history.md, Session 11). The
    store's commands never hand it one. With this, that one look finds no pandas; pyarrow then still imports pandas
    itself the moment a ``to_pandas`` or ``from_pandas`` asks for it, and ``import pandas`` works as before for
    anyone else."""
    import sys

    if "pandas" in sys.modules:
        return
    import pyarrow as pa

    sys.meta_path.insert(0, _NoPandas)  # type: ignore[arg-type]
    try:
        pa.array([0])
    finally:
        sys.meta_path.remove(_NoPandas)  # type: ignore[arg-type]
