"""/v1/models, /v1/units, /v1/motions/{id}/keyframes: train as a job, report, synthesise BVH."""

from __future__ import annotations

import json
import math
import uuid
from pathlib import Path

import pytest

from motionmodel.core import ops
from motionmodel.io.bvh import read_bvh
from motionworker.pipelines import train_model
from motionworker.runner import run_job
from tests.api.conftest import Api


def _upload(api: Api, path: Path, label: str) -> str:
    return api.upload(path, label)


def _run(api: Api) -> list[str]:
    return api.run_queued_jobs(train_model.run)


@pytest.fixture
def trained(api: Api, bandai2_clips: list[Path]) -> tuple[Api, str, list[str]]:
    takes = [p for p in bandai2_clips if "_walk_normal_00" in p.name][:3]
    ids = [_upload(api, p, "walk") for p in takes]
    r = api.client.post(
        "/v1/models", headers=api.auth(), json={"label": "walk", "action": "walk", "name": "w"}
    )
    assert r.status_code == 202, r.text
    assert r.headers["Location"] == f"/v1/jobs/{r.json()['id']}"
    assert r.json()["kind"] == "models.train"
    job_id = r.json()["id"]
    assert _run(api) == ["succeeded"]
    job = api.client.get(f"/v1/jobs/{job_id}", headers=api.auth()).json()
    assert job["state"] == "succeeded" and job["progress"] == 1.0
    return api, job["result"]["model_id"], ids


def test_training_job_stores_a_model_with_its_report(trained: tuple[Api, str, list[str]]) -> None:
    api, model_id, ids = trained
    page = api.client.get("/v1/models", headers=api.auth()).json()
    assert page["total"] == 1 and page["items"][0]["id"] == model_id
    detail = api.client.get(f"/v1/models/{model_id}", headers=api.auth()).json()
    assert detail["action"] == "walk" and detail["units"] >= 15 and detail["m"] >= 1
    report = detail["report"]
    assert report["motion_ids"] == sorted(ids) or set(report["motion_ids"]) == set(ids)
    assert report["geometry_variance_curve"][detail["m"] - 1] >= 0.95
    assert {k["name"] for k in report["knobs"]} >= {"speed", "stride"}
    assert api.client.get(f"/v1/models/{model_id}", headers=api.auth(api.other_key)).status_code == 404


def test_synthesize_returns_bvh_from_the_cache(trained: tuple[Api, str, list[str]], tmp_path: Path) -> None:
    api, model_id, _ = trained
    body = {"knobs": {"speed": 1.1}, "cycles": 3}
    r = api.client.post(f"/v1/models/{model_id}/synthesize", headers=api.auth(), json=body)
    assert r.status_code == 200, r.text
    assert r.headers["content-type"].startswith("application/x-bvh")
    facts = json.loads(r.headers["X-MotionModel-Synthesis"])
    # Three cycles and the stance after the last landing.
    assert facts["pieces"] == 4 and facts["characters"] == 1
    assert facts["quality"]["natural"] is True and facts["quality"]["problems"] == []
    motion = read_bvh(r.content)
    assert motion.n_frames == facts["frames"] and motion.skeleton.unit == "cm"
    cache = api.runtime.models
    loads = cache.loads
    r = api.client.post(
        f"/v1/models/{model_id}/synthesize", headers=api.auth(), json={"to": [2.0, 4.0], "seed": 3}
    )
    assert r.status_code == 200, r.text
    assert cache.loads == loads  # served from the runtime's cache
    end = ops.pelvis_transforms(read_bvh(r.content))[0][-1]
    assert math.hypot(end[0] - 2.0, end[2] - 4.0) < 0.05


def test_bad_synthesis_requests_are_422_naming_what_is_allowed(trained: tuple[Api, str, list[str]]) -> None:
    api, model_id, _ = trained
    url = f"/v1/models/{model_id}/synthesize"
    r = api.client.post(url, headers=api.auth(), json={"knobs": {"sped": 1.0}})
    assert r.status_code == 422
    assert r.headers["content-type"].startswith("application/problem+json")
    assert "unknown knob 'sped'" in r.json()["detail"] and "speed" in r.json()["detail"]
    r = api.client.post(url, headers=api.auth(), json={"knobs": {"speed": 20.0}})
    assert r.status_code == 422 and "allowed" in r.json()["detail"]
    r = api.client.post(url, headers=api.auth(), json={"cycles": 0})
    assert r.status_code == 422
    r = api.client.post(f"/v1/models/{uuid.uuid4()}/synthesize", headers=api.auth(), json={})
    assert r.status_code == 404


