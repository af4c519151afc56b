"""The ``model_sets`` and ``model_set_members`` tables: a named set and its model per action."""

from __future__ import annotations

import datetime as dt
import uuid

from sqlalchemy import ForeignKey, Index, String, Uuid
from sqlalchemy.orm import Mapped, mapped_column, relationship

from motionstore.base import Base, UTCDateTime, utcnow
from motionstore.jobs import tables as _jobs  # noqa: F401  (the table the foreign keys name)
from motionstore.motion_models import tables as _models  # noqa: F401  (likewise)


class ModelSetRow(Base):
    """A named set of motion models, one per action. ``job_id`` is unique, so a re-delivered
    training job finds the set it already stored."""

    __tablename__ = "model_sets"
    __table_args__ = (Index(None, "tenant_id", "name"),)

    id: Mapped[uuid.UUID] = mapped_column(Uuid, primary_key=True, default=uuid.uuid4)
    tenant_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("tenants.id", ondelete="CASCADE"))
    job_id: Mapped[uuid.UUID | None] = mapped_column(
        ForeignKey("jobs.id", ondelete="SET NULL"), nullable=True, unique=True
    )
    name: Mapped[str] = mapped_column(String(255), default="")
    created_at: Mapped[dt.datetime] = mapped_column(UTCDateTime, default=utcnow)
    members: Mapped[list[ModelSetMember]] = relationship(
        cascade="all, delete-orphan", lazy="selectin", order_by="ModelSetMember.action"
    )

    @property
    def model_ids(self) -> dict[str, uuid.UUID]:
        """Action name -> model id."""
        return {m.action: m.model_id for m in self.members}


class ModelSetMember(Base):
    """The model that plays one action of a set."""

    __tablename__ = "model_set_members"

    model_set_id: Mapped[uuid.UUID] = mapped_column(
        ForeignKey("model_sets.id", ondelete="CASCADE"), primary_key=True
    )
    action: Mapped[str] = mapped_column(String(50), primary_key=True)
    model_id: Mapped[uuid.UUID] = mapped_column(
        ForeignKey("motion_models.id", ondelete="CASCADE"), index=True
    )
