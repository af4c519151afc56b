"""Task contracts between the API and the worker: names, job kinds and payload schemas.

The API sends a task by name (it never imports the worker); the worker registers a function
under the same name. Every task takes a job id and nothing else: the parameters live on the job
row, so a re-delivered message carries no stale copy of them.

To add a task: define its params model, then ``register(TaskSpec(...))`` below; the worker binds
a handler to ``spec.name`` (see ``motionworker.tasks``).
"""

from __future__ import annotations

import uuid
from dataclasses import dataclass
from typing import Protocol

from pydantic import BaseModel, Field


class JobMessage(BaseModel):
    """The body of every task message: which job to run."""

    job_id: uuid.UUID


@dataclass(frozen=True)
class TaskSpec:
    """One task: its Celery ``name``, the job ``kind`` it runs and the schema of the job's params."""

    name: str
    kind: str
    params: type[BaseModel]
    queue: str = "default"


REGISTRY: dict[str, TaskSpec] = {}


def register(spec: TaskSpec) -> TaskSpec:
    """Add ``spec`` to :data:`REGISTRY`; names and kinds must be unique."""
    if spec.name in REGISTRY or any(s.kind == spec.kind for s in REGISTRY.values()):
        raise ValueError(f"task {spec.name!r} or kind {spec.kind!r} registered twice")
    REGISTRY[spec.name] = spec
    return spec


def spec_for_kind(kind: str) -> TaskSpec:
    """The task that runs jobs of ``kind``; ``KeyError`` if none."""
    for spec in REGISTRY.values():
        if spec.kind == kind:
            return spec
    raise KeyError(f"no task for job kind {kind!r}; known: {sorted(s.kind for s in REGISTRY.values())}")


class TaskQueue(Protocol):
    """What services need from the broker: send a task by name with a job id."""

    def send(self, spec: TaskSpec, message: JobMessage) -> None: ...

    def ping(self) -> None:
        """Raise if the broker cannot be reached."""
        ...


def celery_config(broker_url: str) -> dict[str, object]:
    """Celery settings both sides must agree on (plain dict: this package does not import Celery).

    ``acks_late`` + ``reject_on_worker_lost``: a message is acknowledged only after its task
    returns, so a worker that dies mid-task leaves it to be redelivered; prefetch 1 so a busy
    worker does not hoard messages another could run.
    """
    config: dict[str, object] = {
        "broker_url": broker_url,
        "task_default_queue": "default",
        "task_serializer": "json",
        "accept_content": ["json"],
        "task_ignore_result": True,
        "task_acks_late": True,
        "task_reject_on_worker_lost": True,
        "worker_prefetch_multiplier": 1,
        "broker_connection_retry_on_startup": True,
        "worker_hijack_root_logger": False,
    }
    if broker_url.startswith(("redis://", "rediss://")):
        # Unacknowledged messages come back after this long; the job state machine makes the
        # late duplicate harmless, and the worker's start-up reaper usually gets there first.
        config["broker_transport_options"] = {"visibility_timeout": 3600}
    return config


class ImportMotionsParams(BaseModel):
    """Params of a batch import: the zip's blob and the labels to give every imported clip."""

    archive_blob_key: str
    archive_name: str = Field(description="the uploaded file name, for error messages")
    members: list[str] = Field(description="the clip files to import, checked safe by the API, in order")
    labels: list[str] = Field(default_factory=list)


IMPORT_MOTIONS = register(
    TaskSpec(name="motionmodel.motions.import_batch", kind="motions.import", params=ImportMotionsParams)
)
