"""Tenant-scoped access to trained motion models."""

from __future__ import annotations

import uuid

from sqlalchemy import func, select
from sqlalchemy.orm import Session, undefer

from motionstore.base import Page
from motionstore.errors import NotFound
from motionstore.motion_models.tables import MotionModelRow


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
        return (
            self.session.scalar(
                select(func.count())
                .select_from(MotionModelRow)
                .where(MotionModelRow.id == model_id, MotionModelRow.tenant_id == self.tenant_id)
            )
            or 0
        ) > 0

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
