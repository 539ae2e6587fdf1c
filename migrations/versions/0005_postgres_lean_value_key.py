"""PostgreSQL: a leaner unique key for derivative_value, and value ids drawn in blocks

On PostgreSQL a bulk load spends most of its time in the server keeping the 13-column unique index
(docs/benchmarks_history.md, Session 5). Three changes make each row cheaper, without changing what is unique:

- The unique index stores the plain columns with NULLS NOT DISTINCT (PostgreSQL 15 and later), so a NULL
  optional field equals another NULL there, as the COALESCE sentinel made it before. The server no longer
  evaluates seven expressions per row, and lookups filter optional fields with IS NULL, which the index
  answers.
- coefficient uses the "C" collation: canonical names are ASCII identifiers, so the order is unchanged (and
  it is now SQLite's BINARY order). Every index comparison is a memcmp instead of a strcoll call:
  PostgreSQL 15 treats the C.UTF-8 locale as a full locale.
- derivative_value.id becomes BIGINT and its sequence hands out blocks of 1,024: a bulk load draws one
  sequence value per 1,024 rows and numbers them itself (app/ingest/writer.py), instead of the server calling
  nextval for every row. Inserts through the column default (single values, and the INSERT ... SELECT of
  a replace or skip ingest) take nextval and use the first id of a block: a BIGINT has room for 9e15 of
  those. Ids stay unique and grow with insertion order, and are never reused. value_history.value_id
  follows.

SQLite keeps its COALESCE index (it has no NULLS NOT DISTINCT) and its rowid ids: nothing changes there.

Revision ID: 0005
Revises: 0004
Create Date: 2026-12-14 04:00:00
"""

from __future__ import annotations

from collections.abc import Sequence

from alembic import op

revision: str = '0005'
down_revision: str | None = '0004'
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None

ID_BLOCK = 1024
PLAIN_KEY = ('configuration_id, coefficient, mach, beta_deg, offset_x, offset_y, offset_z, source_id, alpha_deg, '
             'delta_deg, k, amplitude_deg, reynolds')
SENTINEL_KEY = ('configuration_id, coefficient, mach, beta_deg, coalesce(offset_x, -999999999), '
                'coalesce(offset_y, -999999999), coalesce(offset_z, -999999999), source_id, alpha_deg, '
                'coalesce(delta_deg, -999999999), coalesce(k, -999999999), coalesce(amplitude_deg, -999999999), '
                'coalesce(reynolds, -999999999)')


def upgrade() -> None:
    bind = op.get_bind()
    if bind.dialect.name != 'postgresql':
        return
    version = int(bind.exec_driver_sql('SHOW server_version_num').scalar_one())
    if version < 150000:
        raise RuntimeError(f'StabDB needs PostgreSQL 15 or later (UNIQUE NULLS NOT DISTINCT); this server is '
                           f'{version // 10000}')
    op.execute('DROP INDEX uq_derivative_value_index')
    op.execute('ALTER TABLE derivative_value ALTER COLUMN coefficient TYPE VARCHAR(64) COLLATE "C"')
    op.execute(f'CREATE UNIQUE INDEX uq_derivative_value_index ON derivative_value ({PLAIN_KEY}) NULLS NOT DISTINCT')
    op.execute('ALTER TABLE derivative_value ALTER COLUMN id TYPE BIGINT')
    op.execute(f'ALTER SEQUENCE derivative_value_id_seq AS BIGINT INCREMENT BY {ID_BLOCK}')
    op.execute('ALTER TABLE value_history ALTER COLUMN value_id TYPE BIGINT')


def downgrade() -> None:
    if op.get_bind().dialect.name != 'postgresql':
        return
    # fails (and changes nothing) if an id no longer fits in INTEGER
    op.execute('ALTER TABLE value_history ALTER COLUMN value_id TYPE INTEGER')
    op.execute('ALTER SEQUENCE derivative_value_id_seq INCREMENT BY 1')
    op.execute('ALTER TABLE derivative_value ALTER COLUMN id TYPE INTEGER')
    op.execute('ALTER SEQUENCE derivative_value_id_seq AS INTEGER')
    op.execute('DROP INDEX uq_derivative_value_index')
    op.execute('ALTER TABLE derivative_value ALTER COLUMN coefficient TYPE VARCHAR(64) COLLATE "default"')
    op.execute(f'CREATE UNIQUE INDEX uq_derivative_value_index ON derivative_value ({SENTINEL_KEY})')
