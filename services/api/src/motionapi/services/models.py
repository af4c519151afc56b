"""Deformable motion models: train (a job), list, read the report, synthesise (synchronously,
from a per-process cache), list units, label keyframes."""

from __future__ import annotations

import math
import threading
import uuid
from collections import OrderedDict
from typing import Any

import numpy as np
from sqlalchemy.orm import Session

from motionapi.schemas.models import KeyframesBody, SynthesizeRequest, TrainRequest
from motionapi.services.jobs import enqueue
from motionmodel.core.motion import Motion as MotionClip
from motionmodel.errors import MotionModelError
from motionmodel.io.bvh import format_bvh
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.generate import generate
from motionmodel.model.storage import model_from_bytes
from motionstore import jobs
from motionstore.base import Page, TaskQueue
from motionstore.errors import FileProblem, InvalidInput
from motionstore.jobs.tables import Job
from motionstore.motion_models.repository import MotionModelRepository
from motionstore.motion_models.tables import MotionModelRow
from motionstore.motion_models.tasks import TRAIN_MODEL, TrainModelParams
from motionstore.motions.repository import KeyframeRepository, MotionRepository
from motionstore.tenants.tables import Tenant

CACHE_SIZE = 16


class ModelCache:
    """Loaded models by id, least recently used dropped past ``size``. Models never change once
    stored, so an entry is valid for as long as the row exists (the tenant check comes first)."""

    def __init__(self, size: int = CACHE_SIZE) -> None:
        self.size = size
        self._models: OrderedDict[uuid.UUID, DeformableModel] = OrderedDict()
        self._lock = threading.Lock()
        self.loads = 0

    def get(self, model_id: uuid.UUID, load: Any) -> DeformableModel:
        with self._lock:
            if model_id in self._models:
                self._models.move_to_end(model_id)
                return self._models[model_id]
        model = load()
        with self._lock:
            self.loads += 1
            self._models[model_id] = model
            while len(self._models) > self.size:
                self._models.popitem(last=False)
        return model


CACHE = ModelCache()


def start_training(*, session: Session, queue: TaskQueue, tenant: Tenant, request: TrainRequest) -> Job:
    """Commit a queued training job and send its task (503, and the job failed, if the broker is down)."""
    if request.callback_url is not None and not request.callback_url.startswith(("http://", "https://")):
        raise InvalidInput(
            "callback_url must be an http(s) URL", [FileProblem(file="callback_url", reason="not http(s)")]
        )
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
    job = jobs.create_job(
        session,
        job_id=uuid.uuid4(),
        tenant_id=tenant.id,
        kind=TRAIN_MODEL.kind,
        params=params.model_dump(mode="json"),
        callback_url=request.callback_url,
    )
    enqueue(session=session, queue=queue, task=TRAIN_MODEL, job=job)
    return job


def list_models(
    *, session: Session, tenant: Tenant, offset: int, limit: int, action: str | None = None
) -> Page:
    return MotionModelRepository(session, tenant.id).list(offset=offset, limit=limit, action=action)


def get_model(*, session: Session, tenant: Tenant, model_id: uuid.UUID) -> MotionModelRow:
    return MotionModelRepository(session, tenant.id).get(model_id)


def loaded_model(*, session: Session, tenant: Tenant, model_id: uuid.UUID) -> DeformableModel:
    """The model, from the cache or (once per process) from its stored arrays."""
    repo = MotionModelRepository(session, tenant.id)
    if not repo.exists(model_id):
        repo.get(model_id)  # raises NotFound with the usual message
    return CACHE.get(
        model_id, lambda: model_from_bytes(repo.get(model_id, with_data=True).data, source=str(model_id))
    )


def synthesize(
    *, session: Session, tenant: Tenant, model_id: uuid.UUID, request: SynthesizeRequest
) -> tuple[str, dict[str, Any]]:
    """BVH text of the synthesised motion (character 1; a K-character model's others follow as
    further BVH documents only through the library) and facts about it."""
    motions, facts = synthesize_motions(session=session, tenant=tenant, model_id=model_id, request=request)
    return format_bvh(motions[0]), facts


def synthesize_motions(
    *, session: Session, tenant: Tenant, model_id: uuid.UUID, request: SynthesizeRequest
) -> tuple[list[MotionClip], dict[str, Any]]:
    """Every synthesised character (one per character of the model) and facts about them."""
    model = loaded_model(session=session, tenant=tenant, model_id=model_id)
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
        )
    except MotionModelError as exc:
        raise InvalidInput(str(exc), [FileProblem(file="body", reason=str(exc))]) from None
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
