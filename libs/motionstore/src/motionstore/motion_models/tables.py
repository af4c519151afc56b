"""The ``motion_models`` table: trained deformable models, their report and their arrays."""

from __future__ import annotations

import datetime as dt
import uuid
from typing import Any

from sqlalchemy import Float, ForeignKey, Index, Integer, LargeBinary, String, Uuid
from sqlalchemy.orm import Mapped, mapped_column

from motionstore.base import Base, JSONType, UTCDateTime, utcnow
from motionstore.jobs import tables as _jobs  # noqa: F401  (the table the foreign keys name)


class MotionModelRow(Base):
    """A trained deformable motion model: its report and its arrays (the versioned model file
    of ``motionmodel.model.storage``, a few hundred kilobytes). ``job_id`` is unique, so a
    re-delivered training job finds the model it already stored."""

    __tablename__ = "motion_models"
    __table_args__ = (Index(None, "tenant_id", "created_at"),)

    id: Mapped[uuid.UUID] = mapped_column(Uuid, primary_key=True, default=uuid.uuid4)
    tenant_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("tenants.id", ondelete="CASCADE"))
    job_id: Mapped[uuid.UUID | None] = mapped_column(
        ForeignKey("jobs.id", ondelete="SET NULL"), nullable=True, unique=True
    )
    name: Mapped[str] = mapped_column(String(255), default="")
    action: Mapped[str] = mapped_column(String(50), index=True)
    variance: Mapped[float] = mapped_column(Float)
    n_units: Mapped[int] = mapped_column(Integer)
    m: Mapped[int] = mapped_column(Integer)
    n: Mapped[int] = mapped_column(Integer)
    format_version: Mapped[int] = mapped_column(Integer)
    report: Mapped[dict[str, Any]] = mapped_column(JSONType)
    data: Mapped[bytes] = mapped_column(LargeBinary, deferred=True)
    created_at: Mapped[dt.datetime] = mapped_column(UTCDateTime, default=utcnow)
