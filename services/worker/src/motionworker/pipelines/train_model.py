"""Model training: the job's clips -> units (gait cycles, or one unit per take of any other
action) -> alignment -> PCA -> knobs -> one stored model.

The model's id is ``uuid5(job id, "model")`` and its row carries the job id (unique), so a
re-delivered job finds the model it already stored and returns it instead of training again.
"""

from __future__ import annotations

import uuid
from collections.abc import Callable
from typing import Any

from motionmodel.core.motion import Motion
from motionmodel.errors import ModelError, MotionModelError
from motionmodel.io.bvh import read_bvh
from motionmodel.model.actions import train_action
from motionmodel.model.deformable import FORMAT_VERSION, DeformableModel
from motionmodel.model.report import action_report, training_report
from motionmodel.model.storage import model_to_bytes
from motionmodel.model.training import check_clips, select_gait_units, train_units
from motionmodel.model.units import GAIT_ACTIONS
from motionmodel.semantics.trainable import TRAINABLE_ACTIONS
from motionstore.errors import NotFound
from motionstore.motion_models.repository import MotionModelRepository
from motionstore.motion_models.tables import MotionModelRow
from motionstore.motion_models.tasks import TrainModelParams
from motionstore.motions.repository import MotionRepository
from motionstore.motions.tables import Motion as MotionRow
from motionworker.runner import JobContext, JobFailed

MAX_CLIPS = 500
Progress = Callable[[str, float], None]


def model_id_for(job_id: uuid.UUID) -> uuid.UUID:
    return uuid.uuid5(job_id, "model")


def select_motions(context: JobContext, *, motion_ids: list[uuid.UUID], label: str | None) -> list[MotionRow]:
    """The motions to train on: these ids (each must exist), or every motion with ``label``."""
    repo = MotionRepository(context.session, context.job.tenant_id)
    if motion_ids:
        rows = []
        for motion_id in motion_ids:
            try:
                rows.append(repo.get(motion_id))
            except NotFound:
                raise JobFailed(
                    "motion-not-found", f"motion {motion_id} does not exist (or was deleted)"
                ) from None
        return rows
    page = repo.list(offset=0, limit=MAX_CLIPS + 1, label=label)
    if page.total > MAX_CLIPS:
        raise JobFailed("too-many-clips", f"{page.total} motions match; train on at most {MAX_CLIPS}")
    return list(page.items)


def load_clips(context: JobContext, rows: list[MotionRow], progress: Callable[[float], None]) -> list[Motion]:
    """The rows' clips read from the blob store; ``progress`` hears the fraction read."""
    clips: list[Motion] = []
    for i, motion_row in enumerate(rows):
        clips.append(read_bvh(context.blobs.get(motion_row.blob_key)).with_arrays(name=motion_row.name))
        progress((i + 1) / len(rows))
    return clips


def _gait_model(
    clips: list[Motion], action: str, variance: float, leave_one_take_out: bool, progress: Progress
) -> tuple[DeformableModel, dict[str, Any]]:
    """A gait's model from its cycles, and its training report."""
    progress("units", 0.02)
    selection = select_gait_units(clips, action)
    units = selection.units
    model = train_units(
        units, action=action, variance=variance, progress=lambda s, f: progress(s, 0.9 * f), takes=clips
    )
    model.info["groups"] = selection.groups
    model.info["left_out"] = selection.left_out
    progress("report", 0.9)
    return model, training_report(model, units, leave_one_take_out=leave_one_take_out)


def _action_model(
    clips: list[Motion], action: str, variance: float, progress: Progress
) -> tuple[DeformableModel, dict[str, Any]]:
    """A non-cyclic action's model (one unit per take), and its report (``few_takes`` and
    what it left out)."""
    progress("units", 0.02)
    model = train_action(clips, action, variance=variance, progress=lambda s, f: progress(s, 0.9 * f))
    progress("report", 0.9)
    return model, action_report(model)


def trained_row(
    clips: list[Motion],
    rows: list[MotionRow],
    *,
    model_id: uuid.UUID,
    job_id: uuid.UUID | None,
    action: str,
    variance: float,
    name: str,
    leave_one_take_out: bool,
    progress: Progress,
) -> tuple[MotionModelRow, DeformableModel]:
    """One model of ``action`` trained on ``clips``, and its row ready to add (raises the
    library's MotionModelError). ``progress`` hears each stage with the fraction done of
    training and report."""
    if action not in TRAINABLE_ACTIONS:  # the API checked; a job queued by other means may not be
        raise ModelError(f"unknown action {action!r}: one of {', '.join(TRAINABLE_ACTIONS)}")
    check_clips(clips)
    if action in GAIT_ACTIONS:
        model, report = _gait_model(clips, action, variance, leave_one_take_out, progress)
    else:
        model, report = _action_model(clips, action, variance, progress)
    model.info["clips"] = [c.name for c in clips]
    model.info["motion_ids"] = [str(r.id) for r in rows]
    report["motion_ids"] = [str(r.id) for r in rows]
    row = MotionModelRow(
        id=model_id,
        job_id=job_id,
        name=name or f"{action} model",
        action=action,
        variance=variance,
        n_units=int(report["units"]),
        m=model.m,
        n=model.n,
        format_version=FORMAT_VERSION,
        report=report,
        data=model_to_bytes(model),
    )
    return row, model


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
    rows = select_motions(context, motion_ids=params.motion_ids, label=params.label)
    if not rows:
        raise JobFailed("no-clips", f"no motions with label {params.label!r} to train on")
    clips = load_clips(context, rows, lambda f: context.progress(0.1 * f, "loading clips"))
    try:
        row, _ = trained_row(
            clips,
            rows,
            model_id=model_id,
            job_id=job.id,
            action=params.action,
            variance=params.variance,
            name=params.name,
            leave_one_take_out=params.leave_one_take_out,
            progress=lambda stage, f: context.progress(0.1 + 0.9 * f, stage),
        )
    except MotionModelError as exc:
        raise JobFailed("training-failed", str(exc)) from None
    stored = models.add(row)
    # Committed before the job turns succeeded: a crash in between re-runs and finds it.
    context.session.commit()
    return _to_result(stored)
