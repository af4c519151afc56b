"""What every resource shares: the declarative ``Base``, column types, a generic ``Page``, and the
job machinery's contract (task specs, their registry, the message, the queue protocol).

Task contracts: the API sends a task by name (it never imports the worker); the worker registers a
function under the same name. Every task takes a job id and nothing else: the parameters live on
the job row, so a re-delivered message carries no stale copy of them. A resource declares its
task in its own ``tasks`` module with ``register(TaskSpec(...))``.
"""

from __future__ import annotations

import datetime as dt
import uuid
from dataclasses import dataclass, field
from typing import Generic, Protocol, TypeVar

from pydantic import BaseModel
from sqlalchemy import JSON, DateTime, MetaData, TypeDecorator
from sqlalchemy.dialects.postgresql import JSONB
from sqlalchemy.engine import Dialect
from sqlalchemy.orm import DeclarativeBase

# Named constraints make Alembic migrations reproducible and downgradable on every backend
# (SQLite batch mode needs names to drop constraints).
NAMING_CONVENTION = {
    "ix": "ix_%(table_name)s_%(column_0_N_name)s",
    "uq": "uq_%(table_name)s_%(column_0_N_name)s",
    "ck": "ck_%(table_name)s_%(constraint_name)s",
    "fk": "fk_%(table_name)s_%(column_0_name)s_%(referred_table_name)s",
    "pk": "pk_%(table_name)s",
}

JSONType = JSON().with_variant(JSONB(), "postgresql")


class UTCDateTime(TypeDecorator[dt.datetime]):
    """Timezone-aware UTC datetimes on every backend (SQLite drops the zone, so restore it)."""

    impl = DateTime(timezone=True)
    cache_ok = True

    def process_bind_param(self, value: dt.datetime | None, dialect: Dialect) -> dt.datetime | None:
        if value is not None and value.tzinfo is None:
            raise ValueError("naive datetime: store timezone-aware UTC datetimes only")
        return value

    def process_result_value(self, value: dt.datetime | None, dialect: Dialect) -> dt.datetime | None:
        if value is not None and value.tzinfo is None:
            return value.replace(tzinfo=dt.UTC)
        return value


class Base(DeclarativeBase):
    """Declarative base of every table; ``Base.metadata`` is what Alembic compares against."""

    metadata = MetaData(naming_convention=NAMING_CONVENTION)


def utcnow() -> dt.datetime:
    """The current time, timezone-aware UTC."""
    return dt.datetime.now(dt.UTC)


T = TypeVar("T")


@dataclass(frozen=True)
class Page(Generic[T]):
    """One page of a listing: the items and the total count matching the filters."""

    items: list[T] = field(default_factory=list)
    total: int = 0


# --- tasks: the contract between the API and the worker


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
