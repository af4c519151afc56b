"""API keys are stored as digests and authenticate only their own tenant; rows are tenant-scoped."""

from __future__ import annotations

import uuid

import pytest
from sqlalchemy import select
from sqlalchemy.orm import Session

from motionstore.errors import Conflict, NotFound
from motionstore.jobs.repository import JobRepository
from motionstore.jobs.tables import Job
from motionstore.tenants import keys
from motionstore.tenants.repository import TenantRepository
from motionstore.tenants.tables import ApiKey, Tenant


def test_key_is_stored_hashed_and_authenticates(session: Session, tenant: Tenant) -> None:
    repo = TenantRepository(session)
    new = keys.generate_key()
    repo.add_key(tenant, new)
    session.commit()
    stored = session.scalars(select(ApiKey)).one()
    assert new.plaintext not in (stored.prefix, stored.digest)
    assert new.plaintext.split("_")[2] not in stored.digest
    assert repo.authenticate(new.plaintext) == tenant
    assert repo.authenticate(new.plaintext + "x") is None
    assert repo.authenticate(keys.generate_key().plaintext) is None


def test_operator_chosen_key(session: Session, tenant: Tenant) -> None:
    repo = TenantRepository(session)
    repo.add_key(tenant, keys.key_from_plaintext("s3cret-for-scripts"))
    assert repo.authenticate("s3cret-for-scripts") == tenant
    assert repo.authenticate("s3cret-for-scripts ") is None


def test_duplicate_tenant_is_a_conflict(session: Session, tenant: Tenant) -> None:
    with pytest.raises(Conflict, match="acme"):
        TenantRepository(session).create("acme")


def test_other_tenants_job_is_not_found(session: Session, tenant: Tenant) -> None:
    other = TenantRepository(session).create("other")
    job = Job(tenant_id=tenant.id, kind="k", params={})
    session.add(job)
    session.commit()
    assert JobRepository(session, tenant.id).get(job.id) is job
    with pytest.raises(NotFound):
        JobRepository(session, other.id).get(job.id)
    with pytest.raises(NotFound):
        JobRepository(session, tenant.id).get(uuid.uuid4())
