"""Tenant-scoped access to model sets."""

from __future__ import annotations

import uuid

from sqlalchemy import Select, func, select
from sqlalchemy.orm import Session

from motionstore.base import Page
from motionstore.errors import NotFound
from motionstore.model_sets.tables import ModelSetMember, ModelSetRow


class ModelSetRepository:
    """Model sets of one tenant; another tenant's set is NotFound."""

    def __init__(self, session: Session, tenant_id: uuid.UUID) -> None:
        self.session = session
        self.tenant_id = tenant_id

    def _query(self) -> Select[ModelSetRow]:
        return select(ModelSetRow).where(ModelSetRow.tenant_id == self.tenant_id)

    def get(self, set_id: uuid.UUID) -> ModelSetRow:
        row = self.session.scalar(self._query().where(ModelSetRow.id == set_id))
        if row is None:
            raise NotFound(f"no model set {set_id}")
        return row

    def find(self, key: str) -> ModelSetRow:
        """By id, or else by name (the newest set of that name: retraining under one name
        replaces what the name means without breaking references by id)."""
        try:
            return self.get(uuid.UUID(key))
        except ValueError:
            pass
        row = self.session.scalar(
            self._query()
            .where(ModelSetRow.name == key)
            .order_by(ModelSetRow.created_at.desc(), ModelSetRow.id)
            .limit(1)
        )
        if row is None:
            raise NotFound(f"no model set with the id or name {key!r}")
        return row

    def exists(self, set_id: uuid.UUID) -> bool:
        count = self.session.scalar(
            select(func.count()).select_from(self._query().where(ModelSetRow.id == set_id).subquery())
        )
        return (count or 0) > 0

    def add(
        self, *, set_id: uuid.UUID, job_id: uuid.UUID | None, name: str, models: dict[str, uuid.UUID]
    ) -> ModelSetRow:
        row = ModelSetRow(
            id=set_id,
            tenant_id=self.tenant_id,
            job_id=job_id,
            name=name,
            members=[ModelSetMember(action=a, model_id=m) for a, m in sorted(models.items())],
        )
        self.session.add(row)
        self.session.flush()
        return row

    def list(self, *, offset: int, limit: int) -> Page[ModelSetRow]:
        query = self._query()
        total = self.session.scalar(select(func.count()).select_from(query.subquery())) or 0
        items = self.session.scalars(
            query.order_by(ModelSetRow.created_at.desc(), ModelSetRow.id).offset(offset).limit(limit)
        ).all()
        return Page(items=list(items), total=total)
