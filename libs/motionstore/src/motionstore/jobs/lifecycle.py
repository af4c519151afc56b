"""The job state machine: the only code that changes a job's ``state``.

::

    queued --claim--> running --succeed--> succeeded
      |                 |  \\--fail------> failed
      |                 |   \\--requeue--> queued      (its worker died; the reaper puts it back)
      \\--cancel--------+-----cancel-----> cancelled

Every transition is a compare-and-set ``UPDATE ... WHERE state = <expected>``, so two deliveries
of the same task racing for one job cannot both claim it, on SQLite or on Postgres.
"""

from __future__ import annotations

import datetime as dt
import os
import socket
import uuid
from collections.abc import Callable, Iterable
from enum import StrEnum
from typing import Any

from sqlalchemy import select, update
from sqlalchemy.orm import Session

from motionstore.base import utcnow
from motionstore.jobs.tables import Job


class JobState(StrEnum):
    QUEUED = "queued"
    RUNNING = "running"
    SUCCEEDED = "succeeded"
    FAILED = "failed"
    CANCELLED = "cancelled"


FINAL_STATES = frozenset({JobState.SUCCEEDED, JobState.FAILED, JobState.CANCELLED})

ALLOWED: dict[JobState, frozenset[JobState]] = {
    JobState.QUEUED: frozenset({JobState.RUNNING, JobState.CANCELLED, JobState.FAILED}),
    JobState.RUNNING: frozenset({JobState.SUCCEEDED, JobState.FAILED, JobState.CANCELLED, JobState.QUEUED}),
    JobState.SUCCEEDED: frozenset(),
    JobState.FAILED: frozenset(),
    JobState.CANCELLED: frozenset(),
}


class IllegalTransition(ValueError):
    """A transition the state machine does not allow (for example succeeded -> running)."""


def worker_identity() -> str:
    """``host:pid`` of the calling process: the owner recorded on a running job."""
    return f"{socket.gethostname()}:{os.getpid()}"


def _transition(
    session: Session,
    job_id: uuid.UUID,
    *,
    source: Iterable[JobState],
    target: JobState,
    expect_worker: str | None = None,
    **values: Any,
) -> bool:
    """Move ``job_id`` from one of ``source`` to ``target`` if it is still there; commit.

    Returns whether the row changed. The check and the write are one statement, which is
    what makes concurrent callers safe.
    """
    sources = list(source)
    for s in sources:
        if target not in ALLOWED[s]:
            raise IllegalTransition(f"job state {s} -> {target} is not allowed")
    now = utcnow()
    stmt = update(Job).where(Job.id == job_id, Job.state.in_([str(s) for s in sources]))
    if expect_worker is not None:
        stmt = stmt.where(Job.worker == expect_worker)
    if target in FINAL_STATES:
        values.setdefault("finished_at", now)
    result = session.execute(
        stmt.values(state=str(target), updated_at=now, **values).execution_options(synchronize_session=False)
    )
    session.commit()
    # The UPDATE bypassed the identity map: drop cached rows so readers see the new state.
    session.expire_all()
    return bool(result.rowcount)  # type: ignore[attr-defined]


def create_job(
    session: Session,
    *,
    tenant_id: uuid.UUID,
    kind: str,
    params: dict[str, Any],
    callback_url: str | None = None,
    job_id: uuid.UUID | None = None,
) -> Job:
    """A new queued job, committed (so a worker can see it before the task is sent)."""
    job = Job(
        id=job_id or uuid.uuid4(),
        tenant_id=tenant_id,
        kind=kind,
        state=str(JobState.QUEUED),
        params=params,
        callback_url=callback_url,
    )
    session.add(job)
    session.commit()
    return job


def claim(
    session: Session, job_id: uuid.UUID, *, worker: str, stale_after: dt.timedelta | None = None
) -> bool:
    """Take a queued job for ``worker`` (running, attempts + 1). False if someone else has it.

    With ``stale_after``, a running job whose worker is gone (see :func:`is_abandoned`) is taken
    over too: that is the redelivery Celery makes after a pool process was killed mid-task.
    """
    now = utcnow()
    job = session.get(Job, job_id, populate_existing=True)
    if job is None:
        return False
    if (
        stale_after is not None
        and job.worker is not None
        and is_abandoned(job, now=now, stale_after=stale_after)
        and requeue(session, job_id, worker=job.worker)
    ):
        job = session.get_one(Job, job_id, populate_existing=True)
    return _transition(
        session,
        job_id,
        source=[JobState.QUEUED],
        target=JobState.RUNNING,
        worker=worker,
        attempts=job.attempts + 1,
        started_at=job.started_at or now,
        heartbeat_at=now,
        progress=job.progress,
    )


