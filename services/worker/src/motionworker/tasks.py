"""Binds each task name of ``motionstore.base.REGISTRY`` to its pipeline (add yours to PIPELINES)."""

from __future__ import annotations

import uuid
from collections.abc import Callable

from celery import Celery

from motionstore.base import REGISTRY
from motionstore.motion_models.tasks import TRAIN_MODEL
from motionstore.motions.tasks import IMPORT_MOTIONS
from motionstore.videos.tasks import TRACK_VIDEO
from motionworker.pipelines import import_motions, track_video, train_model
from motionworker.runner import Pipeline

PIPELINES: dict[str, Pipeline] = {
    IMPORT_MOTIONS.name: import_motions.run,
    TRAIN_MODEL.name: train_model.run,
    TRACK_VIDEO.name: track_video.run,
}

RunFn = Callable[[uuid.UUID, Pipeline], str]


def register_tasks(app: Celery, run: RunFn) -> None:
    """One Celery task per registered name; each only forwards the job id to ``run``."""
    missing = set(REGISTRY) - set(PIPELINES)
    if missing:
        raise RuntimeError(f"tasks without a pipeline: {sorted(missing)}")
    for name, pipeline in PIPELINES.items():

        def task(job_id: str, _pipeline: Pipeline = pipeline) -> str:
            return run(uuid.UUID(job_id), _pipeline)

        app.task(name=name, acks_late=True, reject_on_worker_lost=True, ignore_result=True)(task)
