"""/v1/jobs: get, list, cancel."""

from __future__ import annotations

import uuid
from typing import Annotated, Literal

from fastapi import APIRouter, Query

from motionapi.deps import SessionDep, TenantDep
from motionapi.jobs import service
from motionapi.jobs.schemas import JOB_EXAMPLE, JobOut, JobPage
from motionapi.openapi import example, problems
from motionapi.pagination import Limit, Offset
from motionapi.problem_examples import SAMPLE_ID, problem_example
from motionstore.errors import Conflict

router = APIRouter(prefix="/v1/jobs", tags=["jobs"])

FINISHED_JOB = problem_example(
    Conflict(f"job {SAMPLE_ID} already succeeded; only queued or running jobs can be cancelled"),
    f"/v1/jobs/{SAMPLE_ID}",
)
State = Literal["queued", "running", "succeeded", "failed", "cancelled"]


@router.get(
    "/{job_id}",
    operation_id="getJob",
    response_model=JobOut,
    summary="Get a job",
    responses={**example(200, "the job", JOB_EXAMPLE), **problems(401, 404)},
)
def get_job(job_id: uuid.UUID, session: SessionDep, tenant: TenantDep) -> JobOut:
    """State (queued, running, succeeded, failed, cancelled), progress 0..1, stage, result
    reference, error code and message, attempts and timestamps."""
    return JobOut.of(service.get_job(session=session, tenant=tenant, job_id=job_id))


@router.get(
    "",
    operation_id="listJobs",
    response_model=JobPage,
    summary="List jobs",
    responses={
        **example(200, "a page of jobs", {"items": [JOB_EXAMPLE], "total": 1, "offset": 0, "limit": 50}),
        **problems(401),
    },
)
def list_jobs(
    session: SessionDep,
    tenant: TenantDep,
    offset: Offset = 0,
    limit: Limit = 50,
    state: Annotated[State | None, Query(description="only jobs in this state")] = None,
    kind: Annotated[str | None, Query(description="only jobs of this kind, e.g. motions.import")] = None,
) -> JobPage:
    """The tenant's jobs, newest first."""
    page = service.list_jobs(
        session=session, tenant=tenant, offset=offset, limit=limit, state=state, kind=kind
    )
    return JobPage(items=[JobOut.of(j) for j in page.items], total=page.total, offset=offset, limit=limit)


@router.delete(
    "/{job_id}",
    operation_id="cancelJob",
    response_model=JobOut,
    summary="Cancel a job",
    responses={
        **example(200, "the cancelled job", {**JOB_EXAMPLE, "state": "cancelled"}),
        **problems(401, 404, 409, more={409: {"conflict": FINISHED_JOB}}),
    },
)
def cancel_job(job_id: uuid.UUID, session: SessionDep, tenant: TenantDep) -> JobOut:
    """Cancel a queued or running job; a running task stops at its next progress report.
    A finished job is a 409."""
    return JobOut.of(service.cancel_job(session=session, tenant=tenant, job_id=job_id))