def report_progress(
    session: Session, job_id: uuid.UUID, *, worker: str, progress: float, stage: str | None = None
) -> bool:
    """Record progress (0..1) and a heartbeat. False when the job is no longer ours (cancelled,
    or re-queued after we were presumed dead): the caller should stop working on it."""
    now = utcnow()
    result = session.execute(
        update(Job)
        .where(Job.id == job_id, Job.state == str(JobState.RUNNING), Job.worker == worker)
        .values(progress=min(max(progress, 0.0), 1.0), stage=stage, heartbeat_at=now, updated_at=now)
        .execution_options(synchronize_session=False)
    )
    session.commit()
    # The UPDATE bypassed the identity map: drop cached rows so readers see the new state.
    session.expire_all()
    return bool(result.rowcount)  # type: ignore[attr-defined]


def succeed(session: Session, job_id: uuid.UUID, *, worker: str, result: dict[str, Any]) -> bool:
    """Mark a running job of ``worker`` succeeded with its result reference."""
    return _transition(
        session,
        job_id,
        source=[JobState.RUNNING],
        target=JobState.SUCCEEDED,
        expect_worker=worker,
        result=result,
        progress=1.0,
        stage="done",
    )


def fail(
    session: Session,
    job_id: uuid.UUID,
    *,
    code: str,
    message: str,
    worker: str | None = None,
    result: dict[str, Any] | None = None,
) -> bool:
    """Mark a queued or running job failed with a stable ``code`` and a human ``message``."""
    return _transition(
        session,
        job_id,
        source=[JobState.QUEUED, JobState.RUNNING],
        target=JobState.FAILED,
        expect_worker=worker,
        error_code=code,
        error_message=message,
        result=result,
    )


def cancel(session: Session, job_id: uuid.UUID) -> bool:
    """Cancel a job that has not finished. A running task notices at its next progress report."""
    return _transition(
        session,
        job_id,
        source=[JobState.QUEUED, JobState.RUNNING],
        target=JobState.CANCELLED,
        stage="cancelled",
    )


def requeue(session: Session, job_id: uuid.UUID, *, worker: str) -> bool:
    """Put a running job whose ``worker`` died back in the queue (the caller re-sends its task)."""
    return _transition(
        session,
        job_id,
        source=[JobState.RUNNING],
        target=JobState.QUEUED,
        expect_worker=worker,
        worker=None,
        stage="requeued",
    )


def pid_alive(pid: int) -> bool:
    """Whether a process ``pid`` exists on this host (one we may not signal exists too)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def is_abandoned(job: Job, *, now: dt.datetime, stale_after: dt.timedelta, host: str | None = None) -> bool:
    """Whether a running job's worker is gone.

    A worker on this host is gone if its process no longer exists (exact, and immediate after a
    SIGKILL); a worker elsewhere is presumed gone when its heartbeat is older than ``stale_after``.
    """
    if job.state != JobState.RUNNING or job.worker is None:
        return False
    host = host or socket.gethostname()
    owner_host, _, pid = job.worker.rpartition(":")
    if owner_host == host and pid.isdigit():
        return not pid_alive(int(pid))
    beat = job.heartbeat_at or job.updated_at
    return now - beat > stale_after


def requeue_abandoned(
    session: Session,
    *,
    stale_after: dt.timedelta,
    resend: Callable[[Job], None],
    host: str | None = None,
) -> list[uuid.UUID]:
    """Re-queue every running job whose worker is gone and re-send its task; also re-send
    queued jobs older than ``stale_after`` (their message may have died with a broker).

    Re-sending is safe because a delivery for a job that is not queued does nothing.
    Returns the ids re-sent.
    """
    now = utcnow()
    sent: list[uuid.UUID] = []
    running = session.scalars(select(Job).where(Job.state == str(JobState.RUNNING))).all()
    owners = {
        job.id: job.worker
        for job in running
        if is_abandoned(job, now=now, stale_after=stale_after, host=host)
    }
    for job_id, owner in owners.items():
        if owner is not None and requeue(session, job_id, worker=owner):
            job = session.get(Job, job_id)
            if job is not None:
                resend(job)
                sent.append(job_id)
    cutoff = now - stale_after
    for job in session.scalars(
        select(Job).where(Job.state == str(JobState.QUEUED), Job.updated_at < cutoff)
    ).all():
        resend(job)
        sent.append(job.id)
    return sent
