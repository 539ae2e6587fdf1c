"""initial schema: configurations, mass cases, sources, batches, values, history

Revision ID: 0001
Revises:
Create Date: 2026-12-13 20:25:38.068310
"""

from __future__ import annotations

from collections.abc import Sequence

import sqlalchemy as sa
from alembic import op

revision: str = '0001'
down_revision: str | None = None
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None


def upgrade() -> None:
    op.create_table('configuration',
    sa.Column('id', sa.Integer(), nullable=False),
    sa.Column('slug', sa.String(length=64), nullable=False),
    sa.Column('name', sa.String(length=200), nullable=False),
    sa.Column('vehicle_kind', sa.String(length=32), nullable=False),
    sa.Column('description', sa.Text(), nullable=False),
    sa.Column('s_ref', sa.Double(), nullable=False, comment='reference area S [m^2]'),
    sa.Column('b_ref', sa.Double(), nullable=False, comment='lateral reference length b [m]'),
    sa.Column('c_ref', sa.Double(), nullable=False, comment='longitudinal reference length c-bar [m]'),
    sa.Column('length', sa.Double(), nullable=True, comment='body length [m]'),
    sa.Column('mrp_x', sa.Double(), nullable=True, comment='[m] from datum'),
    sa.Column('mrp_y', sa.Double(), nullable=True, comment='[m] from datum'),
    sa.Column('mrp_z', sa.Double(), nullable=True, comment='[m] from datum'),
    sa.Column('mrp_datum', sa.String(length=200), nullable=False),
    sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
    sa.Column('updated_at', sa.DateTime(timezone=True), nullable=False),
    sa.CheckConstraint('b_ref > 0', name=op.f('ck_configuration_b_ref_positive')),
    sa.CheckConstraint('c_ref > 0', name=op.f('ck_configuration_c_ref_positive')),
    sa.CheckConstraint('s_ref > 0', name=op.f('ck_configuration_s_ref_positive')),
    sa.PrimaryKeyConstraint('id', name=op.f('pk_configuration')),
    sa.UniqueConstraint('slug', name=op.f('uq_configuration_slug'))
    )
    op.create_table('ingest_batch',
    sa.Column('id', sa.Integer(), nullable=False),
    sa.Column('file_name', sa.String(length=255), nullable=False),
    sa.Column('sha256', sa.String(length=64), nullable=False),
    sa.Column('kind', sa.String(length=32), nullable=False, comment='csv | api | seed | datcom | ...'),
    sa.Column('status', sa.String(length=16), nullable=False),
    sa.Column('on_conflict', sa.String(length=16), nullable=False),
    sa.Column('rows_total', sa.Integer(), nullable=False),
    sa.Column('rows_inserted', sa.Integer(), nullable=False),
    sa.Column('rows_replaced', sa.Integer(), nullable=False),
    sa.Column('rows_skipped', sa.Integer(), nullable=False),
    sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
    sa.Column('created_by', sa.String(length=200), nullable=False),
    sa.Column('rolled_back_at', sa.DateTime(timezone=True), nullable=True),
    sa.Column('notes', sa.Text(), nullable=False),
    sa.CheckConstraint("status IN ('committed', 'rolled_back')", name=op.f('ck_ingest_batch_status_known')),
    sa.PrimaryKeyConstraint('id', name=op.f('pk_ingest_batch'))
    )
    with op.batch_alter_table('ingest_batch', schema=None) as batch_op:
        batch_op.create_index(batch_op.f('ix_ingest_batch_sha256'), ['sha256'], unique=False)

    op.create_table('source',
    sa.Column('id', sa.Integer(), nullable=False),
    sa.Column('slug', sa.String(length=64), nullable=False),
    sa.Column('kind', sa.String(length=16), nullable=False),
    sa.Column('name', sa.String(length=200), nullable=False),
    sa.Column('facility', sa.String(length=200), nullable=False, comment='tunnel, range or code'),
    sa.Column('method', sa.String(length=200), nullable=False),
    sa.Column('citation', sa.Text(), nullable=False),
    sa.Column('date', sa.String(length=32), nullable=False, comment='ISO date or year'),
    sa.Column('notes', sa.Text(), nullable=False),
    sa.Column('default_k', sa.Double(), nullable=True, comment='reduced frequency'),
    sa.Column('default_amplitude_deg', sa.Double(), nullable=True),
    sa.Column('default_reynolds', sa.Double(), nullable=True),
    sa.Column('created_at', sa.DateTime(timezone=True), nullable=False),
    sa.CheckConstraint("kind IN ('measured', 'estimated', 'cfd', 'illustrative')", name=op.f('ck_source_kind_known')),
    sa.PrimaryKeyConstraint('id', name=op.f('pk_source')),
    sa.UniqueConstraint('slug', name=op.f('uq_source_slug'))
    )
    op.create_table('derivative_value',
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
    sa.CheckConstraint("axes IN ('body', 'stability')", name=op.f('ck_derivative_value_axes_known')),
    sa.CheckConstraint('alpha_deg >= -180 AND alpha_deg <= 180', name=op.f('ck_derivative_value_alpha_range')),
    sa.CheckConstraint('beta_deg >= -90 AND beta_deg <= 90', name=op.f('ck_derivative_value_beta_range')),
    sa.CheckConstraint('mach >= 0 AND mach <= 50', name=op.f('ck_derivative_value_mach_range')),
    sa.ForeignKeyConstraint(['batch_id'], ['ingest_batch.id'], name=op.f('fk_derivative_value_batch_id_ingest_batch'), ondelete='RESTRICT'),
    sa.ForeignKeyConstraint(['configuration_id'], ['configuration.id'], name=op.f('fk_derivative_value_configuration_id_configuration'), ondelete='RESTRICT'),
    sa.ForeignKeyConstraint(['source_id'], ['source.id'], name=op.f('fk_derivative_value_source_id_source'), ondelete='RESTRICT'),
    sa.PrimaryKeyConstraint('id', name=op.f('pk_derivative_value'))
    )
    with op.batch_alter_table('derivative_value', schema=None) as batch_op:
        batch_op.create_index(batch_op.f('ix_derivative_value_batch_id'), ['batch_id'], unique=False)
    # Uniqueness over the full index, NULLs folded to a sentinel (app/derivatives/models.py);
    # column order makes one derivative-vs-alpha curve a single range scan.
    op.create_index(
        'uq_derivative_value_index',
        'derivative_value',
        [
            'configuration_id', 'coefficient', 'mach', 'beta_deg',
            sa.text('coalesce(offset_x, -999999999)'), sa.text('coalesce(offset_y, -999999999)'),
            sa.text('coalesce(offset_z, -999999999)'),
            'source_id', 'alpha_deg',
            sa.text('coalesce(delta_deg, -999999999)'), sa.text('coalesce(k, -999999999)'),
            sa.text('coalesce(amplitude_deg, -999999999)'), sa.text('coalesce(reynolds, -999999999)'),
        ],
        unique=True,
    )

    op.create_table('mass_case',
    sa.Column('id', sa.Integer(), nullable=False),
    sa.Column('configuration_id', sa.Integer(), nullable=False),
    sa.Column('name', sa.String(length=64), nullable=False),
    sa.Column('mass', sa.Double(), nullable=False, comment='[kg]'),
    sa.Column('ix', sa.Double(), nullable=False, comment='body-axis Ix [kg m^2]'),
    sa.Column('iy', sa.Double(), nullable=False, comment='body-axis Iy [kg m^2]'),
    sa.Column('iz', sa.Double(), nullable=False, comment='body-axis Iz [kg m^2]'),
    sa.Column('ixz', sa.Double(), nullable=False, comment='body-axis Ixz [kg m^2]'),
    sa.Column('cg_x', sa.Double(), nullable=True, comment='[m] from the MRP datum'),
    sa.Column('cg_y', sa.Double(), nullable=True),
    sa.Column('cg_z', sa.Double(), nullable=True),
    sa.Column('notes', sa.Text(), nullable=False),
    sa.CheckConstraint('ix > 0 AND iy > 0 AND iz > 0', name=op.f('ck_mass_case_inertia_positive')),
    sa.CheckConstraint('mass > 0', name=op.f('ck_mass_case_mass_positive')),
    sa.ForeignKeyConstraint(['configuration_id'], ['configuration.id'], name=op.f('fk_mass_case_configuration_id_configuration'), ondelete='CASCADE'),
    sa.PrimaryKeyConstraint('id', name=op.f('pk_mass_case')),
    sa.UniqueConstraint('configuration_id', 'name', name=op.f('uq_mass_case_configuration_id_name'))
    )
    op.create_table('value_history',
    sa.Column('id', sa.Integer(), nullable=False),
    sa.Column('value_id', sa.Integer(), nullable=True, comment='derivative_value.id it was'),
    sa.Column('configuration_id', sa.Integer(), nullable=False),
    sa.Column('source_id', sa.Integer(), nullable=False),
    sa.Column('coefficient', sa.String(length=64), nullable=False),
    sa.Column('mach', sa.Double(), nullable=False),
    sa.Column('alpha_deg', sa.Double(), nullable=False),
    sa.Column('beta_deg', sa.Double(), nullable=False),
    sa.Column('offset_x', sa.Double(), nullable=True),
    sa.Column('offset_y', sa.Double(), nullable=True),
    sa.Column('offset_z', sa.Double(), nullable=True),
    sa.Column('delta_deg', sa.Double(), nullable=True),
    sa.Column('k', sa.Double(), nullable=True),
    sa.Column('amplitude_deg', sa.Double(), nullable=True),
    sa.Column('reynolds', sa.Double(), nullable=True),
    sa.Column('axes', sa.String(length=16), nullable=False),
    sa.Column('value', sa.Double(), nullable=False),
    sa.Column('uncertainty', sa.Double(), nullable=True),
    sa.Column('batch_id', sa.Integer(), nullable=False, comment='batch that had written the old value'),
    sa.Column('replaced_by_batch_id', sa.Integer(), nullable=True),
    sa.Column('reason', sa.String(length=16), nullable=False),
    sa.Column('recorded_at', sa.DateTime(timezone=True), nullable=False),
    sa.CheckConstraint("reason IN ('replaced', 'rolled_back', 'deleted')", name=op.f('ck_value_history_reason_known')),
    sa.ForeignKeyConstraint(['batch_id'], ['ingest_batch.id'], name=op.f('fk_value_history_batch_id_ingest_batch'), ondelete='RESTRICT'),
    sa.ForeignKeyConstraint(['configuration_id'], ['configuration.id'], name=op.f('fk_value_history_configuration_id_configuration'), ondelete='RESTRICT'),
    sa.ForeignKeyConstraint(['replaced_by_batch_id'], ['ingest_batch.id'], name=op.f('fk_value_history_replaced_by_batch_id_ingest_batch'), ondelete='RESTRICT'),
    sa.ForeignKeyConstraint(['source_id'], ['source.id'], name=op.f('fk_value_history_source_id_source'), ondelete='RESTRICT'),
    sa.PrimaryKeyConstraint('id', name=op.f('pk_value_history'))
    )
    with op.batch_alter_table('value_history', schema=None) as batch_op:
        batch_op.create_index(batch_op.f('ix_value_history_batch_id'), ['batch_id'], unique=False)
        batch_op.create_index(batch_op.f('ix_value_history_replaced_by_batch_id'), ['replaced_by_batch_id'], unique=False)
        batch_op.create_index(batch_op.f('ix_value_history_value_id'), ['value_id'], unique=False)



def downgrade() -> None:
    with op.batch_alter_table('value_history', schema=None) as batch_op:
        batch_op.drop_index(batch_op.f('ix_value_history_value_id'))
        batch_op.drop_index(batch_op.f('ix_value_history_replaced_by_batch_id'))
        batch_op.drop_index(batch_op.f('ix_value_history_batch_id'))

    op.drop_table('value_history')
    op.drop_table('mass_case')
    op.drop_index('uq_derivative_value_index', table_name='derivative_value')
    with op.batch_alter_table('derivative_value', schema=None) as batch_op:
        batch_op.drop_index(batch_op.f('ix_derivative_value_batch_id'))

    op.drop_table('derivative_value')
    op.drop_table('source')
    with op.batch_alter_table('ingest_batch', schema=None) as batch_op:
        batch_op.drop_index(batch_op.f('ix_ingest_batch_sha256'))

    op.drop_table('ingest_batch')
    op.drop_table('configuration')
