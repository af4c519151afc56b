"""Trajectories uploaded directly: parsed with motionmodel (ETH/UCY, ``frame id x y``, MOT, tracks JSON),
stored as one tracks JSON blob. A file that does not parse gets a 422 naming its line; nothing is stored."""

from __future__ import annotations

import io
import json
import uuid
from pathlib import PurePosixPath
from typing import Any

import numpy as np
from sqlalchemy.orm import Session

from motionapi.uploads import Upload, bad_file, spooled_to_disk
from motionmodel.errors import MotionModelError
from motionstore.blobs import BlobStore
from motionstore.blobs.repository import BlobRepository
from motionstore.errors import FileProblem, InvalidInput
from motionstore.tenants.tables import Tenant
from motionstore.trajectories.repository import TrajectorySetRepository
from motionstore.trajectories.tables import TrajectorySet

FORMATS = ("auto", "eth", "ucy", "frame-id-x-y", "mot", "tracks-json")

Trajectories = list[Any]


def _parse(upload: Upload, fmt: str, vsp_to_world: Upload | None) -> tuple[Trajectories, str]:
    from motionmodel.io import trajectories as tio

    suffix = PurePosixPath(upload.filename).suffix.lower() or ".txt"
    if suffix not in (".txt", ".vsp", ".json", ".csv", ".tsv", ".dat"):
        suffix = ".txt"
    if fmt == "ucy":
        suffix = ".vsp"
    elif fmt == "tracks-json":
        suffix = ".json"
    matrix = None
    if vsp_to_world is not None:
        try:
            matrix = np.loadtxt(io.StringIO(vsp_to_world.file.read().decode("utf-8", errors="replace")))
        except ValueError as exc:
            raise InvalidInput(
                f"{vsp_to_world.filename}: not a 3x3 matrix",
                [FileProblem(file=vsp_to_world.filename, reason=str(exc))],
            ) from exc
        if matrix.shape != (3, 3):
            raise InvalidInput(
                f"{vsp_to_world.filename}: expected a 3x3 matrix, got shape {matrix.shape}",
                [FileProblem(file=vsp_to_world.filename, reason="expected 3 rows of 3 numbers")],
            )
    with spooled_to_disk(upload, suffix) as path:
        try:
            detected = tio.detect_trajectory_format(path) if fmt == "auto" else fmt
            kwargs = {"vsp_to_world": matrix} if detected == "ucy" else {}
            tracks = tio.read_trajectories(path, fmt=detected, **kwargs)
        except (MotionModelError, UnicodeDecodeError) as exc:
            raise bad_file(upload.filename, exc, path=path) from exc
    return tracks, detected


def upload_trajectories(
    *,
    session: Session,
    blobs: BlobStore,
    tenant: Tenant,
    upload: Upload,
    fmt: str = "auto",
    vsp_to_world: Upload | None = None,
    name: str | None = None,
) -> TrajectorySet:
    """Parse, then store the paths as tracks JSON with a summary row."""
    from motionmodel.io.trajectories import tracks_to_dict

    if fmt not in FORMATS:
        raise InvalidInput(
            f"format must be one of {', '.join(FORMATS)}", [FileProblem(file="format", reason=f"got {fmt!r}")]
        )
    tracks, detected = _parse(upload, fmt, vsp_to_world)
    if not tracks:
        raise InvalidInput(
            f"{upload.filename}: no trajectories", [FileProblem(file=upload.filename, reason="empty")]
        )
    set_id = uuid.uuid4()
    key = f"trajectories/{tenant.id}/{set_id}.json"
    data = json.dumps(tracks_to_dict(tracks, meta={"source": upload.filename, "format": detected})).encode()
    blobs.put(key, io.BytesIO(data))
    try:
        BlobRepository(session).record(
            key=key, tenant_id=tenant.id, stream=io.BytesIO(data), content_type="application/json"
        )
        row = TrajectorySet(
            id=set_id,
            tenant_id=tenant.id,
            name=(name or upload.filename)[:255],
            source_format=detected,
            blob_key=key,
            n_tracks=len(tracks),
            n_points=sum(len(t) for t in tracks),
            first_frame=min(t.first_frame for t in tracks),
            last_frame=max(t.last_frame for t in tracks),
            units="metres" if all(t.ground is not None for t in tracks) else "pixels",
        )
        session.add(row)
        session.commit()
    except BaseException:
        session.rollback()
        blobs.delete(key)
        raise
    return row


def get_trajectory_set(*, session: Session, tenant: Tenant, set_id: uuid.UUID) -> TrajectorySet:
    return TrajectorySetRepository(session, tenant.id).get(set_id)


def trajectory_tracks(*, session: Session, blobs: BlobStore, tenant: Tenant, set_id: uuid.UUID) -> bytes:
    return blobs.get(TrajectorySetRepository(session, tenant.id).get(set_id).blob_key)
