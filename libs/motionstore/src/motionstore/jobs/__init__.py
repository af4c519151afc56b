"""Jobs: the table, tenant-scoped reads, and the state machine (``from motionstore import jobs``
gives the transitions: ``jobs.create_job``, ``jobs.claim``, ``jobs.succeed``, ...)."""

from motionstore.jobs.lifecycle import (
    ALLOWED,
    FINAL_STATES,
    IllegalTransition,
    JobState,
    cancel,
    claim,
    create_job,
    fail,
    is_abandoned,
    report_progress,
    requeue,
    requeue_abandoned,
    succeed,
    worker_identity,
)

__all__ = [
    "ALLOWED",
    "FINAL_STATES",
    "IllegalTransition",
    "JobState",
    "cancel",
    "claim",
    "create_job",
    "fail",
    "is_abandoned",
    "report_progress",
    "requeue",
    "requeue_abandoned",
    "succeed",
    "worker_identity",
]
