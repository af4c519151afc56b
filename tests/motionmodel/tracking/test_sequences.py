"""Accuracy on the real sequences with ground truth: the targets of issue 12 that a change could lose."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from motionmodel.io.trajectories import MOTTable, mot_from_trajectories, read_mot
from motionmodel.tracking.appearance import appearance_features
from motionmodel.tracking.boxes import Detections, scores_as_percentiles
from motionmodel.tracking.metrics import TrackingScores, score_tracks
from motionmodel.tracking.pipeline import track_detections, track_video
from motionmodel.tracking.video import VideoReader


def _public_steps(video: Path, det: Path, fps: float) -> list[tuple[int, Detections, np.ndarray]]:
    """A ``det.txt`` with appearance from the video's frames; scores beyond [0, 1] become percentiles."""
    table = read_mot(det)
    scores = scores_as_percentiles(table.scores)
    steps = []
    for k, frame in VideoReader(video, fps=fps):
        sel = table.frames == k + 1
        d = Detections(table.boxes[sel], scores[sel])
        steps.append((k, d, appearance_features(frame, d.boxes)))
    return steps


def _score(gt: MOTTable, tracks: list) -> TrackingScores:
    return score_tracks(gt, mot_from_trajectories(tracks))


def test_s3mf1_offline_pass_no_longer_invents_boxes(crowd_dir: Path) -> None:
    # Issue 12: on the running people of PETS09-S3MF1 the offline pass raised false positives from
    # 63 to 115. 102 of them were one fixed object the detector fires on (the same box in 59 of
    # 102 frames), whose gaps the pass filled; it is now dropped as frozen.
    d = crowd_dir / "video/PETS09-S3MF1"
    steps = _public_steps(d / "PETS09-S3MF1.mp4", d / "det/det.txt", 7.0)
    gt = read_mot(d / "gt/gt.txt")
    online = _score(gt, track_detections(iter(steps), fps=7.0, offline=False))
    tracks = track_detections(iter(steps), fps=7.0)
    offline = _score(gt, tracks)
    assert online.clear.num_false_positives >= 55  # the fixed object is tracked online...
    assert offline.clear.num_false_positives <= 20  # ...and gone after the offline pass
    assert offline.clear.mota > online.clear.mota + 0.05
    # Beside the best peer of the table on the same detections (trackers 2.6.1 BoT-SORT
    # .755 / .861 / .548, measured by benchmarks/bench_tracking.py).
    assert offline.clear.mota >= 0.80 and offline.clear.idf1 >= 0.88 and offline.hota.hota >= 0.59
    fixed = np.array([431.0, 138.0])
    assert all(
        t.boxes is not None and np.abs(np.median(t.boxes[:, :2], axis=0) - fixed).max() > 10 for t in tracks
    )


def test_tud_campus_public_detections_keep_their_scores(crowd_dir: Path) -> None:
    d = crowd_dir / "video/TUD-Campus"
    steps = _public_steps(d / "TUD-Campus.mp4", d / "det/det.txt", 25.0)
    s = _score(read_mot(d / "gt/gt.txt"), track_detections(iter(steps), fps=25.0))
    # 0.660 / 0.656 / 0.490 while a track born on one confident box could not take weak ones;
    # 0.666 / 0.677 / 0.505 since (best peer on these detections: 0.552 MOTA, 0.559 IDF1, 0.376 HOTA);
    # 0.744 / 0.709 / 0.540 with boxes smoothed by local line fits over 0.2 heights of walk.
    assert s.clear.mota >= 0.73 and s.clear.idf1 >= 0.70 and s.hota.hota >= 0.53


@pytest.mark.slow
def test_pets_s2l1_whole_video_no_loss(pets_dir: Path, pets_video: Path) -> None:
    # Issue 12's floor on the sequence the tracker was tuned on: MOTA >= 0.79, IDF1 >= 0.77.
    gt = read_mot(pets_dir / "gt/gt.txt")
    full = _score(gt, track_video(pets_video, detector="combined", fps=7.0).tracks)
    # 0.795 / 0.771 / 0.582 before the boxes were smoothed by local line fits (0.848 / 0.797 / 0.602).
    assert full.clear.mota >= 0.83 and full.clear.idf1 >= 0.79 and full.hota.hota >= 0.59
    # Every second frame (3.5 frames/s): people move twice as far per frame, and the tracker
    # adapts its motion model to it (benchmarks/bench_tracking.py: 0.653 / 0.718 MOTA / IDF1 before).
    # The background model also follows the light half as fast per second: patches of ground lit
    # differently were reported as people until the texture test (0.691 / 0.745 before it).
    result = track_video(pets_video, detector="combined", fps=7.0, stride=2)
    keep = (gt.frames - 1) % 2 == 0
    half = _score(gt.select(keep), result.tracks)
    assert half.clear.mota >= 0.82 and half.clear.idf1 >= 0.81
