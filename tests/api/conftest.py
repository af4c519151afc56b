"""An API app on a fresh SQLite database and blob folder, a recording queue, and two tenants."""

from __future__ import annotations

import contextlib
import uuid
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from motionapi.app import create_app
from motionapi.runtime import Runtime
from motionapi.settings import ApiSettings
from motionapi.tenants import service as tenants
from motionstore.base import JobMessage, TaskSpec
from motionstore.tables import metadata
from motionworker.pipelines import import_motions
from motionworker.runner import Pipeline, run_job
from tests.conftest import data_dir

BANDAI2 = ("walk", "bandai2")


@dataclass
class RecordingQueue:
    """A TaskQueue that keeps what was sent; ``broken`` makes send and ping fail like a dead broker."""

    sent: list[tuple[str, uuid.UUID]] = field(default_factory=list)
    broken: bool = False

    def send(self, spec: TaskSpec, message: JobMessage) -> None:
        if self.broken:
            raise ConnectionError("broker down")
        self.sent.append((spec.name, message.job_id))

    def ping(self) -> None:
        if self.broken:
            raise ConnectionError("broker down")


@dataclass
class Api:
    client: TestClient
    runtime: Runtime
    queue: RecordingQueue
    key: str
    other_key: str
    blob_root: Path

    def auth(self, key: str | None = None) -> dict[str, str]:
        return {"Authorization": f"Bearer {key or self.key}"}

    def run_queued_jobs(self, pipeline: Pipeline = import_motions.run) -> list[str]:
        """Run every sent task in-process, as the worker would (same pipeline, same runner)."""
        outcomes = []
        while self.queue.sent:
            _, job_id = self.queue.sent.pop(0)
            outcomes.append(
                run_job(job_id, pipeline, sessions=self.runtime.sessions, blobs=self.runtime.blobs)
            )
        return outcomes

    def upload(self, path: Path, label: str) -> str:
        """Upload one clip with one label; its motion id."""
        r = self.client.post(
            "/v1/motions",
            headers=self.auth(),
            files={"file": (path.name, path.read_bytes(), "application/octet-stream")},
            data={"labels": [label]},
        )
        assert r.status_code == 201, r.text
        return str(r.json()["id"])

    def stored_blobs(self) -> list[Path]:
        return sorted(p for p in self.blob_root.rglob("*") if p.is_file())


def make_settings(tmp_path: Path, **overrides: object) -> ApiSettings:
    return ApiSettings(
        database_url=f"sqlite:///{tmp_path / 'api.sqlite3'}",
        blob_store=f"file://{tmp_path / 'blobs'}",
        broker_url="memory://",
        **{"data_dir": data_dir(), **overrides},  # type: ignore[arg-type]  (built-in rigs read it)
    )


@contextlib.contextmanager
def open_api(tmp_path: Path) -> Iterator[Api]:
    """An app on a fresh database and blob folder under ``tmp_path``, with tenants acme and globex."""
    settings = make_settings(tmp_path, max_upload_bytes=400_000)
    queue = RecordingQueue()
    app = create_app(settings, queue=queue)
    runtime: Runtime = app.state.runtime
    metadata.create_all(runtime.engine)
    with runtime.sessions() as session:
        key = tenants.create_key(session=session, tenant_name="acme")
        other = tenants.create_key(session=session, tenant_name="globex")
    with TestClient(app) as client:
        yield Api(client, runtime, queue, key, other, tmp_path / "blobs")


@pytest.fixture
def api(tmp_path: Path) -> Iterator[Api]:
    with open_api(tmp_path) as opened:
        yield opened


@pytest.fixture(scope="session")
def bandai2_clips(mocap_dir: Path) -> list[Path]:
    clips = sorted((mocap_dir.joinpath(*BANDAI2)).glob("*.bvh"))
    assert len(clips) >= 20
    return clips
