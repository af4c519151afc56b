"""Motions: upload, list, read, relabel, delete, and batch import (which queues a job)."""

from __future__ import annotations

import uuid
from collections.abc import Sequence
from typing import Any

from sqlalchemy import Engine
from sqlalchemy.orm import Session

import motionmodel
from motionapi.exports import FBXPool, encode_output
from motionapi.formats import Export, Format, safe_filename
from motionapi.jobs.service import checked_callback, enqueue
from motionapi.motions import archives, clips
from motionapi.motions.schemas import KeyframesBody
from motionapi.rigs.reading import TargetRig, on_rig
from motionapi.uploads import Upload, check_content_type, size_of
from motionstore import jobs
from motionstore.base import Page, TaskQueue
from motionstore.blobs import BlobStore
from motionstore.blobs.repository import BlobRepository
from motionstore.callbacks import AllowList
from motionstore.errors import FileProblem, InvalidInput
from motionstore.jobs.tables import Job
from motionstore.motions import ingest
from motionstore.motions.repository import KeyframeRepository, MotionRecord, MotionRepository, read_record
from motionstore.motions.tables import Motion
from motionstore.motions.tasks import IMPORT_MOTIONS, ImportMotionsParams
from motionstore.tenants.tables import Tenant

ZIP_TYPES = frozenset({"application/zip", "application/x-zip-compressed", "application/octet-stream"})


def _clean_labels(labels: Sequence[str]) -> list[str]:
    cleaned = [label.strip() for label in labels if label.strip()]
    for label in cleaned:
        if len(label) > 100:
            raise InvalidInput(
                "labels are at most 100 characters",
                [FileProblem(file="labels", reason=f"too long: {label[:20]}...")],
            )
    return cleaned


def upload_motion(
    *,
    session: Session,
    blobs: BlobStore,
    tenant: Tenant,
    bvh: Upload | None = None,
    asf: Upload | None = None,
    amc: Upload | None = None,
    labels: Sequence[str] = (),
    name: str | None = None,
    quota_bytes: int | None = None,
) -> tuple[Motion, bool]:
    """Validate one clip (a BVH, or an ASF with its AMC) and store it; returns the motion and
    whether it is new. Nothing is stored if it is invalid, nor if the tenant already has a motion
    of exactly these bytes (that one is returned: a re-upload is reported, not duplicated)."""
    labels = _clean_labels(labels)
    if bvh is not None and asf is None and amc is None:
        check_content_type(bvh, clips.BVH_TYPES, "a BVH file")
        clip = clips.parse_bvh(bvh, name=name)
    elif bvh is None and asf is not None and amc is not None:
        check_content_type(asf, clips.ASF_TYPES, "an ASF file")
        check_content_type(amc, clips.TEXT_TYPES, "an AMC file")
        clip = clips.parse_asf_amc(asf, amc, name=name)
    else:
        raise InvalidInput(
            "send either a 'file' part (BVH) or both 'asf' and 'amc' parts",
            [FileProblem(file="(form)", reason="expected 'file', or 'asf' and 'amc'")],
        )
    existing = ingest.find_duplicate(session, tenant.id, clip)
    if existing is not None:
        if set(labels) - set(existing.labels):  # the new labels still apply to the stored clip
            MotionRepository(session, tenant.id).set_labels(existing, [*existing.labels, *labels])
        # End the transaction here, in the route's thread: a session still holding its
        # connection when the route returns has to wait for a thread to close it.
        session.commit()
        return existing, False
    motion = ingest.store_clip(
        session, blobs, tenant_id=tenant.id, clip=clip, labels=labels, quota_bytes=quota_bytes
    )
    return motion, True


def get_motion(*, reads: Engine, tenant: Tenant, motion_id: uuid.UUID) -> MotionRecord:
    """The motion, read in one autocommit statement (no session, no transaction)."""
    with reads.connect() as connection:
        return read_record(connection, tenant_id=tenant.id, motion_id=motion_id)


def motion_bvh(
    *, session: Session, blobs: BlobStore, tenant: Tenant, motion_id: uuid.UUID
) -> tuple[MotionRecord, bytes]:
    motion = MotionRepository(session, tenant.id).record(motion_id)
    session.commit()  # the connection goes back to the pool before the blob is read
    return motion, blobs.get(motion.blob_key)


def list_motions(
    *,
    session: Session,
    tenant: Tenant,
    offset: int,
    limit: int,
    label: str | None = None,
    skeleton: str | None = None,
    job_id: uuid.UUID | None = None,
) -> Page:
    return MotionRepository(session, tenant.id).list(
        offset=offset, limit=limit, label=label, skeleton=skeleton, source_job_id=job_id
    )


