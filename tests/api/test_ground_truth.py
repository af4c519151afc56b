"""POST /v1/videos/{id}/ground-truth: a user's MOT ground truth scores the tracks (HOTA, MOTA, IDF1)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import httpx
import pytest

from motionstore.videos.tasks import TRACK_VIDEO
from motionworker.pipelines import track_video
from motionworker.runner import run_job
from tests.api.conftest import Api
from tests.motionmodel.tracking.conftest import SyntheticVideo, make_walkers_video


@pytest.fixture
def walkers(tmp_path: Path) -> SyntheticVideo:
    return make_walkers_video(tmp_path / "walkers.avi", n_frames=40)


def _tracked(api: Api, video: SyntheticVideo, **form: Any) -> str:
    parts = {"file": (video.path.name, video.path.read_bytes(), "video/x-msvideo")}
    response = api.client.post(
        "/v1/videos", headers=api.auth(), files=parts, data={"detector": "bgsub", **form}
    )
    assert response.status_code == 202, response.text
    name, job_id = api.queue.sent.pop(0)
    assert name == TRACK_VIDEO.name
    assert (
        run_job(job_id, track_video.run, sessions=api.runtime.sessions, blobs=api.runtime.blobs)
        == "succeeded"
    )
    video_id: str = response.json()["id"]
    return video_id


def _mot(video: SyntheticVideo, *, skip_id: int | None = None) -> str:
    lines = []
    for pid, boxes in video.boxes.items():
        if pid == skip_id:
            continue
        for f, (x, y, w, h) in enumerate(boxes):
            lines.append(f"{f + 1},{pid},{x},{y},{w},{h},1,-1,-1,-1")
    return "\n".join(lines) + "\n"


def _post(api: Api, video_id: str, text: str, key: str | None = None, **form: Any) -> httpx.Response:
    return api.client.post(
        f"/v1/videos/{video_id}/ground-truth",
        headers=api.auth(key) if key else api.auth(),
        files={"file": ("gt.txt", text.encode(), "text/plain")},
        data=form,
    )


def test_ground_truth_scores_the_tracks_and_is_kept(api: Api, walkers: SyntheticVideo) -> None:
    video_id = _tracked(api, walkers)
    response = _post(api, video_id, _mot(walkers))
    assert response.status_code == 200, response.text
    s = response.json()
    assert s["rows"] == s["rows_scored"] == 80 and s["frames_scored"] == 40 and s["ids"] == 2
    # Two solid rectangles on a still background: found and kept apart nearly everywhere.
    assert s["mota"] > 0.85 and s["idf1"] > 0.9 and s["hota"] > 0.6 and s["num_switches"] == 0
    got = api.client.get(f"/v1/videos/{video_id}", headers=api.auth()).json()
    assert got["ground_truth"]["hota"] == pytest.approx(s["hota"])
    # Ground truth that misses one of the two people makes the other's track false positives.
    half = _post(api, video_id, _mot(walkers, skip_id=2)).json()
    assert half["ids"] == 1 and half["num_false_positives"] >= 30 and half["mota"] < s["mota"] - 0.5
    again = api.client.get(f"/v1/videos/{video_id}", headers=api.auth()).json()
    assert again["ground_truth"]["ids"] == 1  # the new upload replaced the old scores
    # A stricter overlap for MOTA and IDF1 cannot score better.
    strict = _post(api, video_id, _mot(walkers), iou_threshold="0.9").json()
    assert strict["iou_threshold"] == 0.9 and strict["mota"] <= s["mota"]


def test_only_tracked_frames_are_scored(api: Api, walkers: SyntheticVideo) -> None:
    video_id = _tracked(api, walkers, stride="2")
    s = _post(api, video_id, _mot(walkers)).json()
    assert s["rows"] == 80 and s["rows_scored"] == 40 and s["frames_scored"] == 20
    assert s["mota"] > 0.8  # the untracked odd frames are not counted as misses


def test_bad_ground_truth_is_a_clear_4xx_and_keeps_nothing(api: Api, walkers: SyntheticVideo) -> None:
    parts = {"file": (walkers.path.name, walkers.path.read_bytes(), "video/x-msvideo")}
    early = api.client.post("/v1/videos", headers=api.auth(), files=parts, data={"detector": "bgsub"}).json()
    not_yet = _post(api, early["id"], _mot(walkers))
    assert not_yet.status_code == 409 and "queued" in not_yet.json()["detail"]
    api.queue.sent.clear()

    video_id = _tracked(api, walkers)
    good = _mot(walkers).splitlines()
    bad_row = _post(api, video_id, "\n".join([*good[:5], "6,1,x,2,3,4,1", *good[5:]]))
    assert bad_row.status_code == 422
    assert "gt.txt" in bad_row.json()["detail"] and bad_row.json()["errors"][0]["line"] == 6
    outside = _post(api, video_id, "\n".join([*good, "41,1,10,10,20,40,1,-1,-1,-1"]))
    assert outside.status_code == 422
    body = outside.json()
    assert "data row 81: frame 41" in body["detail"] and body["errors"][0]["expected"] == "1 to 40"
    twice = _post(api, video_id, "\n".join([*good, good[0]]))
    assert twice.status_code == 422 and "id 1 appears twice in frame 1" in twice.json()["detail"]
    assert _post(api, video_id, "").status_code == 422
    too_loose = _post(api, video_id, _mot(walkers), iou_threshold="0")
    assert too_loose.status_code == 422
    # Nothing was scored by the failed uploads.
    assert api.client.get(f"/v1/videos/{video_id}", headers=api.auth()).json()["ground_truth"] is None
    assert _post(api, video_id, _mot(walkers), key=api.other_key).status_code == 404
    not_multipart = api.client.post(
        f"/v1/videos/{video_id}/ground-truth", headers=api.auth(), content=_mot(walkers).encode()
    )
    assert not_multipart.status_code in (415, 422)
