"""Tenants and their API keys (not tenant-scoped: this is where a request finds its tenant)."""

from __future__ import annotations

from sqlalchemy import select
from sqlalchemy.orm import Session

from motionstore.errors import Conflict
from motionstore.tenants import keys
from motionstore.tenants.tables import ApiKey, Tenant, new_webhook_secret


class TenantRepository:
    """Tenants and their API keys."""

    def __init__(self, session: Session) -> None:
        self.session = session

    def create(self, name: str) -> Tenant:
        if self.by_name(name) is not None:
            raise Conflict(f"tenant {name!r} already exists")
        tenant = Tenant(name=name)
        self.session.add(tenant)
        self.session.flush()
        return tenant

    def rotate_webhook_secret(self, tenant: Tenant) -> str:
        """Give ``tenant`` a new callback signing secret (the old one stops at once); returns it."""
        tenant.webhook_secret = new_webhook_secret()
        self.session.flush()
        return tenant.webhook_secret

    def by_name(self, name: str) -> Tenant | None:
        return self.session.scalar(select(Tenant).where(Tenant.name == name))

    def add_key(self, tenant: Tenant, new_key: keys.NewKey, *, name: str = "") -> ApiKey:
        """Store a key's prefix and digest (never the key itself)."""
        if self.session.scalar(select(ApiKey).where(ApiKey.prefix == new_key.prefix)) is not None:
            raise Conflict("an API key with this prefix already exists")
        row = ApiKey(tenant_id=tenant.id, prefix=new_key.prefix, digest=new_key.digest, name=name)
        self.session.add(row)
        self.session.flush()
        return row

    def authenticate(self, plaintext: str) -> Tenant | None:
        """The tenant owning a live key equal to ``plaintext``, or None."""
        candidate = keys.key_from_plaintext(plaintext)
        row = self.session.scalar(
            select(ApiKey).where(ApiKey.prefix == candidate.prefix, ApiKey.revoked_at.is_(None))
        )
        if row is None or not keys.matches(plaintext, row.digest):
            return None
        return self.session.get(Tenant, row.tenant_id)
