"""Crowd videos and pedestrian paths: the ``videos`` and ``trajectory_sets`` tables, their repositories,
and the tracking task's contract.

A video row is stored with its upload; its tracks (one JSON blob in the ``motionmodel.tracks/1``
format) are attached by the tracking job when it succeeds. A trajectory set is paths uploaded
directly (ETH/UCY, ``frame id x y``, MOTChallenge), kept in the same JSON format.
"""

from __future__ import annotations

import datetime as dt
import uuid
from typing import Any

from pydantic import BaseModel, Field
from sqlalchemy import Float, ForeignKey, Index, Integer, String, Uuid, func, select
from sqlalchemy.orm import Mapped, Session, mapped_column

from motionstore.db import Base, JSONType, UTCDateTime, utcnow
from motionstore.errors import NotFound
from motionstore.repositories import Page
from motionstore.tasks import TaskSpec, register


class Video(Base):
    """An uploaded fixed-camera video, its probed properties, and (once tracked) its tracks blob."""

    __tablename__ = "videos"
    __table_args__ = (Index(None, "tenant_id", "created_at"),)

    id: Mapped[uuid.UUID] = mapped_column(Uuid, primary_key=True, default=uuid.uuid4)
    tenant_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("tenants.id", ondelete="CASCADE"))
    name: Mapped[str] = mapped_column(String(255))
    blob_key: Mapped[str] = mapped_column(ForeignKey("blobs.key"))
    size: Mapped[int] = mapped_column(Integer)
    width: Mapped[int] = mapped_column(Integer)
    height: Mapped[int] = mapped_column(Integer)
    fps: Mapped[float] = mapped_column(Float)
    fps_in_file: Mapped[float] = mapped_column(Float)
    n_frames: Mapped[int] = mapped_column(Integer)
    codec: Mapped[str] = mapped_column(String(20))
    job_id: Mapped[uuid.UUID | None] = mapped_column(
        ForeignKey("jobs.id", ondelete="SET NULL"), nullable=True
    )
    tracks_blob_key: Mapped[str | None] = mapped_column(ForeignKey("blobs.key"), nullable=True)
    n_tracks: Mapped[int | None] = mapped_column(Integer, nullable=True)
    summary: Mapped[dict[str, Any]] = mapped_column(JSONType, default=dict)
    created_at: Mapped[dt.datetime] = mapped_column(UTCDateTime, default=utcnow)


class TrajectorySet(Base):
    """Pedestrian paths uploaded directly, stored as one tracks JSON blob."""

    __tablename__ = "trajectory_sets"
    __table_args__ = (Index(None, "tenant_id", "created_at"),)

    id: Mapped[uuid.UUID] = mapped_column(Uuid, primary_key=True, default=uuid.uuid4)
    tenant_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("tenants.id", ondelete="CASCADE"))
    name: Mapped[str] = mapped_column(String(255))
    source_format: Mapped[str] = mapped_column(String(30))
    blob_key: Mapped[str] = mapped_column(ForeignKey("blobs.key"))
    n_tracks: Mapped[int] = mapped_column(Integer)
    n_points: Mapped[int] = mapped_column(Integer)
    first_frame: Mapped[int] = mapped_column(Integer)
    last_frame: Mapped[int] = mapped_column(Integer)
    units: Mapped[str] = mapped_column(String(20))
    created_at: Mapped[dt.datetime] = mapped_column(UTCDateTime, default=utcnow)


class VideoRepository:
    """Videos of one tenant."""

    def __init__(self, session: Session, tenant_id: uuid.UUID) -> None:
        self.session = session
        self.tenant_id = tenant_id

    def get(self, video_id: uuid.UUID) -> Video:
        video = self.session.get(Video, video_id, populate_existing=True)
        if video is None or video.tenant_id != self.tenant_id:
            raise NotFound(f"no video {video_id}")
        return video

    def list(self, *, offset: int, limit: int) -> Page:
        query = select(Video).where(Video.tenant_id == self.tenant_id)
        total = self.session.scalar(select(func.count()).select_from(query.subquery())) or 0
        items = self.session.scalars(
            query.order_by(Video.created_at, Video.id).offset(offset).limit(limit)
        ).all()
        return Page(items=list(items), total=total)


class TrajectorySetRepository:
    """Trajectory sets of one tenant."""

    def __init__(self, session: Session, tenant_id: uuid.UUID) -> None:
        self.session = session
        self.tenant_id = tenant_id

    def get(self, set_id: uuid.UUID) -> TrajectorySet:
        row = self.session.get(TrajectorySet, set_id)
        if row is None or row.tenant_id != self.tenant_id:
            raise NotFound(f"no trajectory set {set_id}")
        return row


class TrackVideoParams(BaseModel):
    """Params of a tracking job: which video, and how to track it."""

    video_id: uuid.UUID
    detector: str = Field(default="combined", description="bgsub, knn, hog or combined")
    fps: float | None = Field(default=None, description="frame rate to use instead of the file's")
    stride: int = Field(default=1, ge=1)
    homography: list[list[float]] | None = Field(
        default=None, description="3x3 image-to-ground matrix taking [x, y, 1] pixels of the video"
    )
    calibration_blob_key: str | None = Field(default=None, description="a Tsai calibration XML blob")
    image_scale: float = Field(default=1.0, gt=0, description="video size relative to the calibrated image")
    max_frames: int = Field(gt=0, description="stop after this many frames (the duration limit)")


TRACK_VIDEO = register(
    TaskSpec(name="motionmodel.videos.track", kind="videos.track", params=TrackVideoParams)
)
