"""Tables of blob metadata, and of blob bytes for the database-backed store."""

from __future__ import annotations

import datetime as dt
import uuid

from sqlalchemy import ForeignKey, Integer, LargeBinary, String
from sqlalchemy.orm import Mapped, mapped_column

from motionstore.base import Base, UTCDateTime, utcnow
from motionstore.tenants import tables as _tenants  # noqa: F401  (the table the foreign keys name)


class Blob(Base):
    """Metadata of one stored blob; the bytes live in whichever :class:`BlobStore` is configured."""

    __tablename__ = "blobs"

    key: Mapped[str] = mapped_column(String(255), primary_key=True)
    tenant_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("tenants.id", ondelete="CASCADE"), index=True)
    size: Mapped[int] = mapped_column(Integer)
    sha256: Mapped[str] = mapped_column(String(64))
    content_type: Mapped[str] = mapped_column(String(100))
    created_at: Mapped[dt.datetime] = mapped_column(UTCDateTime, default=utcnow)


class BlobContent(Base):
    """The bytes of blobs kept by :class:`motionstore.blobs.DatabaseBlobStore`."""

    __tablename__ = "blob_contents"

    key: Mapped[str] = mapped_column(String(255), primary_key=True)
    data: Mapped[bytes] = mapped_column(LargeBinary)
