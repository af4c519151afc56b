"""The job runner: work done once per job, failures recorded, cancellation and crashes handled."""

from __future__ import annotations

import datetime as dt
import hashlib
import hmac
import json
import socket
import subprocess
import sys
import threading
import uuid
from collections.abc import Iterator
from http.server import BaseHTTPRequestHandler, HTTPServer
from typing import Any, ClassVar

import pytest
from sqlalchemy import func, select

from motionstore import jobs
from motionstore.callbacks import AllowList
from motionstore.jobs.tables import Job
from motionstore.motions.tables import Motion
from motionstore.tenants.tables import Tenant
from motionworker import webhooks
from motionworker.pipelines import import_motions
from motionworker.runner import JobContext, JobLost, run_job
from tests.worker.conftest import Store


def run(store: Store, job_id: uuid.UUID, pipeline: Any = import_motions.run, **kwargs: Any) -> str:
    return run_job(job_id, pipeline, sessions=store.sessions, blobs=store.blobs, **kwargs)


def job_row(store: Store, job_id: uuid.UUID) -> Job:
    with store.sessions() as session:
        return session.get_one(Job, job_id)


def motion_names(store: Store) -> list[str]:
    with store.sessions() as session:
        return sorted(session.scalars(select(Motion.source_name)).all())  # type: ignore[arg-type]


def test_import_stores_every_clip_and_a_redelivery_does_nothing(
    store: Store, clips: dict[str, bytes]
) -> None:
    job_id = store.queue_import(clips)
    assert run(store, job_id) == "succeeded"
    job = job_row(store, job_id)
    assert job.result is not None and job.result["imported"] == len(clips)
    assert motion_names(store) == sorted(clips)
    assert run(store, job_id) == "skipped"
    assert motion_names(store) == sorted(clips)
    assert job_row(store, job_id).attempts == 1


def dead_pid() -> int:
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


def test_crash_mid_batch_then_reaper_finishes_without_loss_or_duplicates(
    store: Store, clips: dict[str, bytes]
) -> None:
    job_id = store.queue_import(clips)
    dead = f"{socket.gethostname()}:{dead_pid()}"

    class Crash(BaseException):
        """Stands in for SIGKILL: nothing after it runs, not even the runner's failure handling."""

    def crash_after_three(context: JobContext) -> dict[str, Any]:
        real = context.progress

        def progress(fraction: float, stage: str) -> None:
            real(fraction, stage)
            if fraction >= 3 / len(clips):
                raise Crash

        context.progress = progress  # type: ignore[method-assign]
        return import_motions.run(context)

    with pytest.raises(Crash):
        run(store, job_id, crash_after_three, worker=dead)
    job = job_row(store, job_id)
    assert (job.state, job.worker) == ("running", dead)
    assert len(motion_names(store)) == 3

    resent: list[uuid.UUID] = []
    with store.sessions() as session:
        jobs.requeue_abandoned(
            session, stale_after=dt.timedelta(minutes=5), resend=lambda j: resent.append(j.id)
        )
    assert resent == [job_id]
    assert run(store, job_id) == "succeeded"
    job = job_row(store, job_id)
    assert (job.state, job.attempts) == ("succeeded", 2)
    assert job.result is not None and job.result["imported"] == len(clips)
    assert motion_names(store) == sorted(clips)
    with store.sessions() as session:
        assert session.scalar(select(func.count()).select_from(Motion)) == len(clips)


def test_cancel_stops_the_import(store: Store, clips: dict[str, bytes]) -> None:
    job_id = store.queue_import(clips)

    def cancel_after_two(context: JobContext) -> dict[str, Any]:
        real = context.progress

        def progress(fraction: float, stage: str) -> None:
            if fraction >= 2 / len(clips):
                with store.sessions() as other:
                    jobs.cancel(other, context.job.id)
            real(fraction, stage)

        context.progress = progress  # type: ignore[method-assign]
        return import_motions.run(context)

    notified: list[str] = []
    assert run(store, job_id, cancel_after_two, on_finished=lambda job: notified.append(job.state)) == "lost"
    assert job_row(store, job_id).state == "cancelled"
    assert notified == ["cancelled"]
    assert len(motion_names(store)) == 2


def test_bad_clips_are_reported_and_all_bad_fails_the_job(store: Store) -> None:
    job_id = store.queue_import({"a.bvh": b"", "b.bvh": b"HIERARCHY\nROOT x\n{\n"})
    assert run(store, job_id) == "failed"
    job = job_row(store, job_id)
    assert job.error_code == "no-valid-clips"
    assert job.result is not None
    assert [f["error"]["file"] for f in job.result["files"]] == ["a.bvh", "b.bvh"]
    assert job.result["files"][1]["error"]["line"] is not None


def test_a_crashing_pipeline_fails_the_job_with_its_message(store: Store, clips: dict[str, bytes]) -> None:
    job_id = store.queue_import(clips)

    def broken(context: JobContext) -> dict[str, Any]:
        raise RuntimeError("disk on fire")

    assert run(store, job_id, broken) == "failed"
    job = job_row(store, job_id)
    assert (job.state, job.error_code, job.error_message) == (
        "failed",
        "internal",
        "RuntimeError: disk on fire",
    )


def test_lost_job_does_not_notify(store: Store, clips: dict[str, bytes]) -> None:
    job_id = store.queue_import(clips)
    notified: list[Job] = []

    def lose(context: JobContext) -> dict[str, Any]:
        raise JobLost("gone")

    assert run(store, job_id, lose, on_finished=notified.append) == "lost"
    assert notified == []


