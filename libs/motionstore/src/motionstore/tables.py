"""Every resource's tables on one ``Base.metadata``: what Alembic and ``create_all`` see."""

from __future__ import annotations

from motionstore.base import Base
from motionstore.blobs.tables import Blob, BlobContent
from motionstore.idempotency.tables import IdempotencyKey
from motionstore.jobs.tables import JOB_STATES, Job
from motionstore.model_sets.tables import ModelSetMember, ModelSetRow
from motionstore.motion_models.tables import MotionModelRow
from motionstore.motions.tables import Motion, MotionKeyframes, MotionLabel
from motionstore.rigs.tables import Rig
from motionstore.tenants.tables import ApiKey, Tenant
from motionstore.trajectories.tables import TrajectorySet
from motionstore.videos.tables import Video

metadata = Base.metadata

__all__ = [
    "JOB_STATES",
    "ApiKey",
    "Blob",
    "BlobContent",
    "IdempotencyKey",
    "Job",
    "ModelSetMember",
    "ModelSetRow",
    "Motion",
    "MotionKeyframes",
    "MotionLabel",
    "MotionModelRow",
    "Rig",
    "Tenant",
    "TrajectorySet",
    "Video",
    "metadata",
]