def test_every_synthesis_carries_its_quality_report(trained: tuple[Api, str, list[str]]) -> None:
    api, model_id, _ = trained
    url = f"/v1/models/{model_id}/synthesize"
    r = api.client.post(url + "?format=json", headers=api.auth(), json={"cycles": 2})
    assert r.status_code == 200 and r.headers["content-type"].startswith("application/json")
    quality = r.json()["quality"]
    assert quality["natural"] and 0 < quality["pelvis_accel_ratio"] <= 1.2
    r = api.client.post(url, headers={**api.auth(), "Accept": "application/json"}, json={"cycles": 2})
    assert r.json()["quality"] == quality
    # Far outside the prior the walk lurches: refused with the report, unless asked anyway.
    wild = {"alpha": [9.0, -9.0, 9.0], "beta": [6.0, -6.0], "cycles": 2}
    r = api.client.post(url, headers=api.auth(), json=wild)
    assert r.status_code == 422, r.text
    problem = r.json()
    assert problem["type"] == "/problems/unnatural-motion" and not problem["quality"]["natural"]
    assert problem["quality"]["problems"] and "allow_unnatural" in problem["detail"]
    r = api.client.post(url, headers=api.auth(), json={**wild, "allow_unnatural": True})
    assert r.status_code == 200
    assert json.loads(r.headers["X-MotionModel-Synthesis"])["quality"]["natural"] is False
    # A target the steps cannot reach says what they can.
    r = api.client.post(url, headers=api.auth(), json={"steps": 2, "to": [0.0, 6.0]})
    assert r.status_code == 422
    assert (
        "2 steps of this walk reach at most" in r.json()["detail"] and "needs at least" in r.json()["detail"]
    )


def test_units_and_keyframes(trained: tuple[Api, str, list[str]]) -> None:
    api, model_id, ids = trained
    units = api.client.get("/v1/units", headers=api.auth()).json()["items"]
    assert len(units) == 1 and units[0]["model_id"] == model_id
    assert units[0]["label_sequence"][0] == "left_foot_strike" and units[0]["takes"] == 3
    body = {
        "keyframes": [{"frame": 50, "label": "right_foot_strike"}, {"frame": 31, "label": "left_foot_strike"}]
    }
    r = api.client.put(f"/v1/motions/{ids[0]}/keyframes", headers=api.auth(), json=body)
    assert r.status_code == 200, r.text
    assert [k["frame"] for k in r.json()["keyframes"]] == [31, 50]
    r = api.client.put(
        f"/v1/motions/{ids[0]}/keyframes",
        headers=api.auth(),
        json={"keyframes": [{"frame": 99999, "label": "x"}]},
    )
    assert r.status_code == 422 and "beyond" in r.json()["detail"]
    r = api.client.put(f"/v1/motions/{ids[0]}/keyframes", headers=api.auth(api.other_key), json=body)
    assert r.status_code == 404


def test_training_requests_are_checked_before_queueing(api: Api) -> None:
    r = api.client.post("/v1/models", headers=api.auth(), json={"label": "walk"})
    assert r.status_code == 422 and "no motions have the label" in r.json()["detail"]
    r = api.client.post("/v1/models", headers=api.auth(), json={})
    assert r.status_code == 422
    r = api.client.post("/v1/models", headers=api.auth(), json={"motion_ids": [str(uuid.uuid4())]})
    assert r.status_code == 422
    assert not api.queue.sent


def test_too_few_cycles_fail_the_job_with_the_reason(
    api: Api, bandai2_clips: list[Path], tmp_path: Path
) -> None:
    clip = read_bvh(next(p for p in bandai2_clips if "_walk_normal_001" in p.name))
    short = tmp_path / "short.bvh"
    from motionmodel.io.bvh import write_bvh

    write_bvh(clip[0:60], short)
    motion_id = _upload(api, short, "short")
    r = api.client.post("/v1/models", headers=api.auth(), json={"motion_ids": [motion_id]})
    assert r.status_code == 202
    assert _run(api) == ["failed"]
    job = api.client.get(r.headers["Location"], headers=api.auth()).json()
    assert job["error"]["code"] == "training-failed"
    assert "no units" in job["error"]["message"] and "two left foot landings" in job["error"]["message"]


def test_a_redelivered_training_job_trains_once(trained: tuple[Api, str, list[str]]) -> None:
    api, model_id, _ = trained
    assert api.client.get(f"/v1/models/{model_id}", headers=api.auth()).status_code == 200
    jobs = api.client.get("/v1/jobs?kind=models.train", headers=api.auth()).json()["items"]
    job_id = uuid.UUID(jobs[0]["id"])
    assert (
        run_job(job_id, train_model.run, sessions=api.runtime.sessions, blobs=api.runtime.blobs) == "skipped"
    )
    assert api.client.get("/v1/models", headers=api.auth()).json()["total"] == 1


def test_broker_down_is_503(api: Api, bandai2_clips: list[Path]) -> None:
    _upload(api, bandai2_clips[0], "walk")
    api.queue.broken = True
    r = api.client.post("/v1/models", headers=api.auth(), json={"label": "walk"})
    assert r.status_code == 503
