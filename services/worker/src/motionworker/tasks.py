"""Binds each task name of ``motionstore.base.REGISTRY`` to its pipeline (add yours to PIPELINES)."""

from __future__ import annotations

import logging
import uuid
from collections.abc import Callable

from celery import Celery, Task

from motionstore.base import REGISTRY
from motionstore.commands.tasks import RUN_COMMAND
from motionstore.model_sets.tasks import TRAIN_MODEL_SET
from motionstore.motion_models.tasks import TRAIN_MODEL
from motionstore.motions.tasks import IMPORT_MOTIONS
from motionstore.videos.tasks import TRACK_VIDEO
from motionworker.pipelines import import_motions, run_command, track_video, train_model, train_model_set
from motionworker.runner import Pipeline
from motionworker.webhooks import Delivery

log = logging.getLogger(__name__)

PIPELINES: dict[str, Pipeline] = {
    IMPORT_MOTIONS.name: import_motions.run,
    TRAIN_MODEL.name: train_model.run,
    TRAIN_MODEL_SET.name: train_model_set.run,
    RUN_COMMAND.name: run_command.run,
    TRACK_VIDEO.name: track_video.run,
}

RunFn = Callable[[uuid.UUID, Pipeline], str]

# Job callbacks are the worker's own task (the API never sends it): the runner queues one when a
# job with a callback_url ends.
CALLBACK_TASK = "motionmodel.jobs.callback"
CallbackFn = Callable[[uuid.UUID], Delivery | None]


def register_tasks(app: Celery, run: RunFn, pipelines: dict[str, Pipeline] | None = None) -> None:
    """One Celery task per registered name; each only forwards the job id to ``run``.
    ``pipelines`` replaces :data:`PIPELINES` (the worker binds its settings to some)."""
    pipelines = pipelines or PIPELINES
    missing = set(REGISTRY) - set(pipelines)
    if missing:
        raise RuntimeError(f"tasks without a pipeline: {sorted(missing)}")
    for name, pipeline in pipelines.items():

        def task(job_id: str, _pipeline: Pipeline = pipeline) -> str:
            return run(uuid.UUID(job_id), _pipeline)

        app.task(name=name, acks_late=True, reject_on_worker_lost=True, ignore_result=True)(task)


def register_callback_task(
    app: Celery, deliver: CallbackFn, *, max_attempts: int, backoff: Callable[[int], float]
) -> None:
    """The callback task: one attempt per run; a retryable failure is retried after
    ``backoff(attempt)`` seconds until ``max_attempts``, then given up with a warning."""

    @app.task(name=CALLBACK_TASK, bind=True, acks_late=True, ignore_result=True, max_retries=max_attempts - 1)
    def callback(self: Task, job_id: str) -> str:
        outcome = deliver(uuid.UUID(job_id))
        if outcome is None or outcome.delivered:
            return "delivered" if outcome else "none"
        attempt = self.request.retries + 1
        if outcome.retry and attempt < max_attempts:
            log.info("callback of job %s: attempt %d failed (%s); retrying", job_id, attempt, outcome.detail)
            raise self.retry(countdown=backoff(attempt))
        log.warning("callback of job %s given up after %d attempt(s): %s", job_id, attempt, outcome.detail)
        return "given-up"
