"""model sets: a named set of motion models, one per action, trained by one job

Revision ID: 0007
Revises: 0006
Create Date: 2026-12-17
"""

from __future__ import annotations

from collections.abc import Sequence

import sqlalchemy as sa
from alembic import op

revision: str = "0007"
down_revision: str | None = "0006"
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None


def upgrade() -> None:
    op.create_table(
        "model_sets",
        sa.Column("id", sa.Uuid(), nullable=False),
        sa.Column("tenant_id", sa.Uuid(), nullable=False),
        sa.Column("job_id", sa.Uuid(), nullable=True),
        sa.Column("name", sa.String(length=255), nullable=False),
        sa.Column("created_at", sa.DateTime(timezone=True), nullable=False),
        sa.ForeignKeyConstraint(
            ["job_id"], ["jobs.id"], name=op.f("fk_model_sets_job_id_jobs"), ondelete="SET NULL"
        ),
        sa.ForeignKeyConstraint(
            ["tenant_id"], ["tenants.id"], name=op.f("fk_model_sets_tenant_id_tenants"), ondelete="CASCADE"
        ),
        sa.PrimaryKeyConstraint("id", name=op.f("pk_model_sets")),
        sa.UniqueConstraint("job_id", name=op.f("uq_model_sets_job_id")),
    )
    with op.batch_alter_table("model_sets", schema=None) as batch_op:
        batch_op.create_index(batch_op.f("ix_model_sets_tenant_id_name"), ["tenant_id", "name"], unique=False)

    op.create_table(
        "model_set_members",
        sa.Column("model_set_id", sa.Uuid(), nullable=False),
        sa.Column("action", sa.String(length=50), nullable=False),
        sa.Column("model_id", sa.Uuid(), nullable=False),
        sa.ForeignKeyConstraint(
            ["model_id"],
            ["motion_models.id"],
            name=op.f("fk_model_set_members_model_id_motion_models"),
            ondelete="CASCADE",
        ),
        sa.ForeignKeyConstraint(
            ["model_set_id"],
            ["model_sets.id"],
            name=op.f("fk_model_set_members_model_set_id_model_sets"),
            ondelete="CASCADE",
        ),
        sa.PrimaryKeyConstraint("model_set_id", "action", name=op.f("pk_model_set_members")),
    )
    with op.batch_alter_table("model_set_members", schema=None) as batch_op:
        batch_op.create_index(batch_op.f("ix_model_set_members_model_id"), ["model_id"], unique=False)


def downgrade() -> None:
    with op.batch_alter_table("model_set_members", schema=None) as batch_op:
        batch_op.drop_index(batch_op.f("ix_model_set_members_model_id"))

    op.drop_table("model_set_members")
    with op.batch_alter_table("model_sets", schema=None) as batch_op:
        batch_op.drop_index(batch_op.f("ix_model_sets_tenant_id_name"))

    op.drop_table("model_sets")
