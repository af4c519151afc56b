"""The one wrapper every task goes through: claim the job, run its pipeline, record the outcome.

Tasks are as thin as views: ``run_job(job_id, pipeline, ...)``. A delivery for a job that is not
queued (a duplicate, or one already finished) returns at once, so re-delivery does the work once.
"""

from __future__ import annotations

import datetime as dt
import logging
import time
import uuid
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from sqlalchemy import text
from sqlalchemy.exc import DBAPIError, OperationalError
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


def _lost_database(exc: BaseException) -> bool:
    """Whether ``exc`` is the database connection going away (a restart), not a bug."""
    return isinstance(exc, OperationalError) or (isinstance(exc, DBAPIError) and exc.connection_invalidated)


def _database_back(sessions: sessionmaker[Session], *, within: dt.timedelta) -> bool:
    """Wait (checking every second) until the database answers again; False after ``within``."""
    deadline = time.monotonic() + within.total_seconds()
    while time.monotonic() < deadline:
        try:
            with sessions() as session:
                session.execute(text("SELECT 1"))
            return True
        except DBAPIError:
            time.sleep(1.0)
    return False


def run_job(
    job_id: uuid.UUID,
    pipeline: Pipeline,
    *,
    sessions: sessionmaker[Session],
    blobs: BlobStore,
    on_finished: Callable[[Job], None] | None = None,
    worker: str | None = None,
    stale_after: dt.timedelta = dt.timedelta(minutes=5),
    max_attempts: int = 3,
) -> str:
    """Run ``pipeline`` for ``job_id`` once; returns what happened (for logs and tests):
    ``skipped`` (not queued), ``lost``, ``succeeded`` or ``failed``.

    A job claimed more than ``max_attempts`` times (its worker died each time: a poison job,
    such as one whose input exhausts memory) is failed with ``attempts-exhausted`` instead of
    being run again."""
    worker = worker or jobs.worker_identity()
    with sessions() as session:
        if not jobs.claim(session, job_id, worker=worker, stale_after=stale_after):
            job = session.get(Job, job_id)
            log.info("job %s not claimable (%s): skipping delivery", job_id, job.state if job else "missing")
            return "skipped"
        job = session.get_one(Job, job_id)
        if job.attempts > max_attempts:
            message = (
                f"started {job.attempts} times and its worker died every time "
                f"(last stage: {job.stage or 'none'}); not retried after {max_attempts} attempts"
            )
            log.warning("job %s: %s", job_id, message)
            jobs.fail(session, job_id, code="attempts-exhausted", message=message, worker=worker)
            if on_finished is not None:
                on_finished(session.get_one(Job, job_id))
            return "failed"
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
            if _lost_database(exc) and _database_back(sessions, within=stale_after):
                # The database restarted under us: the work so far is committed clip by clip and
                # the pipeline skips it, so take the job up again rather than fail it.
                log.warning("job %s: database connection lost (%s); running it again", job_id, exc)
                with sessions() as fresh:
                    jobs.requeue(fresh, job_id, worker=worker)
                return run_job(
                    job_id,
                    pipeline,
                    sessions=sessions,
                    blobs=blobs,
                    on_finished=on_finished,
                    worker=worker,
                    stale_after=stale_after,
                    max_attempts=max_attempts,
                )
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
