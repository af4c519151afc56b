"""Videos and trajectories over HTTP in-process: upload, tracking job (run as the worker would), tracks,
preview; bad videos, homographies and trajectory files get clear 4xx or failed jobs and store nothing."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import cv2
import httpx
import numpy as np
import pytest

from motionstore.videos.tasks import TRACK_VIDEO
from motionworker.pipelines import track_video
from motionworker.runner import run_job
from tests.api.conftest import Api
from tests.motionmodel.tracking.conftest import SyntheticVideo, make_walkers_video


@pytest.fixture
def walkers(tmp_path: Path) -> SyntheticVideo:
    return make_walkers_video(tmp_path / "walkers.avi", n_frames=40)


def _upload(api: Api, path: Path, files: dict[str, Any] | None = None, **form: Any) -> httpx.Response:
    parts = {"file": (path.name, path.read_bytes(), "video/x-msvideo"), **(files or {})}
    return api.client.post("/v1/videos", headers=api.auth(), files=parts, data=form)


def _run_tracking(api: Api) -> list[str]:
    outcomes = []
    while api.queue.sent:
        name, job_id = api.queue.sent.pop(0)
        assert name == TRACK_VIDEO.name
        outcomes.append(
            run_job(job_id, track_video.run, sessions=api.runtime.sessions, blobs=api.runtime.blobs)
        )
    return outcomes


def test_upload_track_download(api: Api, walkers: SyntheticVideo, tmp_path: Path) -> None:
    hfile = tmp_path / "H.txt"
    hfile.write_text("0.01 0 0\n0 0.01 0\n0 0 1\n")
    response = _upload(
        api, walkers.path, files={"homography": ("H.txt", hfile.read_bytes(), "text/plain")}, detector="bgsub"
    )
    assert response.status_code == 202, response.text
    body = response.json()
    assert response.headers["Location"] == f"/v1/videos/{body['id']}"
    assert body["state"] == "queued" and body["width"] == 320 and body["frames"] == 40
    assert api.queue.sent and api.queue.sent[0][0] == TRACK_VIDEO.name

    early = api.client.get(f"/v1/videos/{body['id']}/tracks", headers=api.auth())
    assert early.status_code == 409 and "queued" in early.json()["detail"]

    assert _run_tracking(api) == ["succeeded"]
    got = api.client.get(f"/v1/videos/{body['id']}", headers=api.auth()).json()
    assert got["state"] == "succeeded" and got["tracks"] == 2
    assert got["job"]["progress"] == 1.0

    tracks = api.client.get(f"/v1/videos/{body['id']}/tracks", headers=api.auth())
    assert tracks.status_code == 200
    doc = tracks.json()
    assert doc["format"] == "motionmodel.tracks/1" and len(doc["tracks"]) == 2
    first = doc["tracks"][0]
    assert first["ground"] is not None and len(first["speed"]) == len(first["frames"])
    # 1 px = 1 cm: walkers move 0.25-0.3 m/s at 10 fps.
    assert 0.15 < float(np.median(first["speed"])) < 0.45

    mot = api.client.get(f"/v1/videos/{body['id']}/tracks", headers=api.auth(), params={"format": "mot"})
    assert mot.status_code == 200 and mot.headers["content-type"].startswith("text/plain")
    rows = [line.split(",") for line in mot.text.splitlines()]
    assert len(rows) == sum(len(t["frames"]) for t in doc["tracks"]) and len(rows[0]) == 10

    png = api.client.get(f"/v1/videos/{body['id']}/preview.png", headers=api.auth(), params={"frame": 20})
    assert png.status_code == 200 and png.headers["content-type"] == "image/png"
    image = cv2.imdecode(np.frombuffer(png.content, np.uint8), cv2.IMREAD_COLOR)
    assert image is not None and image.shape == (240, 320, 3)

    other = api.client.get(f"/v1/videos/{body['id']}", headers=api.auth(api.other_key))
    assert other.status_code == 404
    listing = api.client.get("/v1/videos", headers=api.auth()).json()
    assert listing["total"] == 1 and listing["items"][0]["state"] == "succeeded"
    assert api.client.get("/v1/videos", headers=api.auth(api.other_key)).json()["total"] == 0


def test_not_a_video_is_refused_and_nothing_stored(api: Api, tmp_path: Path) -> None:
    bad = tmp_path / "notes.mp4"
    bad.write_text("not a video at all\n" * 50)
    response = api.client.post(
        "/v1/videos", headers=api.auth(), files={"file": (bad.name, bad.read_bytes(), "video/mp4")}
    )
    assert response.status_code == 422
    assert response.headers["content-type"].startswith("application/problem+json")
    assert "not a video" in response.json()["detail"]
    assert api.stored_blobs() == [] and api.queue.sent == []


def test_wrong_content_type_and_bad_options(api: Api, walkers: SyntheticVideo) -> None:
    r = api.client.post(
        "/v1/videos", headers=api.auth(), files={"file": ("w.avi", walkers.path.read_bytes(), "text/csv")}
    )
    assert r.status_code == 415
    r = _upload(api, walkers.path, detector="yolo")
    assert r.status_code == 422 and r.json()["errors"][0]["file"] == "detector"
    assert api.stored_blobs() == []


def test_empty_form_values_are_refused_not_read_as_defaults(api: Api, walkers: SyntheticVideo) -> None:
    # FastAPI reads an empty form value as absent; a field that cannot be empty says so instead.
    for field in ("homography_order", "fps", "stride", "image_scale"):
        r = _upload(api, walkers.path, **{field: ""})
        assert r.status_code == 422, (field, r.text)
        assert [error["field"] for error in r.json()["errors"]] == [f"body.{field}"]
    assert api.stored_blobs() == [] and api.queue.sent == []
    # A text field may be empty: no callback, as when it is left out.
    r = _upload(api, walkers.path, detector="bgsub", callback_url="")
    assert r.status_code == 202, r.text


def test_degenerate_homography_is_refused(api: Api, walkers: SyntheticVideo) -> None:
    r = _upload(api, walkers.path, files={"homography": ("H.txt", b"1 2 3\n2 4 6\n0 0 1\n", "text/plain")})
    assert r.status_code == 422 and "degenerate" in r.json()["detail"]
    assert api.stored_blobs() == []


def test_truncated_video_fails_its_job_without_tracks(
    api: Api, walkers: SyntheticVideo, tmp_path: Path
) -> None:
    data = walkers.path.read_bytes()
    cut = tmp_path / "cut.avi"
    cut.write_bytes(data[: len(data) // 2])
    r = _upload(api, cut, detector="bgsub")
    if r.status_code == 422:  # the container could not even be opened: refused at upload
        assert api.stored_blobs() == []
        return
    assert r.status_code == 202, r.text
    assert _run_tracking(api) == ["failed"]
    got = api.client.get(f"/v1/videos/{r.json()['id']}", headers=api.auth()).json()
    assert got["state"] == "failed" and got["job"]["error"]["code"] == "bad-video"
    assert "truncated" in got["job"]["error"]["message"]
    assert got["tracks"] is None
    assert not any(p.name == "tracks.json" for p in api.stored_blobs())


def test_duration_limit(api: Api, walkers: SyntheticVideo) -> None:
    api.runtime.settings.max_video_seconds = 1.0
    r = _upload(api, walkers.path)
    assert r.status_code == 413 and "over the limit" in r.json()["detail"]
    assert api.stored_blobs() == []


def test_broker_down_is_503(api: Api, walkers: SyntheticVideo) -> None:
    api.queue.broken = True
    r = _upload(api, walkers.path)
    assert r.status_code == 503


def test_trajectories_upload_eth_and_ucy(api: Api, crowd_dir: Path) -> None:
    obsmat = crowd_dir / "trajectories" / "eth" / "obsmat.txt"
    r = api.client.post(
        "/v1/trajectories",
        headers=api.auth(),
        files={"file": ("obsmat.txt", obsmat.read_bytes(), "text/plain")},
    )
    assert r.status_code == 201, r.text
    body = r.json()
    assert body["source_format"] == "eth" and body["tracks"] == 360 and body["points"] == 8908
    assert body["units"] == "metres"
    tracks = api.client.get(body["tracks_url"], headers=api.auth()).json()
    assert len(tracks["tracks"]) == 360

    vsp = crowd_dir / "trajectories" / "zara01" / "annotation.vsp"
    h = crowd_dir / "trajectories" / "H_ucy_vsp_to_world.txt"
    r = api.client.post(
        "/v1/trajectories",
        headers=api.auth(),
        files={
            "file": ("annotation.vsp", vsp.read_bytes(), "text/plain"),
            "vsp_to_world": ("H.txt", h.read_bytes()),
        },
    )
    assert r.status_code == 201, r.text
    assert r.json()["source_format"] == "ucy" and r.json()["tracks"] == 148 and r.json()["units"] == "metres"

    sgan = crowd_dir / "trajectories" / "sgan_format" / "biwi_hotel.txt"
    r = api.client.post(
        "/v1/trajectories", headers=api.auth(), files={"file": (sgan.name, sgan.read_bytes(), "text/plain")}
    )
    assert r.status_code == 201 and r.json()["source_format"] == "frame-id-x-y"


def test_bad_trajectory_file_names_the_line(api: Api) -> None:
    r = api.client.post(
        "/v1/trajectories",
        headers=api.auth(),
        files={"file": ("paths.txt", b"1 1 0.5 0.5\n2 1 x 0.5\n", "text/plain")},
    )
    assert r.status_code == 422
    problem = r.json()
    assert problem["errors"][0]["line"] == 2 and problem["errors"][0]["file"] == "paths.txt"
    assert api.stored_blobs() == []


def test_task_contract_is_registered() -> None:
    from motionstore.base import REGISTRY, spec_for_kind

    assert REGISTRY[TRACK_VIDEO.name] is TRACK_VIDEO
    assert spec_for_kind("videos.track") is TRACK_VIDEO
