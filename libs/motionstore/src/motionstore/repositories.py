"""Queries and writes per table, always scoped to a tenant; a missing or foreign row is NotFound."""

from __future__ import annotations

import hashlib
import uuid
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, BinaryIO

from sqlalchemy import func, select
from sqlalchemy.orm import Session

from motionstore import keys
from motionstore.errors import Conflict, NotFound
from motionstore.models import ApiKey, Blob, Job, Motion, MotionLabel, Tenant


def skeleton_fingerprint(names: Sequence[str], parents: Sequence[int]) -> str:
    """A short stable id for a skeleton's topology (joint names and parents, not bone lengths)."""
    text = ";".join(f"{n}<{p}" for n, p in zip(names, parents, strict=True))
    return "sk_" + hashlib.sha1(text.encode()).hexdigest()[:16]


@dataclass(frozen=True)
class Page:
    """One page of a listing: the items and the total count matching the filters."""

    items: list[Any]
    total: int


class TenantRepository:
    """Tenants and their API keys."""

    def __init__(self, session: Session) -> None:
        self.session = session

    def create(self, name: str) -> Tenant:
        if self.by_name(name) is not None:
            raise Conflict(f"tenant {name!r} already exists")
        tenant = Tenant(name=name)
        self.session.add(tenant)
        self.session.flush()
        return tenant

    def by_name(self, name: str) -> Tenant | None:
        return self.session.scalar(select(Tenant).where(Tenant.name == name))

    def add_key(self, tenant: Tenant, new_key: keys.NewKey, *, name: str = "") -> ApiKey:
        """Store a key's prefix and digest (never the key itself)."""
        if self.session.scalar(select(ApiKey).where(ApiKey.prefix == new_key.prefix)) is not None:
            raise Conflict("an API key with this prefix already exists")
        row = ApiKey(tenant_id=tenant.id, prefix=new_key.prefix, digest=new_key.digest, name=name)
        self.session.add(row)
        self.session.flush()
        return row

    def authenticate(self, plaintext: str) -> Tenant | None:
        """The tenant owning a live key equal to ``plaintext``, or None."""
        candidate = keys.key_from_plaintext(plaintext)
        row = self.session.scalar(
            select(ApiKey).where(ApiKey.prefix == candidate.prefix, ApiKey.revoked_at.is_(None))
        )
        if row is None or not keys.matches(plaintext, row.digest):
            return None
        return self.session.get(Tenant, row.tenant_id)


class BlobRepository:
    """Blob metadata rows (the bytes are in the blob store)."""

    def __init__(self, session: Session) -> None:
        self.session = session

    def record(self, *, key: str, tenant_id: uuid.UUID, stream: BinaryIO, content_type: str) -> Blob:
        """Record a blob's size and SHA-256, read from ``stream`` in chunks (then rewound)."""
        digest = hashlib.sha256()
        size = 0
        while chunk := stream.read(1 << 20):
            digest.update(chunk)
            size += len(chunk)
        stream.seek(0)
        blob = Blob(
            key=key, tenant_id=tenant_id, size=size, sha256=digest.hexdigest(), content_type=content_type
        )
        self.session.merge(blob)
        return blob


class MotionRepository:
    """Motions of one tenant."""

    def __init__(self, session: Session, tenant_id: uuid.UUID) -> None:
        self.session = session
        self.tenant_id = tenant_id

    def get(self, motion_id: uuid.UUID) -> Motion:
        motion = self.session.get(Motion, motion_id)
        if motion is None or motion.tenant_id != self.tenant_id:
            raise NotFound(f"no motion {motion_id}")
        return motion

    def exists(self, motion_id: uuid.UUID) -> bool:
        return self.session.scalar(select(Motion.id).where(Motion.id == motion_id)) is not None

    def add(self, motion: Motion, labels: Sequence[str] = ()) -> Motion:
        motion.tenant_id = self.tenant_id
        motion.label_rows = [MotionLabel(label=label) for label in sorted(set(labels))]
        self.session.add(motion)
        self.session.flush()
        return motion

    def set_labels(self, motion: Motion, labels: Sequence[str]) -> None:
        wanted = sorted(set(labels))
        motion.label_rows = [row for row in motion.label_rows if row.label in wanted]
        have = {row.label for row in motion.label_rows}
        motion.label_rows.extend(MotionLabel(label=label) for label in wanted if label not in have)
        self.session.flush()

    def list(
        self,
        *,
        offset: int,
        limit: int,
        label: str | None = None,
        skeleton: str | None = None,
        source_job_id: uuid.UUID | None = None,
    ) -> Page:
        query = select(Motion).where(Motion.tenant_id == self.tenant_id)
        if label is not None:
            query = query.where(
                Motion.id.in_(select(MotionLabel.motion_id).where(MotionLabel.label == label))
            )
        if skeleton is not None:
            query = query.where(Motion.skeleton == skeleton)
        if source_job_id is not None:
            query = query.where(Motion.source_job_id == source_job_id)
        total = self.session.scalar(select(func.count()).select_from(query.subquery())) or 0
        items = self.session.scalars(
            query.order_by(Motion.created_at, Motion.id).offset(offset).limit(limit)
        ).all()
        return Page(items=list(items), total=total)

    def delete(self, motion: Motion) -> None:
        self.session.delete(motion)
        self.session.flush()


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

    def list(self, *, offset: int, limit: int, state: str | None = None, kind: str | None = None) -> Page:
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
