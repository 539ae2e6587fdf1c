"""value_series.mach_independent: a table that does not depend on Mach holds at every Mach.

A DAVE-ML function without Mach among its inputs (or a CSV that says ``# mach = independent``) is one α-sweep
that answers at any Mach; its ``mach`` column keeps 0 only because the series key needs a number, and this flag
says that number is not a condition (docs/conventions.md, Mach-independent tables).

Revision ID: 0010
Revises: 0009
Create Date: 2026-12-23 20:20:00
"""

from __future__ import annotations

from collections.abc import Sequence

import sqlalchemy as sa
from alembic import op

revision: str = '0010'
down_revision: str | None = '0009'
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None


def upgrade() -> None:
    op.add_column("value_series", sa.Column("mach_independent", sa.Boolean(), nullable=False,
                                            server_default=sa.false(),
                                            comment="the series holds at every Mach (its mach is only a key value)"))


def downgrade() -> None:
    op.drop_column("value_series", "mach_independent")
