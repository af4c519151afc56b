"""The curl flow in-process: upload bandai2 clips, list, download, batch-import a zip of 20."""

from __future__ import annotations

import io
import uuid
import zipfile
from pathlib import Path

import motionmodel
from tests.api.conftest import Api


def upload(api: Api, path: Path, **form: object) -> dict:
    response = api.client.post(
        "/v1/motions",
        headers=api.auth(),
        files={"file": (path.name, path.read_bytes(), "application/octet-stream")},
        data=form,
    )
    assert response.status_code == 201, response.text
    return response.json()


def test_upload_list_download(api: Api, bandai2_clips: list[Path]) -> None:
    clips = bandai2_clips[:3]
    created = [upload(api, path, labels=["walk", "bandai"]) for path in clips]
    for body, path in zip(created, clips, strict=True):
        expected = motionmodel.read_bvh(path)
        assert body["frames"] == expected.n_frames
        assert body["summary"]["frames"] == expected.n_frames
        assert body["joints"] == len(expected.skeleton.names)
        assert body["labels"] == ["bandai", "walk"]
        assert body["name"] == path.stem
    assert len({b["skeleton"] for b in created}) == 1

    listing = api.client.get("/v1/motions", headers=api.auth(), params={"limit": 2}).json()
    assert listing["total"] == 3 and len(listing["items"]) == 2
    assert [m["id"] for m in listing["items"]] == [b["id"] for b in created[:2]]
    assert api.client.get("/v1/motions", headers=api.auth(), params={"label": "nope"}).json()["total"] == 0
    assert (
        api.client.get("/v1/motions", headers=api.auth(), params={"skeleton": created[0]["skeleton"]}).json()[
            "total"
        ]
        == 3
    )

    got = api.client.get(f"/v1/motions/{created[0]['id']}", headers=api.auth())
    assert got.status_code == 200 and got.json()["frames"] == created[0]["frames"]

    bvh = api.client.get(f"/v1/motions/{created[0]['id']}/bvh", headers=api.auth())
    assert bvh.status_code == 200 and bvh.headers["content-type"].startswith("application/x-bvh")
    assert bvh.content == clips[0].read_bytes()
    again = motionmodel.read_bvh(bvh.content)
    assert again.skeleton.channels == motionmodel.read_bvh(clips[0]).skeleton.channels


def test_patch_and_delete(api: Api, bandai2_clips: list[Path]) -> None:
    body = upload(api, bandai2_clips[0])
    patched = api.client.patch(
        f"/v1/motions/{body['id']}", headers=api.auth(), json={"labels": ["walk", "active"], "name": "w1"}
    )
    assert patched.status_code == 200
    assert (patched.json()["labels"], patched.json()["name"]) == (["active", "walk"], "w1")
    assert api.client.get("/v1/motions", headers=api.auth(), params={"label": "active"}).json()["total"] == 1
    assert len(api.stored_blobs()) == 1
    assert api.client.delete(f"/v1/motions/{body['id']}", headers=api.auth()).status_code == 204
    assert api.client.get(f"/v1/motions/{body['id']}", headers=api.auth()).status_code == 404
    assert api.stored_blobs() == []


def zip_of(paths: list[Path], extra: dict[str, bytes] | None = None) -> bytes:
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as archive:
        for path in paths:
            archive.write(path, f"clips/{path.name}")
        for name, data in (extra or {}).items():
            archive.writestr(name, data)
    return buffer.getvalue()


def test_batch_import_of_20_clips(api: Api, bandai2_clips: list[Path]) -> None:
    clips = bandai2_clips[:20]
    response = api.client.post(
        "/v1/motions:batch",
        headers=api.auth(),
        files={"archive": ("walks.zip", zip_of(clips, {"README.txt": b"not a clip"}), "application/zip")},
        data={"labels": ["walk"]},
    )
    assert response.status_code == 202, response.text
    job = response.json()
    assert response.headers["location"] == f"/v1/jobs/{job['id']}"
    assert (job["state"], job["progress"], job["kind"]) == ("queued", 0.0, "motions.import")
    assert len(api.queue.sent) == 1

    assert api.run_queued_jobs() == ["succeeded"]
    done = api.client.get(f"/v1/jobs/{job['id']}", headers=api.auth()).json()
    assert (done["state"], done["progress"], done["attempts"], done["error"]) == ("succeeded", 1.0, 1, None)
    assert done["result"]["imported"] == 20 and done["result"]["failed"] == 0
    frames = {f["file"]: f["frames"] for f in done["result"]["files"]}
    for path in clips:
        assert frames[f"clips/{path.name}"] == motionmodel.read_bvh(path).n_frames

    imported = api.client.get(
        "/v1/motions", headers=api.auth(), params={"job_id": job["id"], "limit": 100}
    ).json()
    assert imported["total"] == 20
    assert all(m["labels"] == ["walk"] for m in imported["items"])

    # A duplicate delivery of the same job changes nothing.
    api.queue.sent.append(("motionmodel.motions.import_batch", uuid.UUID(job["id"])))
    assert api.run_queued_jobs() == ["skipped"]
    assert api.client.get("/v1/motions", headers=api.auth()).json()["total"] == 20


def test_batch_with_a_bad_clip_reports_it_and_imports_the_rest(api: Api, bandai2_clips: list[Path]) -> None:
    broken = bandai2_clips[0].read_bytes()[:5000]
    response = api.client.post(
        "/v1/motions:batch",
        headers=api.auth(),
        files={"archive": ("w.zip", zip_of(bandai2_clips[1:3], {"bad.bvh": broken}), "application/zip")},
    )
    assert response.status_code == 202
    api.run_queued_jobs()
    done = api.client.get(response.headers["location"], headers=api.auth()).json()
    assert done["state"] == "succeeded" and done["result"]["imported"] == 2
    (bad,) = [f for f in done["result"]["files"] if "error" in f]
    assert bad["file"] == "bad.bvh" and bad["error"]["line"] is not None and bad["error"]["reason"]
