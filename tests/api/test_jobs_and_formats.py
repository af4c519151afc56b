"""Jobs over HTTP (list filters, cancel, 409 once finished) and ASF/AMC uploads."""

from __future__ import annotations

import io
import zipfile
from pathlib import Path

import motionmodel
from tests.api.conftest import Api


def start_import(api: Api, clip: Path) -> dict:
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as archive:
        archive.write(clip, clip.name)
    response = api.client.post(
        "/v1/motions:batch",
        headers=api.auth(),
        files={"archive": ("a.zip", buffer.getvalue(), "application/zip")},
    )
    assert response.status_code == 202, response.text
    return response.json()


def test_cancel_a_queued_job_then_its_delivery_does_nothing(api: Api, bandai2_clips: list[Path]) -> None:
    job = start_import(api, bandai2_clips[0])
    cancelled = api.client.delete(f"/v1/jobs/{job['id']}", headers=api.auth())
    assert cancelled.status_code == 200 and cancelled.json()["state"] == "cancelled"
    assert cancelled.json()["finished_at"] is not None
    again = api.client.delete(f"/v1/jobs/{job['id']}", headers=api.auth())
    assert again.status_code == 409 and again.json()["type"] == "/problems/conflict"
    assert api.run_queued_jobs() == ["skipped"]
    assert api.client.get("/v1/motions", headers=api.auth()).json()["total"] == 0


def test_list_jobs_filters_by_state_and_kind(api: Api, bandai2_clips: list[Path]) -> None:
    first = start_import(api, bandai2_clips[0])
    api.run_queued_jobs()
    second = start_import(api, bandai2_clips[1])

    def ids(**params: str) -> list[str]:
        return [
            j["id"] for j in api.client.get("/v1/jobs", headers=api.auth(), params=params).json()["items"]
        ]

    assert ids() == [second["id"], first["id"]]
    assert ids(state="succeeded") == [first["id"]]
    assert ids(state="queued") == [second["id"]]
    assert ids(kind="motions.import", state="queued") == [second["id"]]
    assert ids(kind="models.train") == []
    assert api.client.get("/v1/jobs", headers=api.auth(), params={"state": "exploded"}).status_code == 422


def test_asf_amc_upload_is_stored_as_bvh(api: Api, mocap_dir: Path) -> None:
    asf, amc = mocap_dir / "walk" / "cmu35" / "35.asf", mocap_dir / "walk" / "cmu35" / "35_01.amc"
    response = api.client.post(
        "/v1/motions",
        headers=api.auth(),
        files={"asf": (asf.name, asf.read_bytes()), "amc": (amc.name, amc.read_bytes())},
    )
    assert response.status_code == 201, response.text
    body = response.json()
    expected = motionmodel.read_asf_amc(asf, amc)
    assert (body["source_format"], body["frames"], body["name"]) == ("asf+amc", expected.n_frames, "35_01")
    bvh = api.client.get(body["bvh_url"], headers=api.auth()).content
    again = motionmodel.read_bvh(bvh)
    assert again.n_frames == expected.n_frames and again.skeleton.names == expected.skeleton.names


def test_asf_without_amc_is_422(api: Api, mocap_dir: Path) -> None:
    asf = mocap_dir / "walk" / "cmu35" / "35.asf"
    response = api.client.post("/v1/motions", headers=api.auth(), files={"asf": (asf.name, asf.read_bytes())})
    assert response.status_code == 422 and "asf" in response.json()["detail"]
    assert api.stored_blobs() == []


def test_bad_amc_names_the_amc_file(api: Api, mocap_dir: Path) -> None:
    asf = mocap_dir / "walk" / "cmu35" / "35.asf"
    response = api.client.post(
        "/v1/motions",
        headers=api.auth(),
        files={"asf": (asf.name, asf.read_bytes()), "amc": ("bad.amc", b":FULLY-SPECIFIED\n1\nroot 1 2 x\n")},
    )
    assert response.status_code == 422, response.text
    (error,) = response.json()["errors"]
    assert error["file"] == "bad.amc" and error["reason"]
    assert api.stored_blobs() == []


def test_callback_url_is_checked_and_kept(api: Api, bandai2_clips: list[Path]) -> None:
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as archive:
        archive.write(bandai2_clips[0], bandai2_clips[0].name)
    files = {"archive": ("a.zip", buffer.getvalue(), "application/zip")}
    bad = api.client.post(
        "/v1/motions:batch", headers=api.auth(), files=files, data={"callback_url": "ftp://x"}
    )
    assert bad.status_code == 422 and bad.json()["errors"][0]["file"] == "callback_url"
    assert api.stored_blobs() == [] and api.queue.sent == []
    url = "https://93.184.215.14:8443/hook"  # a public address
    good = api.client.post("/v1/motions:batch", headers=api.auth(), files=files, data={"callback_url": url})
    assert good.status_code == 202 and good.json()["callback_url"] == url


def test_every_hostile_callback_url_is_refused_and_nothing_is_stored(
    api: Api, bandai2_clips: list[Path]
) -> None:
    from tests.motionstore.test_callbacks import HOSTILE

    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as archive:
        archive.write(bandai2_clips[0], bandai2_clips[0].name)
    files = {"archive": ("a.zip", buffer.getvalue(), "application/zip")}
    for url in HOSTILE:
        r = api.client.post("/v1/motions:batch", headers=api.auth(), files=files, data={"callback_url": url})
        error = r.json()["errors"][0]
        assert r.status_code == 422 and "callback_url" in error.get("file", error.get("field")), url
        assert r.headers["content-type"] == "application/problem+json"
        train = api.client.post("/v1/models", headers=api.auth(), json={"label": "walk", "callback_url": url})
        error = train.json()["errors"][0]
        assert train.status_code == 422 and "callback_url" in error.get("file", error.get("field")), url
    assert api.stored_blobs() == [] and api.queue.sent == []
