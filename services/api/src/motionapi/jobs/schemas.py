"""Bodies of the jobs resource."""

from __future__ import annotations

import datetime as dt
import uuid
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from motionapi.pagination import Page
from motionstore.jobs.tables import Job


class JobError(BaseModel):
    code: str
    message: str


JOB_EXAMPLE: dict[str, Any] = {
    "id": "0b8e8f57-4b6e-4f0e-9a43-5b1f2b7e1c11",
    "kind": "motions.import",
    "state": "running",
    "progress": 0.45,
    "stage": "importing 9/20",
    "result": None,
    "error": None,
    "attempts": 1,
    "callback_url": None,
    "created_at": "2026-12-13T06:30:00Z",
    "updated_at": "2026-12-13T06:30:04Z",
    "started_at": "2026-12-13T06:30:01Z",
    "finished_at": None,
}


class JobOut(BaseModel):
    """A background job: its state, progress 0..1, stage, result reference or error."""

    id: uuid.UUID
    kind: str
    state: str = Field(description="queued, running, succeeded, failed or cancelled")
    progress: float
    stage: str | None
    result: dict[str, Any] | None
    error: JobError | None
    attempts: int
    callback_url: str | None
    created_at: dt.datetime
    updated_at: dt.datetime
    started_at: dt.datetime | None
    finished_at: dt.datetime | None

    model_config = ConfigDict(json_schema_extra={"examples": [JOB_EXAMPLE]})

    @classmethod
    def of(cls, job: Job) -> JobOut:
        error = JobError(code=job.error_code, message=job.error_message or "") if job.error_code else None
        return cls(
            id=job.id,
            kind=job.kind,
            state=job.state,
            progress=job.progress,
            stage=job.stage,
            result=job.result,
            error=error,
            attempts=job.attempts,
            callback_url=job.callback_url,
            created_at=job.created_at,
            updated_at=job.updated_at,
            started_at=job.started_at,
            finished_at=job.finished_at,
        )


class JobPage(Page[JobOut]):
    """One page of jobs, newest first."""
