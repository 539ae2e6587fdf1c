"""The schema revisions this StabDB knows (Alembic's, migrations/versions), and moving a store between them.

A store's revision is the one row of ``alembic_version``; a store created without Alembic (``metadata.create_all``)
has none and reads as ``""``. ``migrate`` runs the migrations on a connection the caller holds, inside the
caller's transaction (Alembic joins a transaction already begun instead of committing its own), so a restore can
take an empty store down to a dump's revision, load it and bring it back up all or nothing (app/backup.py).
"""

from __future__ import annotations

from functools import cache
from typing import TYPE_CHECKING

from sqlalchemy import Connection, inspect, text

from app.config import REPO_ROOT

if TYPE_CHECKING:
    from alembic.config import Config
    from alembic.script import ScriptDirectory


def alembic_config(connection: Connection | None = None) -> Config:
    """The project's Alembic configuration; with ``connection``, migrations run on it (migrations/env.py)."""
    from alembic.config import Config

    cfg = Config(str(REPO_ROOT / "alembic.ini"))
    cfg.set_main_option("script_location", str(REPO_ROOT / "migrations"))
    if connection is not None:
        cfg.attributes["connection"] = connection
    return cfg


@cache  # the migration files do not change while a process runs
def _scripts() -> ScriptDirectory:
    from alembic.script import ScriptDirectory

    return ScriptDirectory.from_config(alembic_config())


def current(conn: Connection) -> str:
    """The store's revision, ``""`` if Alembic never ran on it."""
    if not inspect(conn).has_table("alembic_version"):
        return ""
    return str(conn.execute(text("SELECT version_num FROM alembic_version")).scalar() or "")


def head() -> str:
    """The newest revision this StabDB knows (its models match it)."""
    return str(_scripts().get_current_head())


def known() -> list[str]:
    """Every revision this StabDB knows, oldest first."""
    return [s.revision for s in reversed(list(_scripts().walk_revisions()))]


def is_before(older: str, newer: str) -> bool:
    """``older`` is one of the revisions ``newer`` was migrated through (both known)."""
    return older != newer and any(s.revision == older for s in _scripts().iterate_revisions(newer, "base"))


def migrate(conn: Connection, revision: str) -> None:
    """Upgrade or downgrade the store on ``conn`` to ``revision``, in the transaction ``conn`` is in."""
    from alembic import command

    cfg = alembic_config(conn)
    here = current(conn)
    if here == revision:
        return
    if here and is_before(revision, here):
        command.downgrade(cfg, revision)
    else:
        command.upgrade(cfg, revision)
