"""Batches that isolate and bound: a zip bomb, a mixed batch, a member that eats memory or time,
a cancel inside a long parse, a poison job's attempt cap, and the upload deleted at the end."""

from __future__ import annotations

import datetime as dt
import io
import threading
import time
import uuid
import zipfile
from pathlib import Path
from typing import Any

import pytest
from sqlalchemy import update

from motionstore import jobs
from motionstore.base import utcnow
from motionstore.blobs.tables import Blob
from motionstore.jobs.tables import Job
from motionstore.motions import ingest
from motionstore.motions.tables import Motion
from motionworker.pipelines import import_motions
from motionworker.runner import run_job
from tests.worker.conftest import Store

GIB = 1 << 30


def run(store: Store, job_id: uuid.UUID, pipeline: Any = import_motions.run, **kwargs: Any) -> str:
    return run_job(job_id, pipeline, sessions=store.sessions, blobs=store.blobs, **kwargs)


def job_row(store: Store, job_id: uuid.UUID) -> Job:
    with store.sessions() as session:
        return session.get_one(Job, job_id)


def queue_zip(store: Store, data: bytes, members: list[str]) -> uuid.UUID:
    """A queued import of an already built zip (``Store.queue_import`` builds its own)."""
    job_id = store.queue_import({})
    with store.sessions() as session:
        job = session.get_one(Job, job_id)
        key = job.params["archive_blob_key"]
        store.blobs.put(key, io.BytesIO(data))
        session.execute(update(Job).where(Job.id == job_id).values(params={**job.params, "members": members}))
        session.commit()
    return job_id


@pytest.fixture(scope="module")
def zip_bomb(tmp_path_factory: pytest.TempPathFactory) -> bytes:
    """The issue's bomb: one member of ``b"0\\n" * 2**29`` (1 GiB), deflated, zip64: about 1 MiB."""
    path = tmp_path_factory.mktemp("bomb") / "bomb.zip"
    chunk = b"0\n" * (1 << 19)  # 1 MiB
    with (
        zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as archive,
        archive.open("bomb.bvh", "w", force_zip64=True) as member,
    ):
        for _ in range(1024):
            member.write(chunk)
    return path.read_bytes()


