"""The ``videos`` table: an uploaded fixed-camera video, its probed properties and, once a tracking
job succeeds, its tracks (one JSON blob in the ``motionmodel.tracks/1`` format)."""

from __future__ import annotations

import datetime as dt
import uuid
from typing import Any

from sqlalchemy import Float, ForeignKey, Index, Integer, String, Uuid
from sqlalchemy.orm import Mapped, mapped_column

from motionstore.base import Base, JSONType, UTCDateTime, utcnow
from motionstore.blobs import tables as _blobs  # noqa: F401  (the tables the foreign keys name)
from motionstore.jobs import tables as _jobs  # noqa: F401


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
