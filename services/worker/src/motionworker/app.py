"""The Celery app: ``celery -A motionworker.app worker --concurrency 1``.

On start, and every ``MOTIONMODEL_REAP_INTERVAL_S`` after, the worker re-queues the jobs of
workers that died (the job row is the truth; the broker may or may not still hold their
message); it consumes one message at a time.
"""

from __future__ import annotations

import datetime as dt
import functools
import logging
import uuid
from typing import Any

from celery import Celery
from celery.signals import worker_process_init, worker_ready, worker_shutdown

from motionmodel.core import kernels
from motionstore import jobs
from motionstore.base import JobMessage, celery_config, spec_for_kind, utcnow
from motionstore.blobs import blob_store_from_url
from motionstore.commands.tasks import RUN_COMMAND
from motionstore.db import make_engine, make_sessionmaker
from motionstore.jobs.tables import Job
from motionstore.motions import ingest
from motionstore.motions.tasks import IMPORT_MOTIONS
from motionstore.tenants.tables import Tenant
from motionworker import clips, webhooks
from motionworker.pipelines import import_motions, run_command
from motionworker.reaper import PeriodicReaper
from motionworker.runner import Pipeline, run_job
from motionworker.settings import WorkerSettings, load_settings
from motionworker.tasks import CALLBACK_TASK, PIPELINES, register_callback_task, register_tasks

log = logging.getLogger(__name__)


class Worker:
    """Process-wide state: engine, sessions, blob store, the Celery app."""

    def __init__(self, settings: WorkerSettings) -> None:
        self.settings = settings
        self.engine = make_engine(settings.database_url, **settings.engine_options())
        self.sessions = make_sessionmaker(self.engine)
        self.blobs = blob_store_from_url(settings.blob_store, engine=self.engine)
        self.celery = Celery("motionworker", set_as_current=True)
        self.celery.conf.update(celery_config(settings.broker_url))
        limits = import_motions.ImportLimits(
            member_bytes=settings.batch_member_max_bytes,
            member_memory_bytes=settings.batch_member_memory_bytes,
            member_timeout_s=settings.batch_member_timeout_s,
            quota_bytes=settings.tenant_quota_bytes or None,
        )
        bound: Pipeline = functools.partial(import_motions.run, limits=limits)
        commands: Pipeline = functools.partial(
            run_command.run, quota_bytes=settings.tenant_quota_bytes or None
        )
        pipelines = {**PIPELINES, IMPORT_MOTIONS.name: bound, RUN_COMMAND.name: commands}
        register_tasks(self.celery, self.run, pipelines)
        register_callback_task(
            self.celery,
            self.callback,
            max_attempts=settings.webhook_max_attempts,
            backoff=lambda attempt: webhooks.backoff_s(
                attempt, base_s=settings.webhook_backoff_s, cap_s=settings.webhook_backoff_cap_s
            ),
        )

    def run(self, job_id: uuid.UUID, pipeline: Pipeline) -> str:
        return run_job(
            job_id,
            pipeline,
            sessions=self.sessions,
            blobs=self.blobs,
            on_finished=self.finished,
            stale_after=dt.timedelta(seconds=self.settings.job_stale_after_s),
            max_attempts=self.settings.job_max_attempts,
        )

    def finished(self, job: Job) -> None:
        """A job ended here: delete its upload (unless kept for a while) and queue its callback."""
        if job.kind == IMPORT_MOTIONS.kind and self.settings.upload_retention_s == 0:
            with self.sessions() as session:
                ingest.discard_batch_upload(session, self.blobs, job)
        self.notify(job)

    def notify(self, job: Job) -> None:
        """Queue the job's callback (its own task: delivery never holds this pipeline)."""
        if job.callback_url:
            self.celery.send_task(CALLBACK_TASK, kwargs={"job_id": str(job.id)}, queue="default")

    def callback(self, job_id: uuid.UUID) -> webhooks.Delivery | None:
        """One delivery attempt of a finished job's callback (None: no callback to send)."""
        with self.sessions() as session:
            job = session.get(Job, job_id)
            if job is None or not job.callback_url:
                return None
            tenant = session.get_one(Tenant, job.tenant_id)
            url, event, secret = job.callback_url, webhooks.job_event(job), tenant.webhook_secret
        return webhooks.deliver(
            url,
            event,
            secret=secret.encode(),
            timeout_s=self.settings.webhook_timeout_s,
            allow=self.settings.callback_allow_list(),
        )

    def resend(self, job: Job) -> None:
        spec = spec_for_kind(job.kind)
        self.celery.send_task(
            spec.name, kwargs=JobMessage(job_id=job.id).model_dump(mode="json"), queue=spec.queue
        )

    def reap(self) -> list[uuid.UUID]:
        """Re-queue jobs whose worker died and re-send their tasks."""
        with self.sessions() as session:
            sent = jobs.requeue_abandoned(
                session, stale_after=dt.timedelta(seconds=self.settings.job_stale_after_s), resend=self.resend
            )
            # Uploads past their retention, and those of jobs cancelled before a worker saw them.
            cutoff = utcnow() - dt.timedelta(seconds=self.settings.upload_retention_s)
            swept = ingest.sweep_batch_uploads(session, self.blobs, finished_before=cutoff)
        if swept:
            log.info("deleted %d batch upload(s) of finished jobs", swept)
        if sent:
            log.warning("re-queued %d abandoned job(s): %s", len(sent), ", ".join(map(str, sent)))
        return sent


worker = Worker(load_settings())
app = worker.celery


@worker_process_init.connect
def _fresh_connections_after_fork(**_: Any) -> None:
    # A forked pool process must not share the parent's database connections.
    worker.engine.dispose(close=False)
    kernels.warm_up()  # compile (or load) the numba kernels before the first job, not during it
    from motionmodel.analysis import contact_kernels  # numba: imported here, not with the app
    from motionmodel.io import decimal_text

    contact_kernels.warm_up()
    decimal_text.warm_up()
    clips.warm_up()  # and import what parsing needs, so forked parser children start warm


_reaper = PeriodicReaper(worker.reap, worker.settings.reap_interval_s)


@worker_ready.connect
def _reap_on_start(**_: Any) -> None:
    if worker.settings.reap_on_start:
        worker.reap()
    _reaper.start()


@worker_shutdown.connect
def _stop_reaping(**_: Any) -> None:
    _reaper.stop()
