"""Model-set training: one model per action from its clips, all checked to chain (one skeleton,
one frame rate), stored with the set in one transaction.

Every action is trained even after one fails, so the job's error names every action that
failed and why; then nothing is stored. Ids are ``uuid5(job id, ...)`` and the set's row
carries the job id (unique), so a re-delivered job returns the set it already stored.
"""

from __future__ import annotations

import uuid
from typing import Any

from motionmodel.errors import MotionModelError
from motionmodel.model.deformable import DeformableModel
from motionmodel.semantics.planner import ModelSet
from motionstore.model_sets.repository import ModelSetRepository
from motionstore.model_sets.tables import ModelSetRow
from motionstore.model_sets.tasks import ActionTraining, TrainModelSetParams
from motionstore.motion_models.repository import MotionModelRepository
from motionstore.motion_models.tables import MotionModelRow
from motionworker.pipelines.train_model import load_clips, select_motions, trained_row
from motionworker.runner import JobContext, JobFailed


def set_id_for(job_id: uuid.UUID) -> uuid.UUID:
    return uuid.uuid5(job_id, "model-set")


def model_id_for(job_id: uuid.UUID, action: str) -> uuid.UUID:
    return uuid.uuid5(job_id, f"model:{action}")


def _result(row: ModelSetRow) -> dict[str, Any]:
    return {
        "model_set_id": str(row.id),
        "name": row.name,
        "models": {action: str(model_id) for action, model_id in row.model_ids.items()},
    }


def _train_action(
    context: JobContext, params: TrainModelSetParams, k: int, wanted: ActionTraining
) -> tuple[MotionModelRow, DeformableModel]:
    """Action ``k`` of the set trained, its progress inside the k-th share of the job."""
    share = 1.0 / len(params.actions)
    action = wanted.action

    def progress(fraction: float, stage: str) -> None:
        context.progress(min(1.0, share * (k + fraction)), f"{action}: {stage}")

    progress(0.0, "loading clips")
    rows = select_motions(context, motion_ids=wanted.motion_ids, label=wanted.label)
    if not rows:
        raise JobFailed("no-clips", f"no motions with label {wanted.label!r} to train on")
    clips = load_clips(context, rows, lambda f: progress(0.1 * f, "loading clips"))
    return trained_row(
        clips,
        rows,
        model_id=model_id_for(context.job.id, action),
        job_id=None,  # the set's row holds the job; a model's job_id is for single trainings
        action=action,
        variance=params.variance,
        name=f"{params.name or 'model set'}: {action}",
        leave_one_take_out=False,
        progress=lambda stage, f: progress(0.1 + 0.9 * f, stage),
    )


def run(context: JobContext) -> dict[str, Any]:
    job = context.job
    params = TrainModelSetParams.model_validate(job.params)
    sets = ModelSetRepository(context.session, job.tenant_id)
    set_id = set_id_for(job.id)
    if sets.exists(set_id):
        return _result(sets.get(set_id))
    trained: dict[str, tuple[MotionModelRow, DeformableModel]] = {}
    failures: dict[str, str] = {}
    for k, wanted in enumerate(params.actions):
        try:
            trained[wanted.action] = _train_action(context, params, k, wanted)
        except MotionModelError as exc:
            failures[wanted.action] = str(exc)
        except JobFailed as exc:
            failures[wanted.action] = exc.message
    outcome = {
        a: "trained" if a in trained else f"failed: {failures[a]}" for a in (w.action for w in params.actions)
    }
    if failures:
        message = "; ".join(f"{action}: {reason}" for action, reason in failures.items())
        raise JobFailed("training-failed", message, result={"actions": outcome})
    try:
        ModelSet({action: model for action, (_, model) in trained.items()})
    except MotionModelError as exc:
        raise JobFailed("incompatible-models", str(exc), result={"actions": outcome}) from None
    models = MotionModelRepository(context.session, job.tenant_id)
    for row, _ in trained.values():
        models.add(row)
    stored = sets.add(
        set_id=set_id,
        job_id=job.id,
        name=params.name,
        models={action: row.id for action, (row, _) in trained.items()},
    )
    # Committed before the job turns succeeded: a crash in between re-runs and finds it.
    context.session.commit()
    return _result(stored)
