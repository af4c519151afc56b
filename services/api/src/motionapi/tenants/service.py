"""Tenants and API keys: the admin command and the bootstrap key use these."""

from __future__ import annotations

from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session

from motionstore.errors import Conflict, NotFound
from motionstore.tenants import keys
from motionstore.tenants.repository import TenantRepository
from motionstore.tenants.tables import Tenant

DEFAULT_TENANT = "default"


def create_tenant(*, session: Session, name: str) -> Tenant:
    tenant = TenantRepository(session).create(name)
    session.commit()
    return tenant


def webhook_secret(*, session: Session, tenant_name: str, rotate: bool = False) -> str:
    """The tenant's callback signing secret; with ``rotate``, a new one replaces it first."""
    repo = TenantRepository(session)
    tenant = repo.by_name(tenant_name)
    if tenant is None:
        raise NotFound(f"no tenant {tenant_name!r}")
    if rotate:
        repo.rotate_webhook_secret(tenant)
        session.commit()
    return tenant.webhook_secret


def create_key(*, session: Session, tenant_name: str, key_name: str = "") -> str:
    """A new key for an existing tenant (created if missing); returns the plaintext, shown once."""
    repo = TenantRepository(session)
    tenant = repo.by_name(tenant_name) or repo.create(tenant_name)
    new = keys.generate_key()
    repo.add_key(tenant, new, name=key_name)
    session.commit()
    return new.plaintext


def ensure_bootstrap_key(*, session: Session, plaintext: str) -> Tenant:
    """Tenant ``default`` holding ``plaintext`` as a key (idempotent: safe at every start, and
    when several API replicas start at once: the loser of the insert race re-reads)."""
    for attempt in range(2):
        repo = TenantRepository(session)
        try:
            tenant = repo.by_name(DEFAULT_TENANT) or repo.create(DEFAULT_TENANT)
            if repo.authenticate(plaintext) is None:
                repo.add_key(tenant, keys.key_from_plaintext(plaintext), name="bootstrap")
            session.commit()
            return tenant
        except (IntegrityError, Conflict):
            session.rollback()
            if attempt:
                raise
    raise AssertionError("unreachable")
