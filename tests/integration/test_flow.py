"""The curl flow against the real stack, a worker SIGKILLed mid-batch, tenants over HTTP."""

from __future__ import annotations

import io
import os
import signal
import socket
import subprocess
import sys
import time
import zipfile
from pathlib import Path
from typing import Any

import httpx
import pytest

import motionmodel
from tests.integration.conftest import Stack

pytestmark = pytest.mark.integration


def zip_of(paths: list[Path]) -> bytes:
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as archive:
        for path in paths:
            archive.write(path, f"{path.parent.name}/{path.name}")
    return buffer.getvalue()


def poll(client: httpx.Client, url: str, *, until: set[str], timeout: float = 180) -> list[dict[str, Any]]:
    """Every distinct (state, progress) seen until the job reaches one of ``until``."""
    seen: list[dict[str, Any]] = []
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        job = client.get(url).json()
        if not seen or (job["state"], job["progress"]) != (seen[-1]["state"], seen[-1]["progress"]):
            seen.append(job)
        if job["state"] in until:
            return seen
        time.sleep(0.01)
    raise AssertionError(f"job did not reach {until}: last {seen[-1] if seen else None}")


def test_curl_flow(stack: Stack, mocap_dir: Path) -> None:
    clips = sorted((mocap_dir / "walk" / "bandai2").glob("*.bvh"))
    with stack.client() as client:
        created = []
        for path in clips:
            response = client.post("/v1/motions", files={"file": (path.name, path.read_bytes())})
            assert response.status_code == 201, response.text
            created.append(response.json())
        for body, path in zip(created, clips, strict=True):
            assert body["frames"] == motionmodel.read_bvh(path).n_frames, path.name

        listing = client.get("/v1/motions", params={"limit": 500}).json()
        assert listing["total"] == len(clips)
        assert {m["id"] for m in listing["items"]} == {b["id"] for b in created}

        bvh = client.get(f"/v1/motions/{created[0]['id']}/bvh")
        assert bvh.status_code == 200
        assert (
            motionmodel.read_bvh(bvh.content).skeleton.channels
            == motionmodel.read_bvh(clips[0]).skeleton.channels
        )

        response = client.post(
            "/v1/motions:batch", files={"archive": ("walks.zip", zip_of(clips[:20]), "application/zip")}
        )
        assert response.status_code == 202, response.text
        seen = poll(client, response.headers["location"], until={"succeeded", "failed"})
        assert any(s["state"] == "running" and 0 < s["progress"] < 1 for s in seen), seen
        final = seen[-1]
        # Every clip was uploaded above: the batch reports them as stored, and stores none twice.
        result = final["result"]
        assert final["state"] == "succeeded" and result["imported"] + result["duplicates"] == 20
        imported = client.get("/v1/motions", params={"job_id": final["id"], "limit": 100}).json()
        assert imported["total"] == result["imported"]
        assert len({f["motion_id"] for f in result["files"]}) == 20


def test_sigkill_mid_batch_then_restart_finishes_exactly_once(stack: Stack, mocap_dir: Path) -> None:
    clips = sorted((mocap_dir / "walk").glob("bandai*/*.bvh")) + sorted(
        (mocap_dir / "run").glob("bandai*/*.bvh")
    )
    clips = clips[:60]
    with stack.client() as client:
        response = client.post(
            "/v1/motions:batch", files={"archive": ("many.zip", zip_of(clips), "application/zip")}
        )
        assert response.status_code == 202, response.text
        url = response.headers["location"]
        deadline = time.monotonic() + 120
        while (job := client.get(url).json())["progress"] < 0.1 and time.monotonic() < deadline:
            time.sleep(0.01)
        assert job["state"] == "running" and job["progress"] < 0.9, job
        stack.kill_worker(stack.workers[-1])
        time.sleep(0.5)
        stuck = client.get(url).json()
        assert stuck["state"] == "running" and stuck["progress"] < 1

        stack.start_worker()
        final = poll(client, url, until={"succeeded", "failed", "cancelled"})[-1]
        assert final["state"] == "succeeded", final
        assert final["attempts"] == 2
        result = final["result"]  # clips an earlier test uploaded count as duplicates, not twice
        assert result["imported"] + result["duplicates"] == len(clips) and result["failed"] == 0
        assert len({f["motion_id"] for f in result["files"]}) == len(clips)
        motions = client.get("/v1/motions", params={"job_id": final["id"], "limit": 500}).json()["items"]
        assert len(motions) == result["imported"]
        assert len({m["name"] for m in motions}) == len(motions) <= len(clips)


