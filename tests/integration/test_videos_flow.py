"""A crowd video through the real stack: upload over HTTP, the Celery worker tracks it with progress by
frame, tracks in metres come back; a damaged video fails its job with the decoder's message."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

from tests.integration.conftest import Stack
from tests.integration.test_flow import poll

pytestmark = pytest.mark.integration


def pets_clip(pets_mp4: Path, out: Path, n_frames: int) -> Path:
    """The first ``n_frames`` of PETS09-S2L1 re-encoded (MJPG), a small upload of real footage."""
    cap = cv2.VideoCapture(str(pets_mp4))
    writer = cv2.VideoWriter(str(out), cv2.VideoWriter.fourcc(*"MJPG"), 7.0, (480, 360))
    for _ in range(n_frames):
        ok, frame = cap.read()
        assert ok
        writer.write(frame)
    writer.release()
    cap.release()
    return out


def test_video_tracking_flow(stack: Stack, crowd_dir: Path, tmp_path: Path) -> None:
    pets = crowd_dir / "video" / "PETS09-S2L1"
    clip = pets_clip(pets / "PETS09-S2L1_480x360.mp4", tmp_path / "pets.avi", 120)
    calibration = pets / "annotations" / "View_001.xml"
    with stack.client() as client:
        response = client.post(
            "/v1/videos",
            files={
                "file": (clip.name, clip.read_bytes(), "video/x-msvideo"),
                "homography": (calibration.name, calibration.read_bytes(), "application/xml"),
            },
            data={"fps": "7", "image_scale": "0.625", "detector": "combined"},
        )
        assert response.status_code == 202, response.text
        video = response.json()
        seen = poll(client, f"/v1/jobs/{video['job']['id']}", until={"succeeded", "failed"})
        assert seen[-1]["state"] == "succeeded", seen[-1]
        stages = [j["stage"] for j in seen if j["stage"] and j["stage"].startswith("tracking frame")]
        assert stages, "no progress by frame was reported"

        got = client.get(f"/v1/videos/{video['id']}").json()
        assert got["tracks"] and got["tracks"] >= 3
        doc = client.get(f"/v1/videos/{video['id']}/tracks").json()
        speeds = np.concatenate([t["speed"] for t in doc["tracks"] if len(t["frames"]) > 20])
        assert 0.8 < float(np.median(speeds)) < 1.8
        mot = client.get(f"/v1/videos/{video['id']}/tracks", params={"format": "mot"})
        assert mot.status_code == 200 and mot.text.count("\n") == sum(len(t["frames"]) for t in doc["tracks"])
        png = client.get(f"/v1/videos/{video['id']}/preview.png")
        assert png.status_code == 200 and png.content[:8] == b"\x89PNG\r\n\x1a\n"


def test_damaged_video_fails_its_job(stack: Stack, crowd_dir: Path, tmp_path: Path) -> None:
    clip = pets_clip(crowd_dir / "video" / "PETS09-S2L1" / "PETS09-S2L1_480x360.mp4", tmp_path / "c.avi", 60)
    data = clip.read_bytes()
    with stack.client() as client:
        response = client.post(
            "/v1/videos",
            files={"file": ("cut.avi", data[: len(data) // 2], "video/x-msvideo")},
            data={"fps": "7"},
        )
        if response.status_code == 422:  # refused at upload: also a clear answer, nothing stored
            return
        assert response.status_code == 202, response.text
        video = response.json()
        seen = poll(client, f"/v1/jobs/{video['job']['id']}", until={"succeeded", "failed"})
        assert seen[-1]["state"] == "failed" and seen[-1]["error"]["code"] == "bad-video"
        assert client.get(f"/v1/videos/{video['id']}/tracks").status_code == 409
