"""Tenant-scoped access to motions and their labelled keyframes; a foreign row is NotFound."""

from __future__ import annotations

import datetime as dt
import hashlib
import uuid
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from sqlalchemy import Connection, bindparam, func, select
from sqlalchemy.orm import Session

from motionstore.base import Page
from motionstore.blobs.tables import Blob
from motionstore.errors import NotFound
from motionstore.motions.tables import Motion, MotionKeyframes, MotionLabel


def skeleton_fingerprint(names: Sequence[str], parents: Sequence[int]) -> str:
    """A short stable id for a skeleton's topology (joint names and parents, not bone lengths)."""
    text = ";".join(f"{n}<{p}" for n, p in zip(names, parents, strict=True))
    return "sk_" + hashlib.sha1(text.encode()).hexdigest()[:16]


@dataclass(frozen=True)
class MotionRecord:
    """A motion's columns and labels as read, for answering a request (no session attached)."""

    id: uuid.UUID
    name: str
    labels: list[str]
    skeleton: str
    source_format: str
    blob_key: str
    n_joints: int
    n_frames: int
    fps: float
    summary: dict[str, Any]
    created_at: dt.datetime
    updated_at: dt.datetime


_motions, _labels = Motion.__table__.c, MotionLabel.__table__.c
_RECORD_COLUMNS = (
    _motions.id,
    _motions.name,
    _motions.skeleton,
    _motions.source_format,
    _motions.blob_key,
    _motions.n_joints,
    _motions.n_frames,
    _motions.fps,
    _motions.summary,
    _motions.created_at,
    _motions.updated_at,
)
_RECORD_KEYS = tuple(c.key for c in _RECORD_COLUMNS)
# Built once, of the tables' columns (Core, not the ORM's attributes): composing the statement
# cost as much as running it, and an ORM-enabled select pays the ORM's compile and row setup.
_RECORD_QUERY = (
    select(*_RECORD_COLUMNS, _labels.label)
    .outerjoin(MotionLabel.__table__, _labels.motion_id == _motions.id)
    .where(_motions.id == bindparam("motion_id"), _motions.tenant_id == bindparam("tenant_id"))
    .order_by(_labels.label)
)


def read_record(connection: Connection, *, tenant_id: uuid.UUID, motion_id: uuid.UUID) -> MotionRecord:
    """The tenant's motion with its labels in one query and no ORM objects (NotFound for another
    tenant's): a warm GET's whole read. ``connection`` may be autocommit, the query is one
    statement (the ORM load plus its selectin of labels cost 3x this one join)."""
    rows = connection.execute(_RECORD_QUERY, {"motion_id": motion_id, "tenant_id": tenant_id}).all()
    if not rows:
        raise NotFound(f"no motion {motion_id}")
    first = rows[0]
    labels = [row[-1] for row in rows if row[-1] is not None]
    return MotionRecord(**dict(zip(_RECORD_KEYS, first, strict=False)), labels=labels)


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

    def record(self, motion_id: uuid.UUID) -> MotionRecord:
        """The motion with its labels, read by ``read_record`` in the session's transaction."""
        return read_record(self.session.connection(), tenant_id=self.tenant_id, motion_id=motion_id)

    def with_content(self, sha256: str) -> Motion | None:
        """The tenant's oldest motion whose stored BVH has this SHA-256 (a re-upload), or None."""
        return self.session.scalar(
            select(Motion)
            .join(Blob, Blob.key == Motion.blob_key)
            .where(
                Motion.tenant_id == self.tenant_id, Blob.tenant_id == self.tenant_id, Blob.sha256 == sha256
            )
            .order_by(Motion.created_at, Motion.id)
            .limit(1)
        )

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
    ) -> Page[Motion]:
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
