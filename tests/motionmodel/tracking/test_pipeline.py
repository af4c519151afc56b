"""The whole pipeline on a synthetic video (exact) and on a short stretch of PETS09-S2L1 (real GT)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from motionmodel.cli import main
from motionmodel.errors import VideoError
from motionmodel.io.trajectories import read_mot, read_tracks_json
from motionmodel.tracking.boxes import iou_matrix
from motionmodel.tracking.ground import Homography, read_tsai_calibration
from motionmodel.tracking.paths import path_kinematics
from motionmodel.tracking.pipeline import track_video
from tests.motionmodel.tracking.conftest import SyntheticVideo


def test_two_walkers_two_tracks(walkers_video: SyntheticVideo) -> None:
    progress: list[tuple[int, int]] = []
    result = track_video(
        walkers_video.path,
        detector="bgsub",
        progress=lambda done, total: progress.append((done, total)),
        progress_every=10,
    )
    assert len(result.tracks) == 2
    assert result.frames_processed == walkers_video.n_frames
    assert progress[-1] == (walkers_video.n_frames, walkers_video.n_frames)
    for t in result.tracks:
        assert t.boxes is not None
        truth = list(walkers_video.boxes.values())
        ious = [float(np.median(np.diag(iou_matrix(t.boxes, b[t.frames])))) for b in truth]
        assert max(ious) > 0.7  # it follows one walker closely...
        assert len(t) > 0.8 * walkers_video.n_frames  # ...for most of the video


def test_stride_reports_video_frames(walkers_video: SyntheticVideo) -> None:
    result = track_video(walkers_video.path, detector="bgsub", stride=2)
    assert result.frames_processed == walkers_video.n_frames // 2
    for t in result.tracks:
        assert np.all(t.frames % 2 == 0)


def test_ground_mapping_gives_speeds(walkers_video: SyntheticVideo) -> None:
    # 1 px = 1 cm on the ground: walker 1 moves sqrt(3^2 + 0.5^2) px per frame at 10 fps.
    h = Homography(np.diag([0.01, 0.01, 1.0]))
    result = track_video(walkers_video.path, detector="bgsub", ground=h)
    speeds = []
    for t in result.tracks:
        assert t.ground is not None
        kin = path_kinematics(t.frames, t.ground, result.info.fps)
        speeds.append(float(np.median(kin.speed)))
    assert sorted(speeds) == pytest.approx(
        sorted([np.hypot(3, 0.5) * 0.1, np.hypot(2.5, 1.0) * 0.1]), rel=0.1
    )


def test_pets_first_frames_match_ground_truth(pets_dir: Path, pets_video: Path) -> None:
    stop = 150
    result = track_video(pets_video, detector="combined", stop=stop)
    gt = read_mot(pets_dir / "gt" / "gt.txt")
    matched = total = 0
    for f in range(40, stop):  # after the scale is learnt
        g = gt.in_frame(f + 1).boxes
        boxes = np.array(
            [t.boxes[t.frames == f][0] for t in result.tracks if t.boxes is not None and f in t.frames]
        )
        total += len(g)
        if len(g) and len(boxes):
            matched += int((iou_matrix(g, boxes.reshape(-1, 4)).max(axis=1) >= 0.5).sum())
    assert matched / total > 0.7


def test_pets_walking_speed_through_the_calibration(pets_dir: Path, pets_video: Path) -> None:
    cam = read_tsai_calibration(pets_dir / "annotations" / "View_001.xml", image_scale=0.625)
    result = track_video(pets_video, detector="bgsub", fps=7.0, stop=120, ground=cam)
    speeds = np.concatenate(
        [
            path_kinematics(t.frames, t.ground, 7.0).speed
            for t in result.tracks
            if t.ground is not None and len(t) > 20
        ]
    )
    assert 0.8 < float(np.median(speeds)) < 1.8
    # At the container's wrong 10 fps the same paths look 10/7 as fast.
    fast = np.concatenate(
        [
            path_kinematics(t.frames, t.ground, 10.0).speed
            for t in result.tracks
            if t.ground is not None and len(t) > 20
        ]
    )
    assert float(np.median(fast)) == pytest.approx(float(np.median(speeds)) * 10 / 7, rel=0.05)


def test_cli_writes_json_and_mot(walkers_video: SyntheticVideo, tmp_path: Path) -> None:
    out = tmp_path / "tracks.json"
    mot = tmp_path / "tracks.txt"
    hfile = tmp_path / "H.txt"
    hfile.write_text("0.01 0 0\n0 0.01 0\n0 0 1\n")
    code = main(
        [
            "track",
            str(walkers_video.path),
            "-o",
            str(out),
            "--mot",
            str(mot),
            "--homography",
            str(hfile),
            "--detector",
            "bgsub",
            "--fps",
            "10",
        ]
    )
    assert code == 0
    tracks = read_tracks_json(out)
    assert len(tracks) == 2
    data = json.loads(out.read_text())
    assert data["meta"]["fps"] == 10.0
    assert len(data["tracks"][0]["speed"]) == len(data["tracks"][0]["frames"])
    assert len(read_mot(mot)) == sum(len(t) for t in tracks)


def test_cli_bad_input_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "x.mp4"
    bad.write_text("nope")
    assert main(["track", str(bad), "-o", str(tmp_path / "o.json")]) == 2
    assert "not a video" in capsys.readouterr().err
    hfile = tmp_path / "H.txt"
    hfile.write_text("0 0 0\n0 0 0\n0 0 0\n")
    assert main(["track", str(bad), "-o", str(tmp_path / "o.json"), "--homography", str(hfile)]) == 2
    assert "degenerate" in capsys.readouterr().err


def test_errors_before_any_work(tmp_path: Path) -> None:
    with pytest.raises(VideoError):
        track_video(tmp_path / "missing.mp4")
