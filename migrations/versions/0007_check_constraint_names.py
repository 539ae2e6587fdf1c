"""Name derivative_value's check constraints once: ck_derivative_value_alpha_range, not ..._ck_derivative_value_...

Migration 0004 rebuilt derivative_value with constraint names already in their final form
(``ck_derivative_value_alpha_range``), and the naming convention (app/db.py, ``ck_%(table_name)s_%(constraint_name)s``)
prefixed them again: ``ck_derivative_value_ck_derivative_value_alpha_range`` (and beta_range, mach_range,
axes_known). The models name them ``ck_derivative_value_<name>`` as every other table's are; this renames the four.

PostgreSQL renames a constraint in place (ALTER TABLE ... RENAME CONSTRAINT, catalogue only). SQLite cannot, and a
rebuild would copy every value; a constraint's name does not change what is on disk, so the table's stored
definition is rewritten in sqlite_schema instead, by the procedure SQLite documents for such changes ("Making Other
Kinds Of Table Schema Changes", https://www.sqlite.org/lang_altertable.html: writable_schema, the schema version
incremented, an integrity check).

Revision ID: 0007
Revises: 0006
Create Date: 2026-12-15 11:30:00
"""

from __future__ import annotations

from collections.abc import Sequence

import sqlalchemy as sa
from alembic import op

revision: str = '0007'
down_revision: str | None = '0006'
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None

TABLE = 'derivative_value'
CHECKS = ('alpha_range', 'beta_range', 'mach_range', 'axes_known')
ONCE = 'ck_derivative_value_'
TWICE = 'ck_derivative_value_ck_derivative_value_'


def _rename(old_prefix: str, new_prefix: str) -> None:
    bind = op.get_bind()
    if bind.dialect.name == 'postgresql':
        have = {r[0] for r in bind.execute(sa.text(
            "SELECT conname FROM pg_constraint WHERE conrelid = 'derivative_value'::regclass AND contype = 'c'"))}
        for name in CHECKS:
            if old_prefix + name in have:
                op.execute(f'ALTER TABLE {TABLE} RENAME CONSTRAINT {old_prefix}{name} TO {new_prefix}{name}')
        return
    sql = bind.execute(sa.text("SELECT sql FROM sqlite_schema WHERE type = 'table' AND name = :t"), {'t': TABLE}).scalar()
    new = sql
    for name in CHECKS:
        new = new.replace(f'CONSTRAINT {old_prefix}{name} ', f'CONSTRAINT {new_prefix}{name} ')
    if new == sql:
        return
    version = bind.execute(sa.text('PRAGMA schema_version')).scalar()
    bind.execute(sa.text('PRAGMA writable_schema = ON'))
    bind.execute(sa.text("UPDATE sqlite_schema SET sql = :sql WHERE type = 'table' AND name = :t"), {'sql': new, 't': TABLE})
    bind.execute(sa.text(f'PRAGMA schema_version = {int(version) + 1}'))
    bind.execute(sa.text('PRAGMA writable_schema = OFF'))
    check = bind.execute(sa.text('PRAGMA integrity_check')).scalar()
    if check != 'ok':
        raise RuntimeError(f'integrity check after renaming the check constraints: {check}')


def upgrade() -> None:
    _rename(TWICE, ONCE)


def downgrade() -> None:
    _rename(ONCE, TWICE)
