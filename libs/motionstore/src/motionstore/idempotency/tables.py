"""The ``idempotency_keys`` table: one row per (tenant, Idempotency-Key) of a creating request."""

from __future__ import annotations

import datetime as dt
import uuid
from typing import Any

from sqlalchemy import ForeignKey, Integer, String, Text
from sqlalchemy.orm import Mapped, mapped_column

from motionstore.base import Base, JSONType, UTCDateTime, utcnow
from motionstore.tenants import tables as _tenants  # noqa: F401  (the table the foreign keys name)


class IdempotencyKey(Base):
    """A creating request seen under a key: which operation, and once done, its response.

    ``status`` is None while the first request is still running, so a concurrent retry can be
    told to wait instead of doing the work twice. ``fingerprint`` is the SHA-256 of what the
    first request asked for (None for keys stored before it was kept), so the same key sent with
    another request is refused instead of answered with the first one's response.
    """

    __tablename__ = "idempotency_keys"

    tenant_id: Mapped[uuid.UUID] = mapped_column(
        ForeignKey("tenants.id", ondelete="CASCADE"), primary_key=True
    )
    key: Mapped[str] = mapped_column(String(200), primary_key=True)
    operation: Mapped[str] = mapped_column(String(200))
    fingerprint: Mapped[str | None] = mapped_column(String(64), nullable=True)
    status: Mapped[int | None] = mapped_column(Integer, nullable=True)
    body: Mapped[dict[str, Any] | None] = mapped_column(JSONType, nullable=True)
    location: Mapped[str | None] = mapped_column(Text, nullable=True)
    created_at: Mapped[dt.datetime] = mapped_column(UTCDateTime, default=utcnow)