def _memory_kib(field: str) -> int:
    """A line of /proc/self/status (VmRSS, VmHWM) in KiB."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith(field + ":"):
            return int(line.split()[1])
    raise AssertionError(f"no {field} in /proc/self/status")


def test_the_zip_bomb_ends_failed_without_expanding(store: Store, zip_bomb: bytes) -> None:
    assert len(zip_bomb) < 2 << 20
    job_id = queue_zip(store, zip_bomb, ["bomb.bvh"])
    # The process's peak so far belongs to earlier tests (trained models): reset it (Linux's
    # clear_refs "5"), so the peak read afterwards is this job's.
    Path("/proc/self/clear_refs").write_text("5")
    before = _memory_kib("VmRSS")
    assert run(store, job_id) == "failed"
    job = job_row(store, job_id)
    assert job.error_code == "no-valid-clips"
    (entry,) = job.result["files"]
    assert entry["error"]["field"] == "size" and "1,073,741,824 bytes" in entry["error"]["reason"]
    # Refused by its declared size: this process never held the gigabyte.
    assert (_memory_kib("VmHWM") - before) * 1024 < GIB


def test_a_mixed_batch_imports_its_good_clips_and_names_the_bad_one(
    store: Store, clips: dict[str, bytes]
) -> None:
    good = list(clips.items())[:2]
    bad = good[0][1].replace(b"Frames:", b"Frames: \xc2\xb2\n#", 1)  # "Frames: ²"
    job_id = store.queue_import({"a.bvh": good[0][1], "b.bvh": bad, "c.bvh": good[1][1]})
    assert run(store, job_id) == "succeeded"
    result = job_row(store, job_id).result
    assert result["imported"] == 2 and result["failed"] == 1
    (failed,) = [f for f in result["files"] if "error" in f]
    assert failed["file"] == "b.bvh" and failed["error"]["line"] is not None


def test_a_member_over_its_memory_cap_is_skipped(
    store: Store, clips: dict[str, bytes], monkeypatch: pytest.MonkeyPatch
) -> None:
    real = import_motions.parse_clip

    def greedy(member: str, data: bytes, **kwargs: Any) -> Any:
        if member == "greedy.bvh":
            bytearray(3 * GIB)  # more than the cap below; only the forked child tries
        return real(member, data, **kwargs)

    monkeypatch.setattr(import_motions, "parse_clip", greedy)
    first = next(iter(clips.values()))
    job_id = store.queue_import({"greedy.bvh": first, "ok.bvh": first})
    limits = import_motions.ImportLimits(member_memory_bytes=512 << 20)
    assert run(store, job_id, lambda context: import_motions.run(context, limits)) == "succeeded"
    files = {f["file"]: f for f in job_row(store, job_id).result["files"]}
    assert files["greedy.bvh"]["error"]["field"] == "memory" and "motion_id" in files["ok.bvh"]


def test_a_member_over_its_time_limit_is_skipped(
    store: Store, clips: dict[str, bytes], monkeypatch: pytest.MonkeyPatch
) -> None:
    real = import_motions.parse_clip

    def slow(member: str, data: bytes, **kwargs: Any) -> Any:
        if member == "slow.bvh":
            time.sleep(60)
        return real(member, data, **kwargs)

    monkeypatch.setattr(import_motions, "parse_clip", slow)
    first = next(iter(clips.values()))
    job_id = store.queue_import({"ok.bvh": first, "slow.bvh": first})
    limits = import_motions.ImportLimits(member_timeout_s=10.0)  # far over a real parse, under load too
    assert run(store, job_id, lambda context: import_motions.run(context, limits)) == "succeeded"
    files = {f["file"]: f for f in job_row(store, job_id).result["files"]}
    assert files["slow.bvh"]["error"]["field"] == "timeout" and "motion_id" in files["ok.bvh"]


def test_cancel_is_noticed_inside_a_long_member_parse(
    store: Store, clips: dict[str, bytes], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(import_motions, "parse_clip", lambda *a, **k: time.sleep(120))
    job_id = store.queue_import(dict(list(clips.items())[:1]))
    outcome: list[str] = []
    worker = threading.Thread(target=lambda: outcome.append(run(store, job_id)))
    worker.start()
    deadline = time.monotonic() + 60
    while job_row(store, job_id).stage != "importing 0/1" and time.monotonic() < deadline:
        time.sleep(0.05)
    with store.sessions() as session:
        assert jobs.cancel(session, job_id)
    worker.join(timeout=10)  # the parse would take 120 s; the cancel must end it long before
    assert not worker.is_alive() and outcome == ["lost"]
    assert job_row(store, job_id).state == "cancelled"


def test_a_poison_job_ends_failed_after_its_attempt_cap(store: Store, clips: dict[str, bytes]) -> None:
    job_id = store.queue_import(dict(list(clips.items())[:1]))
    with store.sessions() as session:  # as if three workers had died running it
        session.execute(update(Job).where(Job.id == job_id).values(attempts=3, stage="importing 0/1"))
        session.commit()
    assert run(store, job_id, max_attempts=3) == "failed"
    job = job_row(store, job_id)
    assert job.error_code == "attempts-exhausted" and "4 times" in (job.error_message or "")
    with store.sessions() as session:
        assert session.query(Motion).count() == 0


def test_the_upload_is_deleted_when_its_job_ends(
    store: Store, clips: dict[str, bytes], tmp_path: Path
) -> None:
    job_id = store.queue_import(dict(list(clips.items())[:1]))
    key = job_row(store, job_id).params["archive_blob_key"]
    with store.sessions() as session:
        session.add(Blob(key=key, tenant_id=store.tenant_id, size=1, sha256="0" * 64, content_type="x"))
        session.commit()
    assert run(store, job_id) == "succeeded"
    with store.sessions() as session:
        # Kept while inside its retention; deleted once past it.
        assert (
            ingest.sweep_batch_uploads(session, store.blobs, finished_before=utcnow() - dt.timedelta(1)) == 0
        )
        assert store.blobs.exists(key)
        assert ingest.sweep_batch_uploads(session, store.blobs, finished_before=utcnow()) == 1
        assert not store.blobs.exists(key) and session.get(Blob, key) is None
