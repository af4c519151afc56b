"""The one wrapper every task goes through: claim the job, run its pipeline, record the outcome.

Tasks are as thin as views: ``run_job(job_id, pipeline, ...)``. A delivery for a job that is not
queued (a duplicate, or one already finished) returns at once, so re-delivery does the work once.
"""

from __future__ import annotations

import datetime as dt
import logging
import uuid
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from sqlalchemy.orm import Session, sessionmaker

from motionstore import jobs
from motionstore.blobs import BlobStore
from motionstore.errors import DomainError
from motionstore.jobs.tables import Job

log = logging.getLogger(__name__)


class JobLost(Exception):
    """The job was cancelled, or re-queued to another worker, while we ran it: stop quietly."""


class JobFailed(Exception):
    """A pipeline's way to fail its job with a stable code and a message (and a partial result)."""

    def __init__(self, code: str, message: str, result: dict[str, Any] | None = None) -> None:
        super().__init__(message)
        self.code = code
        self.message = message
        self.result = result


@dataclass
class JobContext:
    """What a pipeline gets: the job row, a session, the blob store, and ``progress``."""

    job: Job
    session: Session
    blobs: BlobStore
    worker: str

    def progress(self, fraction: float, stage: str) -> None:
        """Record progress (0..1) and a heartbeat; raises :class:`JobLost` if the job is no longer ours."""
        if not jobs.report_progress(
            self.session, self.job.id, worker=self.worker, progress=fraction, stage=stage
        ):
            raise JobLost(str(self.job.id))


Pipeline = Callable[[JobContext], dict[str, Any]]


def run_job(
    job_id: uuid.UUID,
    pipeline: Pipeline,
    *,
    sessions: sessionmaker[Session],
    blobs: BlobStore,
    on_finished: Callable[[Job], None] | None = None,
    worker: str | None = None,
    stale_after: dt.timedelta = dt.timedelta(minutes=5),
) -> str:
    """Run ``pipeline`` for ``job_id`` once; returns what happened (for logs and tests):
    ``skipped`` (not queued), ``lost``, ``succeeded`` or ``failed``."""
    worker = worker or jobs.worker_identity()
    with sessions() as session:
        if not jobs.claim(session, job_id, worker=worker, stale_after=stale_after):
            job = session.get(Job, job_id)
            log.info("job %s not claimable (%s): skipping delivery", job_id, job.state if job else "missing")
            return "skipped"
        job = session.get_one(Job, job_id)
        context = JobContext(job=job, session=session, blobs=blobs, worker=worker)
        try:
            result = pipeline(context)
        except JobLost:
            session.rollback()
            job = session.get_one(Job, job_id, populate_existing=True)
            log.info("job %s was %s while running", job_id, job.state)
            if job.state == jobs.JobState.CANCELLED and on_finished is not None:
                on_finished(job)  # cancelled under us: the callback still hears that it ended
            return "lost"
        except JobFailed as exc:
            session.rollback()
            outcome = "failed"
            jobs.fail(session, job_id, code=exc.code, message=exc.message, worker=worker, result=exc.result)
        except DomainError as exc:
            session.rollback()
            outcome = "failed"
            jobs.fail(session, job_id, code=exc.code, message=exc.detail, worker=worker)
        except Exception as exc:
            log.exception("job %s crashed", job_id)
            session.rollback()
            outcome = "failed"
            jobs.fail(session, job_id, code="internal", message=f"{type(exc).__name__}: {exc}", worker=worker)
        else:
            outcome = "succeeded" if jobs.succeed(session, job_id, worker=worker, result=result) else "lost"
        finished = session.get_one(Job, job_id)
        if on_finished is not None and outcome != "lost":
            on_finished(finished)
        return outcome
