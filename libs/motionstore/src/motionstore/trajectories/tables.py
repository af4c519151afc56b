"""The ``trajectory_sets`` table: pedestrian paths uploaded directly (ETH/UCY, ``frame id x y``,
MOTChallenge), stored as one tracks JSON blob."""

from __future__ import annotations

import datetime as dt
import uuid

from sqlalchemy import ForeignKey, Index, Integer, String, Uuid
from sqlalchemy.orm import Mapped, mapped_column

from motionstore.base import Base, UTCDateTime, utcnow
from motionstore.blobs import tables as _blobs  # noqa: F401  (the table the foreign keys name)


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
