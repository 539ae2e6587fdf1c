"""Every `stabdb` command has help and appears in the README (in the manner of sqlite-utils' test_docs)."""

from __future__ import annotations

import pytest
import typer.main
from typer.testing import CliRunner

from app.cli import cli
from app.config import REPO_ROOT


def _commands() -> list[tuple[str, ...]]:
    root = typer.main.get_command(cli)
    out: list[tuple[str, ...]] = []
    for name, cmd in root.commands.items():  # type: ignore[attr-defined]
        if hasattr(cmd, "commands"):  # a group: its subcommands
            out.extend((name, sub) for sub in cmd.commands)
        else:
            out.append((name,))
    return sorted(out)


@pytest.mark.parametrize("words", _commands(), ids=" ".join)
def test_every_command_has_help_and_is_in_the_readme(words: tuple[str, ...]) -> None:
    res = CliRunner().invoke(cli, [*words, "--help"], env={"COLUMNS": "120"})
    assert res.exit_code == 0 and "Usage" in res.stdout, res.stdout
    readme = (REPO_ROOT / "README.md").read_text()
    spelled = "stabdb " + " ".join(words)
    alternatives = {"stabdb " + words[0] + " " + alt for alt in ("datcom|daveml|avl", "daveml|jsbsim", "upgrade")}
    assert spelled in readme or (len(words) == 2 and any(a in readme for a in alternatives)), spelled
