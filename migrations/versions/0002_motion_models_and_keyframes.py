"""motion models (arrays and report) and labelled keyframes

Revision ID: 0002
Revises: 0001
Create Date: 2026-12-13 06:46:30.547554
"""

from __future__ import annotations

from collections.abc import Sequence

import sqlalchemy as sa
from alembic import op
from sqlalchemy.dialects import postgresql

revision: str = "0002"
down_revision: str | None = "0001"
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None


def upgrade() -> None:
    op.create_table(
        "motion_models",
        sa.Column("id", sa.Uuid(), nullable=False),
        sa.Column("tenant_id", sa.Uuid(), nullable=False),
        sa.Column("job_id", sa.Uuid(), nullable=True),
        sa.Column("name", sa.String(length=255), nullable=False),
        sa.Column("action", sa.String(length=50), nullable=False),
        sa.Column("variance", sa.Float(), nullable=False),
        sa.Column("n_units", sa.Integer(), nullable=False),
        sa.Column("m", sa.Integer(), nullable=False),
        sa.Column("n", sa.Integer(), nullable=False),
        sa.Column("format_version", sa.Integer(), nullable=False),
        sa.Column(
            "report",
            sa.JSON().with_variant(postgresql.JSONB(astext_type=sa.Text()), "postgresql"),
            nullable=False,
        ),
        sa.Column("data", sa.LargeBinary(), nullable=False),
        sa.Column("created_at", sa.DateTime(timezone=True), nullable=False),
        sa.ForeignKeyConstraint(
            ["job_id"], ["jobs.id"], name=op.f("fk_motion_models_job_id_jobs"), ondelete="SET NULL"
        ),
        sa.ForeignKeyConstraint(
            ["tenant_id"], ["tenants.id"], name=op.f("fk_motion_models_tenant_id_tenants"), ondelete="CASCADE"
        ),
        sa.PrimaryKeyConstraint("id", name=op.f("pk_motion_models")),
        sa.UniqueConstraint("job_id", name=op.f("uq_motion_models_job_id")),
    )
    with op.batch_alter_table("motion_models", schema=None) as batch_op:
        batch_op.create_index(batch_op.f("ix_motion_models_action"), ["action"], unique=False)
        batch_op.create_index(
            batch_op.f("ix_motion_models_tenant_id_created_at"), ["tenant_id", "created_at"], unique=False
        )

    op.create_table(
        "motion_keyframes",
        sa.Column("motion_id", sa.Uuid(), nullable=False),
        sa.Column("tenant_id", sa.Uuid(), nullable=False),
        sa.Column(
            "keyframes",
            sa.JSON().with_variant(postgresql.JSONB(astext_type=sa.Text()), "postgresql"),
            nullable=False,
        ),
        sa.Column("updated_at", sa.DateTime(timezone=True), nullable=False),
        sa.ForeignKeyConstraint(
            ["motion_id"],
            ["motions.id"],
            name=op.f("fk_motion_keyframes_motion_id_motions"),
            ondelete="CASCADE",
        ),
        sa.ForeignKeyConstraint(
            ["tenant_id"],
            ["tenants.id"],
            name=op.f("fk_motion_keyframes_tenant_id_tenants"),
            ondelete="CASCADE",
        ),
        sa.PrimaryKeyConstraint("motion_id", name=op.f("pk_motion_keyframes")),
    )
    with op.batch_alter_table("motion_keyframes", schema=None) as batch_op:
        batch_op.create_index(batch_op.f("ix_motion_keyframes_tenant_id"), ["tenant_id"], unique=False)


def downgrade() -> None:
    with op.batch_alter_table("motion_keyframes", schema=None) as batch_op:
        batch_op.drop_index(batch_op.f("ix_motion_keyframes_tenant_id"))

    op.drop_table("motion_keyframes")
    with op.batch_alter_table("motion_models", schema=None) as batch_op:
        batch_op.drop_index(batch_op.f("ix_motion_models_tenant_id_created_at"))
        batch_op.drop_index(batch_op.f("ix_motion_models_action"))

    op.drop_table("motion_models")
