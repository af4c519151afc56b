"""Tenant-scoped access to trained models and labelled keyframes."""

from __future__ import annotations

import uuid
from typing import Any

from sqlalchemy import func, select
from sqlalchemy.orm import Session, undefer

from motionstore.errors import NotFound
from motionstore.model_tables import MotionKeyframes, MotionModelRow
from motionstore.repositories import Page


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

    def list(self, *, offset: int, limit: int, action: str | None = None) -> Page:
        query = select(MotionModelRow).where(MotionModelRow.tenant_id == self.tenant_id)
        if action is not None:
            query = query.where(MotionModelRow.action == action)
        total = self.session.scalar(select(func.count()).select_from(query.subquery())) or 0
        items = self.session.scalars(
            query.order_by(MotionModelRow.created_at.desc(), MotionModelRow.id).offset(offset).limit(limit)
        ).all()
        return Page(items=list(items), total=total)


class KeyframeRepository:
    """Labelled keyframes per motion, for one tenant."""

    def __init__(self, session: Session, tenant_id: uuid.UUID) -> None:
        self.session = session
        self.tenant_id = tenant_id

    def get(self, motion_id: uuid.UUID) -> list[dict[str, Any]] | None:
        row = self.session.get(MotionKeyframes, motion_id)
        return None if row is None or row.tenant_id != self.tenant_id else list(row.keyframes)

    def put(self, motion_id: uuid.UUID, keyframes: list[dict[str, Any]]) -> MotionKeyframes:
        row = self.session.get(MotionKeyframes, motion_id)
        if row is None:
            row = MotionKeyframes(motion_id=motion_id, tenant_id=self.tenant_id, keyframes=keyframes)
            self.session.add(row)
        else:
            row.keyframes = keyframes
        self.session.flush()
        return row
