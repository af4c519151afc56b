"""The ``rigs`` table: a skeleton a tenant uploaded (BVH or GLB) to receive motion on, and what
was found in it (joints, naming family, leg length, the role of each joint)."""

from __future__ import annotations

import datetime as dt
import uuid
from typing import Any

from sqlalchemy import Float, ForeignKey, Index, Integer, String, Uuid
from sqlalchemy.orm import Mapped, mapped_column

from motionstore.base import Base, JSONType, UTCDateTime, utcnow
from motionstore.blobs import tables as _blobs  # noqa: F401  (the table the foreign keys name)


class Rig(Base):
    """An uploaded rig. The file itself is the blob; the rest is read from it at upload.

    ``joints`` is ``[{"name", "parent"}]`` in file order (parent -1 for the root); ``joint_map``
    the explicit map as given (target joint -> source joint or role); ``roles`` the map every
    retargeting uses (role -> joint name), the names' and the explicit map's together.
    """

    __tablename__ = "rigs"
    __table_args__ = (Index(None, "tenant_id", "created_at"),)

    id: Mapped[uuid.UUID] = mapped_column(Uuid, primary_key=True, default=uuid.uuid4)
    tenant_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("tenants.id", ondelete="CASCADE"))
    name: Mapped[str] = mapped_column(String(255))
    source_format: Mapped[str] = mapped_column(String(10))
    blob_key: Mapped[str] = mapped_column(ForeignKey("blobs.key"))
    n_joints: Mapped[int] = mapped_column(Integer)
    family: Mapped[str | None] = mapped_column(String(40), nullable=True)
    leg_length_m: Mapped[float] = mapped_column(Float)
    joints: Mapped[list[dict[str, Any]]] = mapped_column(JSONType)
    joint_map: Mapped[dict[str, str]] = mapped_column(JSONType)
    roles: Mapped[dict[str, str]] = mapped_column(JSONType)
    created_at: Mapped[dt.datetime] = mapped_column(UTCDateTime, default=utcnow)
