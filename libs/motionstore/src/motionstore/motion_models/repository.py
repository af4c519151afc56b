"""Tenant-scoped access to trained motion models."""

from __future__ import annotations

import uuid

from sqlalchemy import Connection, bindparam, func, select
from sqlalchemy.orm import Session, undefer

from motionstore.base import Page
from motionstore.errors import NotFound
from motionstore.motion_models.tables import MotionModelRow

_models = MotionModelRow.__table__.c
# Built once, of the table's columns: a synthesis asks this before every use of a cached model.
_EXISTS_QUERY = select(_models.id).where(
    _models.id == bindparam("model_id"), _models.tenant_id == bindparam("tenant_id")
)


def model_exists(connection: Connection, *, tenant_id: uuid.UUID, model_id: uuid.UUID) -> bool:
    """Whether the tenant has this model: one statement (``connection`` may be autocommit)."""
    return (
        connection.execute(_EXISTS_QUERY, {"model_id": model_id, "tenant_id": tenant_id}).first() is not None
    )


class MotionModelRepository:
    """Models of one tenant; another tenant's model is NotFound."""

    def __init__(self, session: Session, tenant_id: uuid.UUID) -> None:
        self.session = session
        self.tenant_id = tenant_id

    def get(self, model_id: uuid.UUID, *, with_data: bool = False) -> MotionModelRow:
        query = select(MotionModelRow).where(
            MotionModelRow.id == model_id, MotionModelRow.tenant_id == self.tenant_id
        )
        if with_data:
            query = query.options(undefer(MotionModelRow.data))
        row = self.session.scalar(query)
        if row is None:
            raise NotFound(f"no model {model_id}")
        return row

    def exists(self, model_id: uuid.UUID) -> bool:
        return model_exists(self.session.connection(), tenant_id=self.tenant_id, model_id=model_id)

    def add(self, row: MotionModelRow) -> MotionModelRow:
        row.tenant_id = self.tenant_id
        self.session.add(row)
        self.session.flush()
        return row

    def list(self, *, offset: int, limit: int, action: str | None = None) -> Page[MotionModelRow]:
        query = select(MotionModelRow).where(MotionModelRow.tenant_id == self.tenant_id)
        if action is not None:
            query = query.where(MotionModelRow.action == action)
        total = self.session.scalar(select(func.count()).select_from(query.subquery())) or 0
        items = self.session.scalars(
            query.order_by(MotionModelRow.created_at.desc(), MotionModelRow.id).offset(offset).limit(limit)
        ).all()
        return Page(items=list(items), total=total)
