"""Batch import: each clip of a zip becomes a motion, exactly once even across re-deliveries, and
one bad member is reported and skipped while the rest are imported.

A clip's motion id is ``uuid5(job id, member name)``, so a re-run after a crash finds the clips
already stored (by primary key) and skips them; a clip is stored in one transaction with its
blob, so a crash never leaves half a clip.

What a member may cost (:class:`ImportLimits`): its declared size is checked before it is read
(the zip's own bound: ``zipfile`` never yields more than the declared size, so a lying header
cannot expand further); the worker then holds at most that many bytes of it, and parses it in a
forked child whose extra address space is capped at ``member_memory_bytes`` and whose time is
capped at ``member_timeout_s``. While the child parses, the job's state is polled every 0.25 s,
so a cancel stops the work within a second.
"""

from __future__ import annotations

import uuid
import zipfile
from dataclasses import dataclass
from pathlib import PurePosixPath
from typing import Any

from sqlalchemy import select
from sqlalchemy.exc import IntegrityError

from motionmodel.io.checked import ClipLimits
from motionstore.errors import FileProblem, LimitExceeded
from motionstore.jobs.tables import Job
from motionstore.motions import ingest
from motionstore.motions.repository import MotionRepository
from motionstore.motions.tasks import ImportMotionsParams
from motionworker.clips import parse_clip, warm_up
from motionworker.isolation import Cancelled, StepFailed, run_isolated
from motionworker.runner import JobContext, JobFailed, JobLost

MIB = 1 << 20


@dataclass(frozen=True)
class ImportLimits:
    """Bounds on one batch member (worker settings ``MOTIONMODEL_BATCH_MEMBER_*``)."""

    member_bytes: int = 64 * MIB
    member_memory_bytes: int = 1024 * MIB
    member_timeout_s: float = 120.0
    poll_interval_s: float = 0.25
    quota_bytes: int | None = None


def clip_motion_id(job_id: uuid.UUID, member: str) -> uuid.UUID:
    return uuid.uuid5(job_id, member)


def run(context: JobContext, limits: ImportLimits | None = None) -> dict[str, Any]:
    limits = limits or ImportLimits()
    job = context.job
    params = ImportMotionsParams.model_validate(job.params)
    repo = MotionRepository(context.session, job.tenant_id)
    files: list[dict[str, Any]] = []
    total = len(params.members)
    context.progress(0.0, f"importing 0/{total}")
    warm_up()
    with context.blobs.open(params.archive_blob_key) as blob, zipfile.ZipFile(blob) as archive:
        for index, member in enumerate(params.members):
            motion_id = clip_motion_id(job.id, member)
            if repo.exists(motion_id):
                motion = repo.get(motion_id)
                files.append({"file": member, "motion_id": str(motion_id), "frames": motion.n_frames})
            else:
                files.append(_import_one(context, archive, member, motion_id, params, limits))
            context.progress((index + 1) / total, f"importing {index + 1}/{total}")
    stored = [f for f in files if "motion_id" in f]
    duplicates = [f for f in stored if f.get("duplicate")]
    result = {
        "archive": params.archive_name,
        "imported": len(stored) - len(duplicates),
        "duplicates": len(duplicates),
        "failed": total - len(stored),
        "motion_ids": [f["motion_id"] for f in stored if not f.get("duplicate")],
        "files": files,
    }
    if not stored:
        raise JobFailed(
            "no-valid-clips", f"{params.archive_name}: none of the {total} clips could be read", result
        )
    return result


def _stopped(context: JobContext) -> bool:
    """Whether the job is no longer ours (cancelled, or taken over): a read, not a heartbeat."""
    row = context.session.execute(
        select(Job.state, Job.worker)
        .where(Job.id == context.job.id)
        .execution_options(populate_existing=True)
    ).one_or_none()
    context.session.rollback()  # end the read so the next poll sees new commits
    return row is None or row.state != "running" or row.worker != context.worker


def _problem(member: str, reason: str, **extra: Any) -> dict[str, Any]:
    return {"file": member, "error": FileProblem(file=member, reason=reason, **extra).to_dict()}


def _import_one(
    context: JobContext,
    archive: zipfile.ZipFile,
    member: str,
    motion_id: uuid.UUID,
    params: ImportMotionsParams,
    limits: ImportLimits,
) -> dict[str, Any]:
    try:
        info = archive.getinfo(member)
    except KeyError:
        return _problem(member, "not in the archive")
    if info.file_size > limits.member_bytes:
        return _problem(
            member,
            f"expands to {info.file_size:,} bytes, over the {limits.member_bytes:,}-byte limit per clip",
            field="size",
            expected=f"at most {limits.member_bytes:,} bytes",
        )
    try:
        with archive.open(info) as stream:
            data = stream.read(limits.member_bytes + 1)
    except (zipfile.BadZipFile, OSError, EOFError, NotImplementedError, RuntimeError) as exc:
        return _problem(member, f"cannot extract: {exc}")
    clip_limits = ClipLimits(max_bytes=limits.member_bytes)
    name = PurePosixPath(member).stem
    try:
        # The child returns the clip without its bytes (the parent has them): a small pickle.
        clip = run_isolated(
            lambda: _without_bytes(parse_clip(member, data, name=name, limits=clip_limits)),
            memory_bytes=limits.member_memory_bytes,
            timeout_s=limits.member_timeout_s,
            should_stop=lambda: _stopped(context),
            poll_interval_s=limits.poll_interval_s,
        )
    except Cancelled:
        raise JobLost(str(context.job.id)) from None
    except StepFailed as exc:
        return _problem(member, exc.reason, field=exc.kind)
    if isinstance(clip, FileProblem):
        return {"file": member, "error": clip.to_dict()}
    parsed = ingest.ParsedClip(**{**clip, "bvh": data})
    existing = ingest.find_duplicate(context.session, context.job.tenant_id, parsed)
    if existing is not None:  # these exact bytes are stored already: reported, not duplicated
        if set(params.labels) - set(existing.labels):  # the batch's labels still apply to it
            MotionRepository(context.session, context.job.tenant_id).set_labels(
                existing, [*existing.labels, *params.labels]
            )
            context.session.commit()
        return {"file": member, "motion_id": str(existing.id), "frames": existing.n_frames, "duplicate": True}
    try:
        motion = ingest.store_clip(
            context.session,
            context.blobs,
            tenant_id=context.job.tenant_id,
            clip=parsed,
            quota_bytes=limits.quota_bytes,
            labels=params.labels,
            motion_id=motion_id,
            source_job_id=context.job.id,
            source_name=member,
        )
    except LimitExceeded as exc:
        return _problem(member, exc.detail, field="quota")
    except IntegrityError:
        # Another delivery stored this clip between our check and our insert: it is there once.
        motion = MotionRepository(context.session, context.job.tenant_id).get(motion_id)
    return {"file": member, "motion_id": str(motion_id), "frames": motion.n_frames}


def _without_bytes(clip: ingest.ParsedClip | FileProblem) -> dict[str, Any] | FileProblem:
    if isinstance(clip, FileProblem):
        return clip
    fields = dict(vars(clip))
    fields.pop("bvh")
    return fields