class Receiver(BaseHTTPRequestHandler):
    received: ClassVar[list[tuple[str, dict[str, str], bytes]]] = []
    # path -> (status, Location) answered instead of 204
    answers: ClassVar[dict[str, tuple[int, str | None]]] = {}

    def do_POST(self) -> None:
        body = self.rfile.read(int(self.headers["Content-Length"]))
        Receiver.received.append((self.path, dict(self.headers), body))
        status, location = Receiver.answers.get(self.path, (204, None))
        self.send_response(status)
        if location:
            self.send_header("Location", location)
        self.send_header("Content-Length", "0")
        self.end_headers()

    def log_message(self, *args: object) -> None:
        pass


@pytest.fixture
def receiver() -> Iterator[str]:
    Receiver.received.clear()
    Receiver.answers.clear()
    server = HTTPServer(("127.0.0.1", 0), Receiver)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_port}"
    finally:
        server.shutdown()


LOOPBACK = AllowList.parse(["127.0.0.1"])


def test_callback_is_signed_with_the_tenants_secret(
    store: Store, clips: dict[str, bytes], receiver: str
) -> None:
    url = f"{receiver}/hook"
    job_id = store.queue_import(dict(list(clips.items())[:1]), callback_url=url)
    finished: list[Job] = []
    assert run(store, job_id, on_finished=finished.append) == "succeeded"
    with store.sessions() as session:
        secret = session.get_one(Tenant, finished[0].tenant_id).webhook_secret.encode()
    assert len(secret) == 64
    outcome = webhooks.deliver(
        url, webhooks.job_event(finished[0]), secret=secret, timeout_s=5, allow=LOOPBACK
    )
    assert outcome.delivered, outcome
    (_, headers, body), *_ = Receiver.received
    event = json.loads(body)
    assert event["event"] == "job.succeeded" and event["job"]["id"] == str(job_id)
    expected = hmac.new(secret, headers["X-MotionModel-Timestamp"].encode() + b"." + body, hashlib.sha256)
    assert headers["X-MotionModel-Signature"] == "sha256=" + expected.hexdigest()


def test_a_loopback_callback_is_never_posted_unless_allowed(receiver: str) -> None:
    outcome = webhooks.deliver(f"{receiver}/hook", {"event": "x"}, secret=b"k", timeout_s=5)
    assert not outcome.delivered and not outcome.retry and "not a public address" in outcome.detail
    assert Receiver.received == []


def test_a_redirect_is_checked_like_the_first_url(receiver: str) -> None:
    Receiver.answers["/hook"] = (307, "http://169.254.169.254/latest/meta-data/")
    outcome = webhooks.deliver(f"{receiver}/hook", {"event": "x"}, secret=b"k", timeout_s=5, allow=LOOPBACK)
    assert not outcome.delivered and "169.254.169.254" in outcome.detail
    assert [path for path, _, _ in Receiver.received] == ["/hook"]
    Receiver.answers["/hook"] = (308, "/moved")
    assert webhooks.deliver(f"{receiver}/hook", {}, secret=b"k", timeout_s=5, allow=LOOPBACK).delivered


def test_server_errors_are_retried_client_errors_are_not(receiver: str) -> None:
    Receiver.answers["/busy"] = (503, None)
    Receiver.answers["/gone"] = (410, None)
    busy = webhooks.deliver(f"{receiver}/busy", {}, secret=b"k", timeout_s=5, allow=LOOPBACK)
    gone = webhooks.deliver(f"{receiver}/gone", {}, secret=b"k", timeout_s=5, allow=LOOPBACK)
    assert (busy.delivered, busy.retry) == (False, True) and (gone.delivered, gone.retry) == (False, False)
    assert [webhooks.backoff_s(n, base_s=5, cap_s=30) for n in (1, 2, 3, 4, 5)] == [5, 10, 20, 30, 30]


def test_the_callback_task_retries_until_delivered_then_gives_up_at_the_cap() -> None:
    from celery import Celery

    from motionworker.tasks import CALLBACK_TASK, register_callback_task

    app = Celery("callback-test", set_as_current=False)
    app.conf.task_always_eager = True  # retries run at once, in-process
    script: list[webhooks.Delivery] = []
    calls: list[uuid.UUID] = []

    def deliver(job_id: uuid.UUID) -> webhooks.Delivery | None:
        calls.append(job_id)
        return script.pop(0)

    register_callback_task(app, deliver, max_attempts=3, backoff=lambda attempt: 0.0)
    down, up = webhooks.Delivery(False, True, "HTTP 503"), webhooks.Delivery(True, False, "HTTP 204")
    script[:] = [down, up]
    assert app.tasks[CALLBACK_TASK].apply(kwargs={"job_id": str(uuid.uuid4())}).result == "delivered"
    assert len(calls) == 2
    script[:] = [down, down, down, up]
    assert app.tasks[CALLBACK_TASK].apply(kwargs={"job_id": str(uuid.uuid4())}).result == "given-up"
    assert len(calls) == 5  # three attempts, not four
    script[:] = [webhooks.Delivery(False, False, "HTTP 410")]
    assert app.tasks[CALLBACK_TASK].apply(kwargs={"job_id": str(uuid.uuid4())}).result == "given-up"
    assert len(calls) == 6
