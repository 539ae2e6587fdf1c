"""suspect_flag: α-sweeps an ingest found implausible (per degree against another source or a physical bound, or
a sign no conventional vehicle has), kept with the batch that raised them and their review (who, when).

Revision ID: 0009
Revises: 0008
Create Date: 2026-12-23 20:05:00
"""

from __future__ import annotations

from collections.abc import Sequence

import sqlalchemy as sa
from alembic import op

revision: str = '0009'
down_revision: str | None = '0008'
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None


def upgrade() -> None:
    sqlite = op.get_bind().dialect.name == 'sqlite'
    coefficient = sa.String(length=64) if sqlite else sa.String(length=64, collation='C')
    series_id = sa.Integer() if sqlite else sa.BigInteger()
    op.create_table(
        'suspect_flag',
        sa.Column('id', sa.Integer(), nullable=False),
        sa.Column('batch_id', sa.Integer(), nullable=False, comment='the batch whose values raised it'),
        sa.Column('series_id', series_id, nullable=False,
                  comment='value_series.id (no foreign key: a rollback removes the series)'),
        sa.Column('configuration_id', sa.Integer(), nullable=False),
        sa.Column('source_id', sa.Integer(), nullable=False),
        sa.Column('check_name', sa.String(length=32), nullable=False,
                  comment='SUSPECT_CHECKS: per_degree_vs_source | per_degree_bounds | sign'),
        sa.Column('reason', sa.String(length=500), nullable=False),
        sa.Column('ratio', sa.Double(), nullable=True, comment='other source / this one on the common α (vs_source)'),
        sa.Column('other_source_id', sa.Integer(), nullable=True),
        sa.Column('points', sa.Integer(), nullable=False, comment='values the check used'),
        sa.Column('typical', sa.Double(), nullable=False, comment='mean |value| of the series [per rad]'),
        sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
        sa.Column('reviewed_by', sa.String(length=200), nullable=True),
        sa.Column('reviewed_at', sa.DateTime(timezone=True), nullable=True),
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
        sa.ForeignKeyConstraint(['batch_id'], ['ingest_batch.id'], name=op.f('fk_suspect_flag_batch_id_ingest_batch'),
                                ondelete='CASCADE'),
        sa.ForeignKeyConstraint(['configuration_id'], ['configuration.id'],
                                name=op.f('fk_suspect_flag_configuration_id_configuration'), ondelete='CASCADE'),
        sa.ForeignKeyConstraint(['source_id'], ['source.id'], name=op.f('fk_suspect_flag_source_id_source'),
                                ondelete='CASCADE'),
        sa.ForeignKeyConstraint(['other_source_id'], ['source.id'],
                                name=op.f('fk_suspect_flag_other_source_id_source'), ondelete='CASCADE'),
        sa.PrimaryKeyConstraint('id', name=op.f('pk_suspect_flag')),
    )
    op.create_index(op.f('ix_suspect_flag_batch_id'), 'suspect_flag', ['batch_id'])
    op.create_index(op.f('ix_suspect_flag_series_id'), 'suspect_flag', ['series_id'])
    op.create_index(op.f('ix_suspect_flag_configuration_id'), 'suspect_flag', ['configuration_id'])


def downgrade() -> None:
    op.drop_table('suspect_flag')
