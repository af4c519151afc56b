"""Tables of motion clips: the motion, its labels, and the keyframes users label on it."""

from __future__ import annotations

import datetime as dt
import uuid
from typing import Any

from sqlalchemy import Float, ForeignKey, Index, Integer, String, UniqueConstraint, Uuid
from sqlalchemy.orm import Mapped, mapped_column, relationship

from motionstore.base import Base, JSONType, UTCDateTime, utcnow

# The tables the foreign keys name, so this module works on its own.
from motionstore.blobs import tables as _blobs  # noqa: F401
from motionstore.jobs import tables as _jobs  # noqa: F401


class Motion(Base):
    """An uploaded or imported clip: its summary, its skeleton fingerprint and its BVH blob.

    Clips imported by a job have ``source_job_id`` and ``source_name`` set; the pair is unique,
    which is what makes a re-delivered import job skip the clips it already stored.
    """

    __tablename__ = "motions"
    __table_args__ = (
        UniqueConstraint("source_job_id", "source_name"),
        Index(None, "tenant_id", "created_at"),
    )

    id: Mapped[uuid.UUID] = mapped_column(Uuid, primary_key=True, default=uuid.uuid4)
    tenant_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("tenants.id", ondelete="CASCADE"))
    name: Mapped[str] = mapped_column(String(255))
    source_format: Mapped[str] = mapped_column(String(20))
    blob_key: Mapped[str] = mapped_column(ForeignKey("blobs.key"))
    skeleton: Mapped[str] = mapped_column(String(40), index=True)
    n_joints: Mapped[int] = mapped_column(Integer)
    n_frames: Mapped[int] = mapped_column(Integer)
    fps: Mapped[float] = mapped_column(Float)
    summary: Mapped[dict[str, Any]] = mapped_column(JSONType)
    source_job_id: Mapped[uuid.UUID | None] = mapped_column(
        ForeignKey("jobs.id", ondelete="SET NULL"), nullable=True
    )
    source_name: Mapped[str | None] = mapped_column(String(255), nullable=True)
    created_at: Mapped[dt.datetime] = mapped_column(UTCDateTime, default=utcnow)
    updated_at: Mapped[dt.datetime] = mapped_column(UTCDateTime, default=utcnow, onupdate=utcnow)

    label_rows: Mapped[list[MotionLabel]] = relationship(
        cascade="all, delete-orphan", lazy="selectin", order_by="MotionLabel.label"
    )

    @property
    def labels(self) -> list[str]:
        return [row.label for row in self.label_rows]


class MotionLabel(Base):
    """One label of a motion (an action name, a style); a table so that filtering is indexed."""

    __tablename__ = "motion_labels"

    motion_id: Mapped[uuid.UUID] = mapped_column(
        ForeignKey("motions.id", ondelete="CASCADE"), primary_key=True
    )
    label: Mapped[str] = mapped_column(String(100), primary_key=True, index=True)


class MotionKeyframes(Base):
    """Keyframes a user labelled on one motion (exemplars for semi-automatic labelling)."""

    __tablename__ = "motion_keyframes"

    motion_id: Mapped[uuid.UUID] = mapped_column(
        ForeignKey("motions.id", ondelete="CASCADE"), primary_key=True
    )
    tenant_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("tenants.id", ondelete="CASCADE"), index=True)
    keyframes: Mapped[list[dict[str, Any]]] = mapped_column(JSONType)
    updated_at: Mapped[dt.datetime] = mapped_column(UTCDateTime, default=utcnow, onupdate=utcnow)
