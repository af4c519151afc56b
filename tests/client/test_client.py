"""The generated client (motionmodel_client) against the live app: upload BVH clips, train a model
and wait for its job, synthesise BVH and GLB (the bytes kept and parsed), and errors parsed into
the ``Problem`` model."""

from __future__ import annotations

import json
import uuid
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from motionapi.formats import FORMATS
from motionmodel.io.bvh import read_bvh
from motionmodel.io.glb_read import read_glb_motion
from motionmodel_client import AuthenticatedClient
from motionmodel_client.api.jobs import get_job
from motionmodel_client.api.models import synthesize, train_model
from motionmodel_client.api.motions import get_motion, upload_motion
from motionmodel_client.models import (
    JobOut,
    MotionOut,
    Problem,
    SynthesizeRequest,
    SynthesizeRequestKnobs,
    TrainableAction,
    TrainRequest,
    UploadMotionBody,
)
from motionmodel_client.types import File
from motionworker.pipelines import train_model as train_pipeline
from motionworker.runner import run_job
from tests.api.conftest import Api

BASE_URL = "http://testserver"


def _client(api: Api, key: str | None) -> AuthenticatedClient:
    """The generated client over the ASGI app (Starlette's test transport); ``key=None`` sends none."""
    headers = {} if key is None else {"Authorization": f"Bearer {key}"}
    return AuthenticatedClient(base_url=BASE_URL, token=key or "").set_httpx_client(
        TestClient(api.client.app, base_url=BASE_URL, headers=headers)
    )


def _work(api: Api) -> None:
    """The worker: run every task sent so far (in-process, the same runner and pipeline)."""
    while api.queue.sent:
        _, job_id = api.queue.sent.pop(0)
        run_job(job_id, train_pipeline.run, sessions=api.runtime.sessions, blobs=api.runtime.blobs)


def _wait(client: AuthenticatedClient, api: Api, job_id: uuid.UUID, polls: int = 5) -> JobOut:
    """Poll the job through the client until it is finished (the worker runs between polls)."""
    for _ in range(polls):
        job = get_job.sync(job_id, client=client)
        assert isinstance(job, JobOut)
        if job.state in {"succeeded", "failed", "cancelled"}:
            return job
        _work(api)
    raise AssertionError(f"job {job_id} still {job.state} after {polls} polls")


@pytest.fixture
def model_id(api: Api, bandai2_clips: list[Path]) -> tuple[AuthenticatedClient, str]:
    client = _client(api, api.key)
    for path in [p for p in bandai2_clips if "_walk_normal_00" in p.name][:3]:
        with path.open("rb") as f:
            body = UploadMotionBody(file=File(payload=f, file_name=path.name), labels=["walk"])
            uploaded = upload_motion.sync_detailed(client=client, body=body)
        assert uploaded.status_code == 201, uploaded.content
        assert isinstance(uploaded.parsed, MotionOut) and uploaded.parsed.labels == ["walk"]
        assert uploaded.headers["Location"] == f"/v1/motions/{uploaded.parsed.id}"
    started = train_model.sync_detailed(
        client=client, body=TrainRequest(label="walk", action=TrainableAction.WALK, name="w")
    )
    assert started.status_code == 202 and isinstance(started.parsed, JobOut), started.content
    assert started.parsed.state == "queued" and started.parsed.kind == "models.train"
    job = _wait(client, api, started.parsed.id)
    assert job.state == "succeeded" and job.progress == 1.0, job.error
    assert job.result is not None
    return client, str(job.result["model_id"])


def test_synthesis_through_the_client_keeps_bvh_and_glb_bytes(
    model_id: tuple[AuthenticatedClient, str],
) -> None:
    client, model = model_id
    body = SynthesizeRequest(knobs=SynthesizeRequestKnobs.from_dict({"speed": 1.1}), cycles=2)
    as_bvh = synthesize.sync_detailed(uuid.UUID(model), client=client, body=body, format_="bvh")
    assert as_bvh.status_code == 200, as_bvh.content
    assert as_bvh.headers["content-type"].startswith(FORMATS["bvh"].media_type)
    assert isinstance(as_bvh.parsed, File)
    bvh = as_bvh.parsed.payload.read()
    motion = read_bvh(bvh)
    facts = json.loads(as_bvh.headers["X-MotionModel-Synthesis"])
    assert motion.n_frames == facts["frames"] > 30 and motion.skeleton.n_joints == 22

    as_glb = synthesize.sync_detailed(uuid.UUID(model), client=client, body=body, accept="model/gltf-binary")
    assert as_glb.status_code == 200, as_glb.content
    assert as_glb.headers["content-type"] == FORMATS["glb"].media_type
    assert isinstance(as_glb.parsed, File)
    glb = as_glb.parsed.payload.read()
    assert glb[:4] == b"glTF" and int.from_bytes(glb[8:12], "little") == len(glb)
    figure = read_glb_motion(glb)
    # The same synthesis (same request, cached model) in both formats.
    assert figure.n_frames == motion.n_frames and figure.skeleton.n_joints == motion.skeleton.n_joints


def test_errors_come_back_as_problems(api: Api, model_id: tuple[AuthenticatedClient, str]) -> None:
    client, model = model_id
    missing = uuid.uuid4()
    not_found = get_motion.sync_detailed(missing, client=client)
    assert not_found.status_code == 404 and isinstance(not_found.parsed, Problem)
    assert not_found.parsed.type_ == "/problems/not-found" and str(missing) in not_found.parsed.detail

    unknown_knob = SynthesizeRequest(knobs=SynthesizeRequestKnobs.from_dict({"sped": 1.0}))
    invalid = synthesize.sync_detailed(uuid.UUID(model), client=client, body=unknown_knob)
    assert invalid.status_code == 422 and isinstance(invalid.parsed, Problem), invalid.content
    assert invalid.parsed.type_ == "/problems/invalid-input" and invalid.parsed.title == "Invalid input"
    assert invalid.parsed.errors and "sped" in invalid.parsed.errors[0].reason + invalid.parsed.detail

    anonymous = get_motion.sync_detailed(missing, client=_client(api, None))
    assert anonymous.status_code == 401 and isinstance(anonymous.parsed, Problem)
    assert anonymous.parsed.type_ == "/problems/unauthorized"