def update_motion(
    *,
    session: Session,
    tenant: Tenant,
    motion_id: uuid.UUID,
    name: str | None = None,
    labels: Sequence[str] | None = None,
) -> Motion:
    repo = MotionRepository(session, tenant.id)
    motion = repo.get(motion_id)
    if name is not None:
        motion.name = name
    if labels is not None:
        repo.set_labels(motion, _clean_labels(labels))
    session.commit()
    session.refresh(motion)
    return motion


def delete_motion(*, session: Session, blobs: BlobStore, tenant: Tenant, motion_id: uuid.UUID) -> None:
    ingest.delete_motion(session, blobs, MotionRepository(session, tenant.id).get(motion_id))


def start_batch_import(
    *,
    session: Session,
    blobs: BlobStore,
    queue: TaskQueue,
    tenant: Tenant,
    archive: Upload,
    labels: Sequence[str] = (),
    callback_url: str | None = None,
    callback_allow: AllowList | None = None,
    max_files: int,
    max_uncompressed_bytes: int,
    quota_bytes: int | None = None,
) -> Job:
    """Check the zip, store it, commit a queued job and send its task. 503 if the broker is down
    (the job is then marked failed, and the zip deleted)."""
    callback_url = checked_callback(callback_url, allow=callback_allow)
    check_content_type(archive, ZIP_TYPES, "a zip archive")
    members = archives.check_archive(
        archive.filename, archive.file, max_files=max_files, max_uncompressed_bytes=max_uncompressed_bytes
    )
    BlobRepository(session).check_quota(tenant.id, size_of(archive), quota_bytes)
    session.commit()  # end the read: no connection is held while the zip is stored
    job_id = uuid.uuid4()
    key = f"uploads/{tenant.id}/{job_id}.zip"
    blobs.put(key, archive.file)
    archive.file.seek(0)
    try:
        BlobRepository(session).record(
            key=key, tenant_id=tenant.id, stream=archive.file, content_type="application/zip"
        )
        params = ImportMotionsParams(
            archive_blob_key=key, archive_name=archive.filename, members=members, labels=_clean_labels(labels)
        )
        job = jobs.create_job(
            session,
            job_id=job_id,
            tenant_id=tenant.id,
            kind=IMPORT_MOTIONS.kind,
            params=params.model_dump(mode="json"),
            callback_url=callback_url,
        )
    except BaseException:
        session.rollback()
        blobs.delete(key)
        raise
    enqueue(session=session, queue=queue, task=IMPORT_MOTIONS, job=job)
    return job


def export_motion(
    *,
    session: Session,
    blobs: BlobStore,
    tenant: Tenant,
    motion_id: uuid.UUID,
    fmt: Format,
    poses: int = 8,
    fps: float = 15.0,
    size: int = 320,
    rotation_order: str | None = None,
    bvh_fps: float | None = None,
    rig: TargetRig | None = None,
    fbx: FBXPool | None = None,
) -> Export:
    """A stored motion in ``fmt``, performed by ``rig`` if given. BVH is the uploaded file
    itself, byte for byte, unless a ``rotation_order``, a frame rate (``bvh_fps``) or a rig asks
    for it rewritten. FBX runs on the ``fbx`` pool."""
    row, data = motion_bvh(session=session, blobs=blobs, tenant=tenant, motion_id=motion_id)
    per_format: dict[str, dict[str, Any]] = {
        "bvh": {"rotation_order": rotation_order, "fps": bvh_fps},
        "glb": {},
        "fbx": {},
        "png": {"poses": poses},
        "gif": {"fps": fps, "size": size},
        "zip": {"rotation_order": rotation_order, "fps": bvh_fps},
    }
    options = per_format[fmt.name]
    if fmt.name != "bvh" or rig is not None or any(v is not None for v in options.values()):
        motions = on_rig([motionmodel.read_bvh(data, name=row.name)], rig)
        data = encode_output(motions, fmt, fbx=fbx, **options)
    return Export(data, fmt, safe_filename(row.name, fmt.suffix))


def put_keyframes(
    *, session: Session, tenant: Tenant, motion_id: uuid.UUID, body: KeyframesBody
) -> list[dict[str, Any]]:
    """Store a motion's labelled keyframes (replacing earlier ones); frames must be in the clip."""
    motion = MotionRepository(session, tenant.id).get(motion_id)
    bad = [k for k in body.keyframes if k.frame >= motion.n_frames]
    if bad:
        raise InvalidInput(
            f"{len(bad)} keyframes lie beyond the motion's last frame {motion.n_frames - 1}",
            [FileProblem(file="keyframes", reason=f"{k.label!r} at frame {k.frame}") for k in bad],
        )
    keyframes = sorted(
        ({"frame": k.frame, "label": k.label} for k in body.keyframes), key=lambda k: (k["frame"], k["label"])
    )
    KeyframeRepository(session, tenant.id).put(motion_id, keyframes)
    session.commit()
    return keyframes
