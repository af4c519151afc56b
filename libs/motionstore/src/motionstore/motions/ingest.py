"""Storing one validated clip: its BVH bytes in the blob store, its rows in the database.

Callers parse and summarise the clip with motionmodel first (motionstore never imports it) and
pass plain values in :class:`ParsedClip`. The write is all-or-nothing: if the rows cannot be
committed, the blob is deleted again.
"""

from __future__ import annotations

import io
import json
import uuid
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from sqlalchemy.orm import Session

from motionstore.blobs import BlobStore
from motionstore.blobs.repository import BlobRepository
from motionstore.blobs.tables import Blob
from motionstore.motions.repository import MotionRepository, skeleton_fingerprint
from motionstore.motions.tables import Motion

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
) -> Motion:
    """Write the clip's blob and rows and commit; on any failure delete the blob and re-raise."""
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


def delete_motion(session: Session, blobs: BlobStore, motion: Motion) -> None:
    """Delete a motion's rows, then its blob (a crash in between leaves an orphan blob, never a
    row pointing at nothing)."""
    key = motion.blob_key
    session.delete(motion)
    session.flush()
    blob = session.get(Blob, key)
    if blob is not None:
        session.delete(blob)
    session.commit()
    blobs.delete(key)
