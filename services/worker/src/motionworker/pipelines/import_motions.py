"""Batch import: each clip of a zip becomes a motion, exactly once even across re-deliveries.

A clip's motion id is ``uuid5(job id, member name)``, so a re-run after a crash finds the clips
already stored (by primary key) and skips them; a clip is stored in one transaction with its
blob, so a crash never leaves half a clip.
"""

from __future__ import annotations

import io
import uuid
import zipfile
from pathlib import PurePosixPath
from typing import Any

from sqlalchemy.exc import IntegrityError

from motionstore.errors import FileProblem
from motionstore.motions import ingest
from motionstore.motions.repository import MotionRepository
from motionstore.motions.tasks import ImportMotionsParams
from motionworker.clips import parse_clip
from motionworker.runner import JobContext, JobFailed


def clip_motion_id(job_id: uuid.UUID, member: str) -> uuid.UUID:
    return uuid.uuid5(job_id, member)


def run(context: JobContext) -> dict[str, Any]:
    job = context.job
    params = ImportMotionsParams.model_validate(job.params)
    repo = MotionRepository(context.session, job.tenant_id)
    archive = zipfile.ZipFile(io.BytesIO(context.blobs.get(params.archive_blob_key)))
    files: list[dict[str, Any]] = []
    total = len(params.members)
    context.progress(0.0, f"importing 0/{total}")
    for index, member in enumerate(params.members):
        motion_id = clip_motion_id(job.id, member)
        if repo.exists(motion_id):
            motion = repo.get(motion_id)
            files.append({"file": member, "motion_id": str(motion_id), "frames": motion.n_frames})
        else:
            files.append(_import_one(context, archive, member, motion_id, params))
        context.progress((index + 1) / total, f"importing {index + 1}/{total}")
    imported = [f for f in files if "motion_id" in f]
    result = {
        "archive": params.archive_name,
        "imported": len(imported),
        "failed": total - len(imported),
        "motion_ids": [f["motion_id"] for f in imported],
        "files": files,
    }
    if not imported:
        raise JobFailed(
            "no-valid-clips", f"{params.archive_name}: none of the {total} clips could be read", result
        )
    return result


def _import_one(
    context: JobContext,
    archive: zipfile.ZipFile,
    member: str,
    motion_id: uuid.UUID,
    params: ImportMotionsParams,
) -> dict[str, Any]:
    try:
        data = archive.read(member)
    except (KeyError, zipfile.BadZipFile, OSError) as exc:
        return {"file": member, "error": FileProblem(file=member, reason=f"cannot extract: {exc}").to_dict()}
    clip = parse_clip(member, data, name=PurePosixPath(member).stem)
    if isinstance(clip, FileProblem):
        return {"file": member, "error": clip.to_dict()}
    try:
        motion = ingest.store_clip(
            context.session,
            context.blobs,
            tenant_id=context.job.tenant_id,
            clip=clip,
            labels=params.labels,
            motion_id=motion_id,
            source_job_id=context.job.id,
            source_name=member,
        )
    except IntegrityError:
        # Another delivery stored this clip between our check and our insert: it is there once.
        motion = MotionRepository(context.session, context.job.tenant_id).get(motion_id)
    return {"file": member, "motion_id": str(motion_id), "frames": motion.n_frames}
