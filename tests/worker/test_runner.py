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
from http.server import BaseHTTPRequestHandler, HTTPServer
from typing import Any, ClassVar

import pytest
from sqlalchemy import func, select

from motionstore import jobs
from motionstore.jobs.tables import Job
from motionstore.motions.tables import Motion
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
    received: ClassVar[list[tuple[dict[str, str], bytes]]] = []

    def do_POST(self) -> None:
        body = self.rfile.read(int(self.headers["Content-Length"]))
        Receiver.received.append((dict(self.headers), body))
        self.send_response(204)
        self.end_headers()

    def log_message(self, *args: object) -> None:
        pass


def test_callback_is_signed(store: Store, clips: dict[str, bytes]) -> None:
    server = HTTPServer(("127.0.0.1", 0), Receiver)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        url = f"http://127.0.0.1:{server.server_port}/hook"
        job_id = store.queue_import(dict(list(clips.items())[:1]), callback_url=url)
        secret = b"shh"
        outcome = run(
            store, job_id, on_finished=lambda job: webhooks.send_callback(job, secret=secret, timeout_s=5)
        )
        assert outcome == "succeeded"
    finally:
        server.shutdown()
    (headers, body), *_ = Receiver.received
    event = json.loads(body)
    assert event["event"] == "job.succeeded" and event["job"]["id"] == str(job_id)
    expected = hmac.new(secret, headers["X-MotionModel-Timestamp"].encode() + b"." + body, hashlib.sha256)
    assert headers["X-MotionModel-Signature"] == "sha256=" + expected.hexdigest()
