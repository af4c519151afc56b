"""The job state machine: legal transitions only, one claimant, dead workers re-queued."""

from __future__ import annotations

import datetime as dt
import subprocess
import sys

import pytest
from sqlalchemy.engine import Engine
from sqlalchemy.orm import Session

from motionstore import jobs
from motionstore.base import utcnow
from motionstore.db import make_sessionmaker
from motionstore.jobs.tables import Job
from motionstore.tenants.tables import Tenant

STALE = dt.timedelta(minutes=5)


def new_job(session: Session, tenant: Tenant) -> Job:
    return jobs.create_job(session, tenant_id=tenant.id, kind="motions.import", params={"x": 1})


def test_lifecycle_records_attempts_timestamps_and_result(session: Session, tenant: Tenant) -> None:
    job = new_job(session, tenant)
    assert job.state == "queued" and job.attempts == 0
    assert jobs.claim(session, job.id, worker="h:1")
    assert jobs.report_progress(session, job.id, worker="h:1", progress=0.5, stage="importing")
    job = session.get_one(Job, job.id)
    assert (job.state, job.progress, job.stage, job.attempts) == ("running", 0.5, "importing", 1)
    assert job.started_at is not None and job.heartbeat_at is not None
    assert jobs.succeed(session, job.id, worker="h:1", result={"motions": 3})
    job = session.get_one(Job, job.id)
    assert (job.state, job.progress, job.result) == ("succeeded", 1.0, {"motions": 3})
    assert job.started_at is not None and job.finished_at is not None
    assert job.finished_at >= job.started_at


def test_second_claim_of_the_same_job_loses(session: Session, tenant: Tenant) -> None:
    job = new_job(session, tenant)
    assert jobs.claim(session, job.id, worker="h:1")
    assert not jobs.claim(session, job.id, worker="h:2")
    assert session.get_one(Job, job.id).worker == "h:1"


def test_finished_jobs_cannot_be_claimed_or_cancelled(session: Session, tenant: Tenant) -> None:
    job = new_job(session, tenant)
    jobs.claim(session, job.id, worker="h:1")
    jobs.fail(session, job.id, code="boom", message="it broke", worker="h:1")
    assert not jobs.claim(session, job.id, worker="h:1")
    assert not jobs.cancel(session, job.id)
    job = session.get_one(Job, job.id)
    assert (job.state, job.error_code, job.error_message) == ("failed", "boom", "it broke")


def test_cancel_makes_the_running_worker_stop(session: Session, tenant: Tenant) -> None:
    job = new_job(session, tenant)
    jobs.claim(session, job.id, worker="h:1")
    assert jobs.cancel(session, job.id)
    assert not jobs.report_progress(session, job.id, worker="h:1", progress=0.9)
    assert not jobs.succeed(session, job.id, worker="h:1", result={})
    assert session.get_one(Job, job.id).state == "cancelled"


def test_illegal_transition_is_refused() -> None:
    with pytest.raises(jobs.IllegalTransition, match="succeeded -> running"):
        jobs.lifecycle._transition(None, None, source=[jobs.JobState.SUCCEEDED], target=jobs.JobState.RUNNING)  # type: ignore[arg-type]


def dead_pid() -> int:
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


def test_job_of_a_dead_local_worker_is_requeued_and_resent(session: Session, tenant: Tenant) -> None:
    job = new_job(session, tenant)
    jobs.claim(session, job.id, worker=f"thishost:{dead_pid()}")
    sent: list[object] = []
    assert jobs.requeue_abandoned(
        session, stale_after=STALE, resend=lambda j: sent.append(j.id), host="thishost"
    ) == [job.id]
    assert sent == [job.id]
    job = session.get_one(Job, job.id)
    assert (job.state, job.worker, job.attempts) == ("queued", None, 1)
    assert jobs.claim(session, job.id, worker="thishost:2")
    assert session.get_one(Job, job.id).attempts == 2


def test_job_of_a_live_worker_is_left_alone(session: Session, tenant: Tenant) -> None:
    import os

    job = new_job(session, tenant)
    jobs.claim(session, job.id, worker=f"thishost:{os.getpid()}")
    assert jobs.requeue_abandoned(session, stale_after=STALE, resend=lambda j: None, host="thishost") == []
    assert session.get_one(Job, job.id).state == "running"


def test_remote_worker_is_presumed_dead_after_a_silent_heartbeat(session: Session, tenant: Tenant) -> None:
    job = new_job(session, tenant)
    jobs.claim(session, job.id, worker="otherhost:1")
    job = session.get_one(Job, job.id)
    assert not jobs.is_abandoned(job, now=utcnow(), stale_after=STALE, host="thishost")
    assert jobs.is_abandoned(job, now=utcnow() + STALE * 2, stale_after=STALE, host="thishost")


def test_concurrent_sessions_see_one_claim(engine: Engine, tenant: Tenant) -> None:
    factory = make_sessionmaker(engine)
    with factory() as a, factory() as b:
        job = new_job(a, tenant)
        results = [jobs.claim(a, job.id, worker="h:1"), jobs.claim(b, job.id, worker="h:2")]
    assert results == [True, False]


def test_redelivery_takes_over_the_job_of_a_dead_worker(session: Session, tenant: Tenant) -> None:
    import socket

    job = new_job(session, tenant)
    jobs.claim(session, job.id, worker=f"{socket.gethostname()}:{dead_pid()}")
    assert not jobs.claim(session, job.id, worker="h:2")
    assert jobs.claim(session, job.id, worker="h:2", stale_after=STALE)
    job = session.get_one(Job, job.id)
    assert (job.state, job.worker, job.attempts) == ("running", "h:2", 2)
