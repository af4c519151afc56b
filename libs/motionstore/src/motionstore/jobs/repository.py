"""Tenant-scoped reads of jobs (state changes go through :mod:`motionstore.jobs.lifecycle`)."""

from __future__ import annotations

import uuid

from sqlalchemy import func, select
from sqlalchemy.orm import Session

from motionstore.base import Page
from motionstore.errors import NotFound
from motionstore.jobs.tables import Job


class JobRepository:
    """Jobs of one tenant (reads only: state changes go through :mod:`motionstore.jobs`)."""

    def __init__(self, session: Session, tenant_id: uuid.UUID) -> None:
        self.session = session
        self.tenant_id = tenant_id

    def get(self, job_id: uuid.UUID) -> Job:
        job = self.session.get(Job, job_id, populate_existing=True)
        if job is None or job.tenant_id != self.tenant_id:
            raise NotFound(f"no job {job_id}")
        return job

    def list(
        self, *, offset: int, limit: int, state: str | None = None, kind: str | None = None
    ) -> Page[Job]:
        query = select(Job).where(Job.tenant_id == self.tenant_id)
        if state is not None:
            query = query.where(Job.state == state)
        if kind is not None:
            query = query.where(Job.kind == kind)
        total = self.session.scalar(select(func.count()).select_from(query.subquery())) or 0
        items = self.session.scalars(
            query.order_by(Job.created_at.desc(), Job.id).offset(offset).limit(limit)
        ).all()
        return Page(items=list(items), total=total)


def count_jobs_by_state(session: Session) -> dict[str, int]:
    """Jobs per state across all tenants (for the metrics endpoint)."""
    rows = session.execute(select(Job.state, func.count()).group_by(Job.state)).all()
    return dict(rows)
