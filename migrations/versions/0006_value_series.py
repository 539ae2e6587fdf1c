"""value_series: one row per α-sweep; derivative_value unique over (series, α)

A bulk load into PostgreSQL spent nearly all its server time keeping the 13-column unique index of
derivative_value (docs/benchmarks_history.md, Session 5 and Session 6): 56-64-byte entries, inserted wherever each coefficient's
block falls in the index, so every leaf page split 50/50. Everything in that key but α names one α-sweep of
one coefficient (a DATCOM table, a tunnel polar). So:

- value_series holds each sweep once: configuration, source, coefficient, Mach, β, offset x/y/z, δ, k,
  amplitude, Reynolds, unique over all twelve (PostgreSQL: plain columns, NULLS NOT DISTINCT; SQLite: the
  COALESCE sentinel). A 1M-row file has a few thousand of them.
- derivative_value gets series_id (NOT NULL) and is unique over (series_id, alpha_deg): 24-byte entries.
  The ingest numbers new series as it meets them, so a file's rows go in at the right-hand end of this index,
  in its own order. The 13-column index goes; a value keeps its copy of the series fields.
- value_history records the series a value belonged to, so a rollback puts a replaced value back in it.
- PostgreSQL: (series_id, alpha_deg) is the table's key, and derivative_value.id loses its own index (the
  primary-key constraint): nothing looks a value up by id, and that second btree cost a sixth of a bulk load
  (docs/benchmarks_history.md, Session 6). Ids stay unique as they come from the sequence (in blocks, migration 0005)
  and are never written twice: a rollback restores a replaced value under the id it had, after deleting the
  row that held it. The key's index is the table's replica identity. SQLite keeps id as its rowid (free).

Existing values are grouped into series here. Downgrade restores the 13-column index (0005's form on
PostgreSQL, 0004's on SQLite) and drops the series.

Revision ID: 0006
Revises: 0005
Create Date: 2026-12-14 05:10:00
"""

from __future__ import annotations

from collections.abc import Sequence

import sqlalchemy as sa
from alembic import op

revision: str = '0006'
down_revision: str | None = '0005'
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None

SENTINEL = '-999999999'
OPTIONAL = ('offset_x', 'offset_y', 'offset_z', 'delta_deg', 'k', 'amplitude_deg', 'reynolds')
SERIES = ('configuration_id', 'coefficient', 'mach', 'beta_deg', 'offset_x', 'offset_y', 'offset_z', 'source_id',
          'delta_deg', 'k', 'amplitude_deg', 'reynolds')
VALUE_KEY = (*SERIES[:8], 'alpha_deg', *SERIES[8:])  # the 13-column key of 0004/0005, in its order


def _keyed(col: str, sqlite: bool, alias: str = '') -> str:
    name = f'{alias}{col}'
    return f'coalesce({name}, {SENTINEL})' if sqlite and col in OPTIONAL else name


def _key(cols: Sequence[str], sqlite: bool) -> str:
    return ', '.join(_keyed(c, sqlite) for c in cols)


def _match(left: str, right: str) -> str:
    """The series fields of ``left`` equal to those of ``right``, NULL equal to NULL (hashable on PostgreSQL)."""
    return ' AND '.join(f'{_keyed(c, True, left)} = {_keyed(c, True, right)}' if c in OPTIONAL
                        else f'{left}{c} = {right}{c}' for c in SERIES)


def _unique(name: str, table: str, cols: Sequence[str], sqlite: bool) -> None:
    op.execute(f'CREATE UNIQUE INDEX {name} ON {table} ({_key(cols, sqlite)})'
               + ('' if sqlite else ' NULLS NOT DISTINCT'))


def _id_type() -> sa.types.TypeEngine[int]:
    return sa.BigInteger().with_variant(sa.Integer(), 'sqlite')


