"""``Idempotency-Key`` on creating POSTs: the first request under a key runs, a retry with the
same key gets the stored response (``Idempotent-Replayed: true``) instead of a second resource."""

from __future__ import annotations

from collections.abc import Callable
from typing import Annotated, Any

from fastapi import Header, Response
from fastapi.responses import JSONResponse
from pydantic import BaseModel
from sqlalchemy.orm import Session

from motionapi.jobs.schemas import JobOut
from motionstore.idempotency.repository import IdempotencyRepository
from motionstore.jobs.tables import Job
from motionstore.tenants.tables import Tenant

KeyHeader = Annotated[
    str | None,
    Header(
        alias="Idempotency-Key",
        min_length=1,
        max_length=200,
        pattern=r"^[\x21-\x7e]+$",
        description="any printable ASCII token; a retry with the same key does not create twice",
    ),
]
REPLAYED = "Idempotent-Replayed"


def once(
    *,
    session: Session,
    tenant: Tenant,
    key: str | None,
    operation: str,
    response: Response,
    status: int,
    run: Callable[[], BaseModel],
) -> Any:
    """``run()`` (its body sent with ``status`` and the ``Location`` it set on ``response``), or
    the response stored for ``key`` by an earlier run of ``operation``."""
    if key is None:
        return run()
    repo = IdempotencyRepository(session, tenant.id)
    stored = repo.claim(key, operation)
    if stored is not None:
        headers = {REPLAYED: "true"}
        if stored.location:
            headers["Location"] = stored.location
        return JSONResponse(stored.body, status_code=stored.status or status, headers=headers)
    try:
        body = run()
    except BaseException:
        repo.release(key)
        raise
    repo.complete(
        key,
        status=response.status_code or status,
        body=body.model_dump(mode="json"),
        location=response.headers.get("Location"),
    )
    return body


def job_once(
    *,
    session: Session,
    tenant: Tenant,
    key: str | None,
    operation: str,
    response: Response,
    start: Callable[[], Job],
) -> Any:
    """:func:`once` for an operation that starts a job: 202 with the job and its ``Location``."""

    def run() -> BaseModel:
        job = start()
        response.headers["Location"] = f"/v1/jobs/{job.id}"
        return JobOut.of(job)

    return once(
        session=session, tenant=tenant, key=key, operation=operation, response=response, status=202, run=run
    )
