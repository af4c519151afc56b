"""Idempotency-Key on creating POSTs, and a re-uploaded clip reported instead of stored twice."""

from __future__ import annotations

import io
import zipfile
from pathlib import Path

from tests.api.conftest import Api


def test_a_retried_upload_with_its_key_creates_one_motion(api: Api, bandai2_clips: list[Path]) -> None:
    data = bandai2_clips[0].read_bytes()
    headers = {**api.auth(), "Idempotency-Key": "upload-1"}
    first = api.client.post("/v1/motions", headers=headers, files={"file": ("a.bvh", data)})
    # A retry of the same request (say the first answer was lost; the client's multipart
    # boundary is new): the stored answer comes back.
    retry = api.client.post("/v1/motions", headers=headers, files={"file": ("a.bvh", data)})
    assert first.status_code == retry.status_code == 201
    assert retry.headers["Idempotent-Replayed"] == "true" and "Idempotent-Replayed" not in first.headers
    assert retry.json() == first.json() and retry.headers["Location"] == first.headers["Location"]
    assert api.client.get("/v1/motions", headers=api.auth()).json()["total"] == 1
    # The same key on another operation is a conflict, and keys are per tenant.
    other = api.client.post("/v1/models", headers=headers, json={"label": "walk"})
    assert other.status_code == 409 and other.headers["content-type"] == "application/problem+json"
    theirs = api.client.post(
        "/v1/motions",
        headers={**api.auth(api.other_key), "Idempotency-Key": "upload-1"},
        files={"file": ("a.bvh", data)},
    )
    assert theirs.status_code == 201 and theirs.json()["id"] != first.json()["id"]


def test_a_key_reused_for_another_request_is_a_conflict_not_the_first_answer(
    api: Api, bandai2_clips: list[Path]
) -> None:
    # Found by schemathesis: an invalid upload under a key a valid one had used got its 202.
    data = bandai2_clips[0].read_bytes()
    headers = {**api.auth(), "Idempotency-Key": "reused"}
    first = api.client.post("/v1/motions", headers=headers, files={"file": ("a.bvh", data)})
    assert first.status_code == 201
    for files, form in [
        ({"file": ("a.bvh", data + b"\n")}, {}),  # other bytes
        ({"file": ("b.bvh", data)}, {}),  # another file name
        ({"file": ("a.bvh", data)}, {"labels": "walk"}),  # another field
    ]:
        other = api.client.post("/v1/motions", headers=headers, files=files, data=form)
        assert other.status_code == 409, other.text
        assert "different POST /v1/motions request" in other.json()["detail"]
    assert api.client.get("/v1/motions", headers=api.auth()).json()["total"] == 1
    # JSON bodies compare as JSON: the same request with its keys in another order is a retry.
    model = {**api.auth(), "Idempotency-Key": "model-1"}
    ids = [first.json()["id"]]
    trained = api.client.post("/v1/models", headers=model, json={"motion_ids": ids, "variance": 0.9})
    again = api.client.post("/v1/models", headers=model, json={"variance": 0.9, "motion_ids": ids})
    assert trained.status_code == again.status_code == 202, trained.text
    assert again.json() == trained.json() and again.headers["Idempotent-Replayed"] == "true"
    other = api.client.post("/v1/models", headers=model, json={"motion_ids": ids, "variance": 0.8})
    assert other.status_code == 409 and len(api.queue.sent) == 1


def test_a_failed_request_releases_its_key(api: Api, bandai2_clips: list[Path]) -> None:
    headers = {**api.auth(), "Idempotency-Key": "k2"}
    bad = api.client.post("/v1/motions", headers=headers, files={"file": ("a.bvh", b"HIERARCHY\n")})
    assert bad.status_code == 422
    good = api.client.post(
        "/v1/motions", headers=headers, files={"file": ("a.bvh", bandai2_clips[0].read_bytes())}
    )
    assert good.status_code == 201


def test_a_batch_retried_with_its_key_queues_one_job(api: Api, bandai2_clips: list[Path]) -> None:
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as archive:
        archive.write(bandai2_clips[0], bandai2_clips[0].name)
    headers = {**api.auth(), "Idempotency-Key": "batch-1"}
    files = {"archive": ("a.zip", buffer.getvalue(), "application/zip")}
    first = api.client.post("/v1/motions:batch", headers=headers, files=files)
    again = api.client.post("/v1/motions:batch", headers=headers, files=files)
    assert first.status_code == again.status_code == 202 and first.json()["id"] == again.json()["id"]
    assert len(api.queue.sent) == 1


def test_the_same_clip_uploaded_again_is_reported_not_stored(api: Api, bandai2_clips: list[Path]) -> None:
    data = bandai2_clips[0].read_bytes()
    first = api.client.post("/v1/motions", headers=api.auth(), files={"file": ("a.bvh", data)})
    again = api.client.post("/v1/motions", headers=api.auth(), files={"file": ("renamed.bvh", data)})
    assert (first.status_code, again.status_code) == (201, 200)
    assert again.json()["id"] == first.json()["id"]
    assert api.client.get("/v1/motions", headers=api.auth()).json()["total"] == 1
    # In a batch too: reported as a duplicate of the stored motion, not imported twice.
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as archive:
        archive.writestr("same.bvh", data)
        archive.write(bandai2_clips[1], bandai2_clips[1].name)
    files = {"archive": ("a.zip", buffer.getvalue(), "application/zip")}
    job = api.client.post("/v1/motions:batch", headers=api.auth(), files=files).json()
    api.run_queued_jobs()
    result = api.client.get(f"/v1/jobs/{job['id']}", headers=api.auth()).json()["result"]
    assert (result["imported"], result["duplicates"], result["failed"]) == (1, 1, 0)
    (duplicate,) = [f for f in result["files"] if f.get("duplicate")]
    assert duplicate["file"] == "same.bvh" and duplicate["motion_id"] == first.json()["id"]
    assert api.client.get("/v1/motions", headers=api.auth()).json()["total"] == 2


def test_a_reupload_with_new_labels_labels_the_stored_motion(api: Api, bandai2_clips: list[Path]) -> None:
    data = bandai2_clips[0].read_bytes()
    first = api.client.post(
        "/v1/motions", headers=api.auth(), files={"file": ("a.bvh", data)}, data={"labels": "a"}
    )
    again = api.client.post(
        "/v1/motions", headers=api.auth(), files={"file": ("a.bvh", data)}, data={"labels": "b"}
    )
    assert again.status_code == 200 and again.json()["id"] == first.json()["id"]
    assert again.json()["labels"] == ["a", "b"]
