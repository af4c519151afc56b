"""Storing one validated clip: its BVH bytes in the blob store, its rows in the database.

Callers parse and summarise the clip with motionmodel first (motionstore never imports it) and
pass plain values in :class:`ParsedClip`. The write is all-or-nothing: if the rows cannot be
committed, the blob is deleted again.
"""

from __future__ import annotations

import datetime as dt
import hashlib
import io
import json
import uuid
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from sqlalchemy import select
from sqlalchemy.orm import Session

from motionstore.blobs import BlobStore
from motionstore.blobs.repository import BlobRepository, delete_with_blob
from motionstore.blobs.tables import Blob
from motionstore.jobs.tables import Job
from motionstore.motions.repository import MotionRepository, skeleton_fingerprint
from motionstore.motions.tables import Motion
from motionstore.motions.tasks import IMPORT_MOTIONS, ImportMotionsParams

BVH_CONTENT_TYPE = "application/x-bvh"


@dataclass(frozen=True)
class ParsedClip:
    """What the store needs to know about a parsed clip."""

    name: str
    bvh: bytes
    source_format: str
    joint_names: Sequence[str]
    joint_parents: Sequence[int]
    n_frames: int
    fps: float
    summary: dict[str, Any]

    @classmethod
    def of(cls, motion: Any, *, bvh: bytes, source_format: str, summary: dict[str, Any]) -> ParsedClip:
        """From a parsed ``motionmodel.Motion`` (read by attribute: name, n_frames, fps,
        skeleton.names, skeleton.parents; this package does not import motionmodel)."""
        return cls(
            name=motion.name,
            bvh=bvh,
            source_format=source_format,
            joint_names=tuple(motion.skeleton.names),
            joint_parents=[int(p) for p in motion.skeleton.parents],
            n_frames=int(motion.n_frames),
            fps=float(motion.fps),
            summary=summary,
        )


def json_safe(value: Any) -> Any:
    """``value`` with numpy scalars and arrays turned into plain JSON types (for JSON columns)."""

    def default(obj: Any) -> Any:
        if hasattr(obj, "tolist"):
            return obj.tolist()
        if hasattr(obj, "item"):
            return obj.item()
        raise TypeError(f"cannot store {type(obj).__name__} in a JSON column")

    return json.loads(json.dumps(value, default=default, allow_nan=False))


def content_hash(data: bytes) -> str:
    """The SHA-256 the ``blobs`` table keeps for a clip's stored bytes (hex)."""
    return hashlib.sha256(data).hexdigest()


def find_duplicate(session: Session, tenant_id: uuid.UUID, clip: ParsedClip) -> Motion | None:
    """The tenant's motion already holding exactly these BVH bytes, or None."""
    return MotionRepository(session, tenant_id).with_content(content_hash(clip.bvh))


def motion_blob_key(tenant_id: uuid.UUID, motion_id: uuid.UUID) -> str:
    return f"motions/{tenant_id}/{motion_id}.bvh"


def store_clip(
    session: Session,
    blobs: BlobStore,
    *,
    tenant_id: uuid.UUID,
    clip: ParsedClip,
    labels: Sequence[str] = (),
    motion_id: uuid.UUID | None = None,
    source_job_id: uuid.UUID | None = None,
    source_name: str | None = None,
    quota_bytes: int | None = None,
) -> Motion:
    """Write the clip's blob and rows and commit; on any failure delete the blob and re-raise.
    :class:`LimitExceeded` first if the clip would take the tenant past ``quota_bytes``."""
    BlobRepository(session).check_quota(tenant_id, len(clip.bvh), quota_bytes)
    motion_id = motion_id or uuid.uuid4()
    key = motion_blob_key(tenant_id, motion_id)
    # A deterministic id (batch imports) may already have its blob from a concurrent delivery;
    # the bytes are the same, but on failure only a blob we created may be removed.
    existed = blobs.exists(key)
    blobs.put(key, io.BytesIO(clip.bvh))
    try:
        BlobRepository(session).record(
            key=key, tenant_id=tenant_id, stream=io.BytesIO(clip.bvh), content_type=BVH_CONTENT_TYPE
        )
        motion = MotionRepository(session, tenant_id).add(
            Motion(
                id=motion_id,
                name=clip.name,
                source_format=clip.source_format,
                blob_key=key,
                skeleton=skeleton_fingerprint(clip.joint_names, clip.joint_parents),
                n_joints=len(clip.joint_names),
                n_frames=clip.n_frames,
                fps=clip.fps,
                summary=json_safe(clip.summary),
                source_job_id=source_job_id,
                source_name=source_name,
            ),
            labels,
        )
        session.commit()
    except BaseException:
        session.rollback()
        if not existed:
            blobs.delete(key)
        raise
    return motion


def store_clips(
    session: Session,
    blobs: BlobStore,
    *,
    tenant_id: uuid.UUID,
    clips: Sequence[tuple[uuid.UUID, ParsedClip, str]],
    source_job_id: uuid.UUID | None = None,
    quota_bytes: int | None = None,
) -> list[Motion]:
    """Several clips that belong together (a command's characters), as (motion id, clip,
    source name): the quota is checked for all of them first, so one past it stores none; an
    id already stored (a re-run) is returned as it is."""
    BlobRepository(session).check_quota(tenant_id, sum(len(c.bvh) for _, c, _ in clips), quota_bytes)
    repo = MotionRepository(session, tenant_id)
    out = []
    for motion_id, clip, source_name in clips:
        if repo.exists(motion_id):
            out.append(repo.get(motion_id))
            continue
        out.append(
            store_clip(
                session,
                blobs,
                tenant_id=tenant_id,
                clip=clip,
                motion_id=motion_id,
                source_job_id=source_job_id,
                source_name=source_name,
            )
        )
    return out


def delete_motion(session: Session, blobs: BlobStore, motion: Motion) -> None:
    """Delete a motion's rows, then its blob (a crash in between leaves an orphan blob, never a
    row pointing at nothing)."""
    delete_with_blob(session, blobs, motion, motion.blob_key)


def discard_batch_upload(session: Session, blobs: BlobStore, job: Job) -> bool:
    """Delete a finished batch-import job's zip (blob and row); False if it was already gone."""
    key = ImportMotionsParams.model_validate(job.params).archive_blob_key
    row = session.get(Blob, key)
    if row is not None:
        session.delete(row)
        session.commit()
    existed = blobs.exists(key)
    blobs.delete(key)
    return row is not None or existed


def sweep_batch_uploads(session: Session, blobs: BlobStore, *, finished_before: dt.datetime) -> int:
    """Delete the zips of batch imports that ended before ``finished_before`` (also those
    cancelled before a worker saw them); returns how many were deleted."""
    done = session.scalars(
        select(Job).where(
            Job.kind == IMPORT_MOTIONS.kind,
            Job.state.in_(("succeeded", "failed", "cancelled")),
            Job.finished_at < finished_before,
            Job.params["archive_blob_key"].as_string().in_(select(Blob.key)),
        )
    ).all()
    return sum(discard_batch_upload(session, blobs, job) for job in done)
