"""derivative_value: referential integrity checked once per batch, not once per row

PostgreSQL checks a foreign key with one trigger call per inserted row; on a 1M-row ingest the three
foreign keys of derivative_value cost more than everything else together (56k rows/s with them,
150-200k without, docs/benchmarks_history.md, Session 4). The ingest already resolves every configuration and source slug
once per file and locks those rows FOR KEY SHARE for its transaction (app/ingest/service.py), and the
batch row is its own. So the foreign keys of derivative_value go; what they guarded is kept by:

- triggers refusing to delete (or renumber) a configuration, source or ingest batch that values still
  reference, on both engines, with a foreign-key error as before;
- the ingest's row locks, so a concurrent delete waits for the ingest and then sees its rows.

value_history keeps its foreign keys (it is written only by replace and rollback). On PostgreSQL the
batch index becomes BRIN: batch ids grow with insertion order, so a block-range index answers
"rows of batch N" for a fraction of a btree's upkeep.

Revision ID: 0004
Revises: 0003
Create Date: 2026-12-14 02:30:00
"""

from __future__ import annotations

from collections.abc import Sequence

import sqlalchemy as sa
from alembic import op

revision: str = '0004'
down_revision: str | None = '0003'
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None

FKS = (('fk_derivative_value_configuration_id_configuration', 'configuration_id', 'configuration'),
       ('fk_derivative_value_source_id_source', 'source_id', 'source'),
       ('fk_derivative_value_batch_id_ingest_batch', 'batch_id', 'ingest_batch'))
GUARDED = (('configuration', 'configuration_id'), ('source', 'source_id'), ('ingest_batch', 'batch_id'))
UNIQUE_COLUMNS = ('configuration_id, coefficient, mach, beta_deg, coalesce(offset_x, -999999999), '
                  'coalesce(offset_y, -999999999), coalesce(offset_z, -999999999), source_id, alpha_deg, '
                  'coalesce(delta_deg, -999999999), coalesce(k, -999999999), coalesce(amplitude_deg, -999999999), '
                  'coalesce(reynolds, -999999999)')


def _value_table(name: str, with_fks: bool) -> None:
    fks = [sa.ForeignKeyConstraint([col], [f'{parent}.id'], name=fk, ondelete='RESTRICT') for fk, col, parent in FKS
           ] if with_fks else []
    op.create_table(name,
    sa.Column('id', sa.Integer(), nullable=False),
    sa.Column('configuration_id', sa.Integer(), nullable=False),
    sa.Column('source_id', sa.Integer(), nullable=False),
    sa.Column('coefficient', sa.String(length=64), nullable=False, comment='canonical name (app.registry)'),
    sa.Column('mach', sa.Double(), nullable=False),
    sa.Column('alpha_deg', sa.Double(), nullable=False, comment='angle of attack [deg]'),
    sa.Column('beta_deg', sa.Double(), nullable=False, comment='sideslip [deg]'),
    sa.Column('offset_x', sa.Double(), nullable=True, comment='formation offset; NULL = single vehicle'),
    sa.Column('offset_y', sa.Double(), nullable=True),
    sa.Column('offset_z', sa.Double(), nullable=True),
    sa.Column('delta_deg', sa.Double(), nullable=True, comment='control deflection [deg]'),
    sa.Column('k', sa.Double(), nullable=True, comment='reduced frequency'),
    sa.Column('amplitude_deg', sa.Double(), nullable=True, comment='oscillation amplitude [deg]'),
    sa.Column('reynolds', sa.Double(), nullable=True),
    sa.Column('axes', sa.String(length=16), nullable=False),
    sa.Column('value', sa.Double(), nullable=False, comment='per radian (derivatives) or absolute'),
    sa.Column('uncertainty', sa.Double(), nullable=True, comment='1-sigma, same units'),
    sa.Column('batch_id', sa.Integer(), nullable=False),
    sa.Column('updated_at', sa.DateTime(timezone=True), nullable=False),
    sa.CheckConstraint("axes IN ('body', 'stability')", name='ck_derivative_value_axes_known'),
    sa.CheckConstraint('alpha_deg >= -180 AND alpha_deg <= 180', name='ck_derivative_value_alpha_range'),
    sa.CheckConstraint('beta_deg >= -90 AND beta_deg <= 90', name='ck_derivative_value_beta_range'),
    sa.CheckConstraint('mach >= 0 AND mach <= 50', name='ck_derivative_value_mach_range'),
    *fks,
    sa.PrimaryKeyConstraint('id', name='pk_derivative_value'),
    )


