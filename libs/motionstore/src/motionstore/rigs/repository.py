"""Tenant-scoped access to rigs; storing one (blob and row, all or nothing) and deleting one."""

from __future__ import annotations

import uuid
from dataclasses import dataclass
from typing import Any

from sqlalchemy import func, select
from sqlalchemy.orm import Session

from motionstore.base import Page
from motionstore.blobs import BlobStore
from motionstore.blobs.repository import BlobRepository, blob_with_rows, delete_with_blob
from motionstore.errors import NotFound
from motionstore.rigs.tables import Rig

CONTENT_TYPES = {"bvh": "application/x-bvh", "glb": "model/gltf-binary"}


class RigRepository:
    """Rigs of one tenant."""

    def __init__(self, session: Session, tenant_id: uuid.UUID) -> None:
        self.session = session
        self.tenant_id = tenant_id

    def get(self, rig_id: uuid.UUID) -> Rig:
        row = self.session.get(Rig, rig_id)
        if row is None or row.tenant_id != self.tenant_id:
            raise NotFound(f"no rig {rig_id}")
        return row

    def list(self, *, offset: int, limit: int) -> Page[Rig]:
        query = select(Rig).where(Rig.tenant_id == self.tenant_id)
        total = self.session.scalar(select(func.count()).select_from(query.subquery())) or 0
        items = self.session.scalars(query.order_by(Rig.created_at, Rig.id).offset(offset).limit(limit)).all()
        return Page(items=list(items), total=total)


@dataclass(frozen=True)
class ParsedRig:
    """What the store keeps of a checked rig file (callers read it with motionmodel)."""

    name: str
    data: bytes
    source_format: str
    family: str | None
    leg_length_m: float
    joints: list[dict[str, Any]]
    joint_map: dict[str, str]
    roles: dict[str, str]


def rig_blob_key(tenant_id: uuid.UUID, rig_id: uuid.UUID, source_format: str) -> str:
    return f"rigs/{tenant_id}/{rig_id}.{source_format}"


def store_rig(
    session: Session,
    blobs: BlobStore,
    *,
    tenant_id: uuid.UUID,
    rig: ParsedRig,
    quota_bytes: int | None = None,
) -> Rig:
    """Write the rig's file and row and commit; on any failure delete the file and re-raise.
    :class:`LimitExceeded` first if the file would take the tenant past ``quota_bytes``."""
    if rig.source_format not in CONTENT_TYPES:
        raise ValueError(f"rig format must be one of {', '.join(CONTENT_TYPES)}, got {rig.source_format!r}")
    BlobRepository(session).check_quota(tenant_id, len(rig.data), quota_bytes)
    rig_id = uuid.uuid4()
    key = rig_blob_key(tenant_id, rig_id, rig.source_format)
    row = Rig(
        id=rig_id,
        tenant_id=tenant_id,
        name=rig.name,
        source_format=rig.source_format,
        blob_key=key,
        n_joints=len(rig.joints),
        family=rig.family,
        leg_length_m=rig.leg_length_m,
        joints=rig.joints,
        joint_map=rig.joint_map,
        roles=rig.roles,
    )
    content_type = CONTENT_TYPES[rig.source_format]
    with blob_with_rows(
        session, blobs, key=key, data=rig.data, tenant_id=tenant_id, content_type=content_type
    ):
        session.add(row)
    return row


def delete_rig(session: Session, blobs: BlobStore, rig: Rig) -> None:
    """Delete a rig's row, then its file."""
    delete_with_blob(session, blobs, rig, rig.blob_key)
