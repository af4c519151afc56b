"""The rigs repository: tenant-scoped, paginated, all-or-nothing store, delete with its file."""

from __future__ import annotations

from pathlib import Path

import pytest
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session

from motionstore.blobs.store import BlobStore, LocalDiskBlobStore
from motionstore.errors import LimitExceeded, NotFound
from motionstore.rigs.repository import ParsedRig, RigRepository, delete_rig, store_rig
from motionstore.tenants.repository import TenantRepository
from motionstore.tenants.tables import Tenant


def parsed(name: str = "hero", data: bytes = b"HIERARCHY\nROOT Hips\n", fmt: str = "bvh") -> ParsedRig:
    return ParsedRig(
        name=name,
        data=data,
        source_format=fmt,
        family="motionbuilder",
        leg_length_m=0.84,
        joints=[{"name": "Hips", "parent": -1}],
        joint_map={"Hips": "hips"},
        roles={"hips": "Hips"},
    )


@pytest.fixture
def blobs(tmp_path: Path) -> BlobStore:
    return LocalDiskBlobStore(tmp_path / "blobs")


def test_rigs_are_stored_listed_and_scoped_to_their_tenant(
    session: Session, tenant: Tenant, blobs: BlobStore
) -> None:
    rows = [store_rig(session, blobs, tenant_id=tenant.id, rig=parsed(f"rig{k}")) for k in range(3)]
    assert blobs.get(rows[0].blob_key) == b"HIERARCHY\nROOT Hips\n"
    assert rows[0].blob_key.endswith(f"{rows[0].id}.bvh")
    repo = RigRepository(session, tenant.id)
    assert repo.get(rows[1].id).joint_map == {"Hips": "hips"}
    page = repo.list(offset=1, limit=1)
    assert page.total == 3 and [r.name for r in page.items] == ["rig1"]
    other = TenantRepository(session).create("globex")
    session.commit()
    with pytest.raises(NotFound):
        RigRepository(session, other.id).get(rows[0].id)
    assert RigRepository(session, other.id).list(offset=0, limit=10).total == 0


def test_delete_removes_row_and_file(session: Session, tenant: Tenant, blobs: BlobStore) -> None:
    row = store_rig(session, blobs, tenant_id=tenant.id, rig=parsed(data=b"glTF...", fmt="glb"))
    key = row.blob_key
    delete_rig(session, blobs, row)
    assert not blobs.exists(key)
    with pytest.raises(NotFound):
        RigRepository(session, tenant.id).get(row.id)


def test_a_failed_store_leaves_no_file(
    session: Session, tenant: Tenant, blobs: BlobStore, tmp_path: Path
) -> None:
    with pytest.raises(LimitExceeded):
        store_rig(session, blobs, tenant_id=tenant.id, rig=parsed(), quota_bytes=4)
    with pytest.raises(IntegrityError):  # a row that cannot be written: no tenant of that id
        store_rig(session, blobs, tenant_id=tenant.id.__class__(int=1), rig=parsed())
    assert not any(p.is_file() for p in (tmp_path / "blobs").rglob("*"))
    with pytest.raises(ValueError, match="rig format must be one of bvh, glb"):
        store_rig(session, blobs, tenant_id=tenant.id, rig=parsed(fmt="fbx"))
