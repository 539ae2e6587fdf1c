"""The ``stabdb`` Typer application and the consoles every command group prints to."""

from __future__ import annotations

import json
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console

cli = typer.Typer(help="StabDB: stability-derivative store and analysis service", no_args_is_help=True,
                  pretty_exceptions_enable=False)
err = Console(stderr=True)
out = Console()

# options the analysis commands (and interp) share
ConfigOpt = Annotated[str | None, typer.Option(help="configuration slug")]
MachOpt = Annotated[float | None, typer.Option(help="Mach number")]
AltitudeOpt = Annotated[float | None, typer.Option(help="ISA altitude [m]")]
AlphaOpt = Annotated[float | None, typer.Option("--alpha", help="α0 [deg]")]
LoadOpt = Annotated[float, typer.Option(help="n of a level coordinated turn")]
RequestOpt = Annotated[Path | None, typer.Option(help="JSON file with the model part (stored or inline)")]
JsonOpt = Annotated[bool, typer.Option("--json", help="print the API's JSON answer")]


@contextmanager
def refused(code: int = 1, prefix: str = "refused", as_json: bool = False) -> Iterator[None]:
    """The one way a command refuses: the error's message on stderr (or the envelope as JSON on stdout) and
    exit ``code`` (1: refused by the store, 2: a usage error). A request that fails validation lists each
    field and exits 2."""
    from pydantic import ValidationError

    from app.errors import AppError

    try:
        yield
    except ValidationError as exc:
        for e in exc.errors():
            err.print(f"{'.'.join(str(p) for p in e['loc'])}: {e['msg']}")
        raise typer.Exit(2) from exc
    except AppError as exc:
        if as_json:
            print(json.dumps({"status": "rejected", "message": exc.message, "errors": exc.details}))
        else:
            err.print(f"{prefix}: {exc.message}")
        raise typer.Exit(code) from exc


class _NoPandas:
    """A meta-path finder that refuses ``import pandas`` while it is installed (``arrow_without_pandas``)."""

    @staticmethod
    def find_spec(name: str, path: object = None, target: object = None) -> None:
        if name == "pandas" or name.startswith("pandas."):
            raise ImportError("pandas is not loaded by this command")


def arrow_without_pandas() -> None:
    """Let pyarrow's first array look for pandas and find none.

    pyarrow imports pandas, when it is installed, the first time it builds any array or scalar, only to recognise
    pandas objects handed to it (0.13-0.2 s, paid by the ingest's first chunk). The store's commands never hand
    it one. With this, that one look finds no pandas; pyarrow then still imports pandas itself the moment a
    ``to_pandas`` or ``from_pandas`` asks for it, and ``import pandas`` works as before for anyone else."""
    import sys

    if "pandas" in sys.modules:
        return
    import pyarrow as pa

    sys.meta_path.insert(0, _NoPandas)  # type: ignore[arg-type]
    try:
        pa.array([0])
    finally:
        sys.meta_path.remove(_NoPandas)  # type: ignore[arg-type]