def test_tenants_over_http(stack: Stack, mocap_dir: Path) -> None:
    other_key = subprocess.run(
        [sys.executable, "-m", "motionapi.admin", "create-key", "other-tenant", "--name", "it"],
        env=stack.env,
        check=True,
        capture_output=True,
        text=True,
    ).stdout.strip()
    clip = sorted((mocap_dir / "walk" / "bandai2").glob("*.bvh"))[0]
    with stack.client() as mine, stack.client(other_key) as theirs, stack.client("mmk_nope_nope") as wrong:
        motion = mine.post("/v1/motions", files={"file": (clip.name, clip.read_bytes())}).json()
        assert wrong.get("/v1/motions").status_code == 401
        assert theirs.get(f"/v1/motions/{motion['id']}").status_code == 404
        assert theirs.get("/v1/motions").json()["total"] == 0
        assert theirs.post("/v1/motions", files={"file": (clip.name, clip.read_bytes())}).status_code == 201
        assert theirs.get("/v1/motions").json()["total"] == 1


def test_killed_pool_process_is_redelivered_and_taken_over(stack: Stack, mocap_dir: Path) -> None:
    """SIGKILL only the pool process running the task: Celery rejects the message back to the
    queue (reject_on_worker_lost), a fresh pool process takes the job over, no clip twice."""
    clips = (
        sorted((mocap_dir / "walk").glob("bandai*/*.bvh")) + sorted((mocap_dir / "run").glob("bandai*/*.bvh"))
    )[:60]
    with stack.client() as client:
        response = client.post(
            "/v1/motions:batch", files={"archive": ("k.zip", zip_of(clips), "application/zip")}
        )
        assert response.status_code == 202, response.text
        url = response.headers["location"]
        job_id = response.json()["id"]
        deadline = time.monotonic() + 120
        while (job := client.get(url).json())["progress"] < 0.1 and time.monotonic() < deadline:
            time.sleep(0.01)
        assert job["state"] == "running", job
        pid = _running_pid(stack, job_id)
        os.kill(pid, signal.SIGKILL)
        final = poll(client, url, until={"succeeded", "failed", "cancelled"})[-1]
        assert final["state"] == "succeeded" and final["attempts"] == 2, final
        # The clips are an earlier test's too: each is in the result once, imported or reported
        # as the motion already stored, and no name is stored twice in the tenant.
        result = final["result"]
        assert result["imported"] + result["duplicates"] == len(clips) and result["failed"] == 0
        assert len({f["motion_id"] for f in result["files"]}) == len(clips)
        names = [m["name"] for m in client.get("/v1/motions", params={"limit": 500}).json()["items"]]
        assert {p.stem for p in clips} <= set(names) and len(names) == len(set(names))


def _running_pid(stack: Stack, job_id: str) -> int:
    """The pid recorded as the job's owner (``host:pid`` of the pool process running it)."""
    import sqlalchemy as sa

    engine = sa.create_engine(stack.env["MOTIONMODEL_DATABASE_URL"])
    try:
        with engine.connect() as conn:
            owner = conn.execute(
                sa.text("SELECT worker FROM jobs WHERE id = :id"), {"id": job_id}
            ).scalar_one()
    finally:
        engine.dispose()
    host, _, pid = owner.rpartition(":")
    assert host == socket.gethostname(), owner
    return int(pid)
