"""Deformable motion models: train (a job), list, read the report, synthesise (synchronously,
from the runtime's model cache), list units."""

from __future__ import annotations

import math
import uuid
from collections.abc import Callable
from typing import Any

import numpy as np
from sqlalchemy import Engine
from sqlalchemy.orm import Session

from motionapi.jobs.service import checked_callback, start_job
from motionapi.motion_models.cache import ModelCache
from motionapi.motion_models.schemas import SynthesizeRequest, TrainRequest
from motionapi.uploads import bad_file
from motionmodel.analysis.quality import QualityReport
from motionmodel.core.motion import Motion as MotionClip
from motionmodel.errors import MotionModelError, UnnaturalMotionError
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.generate import generate
from motionmodel.model.storage import model_from_bytes
from motionstore.base import Page, TaskQueue
from motionstore.callbacks import AllowList
from motionstore.errors import FileProblem, InvalidInput, NotFound, UnnaturalOutput
from motionstore.jobs.tables import Job
from motionstore.motion_models.repository import MotionModelRepository, model_exists
from motionstore.motion_models.tables import MotionModelRow
from motionstore.motion_models.tasks import TRAIN_MODEL, TrainModelParams
from motionstore.motions.repository import MotionRepository
from motionstore.tenants.tables import Tenant


def start_training(
    *,
    session: Session,
    queue: TaskQueue,
    tenant: Tenant,
    request: TrainRequest,
    callback_allow: AllowList | None = None,
) -> Job:
    """Commit a queued training job and send its task (503, and the job failed, if the broker is down)."""
    callback_url = checked_callback(request.callback_url, allow=callback_allow)
    motions = MotionRepository(session, tenant.id)
    missing = [str(m) for m in request.motion_ids if not motions.exists(m)]
    if missing:
        raise InvalidInput(
            f"{len(missing)} of the motions do not exist",
            [FileProblem(file=m, reason="no such motion") for m in missing],
        )
    if request.label is not None and motions.list(offset=0, limit=1, label=request.label).total == 0:
        raise InvalidInput(
            f"no motions have the label {request.label!r}",
            [FileProblem(file="label", reason="matches no motion")],
        )
    params = TrainModelParams(
        motion_ids=request.motion_ids,
        label=request.label,
        action=request.action,
        variance=request.variance,
        name=request.name,
        leave_one_take_out=request.leave_one_take_out,
    )
    return start_job(
        session=session,
        queue=queue,
        tenant=tenant,
        task=TRAIN_MODEL,
        params=params,
        callback_url=callback_url,
    )


def list_models(
    *, session: Session, tenant: Tenant, offset: int, limit: int, action: str | None = None
) -> Page:
    return MotionModelRepository(session, tenant.id).list(offset=offset, limit=limit, action=action)


def get_model(*, session: Session, tenant: Tenant, model_id: uuid.UUID) -> MotionModelRow:
    return MotionModelRepository(session, tenant.id).get(model_id)


def loaded_model(
    *,
    session: Session,
    cache: ModelCache,
    tenant: Tenant,
    model_id: uuid.UUID,
    owned: bool = False,
    reads: Engine | None = None,
) -> DeformableModel:
    """The model, from the cache or (once per process) from its stored arrays. Unless ``owned``
    (the caller already read it as the tenant's, a member of the tenant's set), first asks
    whether the tenant has it, in one autocommit statement on ``reads`` when given: a cached
    model then costs no session transaction at all."""
    if not owned:
        if reads is None:
            exists = MotionModelRepository(session, tenant.id).exists(model_id)
        else:
            with reads.connect() as connection:
                exists = model_exists(connection, tenant_id=tenant.id, model_id=model_id)
        if not exists:
            raise NotFound(f"no model {model_id}")

    def load() -> DeformableModel:
        row = MotionModelRepository(session, tenant.id).get(model_id, with_data=True)
        return model_from_bytes(row.data, source=str(model_id))

    model = cache.get(model_id, load)
    # End the read transaction (if any): the connection goes back to the pool before synthesis runs.
    if session.in_transaction():
        session.commit()
    return model


def synthesize_motions(
    *,
    sessions: Callable[[], Session],
    reads: Engine,
    cache: ModelCache,
    tenant: Tenant,
    model_id: uuid.UUID,
    request: SynthesizeRequest,
) -> tuple[list[MotionClip], dict[str, Any]]:
    """Every synthesised character (one per character of the model) and facts about them. A
    session is made from ``sessions`` for the model's check; it touches the database only when
    the model is not in ``cache`` (making one does no I/O)."""
    with sessions() as session:
        model = loaded_model(session=session, reads=reads, cache=cache, tenant=tenant, model_id=model_id)
    try:
        result = generate(
            model,
            knobs=request.knobs or None,
            alpha=request.alpha,
            beta=request.beta,
            rng=np.random.default_rng(request.seed) if request.seed is not None else None,
            cycles=request.cycles,
            steps=request.steps,
            lead=request.lead,
            to=request.to,
            end_heading_deg=request.heading,
            duration=request.duration,
            start=request.start,
            start_heading_deg=request.start_heading,
            allow_unnatural=request.allow_unnatural,
        )
    except UnnaturalMotionError as exc:
        report = exc.report if isinstance(exc.report, QualityReport) else None
        raise UnnaturalOutput(str(exc), report.to_dict() if report is not None else {}) from None
    except MotionModelError as exc:
        raise bad_file("body", exc) from None
    motion = result.motions[0]
    facts: dict[str, Any] = {
        "frames": motion.n_frames,
        "fps": motion.fps,
        "pieces": len(result.pieces),
        "characters": len(result.motions),
        "mahalanobis": result.meta.get("mahalanobis"),
    }
    errors = result.meta.get("constraint_errors")
    if isinstance(errors, dict):
        facts["constraint_errors"] = {k: float(v) for k, v in errors.items() if math.isfinite(v)}
    if result.quality is not None:
        facts["quality"] = result.quality.to_dict()
    return list(result.motions), facts


def list_units(*, session: Session, tenant: Tenant) -> list[dict[str, Any]]:
    """The units the tenant's models were trained on, newest model first."""
    page = MotionModelRepository(session, tenant.id).list(offset=0, limit=500)
    out = []
    for row in page.items:
        report = row.report
        out.append(
            {
                "action": row.action,
                "label_sequence": list(report.get("label_sequence", [])),
                "instances": row.n_units,
                "takes": int(report.get("takes", 0)),
                "model_id": row.id,
            }
        )
    return out
