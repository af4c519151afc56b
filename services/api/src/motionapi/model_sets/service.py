"""Model sets: train (one job, one model per action), list, get by id or name."""

from __future__ import annotations

from sqlalchemy.orm import Session

from motionapi.jobs.service import checked_callback, start_job
from motionapi.model_sets.schemas import ModelSetRequest
from motionstore.base import Page, TaskQueue
from motionstore.callbacks import AllowList
from motionstore.errors import FileProblem, InvalidInput
from motionstore.jobs.tables import Job
from motionstore.model_sets.repository import ModelSetRepository
from motionstore.model_sets.tables import ModelSetRow
from motionstore.model_sets.tasks import TRAIN_MODEL_SET, ActionTraining, TrainModelSetParams
from motionstore.motions.repository import MotionRepository
from motionstore.tenants.tables import Tenant


def _problems(session: Session, tenant: Tenant, request: ModelSetRequest) -> list[FileProblem]:
    """What is wrong with each action before anything is queued (the schema has already
    checked that each is a trainable action; whether the library can train it from these
    clips is the job's to say): an action twice, clips that do not exist."""
    motions = MotionRepository(session, tenant.id)
    seen: set[str] = set()
    out = []
    for k, wanted in enumerate(request.per_action()):
        at = f"actions/{k}" if request.actions else f"labels/{k}"
        if wanted.action in seen:
            out.append(FileProblem(file=at, field="action", reason=f"{wanted.action!r} is given twice"))
        seen.add(wanted.action)
        missing = [str(m) for m in wanted.motion_ids if not motions.exists(m)]
        if missing:
            out.append(
                FileProblem(file=at, field="motion_ids", reason=f"no such motions: {', '.join(missing)}")
            )
        if wanted.label is not None and motions.list(offset=0, limit=1, label=wanted.label).total == 0:
            out.append(
                FileProblem(file=at, field="label", reason=f"no motions have the label {wanted.label!r}")
            )
    return out


def start_training(
    *,
    session: Session,
    queue: TaskQueue,
    tenant: Tenant,
    request: ModelSetRequest,
    callback_allow: AllowList | None = None,
) -> Job:
    """Commit a queued model-set job and send its task (503, and the job failed, if the broker is down)."""
    callback_url = checked_callback(request.callback_url, allow=callback_allow)
    problems = _problems(session, tenant, request)
    if problems:
        shown = "; ".join(f"{p.file}: {p.reason}" for p in problems)
        raise InvalidInput(f"{len(problems)} problem(s) with the actions: {shown}", problems)
    params = TrainModelSetParams(
        actions=[
            ActionTraining(action=a.action, motion_ids=a.motion_ids, label=a.label)
            for a in request.per_action()
        ],
        variance=request.variance,
        name=request.name,
    )
    return start_job(
        session=session,
        queue=queue,
        tenant=tenant,
        task=TRAIN_MODEL_SET,
        params=params,
        callback_url=callback_url,
    )


def list_model_sets(*, session: Session, tenant: Tenant, offset: int, limit: int) -> Page[ModelSetRow]:
    return ModelSetRepository(session, tenant.id).list(offset=offset, limit=limit)


def get_model_set(*, session: Session, tenant: Tenant, key: str) -> ModelSetRow:
    """By id, or by name (the newest set of that name)."""
    return ModelSetRepository(session, tenant.id).find(key)