def upgrade() -> None:
    sqlite = op.get_bind().dialect.name == 'sqlite'
    coefficient = sa.String(length=64) if sqlite else sa.String(length=64, collation='C')
    op.create_table('value_series',
    sa.Column('id', _id_type(), nullable=False),
    sa.Column('configuration_id', sa.Integer(), nullable=False),
    sa.Column('source_id', sa.Integer(), nullable=False),
    sa.Column('coefficient', coefficient, nullable=False, comment='canonical name (app.registry)'),
    sa.Column('mach', sa.Double(), nullable=False),
    sa.Column('beta_deg', sa.Double(), nullable=False, comment='sideslip [deg]'),
    sa.Column('offset_x', sa.Double(), nullable=True, comment='formation offset; NULL = single vehicle'),
    sa.Column('offset_y', sa.Double(), nullable=True),
    sa.Column('offset_z', sa.Double(), nullable=True),
    sa.Column('delta_deg', sa.Double(), nullable=True, comment='control deflection [deg]'),
    sa.Column('k', sa.Double(), nullable=True, comment='reduced frequency'),
    sa.Column('amplitude_deg', sa.Double(), nullable=True, comment='oscillation amplitude [deg]'),
    sa.Column('reynolds', sa.Double(), nullable=True),
    sa.ForeignKeyConstraint(['configuration_id'], ['configuration.id'],
                            name=op.f('fk_value_series_configuration_id_configuration'), ondelete='CASCADE'),
    sa.ForeignKeyConstraint(['source_id'], ['source.id'], name=op.f('fk_value_series_source_id_source'),
                            ondelete='CASCADE'),
    sa.PrimaryKeyConstraint('id', name=op.f('pk_value_series')),
    sqlite_autoincrement=True,  # a series id freed by a rollback is never reused (history rows keep it)
    )
    _unique('uq_value_series_key', 'value_series', SERIES, sqlite)
    cols = ', '.join(SERIES)
    op.execute(f'INSERT INTO value_series ({cols}) SELECT DISTINCT {cols} FROM derivative_value')
    op.drop_index('uq_derivative_value_index', table_name='derivative_value')
    op.add_column('derivative_value', sa.Column('series_id', _id_type(), nullable=True, comment='value_series.id'))
    op.add_column('value_history', sa.Column('series_id', _id_type(), nullable=True,
                                             comment='value_series.id it belonged to (set since migration 0006)'))
    for table in ('derivative_value', 'value_history'):
        op.execute(f'UPDATE {table} SET series_id = v.id FROM value_series v WHERE {_match("v.", table + ".")}')
    if sqlite:
        # SQLite cannot add NOT NULL to a column: the table is rebuilt with it. The delete guards of 0004 name
        # the table, and SQLite refuses a rename under them, so they are set aside and put back as they were.
        bind = op.get_bind()
        triggers = bind.exec_driver_sql("SELECT name, sql FROM sqlite_master WHERE type = 'trigger' "
                                        "AND sql LIKE '%derivative_value%'").all()
        for name, _sql in triggers:
            op.execute(f'DROP TRIGGER {name}')
        with op.batch_alter_table('derivative_value', recreate='always') as batch:
            batch.alter_column('series_id', existing_type=_id_type(), nullable=False,
                               existing_comment='value_series.id')
        for _name, sql in triggers:
            op.execute(sql)
    else:
        op.alter_column('derivative_value', 'series_id', nullable=False)
    op.create_index('uq_derivative_value_point', 'derivative_value', ['series_id', 'alpha_deg'], unique=True)
    if not sqlite:
        op.execute('ALTER TABLE derivative_value REPLICA IDENTITY USING INDEX uq_derivative_value_point')
        op.drop_constraint('pk_derivative_value', 'derivative_value', type_='primary')


def downgrade() -> None:
    sqlite = op.get_bind().dialect.name == 'sqlite'
    if not sqlite:  # fails, changing nothing, if two values somehow share an id
        op.create_primary_key('pk_derivative_value', 'derivative_value', ['id'])
        op.execute('ALTER TABLE derivative_value REPLICA IDENTITY DEFAULT')
    op.drop_index('uq_derivative_value_point', table_name='derivative_value')
    _unique('uq_derivative_value_index', 'derivative_value', VALUE_KEY, sqlite)
    op.drop_column('value_history', 'series_id')
    op.drop_column('derivative_value', 'series_id')
    op.drop_index('uq_value_series_key', table_name='value_series')
    op.drop_table('value_series')
