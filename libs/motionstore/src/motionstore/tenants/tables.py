"""Tables of tenants and their API keys (stored as digests)."""

from __future__ import annotations

import datetime as dt
import secrets
import uuid

from sqlalchemy import ForeignKey, String, Uuid
from sqlalchemy.orm import Mapped, mapped_column, relationship

from motionstore.base import Base, UTCDateTime, utcnow


def new_webhook_secret() -> str:
    """64 hex characters (256 bits) from the OS's CSPRNG."""
    return secrets.token_hex(32)


class Tenant(Base):
    """An isolated customer: every motion and job belongs to exactly one tenant."""

    __tablename__ = "tenants"

    id: Mapped[uuid.UUID] = mapped_column(Uuid, primary_key=True, default=uuid.uuid4)
    name: Mapped[str] = mapped_column(String(100), unique=True)
    # HMAC-SHA256 key of the tenant's job callbacks: created with the tenant, rotatable.
    webhook_secret: Mapped[str] = mapped_column(String(64), default=lambda: new_webhook_secret())
    created_at: Mapped[dt.datetime] = mapped_column(UTCDateTime, default=utcnow)

    api_keys: Mapped[list[ApiKey]] = relationship(back_populates="tenant", cascade="all, delete-orphan")


class ApiKey(Base):
    """An API key, stored as its SHA-256 digest; ``prefix`` is the public part used for lookup."""

    __tablename__ = "api_keys"

    id: Mapped[uuid.UUID] = mapped_column(Uuid, primary_key=True, default=uuid.uuid4)
    tenant_id: Mapped[uuid.UUID] = mapped_column(ForeignKey("tenants.id", ondelete="CASCADE"), index=True)
    prefix: Mapped[str] = mapped_column(String(32), unique=True)
    digest: Mapped[str] = mapped_column(String(64))
    name: Mapped[str] = mapped_column(String(100), default="")
    created_at: Mapped[dt.datetime] = mapped_column(UTCDateTime, default=utcnow)
    revoked_at: Mapped[dt.datetime | None] = mapped_column(UTCDateTime, nullable=True)

    tenant: Mapped[Tenant] = relationship(back_populates="api_keys")