def _rebuild_sqlite(with_fks: bool) -> None:
    """SQLite cannot drop or add a constraint: rename, create anew, copy, drop the old table."""
    op.execute('ALTER TABLE derivative_value RENAME TO derivative_value_old')
    op.execute('DROP INDEX ix_derivative_value_batch_id')
    op.execute('DROP INDEX uq_derivative_value_index')
    _value_table('derivative_value', with_fks)
    op.execute('INSERT INTO derivative_value SELECT * FROM derivative_value_old')
    op.execute('DROP TABLE derivative_value_old')
    op.execute('CREATE INDEX ix_derivative_value_batch_id ON derivative_value (batch_id)')
    op.execute(f'CREATE UNIQUE INDEX uq_derivative_value_index ON derivative_value ({UNIQUE_COLUMNS})')


def upgrade() -> None:
    if op.get_bind().dialect.name == 'sqlite':
        _rebuild_sqlite(with_fks=False)
        for parent, col in GUARDED:
            for event, name in (('DELETE', 'delete'), ('UPDATE OF id', 'renumber')):
                op.execute(
                    f"CREATE TRIGGER guard_{parent}_{name} BEFORE {event} ON {parent} "
                    f"WHEN EXISTS (SELECT 1 FROM derivative_value WHERE {col} = OLD.id) "
                    f"BEGIN SELECT RAISE(ABORT, 'FOREIGN KEY constraint failed: derivative_value.{col} "
                    f"references this {parent}'); END")
        return
    for fk, _col, _parent in FKS:
        op.drop_constraint(fk, 'derivative_value', type_='foreignkey')
    op.drop_index('ix_derivative_value_batch_id', table_name='derivative_value')
    op.create_index('ix_derivative_value_batch_id', 'derivative_value', ['batch_id'], postgresql_using='brin')
    op.execute("""
CREATE FUNCTION guard_referenced_by_values() RETURNS trigger LANGUAGE plpgsql AS $$
DECLARE referenced boolean;
BEGIN
  EXECUTE format('SELECT EXISTS (SELECT 1 FROM derivative_value WHERE %I = $1)', TG_ARGV[0]) INTO referenced USING OLD.id;
  IF referenced THEN
    RAISE EXCEPTION 'derivative_value.% references % %', TG_ARGV[0], TG_TABLE_NAME, OLD.id
      USING ERRCODE = 'foreign_key_violation';
  END IF;
  RETURN OLD;
END $$""")
    for parent, col in GUARDED:
        op.execute(f"CREATE TRIGGER guard_{parent}_referenced BEFORE DELETE OR UPDATE OF id ON {parent} "
                   f"FOR EACH ROW EXECUTE FUNCTION guard_referenced_by_values('{col}')")


def downgrade() -> None:
    if op.get_bind().dialect.name == 'sqlite':
        for parent, _col in GUARDED:
            op.execute(f'DROP TRIGGER guard_{parent}_delete')
            op.execute(f'DROP TRIGGER guard_{parent}_renumber')
        _rebuild_sqlite(with_fks=True)
        return
    for parent, _col in GUARDED:
        op.execute(f'DROP TRIGGER guard_{parent}_referenced ON {parent}')
    op.execute('DROP FUNCTION guard_referenced_by_values()')
    op.drop_index('ix_derivative_value_batch_id', table_name='derivative_value')
    op.create_index('ix_derivative_value_batch_id', 'derivative_value', ['batch_id'])
    for fk, col, parent in FKS:
        op.create_foreign_key(fk, 'derivative_value', parent, [col], ['id'], ondelete='RESTRICT')
