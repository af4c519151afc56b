"""Model training: the job's clips -> gait cycles -> alignment -> PCA -> knobs -> one stored model.

The model's id is ``uuid5(job id, "model")`` and its row carries the job id (unique), so a
re-delivered job finds the model it already stored and returns it instead of training again.
"""

from __future__ import annotations

import uuid
from typing import Any

from motionmodel.core.motion import Motion
from motionmodel.errors import MotionModelError
from motionmodel.io.bvh import read_bvh
from motionmodel.model.deformable import FORMAT_VERSION
from motionmodel.model.report import training_report
from motionmodel.model.storage import model_to_bytes
from motionmodel.model.training import check_clips, collect_units, train_units
from motionstore.errors import NotFound
from motionstore.motion_models.repository import MotionModelRepository
from motionstore.motion_models.tables import MotionModelRow
from motionstore.motion_models.tasks import TrainModelParams
from motionstore.motions.repository import MotionRepository
from motionstore.motions.tables import Motion as MotionRow
from motionworker.runner import JobContext, JobFailed

MAX_CLIPS = 500


def model_id_for(job_id: uuid.UUID) -> uuid.UUID:
    return uuid.uuid5(job_id, "model")


def _select(context: JobContext, params: TrainModelParams) -> list[MotionRow]:
    repo = MotionRepository(context.session, context.job.tenant_id)
    if params.motion_ids:
        rows = []
        for motion_id in params.motion_ids:
            try:
                rows.append(repo.get(motion_id))
            except NotFound:
                raise JobFailed(
                    "motion-not-found", f"motion {motion_id} does not exist (or was deleted)"
                ) from None
        return rows
    page = repo.list(offset=0, limit=MAX_CLIPS + 1, label=params.label)
    if page.total > MAX_CLIPS:
        raise JobFailed("too-many-clips", f"{page.total} motions match; train on at most {MAX_CLIPS}")
    return list(page.items)


def _to_result(row: MotionModelRow) -> dict[str, Any]:
    return {"model_id": str(row.id), "action": row.action, "units": row.n_units, "m": row.m, "n": row.n}


def run(context: JobContext) -> dict[str, Any]:
    job = context.job
    params = TrainModelParams.model_validate(job.params)
    models = MotionModelRepository(context.session, job.tenant_id)
    model_id = model_id_for(job.id)
    if models.exists(model_id):
        return _to_result(models.get(model_id))
    context.progress(0.0, "loading clips")
    rows = _select(context, params)
    if not rows:
        raise JobFailed("no-clips", f"no motions with label {params.label!r} to train on")
    clips: list[Motion] = []
    for i, motion_row in enumerate(rows):
        clips.append(read_bvh(context.blobs.get(motion_row.blob_key)).with_arrays(name=motion_row.name))
        context.progress(0.1 * (i + 1) / len(rows), "loading clips")

    def progress(stage: str, fraction: float) -> None:
        context.progress(0.1 + 0.8 * fraction, stage)

    try:
        check_clips(clips)
        context.progress(0.12, "units")
        units = collect_units(clips, params.action)
        model = train_units(units, action=params.action, variance=params.variance, progress=progress)
        model.info["clips"] = [c.name for c in clips]
        model.info["motion_ids"] = [str(r.id) for r in rows]
        context.progress(0.9, "report")
        report = training_report(model, units, leave_one_take_out=params.leave_one_take_out)
    except MotionModelError as exc:
        raise JobFailed("training-failed", str(exc)) from None
    report["motion_ids"] = [str(r.id) for r in rows]
    stored = models.add(
        MotionModelRow(
            id=model_id,
            job_id=job.id,
            name=params.name or f"{params.action} model",
            action=params.action,
            variance=params.variance,
            n_units=len(units),
            m=model.m,
            n=model.n,
            format_version=FORMAT_VERSION,
            report=report,
            data=model_to_bytes(model),
        )
    )
    # Committed before the job turns succeeded: a crash in between re-runs and finds it.
    context.session.commit()
    return _to_result(stored)
