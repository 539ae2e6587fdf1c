"""The ``stabdb`` Typer application and the consoles every command group prints to."""

from __future__ import annotations

import json
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console

from app.arrow_start import arrow_without_pandas

cli = typer.Typer(help="StabDB: stability-derivative store and analysis service", no_args_is_help=True,
                  rich_markup_mode="markdown",  # help says units in [brackets]: not rich markup, which drops them
                  pretty_exceptions_enable=False)
__all__ = ["arrow_without_pandas", "cli", "err", "out", "refused"]

err = Console(stderr=True)
out = Console()

# options the analysis commands (and interp) share
ConfigOpt = Annotated[str | None, typer.Option(help="configuration slug")]
MachOpt = Annotated[float | None, typer.Option(help="Mach number")]
AltitudeOpt = Annotated[float | None, typer.Option(help="ISA altitude [m]")]
AlphaOpt = Annotated[float | None, typer.Option("--alpha-deg", "--alpha", help="α0 [deg]")]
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
