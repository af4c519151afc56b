"""Rigs: upload (checked, then stored), list (the built-in ones first), read, delete; and
`target_rig`, which every output's ``rig=`` goes through."""

from __future__ import annotations

import uuid
from dataclasses import dataclass
from pathlib import Path

from sqlalchemy.orm import Session

from motionapi.motions.clips import BVH_TYPES, stem
from motionapi.rigs.builtin import BUILTIN_RIGS, PREFIX, BuiltinRig, available
from motionapi.rigs.cache import RigCache
from motionapi.rigs.reading import TargetRig, hierarchy, parse_joint_map, read_rig_file
from motionapi.uploads import Upload, check_content_type
from motionstore.blobs import BlobStore
from motionstore.errors import Conflict, NotFound
from motionstore.rigs.repository import ParsedRig, RigRepository, store_rig
from motionstore.rigs.repository import delete_rig as delete_stored
from motionstore.rigs.tables import Rig as RigRow
from motionstore.tenants.tables import Tenant

RIG_TYPES = BVH_TYPES | {"model/gltf-binary"}


@dataclass(frozen=True)
class RigEntry:
    """A rig as the API shows it: a stored row, or a built-in rig and what was read from it."""

    row: RigRow | None = None
    builtin: BuiltinRig | None = None
    target: TargetRig | None = None


def upload_rig(
    *,
    session: Session,
    blobs: BlobStore,
    tenant: Tenant,
    upload: Upload,
    joint_map: str | None = None,
    name: str | None = None,
    quota_bytes: int | None = None,
) -> RigRow:
    """Check a rig file (and its joint map) and store it; nothing is stored if either is bad."""
    check_content_type(upload, RIG_TYPES, "a rig (a BVH or GLB file)")
    upload.file.seek(0)
    data = upload.file.read()
    explicit = parse_joint_map(joint_map)
    target = read_rig_file(data, filename=upload.filename, rig_id="upload", joint_map=explicit)
    parsed = ParsedRig(
        name=name or stem(upload.filename),
        data=data,
        source_format=target.source_format,
        family=target.family,
        leg_length_m=target.leg_length_m,
        joints=hierarchy(target),
        joint_map=explicit,
        roles=target.role_names(),
    )
    return store_rig(session, blobs, tenant_id=tenant.id, rig=parsed, quota_bytes=quota_bytes)


def _builtin(rig_id: str, data_dir: Path | None) -> BuiltinRig:
    builtin = BUILTIN_RIGS.get(rig_id)
    offered = ", ".join(r.id for r in available(data_dir)) or "none on this server"
    if builtin is None:
        raise NotFound(f"no built-in rig {rig_id!r}; the built-in rigs are {offered}")
    if builtin.path(data_dir) is None:
        raise NotFound(
            f"the built-in rig {rig_id} is not available on this server: its skeleton is read from "
            f"mocap/{builtin.clip} in the shared data folder (MOTIONMODEL_DATA_DIR), "
            + ("which is not set" if data_dir is None else f"which {data_dir} does not hold")
        )
    return builtin


def _stored_id(rig_id: str) -> uuid.UUID:
    try:
        return uuid.UUID(rig_id)
    except ValueError:
        raise NotFound(f"no rig {rig_id!r}: a rig id is a stored rig's uuid or builtin:<name>") from None


def _read_builtin(builtin: BuiltinRig, data_dir: Path | None, cache: RigCache) -> TargetRig:
    path = builtin.path(data_dir)
    if path is None:  # the data folder changed under us
        raise NotFound(f"the built-in rig {builtin.id} is not available on this server")
    return cache.get(
        builtin.id, lambda: read_rig_file(path.read_bytes(), filename=path.name, rig_id=builtin.id)
    )


def _read_stored(row: RigRow, blobs: BlobStore, cache: RigCache) -> TargetRig:
    def load() -> TargetRig:
        return read_rig_file(
            blobs.get(row.blob_key), filename=row.name, rig_id=str(row.id), joint_map=row.joint_map
        )

    return cache.get(str(row.id), load)


def target_rig(
    *,
    session: Session,
    blobs: BlobStore,
    tenant: Tenant,
    cache: RigCache,
    data_dir: Path | None,
    rig_id: str,
) -> TargetRig:
    """The rig ``rig_id`` names, read (once per process) and ready to retarget onto; 404 for an
    unknown id, another tenant's rig, or a built-in one this server lacks the data for."""
    if rig_id.startswith(PREFIX):
        return _read_builtin(_builtin(rig_id, data_dir), data_dir, cache)
    row = RigRepository(session, tenant.id).get(_stored_id(rig_id))
    session.commit()  # end the read: the connection goes back to the pool before retargeting
    return _read_stored(row, blobs, cache)


def get_rig(
    *, session: Session, tenant: Tenant, cache: RigCache, data_dir: Path | None, rig_id: str
) -> RigEntry:
    if rig_id.startswith(PREFIX):
        builtin = _builtin(rig_id, data_dir)
        return RigEntry(builtin=builtin, target=_read_builtin(builtin, data_dir, cache))
    return RigEntry(row=RigRepository(session, tenant.id).get(_stored_id(rig_id)))


def list_rigs(
    *, session: Session, tenant: Tenant, cache: RigCache, data_dir: Path | None, offset: int, limit: int
) -> tuple[list[RigEntry], int]:
    """One page of the built-in rigs (by id) followed by the tenant's (oldest first), and the total."""
    builtins = available(data_dir)
    shown = builtins[offset : offset + limit]
    entries = [RigEntry(builtin=b, target=_read_builtin(b, data_dir, cache)) for b in shown]
    page = RigRepository(session, tenant.id).list(
        offset=max(0, offset - len(builtins)), limit=max(1, limit - len(shown))
    )
    if len(shown) < limit:
        entries += [RigEntry(row=row) for row in page.items]
    return entries, len(builtins) + page.total


def delete_rig(*, session: Session, blobs: BlobStore, tenant: Tenant, rig_id: str) -> None:
    if rig_id.startswith(PREFIX):
        if rig_id not in BUILTIN_RIGS:
            raise NotFound(f"no built-in rig {rig_id!r}")
        raise Conflict(f"{rig_id} is a built-in rig: it cannot be deleted")
    delete_stored(session, blobs, RigRepository(session, tenant.id).get(_stored_id(rig_id)))
