"""Jobs: enqueue, read, list and cancel (state changes go through motionstore.jobs)."""

from __future__ import annotations

import uuid

from pydantic import BaseModel
from sqlalchemy.orm import Session

from motionstore import jobs
from motionstore.base import JobMessage, Page, TaskQueue, TaskSpec
from motionstore.callbacks import AllowList, check_callback_url
from motionstore.errors import Conflict, Unavailable
from motionstore.jobs.repository import JobRepository
from motionstore.jobs.tables import Job
from motionstore.tenants.tables import Tenant


def enqueue(*, session: Session, queue: TaskQueue, task: TaskSpec, job: Job) -> None:
    """Send a committed job's task; if the broker is down, fail the job and raise Unavailable.

    A job the queue never received must not sit in ``queued`` forever.
    """
    try:
        queue.send(task, JobMessage(job_id=job.id))
    except Exception as exc:
        jobs.fail(session, job.id, code="broker-unavailable", message=f"could not queue the job: {exc}")
        raise Unavailable(f"the job queue is unreachable: {exc}") from exc


def start_job(
    *,
    session: Session,
    queue: TaskQueue,
    tenant: Tenant,
    task: TaskSpec,
    params: BaseModel,
    callback_url: str | None = None,
) -> Job:
    """Commit a queued job of ``task`` with ``params`` and send it (see :func:`enqueue`)."""
    job = jobs.create_job(
        session,
        job_id=uuid.uuid4(),
        tenant_id=tenant.id,
        kind=task.kind,
        params=params.model_dump(mode="json"),
        callback_url=callback_url,
    )
    enqueue(session=session, queue=queue, task=task, job=job)
    return job


def checked_callback(url: str | None, *, allow: AllowList | None) -> str | None:
    """``url`` if it may be a job's callback (public http(s), no credentials, length-limited, or
    allowed by ``MOTIONMODEL_WEBHOOK_ALLOW``), else :class:`InvalidInput` naming ``callback_url``.

    A literal address or a name that resolves is judged by its addresses; a name that does not
    resolve yet is accepted, because the worker checks again before every delivery.
    """
    if url is None:
        return None
    return check_callback_url(url, allow=allow, require_resolution=False).url


def get_job(*, session: Session, tenant: Tenant, job_id: uuid.UUID) -> Job:
    return JobRepository(session, tenant.id).get(job_id)


def list_jobs(
    *,
    session: Session,
    tenant: Tenant,
    offset: int,
    limit: int,
    state: str | None = None,
    kind: str | None = None,
) -> Page:
    return JobRepository(session, tenant.id).list(offset=offset, limit=limit, state=state, kind=kind)


def cancel_job(*, session: Session, tenant: Tenant, job_id: uuid.UUID) -> Job:
    """Cancel a queued or running job; a finished one is a 409."""
    repo = JobRepository(session, tenant.id)
    job = repo.get(job_id)
    if not jobs.cancel(session, job.id):
        raise Conflict(
            f"job {job_id} already {repo.get(job_id).state}; only queued or running jobs can be cancelled"
        )
    return repo.get(job_id)
