"""Detectors: background subtraction on synthetic frames, splitting, scale, HOG on real PETS frames, ONNX."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

from motionmodel.errors import TrackingError
from motionmodel.io.trajectories import read_mot
from motionmodel.tracking.boxes import iou_matrix
from motionmodel.tracking.detectors.bgsub import BackgroundSubtractionDetector
from motionmodel.tracking.detectors.factory import make_detector
from motionmodel.tracking.detectors.hog import HOGDetector
from motionmodel.tracking.detectors.onnx import ONNXDetector, decode_output
from motionmodel.tracking.offline import OfflineConfig
from motionmodel.tracking.scale import PersonScale, fit_person_scale, person_scale_from_camera
from motionmodel.tracking.video import VideoReader, read_frame
from tests.motionmodel.tracking.conftest import SyntheticVideo


def test_bgsub_finds_the_moving_rectangles(walkers_video: SyntheticVideo) -> None:
    det = BackgroundSubtractionDetector(min_person_height=0.0)
    frames = [f for _, f in VideoReader(walkers_video.path)]
    det.prime(frames[::6])
    hits = 0
    for t, frame in enumerate(frames[5:], start=5):
        found = det.detect(frame)
        truth = np.stack([b[t] for b in walkers_video.boxes.values()])
        best = iou_matrix(truth, found.boxes).max(axis=1) if len(found) else np.zeros(len(truth))
        hits += int((best > 0.6).sum())
    assert hits >= 0.9 * 2 * (len(frames) - 5)


def test_bgsub_splits_two_people_walking_side_by_side() -> None:
    scale = PersonScale(slope=0.0, intercept=50.0, aspect=0.4)
    det = BackgroundSubtractionDetector(scale=scale, min_person_height=0.0, regular_width=False)
    bg = np.full((120, 200, 3), 90, np.uint8)
    det.prime([bg] * 3)
    frame = bg.copy()
    # Two 20x50 people touching at the shoulders, a narrow waist between them.
    cv2.rectangle(frame, (60, 40), (79, 89), (20, 20, 200), -1)
    cv2.rectangle(frame, (80, 44), (99, 89), (200, 20, 20), -1)
    frame[44:60, 78:82] = 90
    found = det.detect(frame)
    assert len(found) == 2
    truth = np.array([[60, 40, 20, 50], [80, 44, 20, 46]], dtype=float)
    assert np.all(iou_matrix(truth, found.boxes).max(axis=1) > 0.6)
    # Without splitting it is one blob.
    whole = BackgroundSubtractionDetector(scale=scale, split=False, min_person_height=0.0)
    whole.prime([bg] * 3)
    assert len(whole.detect(frame)) == 1


def test_bgsub_ignores_a_change_of_light_but_not_a_person() -> None:
    # A patch of textured ground lit brighter (a cloud moving off) keeps its texture, so it
    # correlates with the plate; a person in front of the ground does not.
    rng = np.random.default_rng(3)
    bg = cv2.GaussianBlur(rng.integers(40, 180, (120, 200, 3), dtype=np.uint8), (5, 5), 0)
    scale = PersonScale(slope=0.0, intercept=50.0, aspect=0.4)
    frame = bg.copy()
    lit = frame[30:90, 120:160].astype(np.float64) * 1.25 + 10
    frame[30:90, 120:160] = np.clip(lit, 0, 255).astype(np.uint8)
    cv2.rectangle(frame, (40, 40), (59, 89), (20, 20, 200), -1)
    person = np.array([[40, 40, 20, 50]], dtype=float)
    found = {}
    for threshold in (0.75, 0.0):
        det = BackgroundSubtractionDetector(
            scale=scale, min_person_height=0.0, regular_width=False, max_texture_match=threshold
        )
        det.prime([bg] * 3)
        found[threshold] = det.detect(frame)
    assert len(found[0.75]) == 1 and iou_matrix(person, found[0.75].boxes).max() > 0.8
    # Without the test the lit patch is reported as well (cut into person-wide boxes).
    assert len(found[0.0]) > 1
    lit_patch = np.array([[120, 30, 40, 60]], dtype=float)
    assert iou_matrix(lit_patch, found[0.0].boxes).max() > 0.3


def test_person_scale_fit_is_robust_to_merged_blobs() -> None:
    rng = np.random.default_rng(1)
    feet = rng.uniform(100, 350, 200)
    h = 0.25 * feet + 10 + rng.normal(0, 1.0, 200)
    boxes = np.stack([np.zeros(200), feet - h, 0.38 * h, h], axis=1)
    boxes[:20, 2] *= 2.2  # merged pairs: wide
    boxes[20:40, 3] *= 1.8  # stacked pairs: tall
    boxes[20:40, 1] = feet[20:40] - boxes[20:40, 3]
    s = fit_person_scale(boxes)
    assert s.slope == pytest.approx(0.25, abs=0.03)
    assert float(s.height_at(300)) == pytest.approx(85, rel=0.05)
    assert s.aspect == pytest.approx(0.38, abs=0.03)
    with pytest.raises(TrackingError, match="at least"):
        fit_person_scale(boxes[:5])


def test_person_scale_from_pets_calibration_matches_the_ground_truth_sizes(pets_dir: Path) -> None:
    from motionmodel.tracking.ground import read_tsai_calibration

    cam = read_tsai_calibration(pets_dir / "annotations" / "View_001.xml", image_scale=0.625)
    scale = person_scale_from_camera(cam, (480, 360))
    gt = read_mot(pets_dir / "gt" / "gt.txt")
    ratio = gt.boxes[:, 3] / scale.height_at(gt.boxes[:, 1] + gt.boxes[:, 3])
    assert 0.8 < float(np.median(ratio)) < 1.2


def test_learnt_scale_on_pets_agrees_with_ground_truth_sizes(pets_dir: Path, pets_video: Path) -> None:
    """Learnt from the video's own blobs (GT only checks it afterwards)."""
    det = BackgroundSubtractionDetector(learn_after=30)
    det.prime([f for _, f in VideoReader(pets_video, stride=20, stop=200)])
    for _, frame in VideoReader(pets_video, stop=120):
        det.detect(frame)
    assert det.scale_ is not None
    gt = read_mot(pets_dir / "gt" / "gt.txt")
    ratio = gt.boxes[:, 3] / det.scale_.height_at(gt.boxes[:, 1] + gt.boxes[:, 3])
    assert 0.85 < float(np.median(ratio)) < 1.15


def test_hog_finds_pets_pedestrians(pets_dir: Path, pets_video: Path) -> None:
    frame = read_frame(pets_video, 100)
    gt = read_mot(pets_dir / "gt" / "gt.txt").in_frame(101)
    found = HOGDetector(upscale=2.0).detect(frame)
    assert len(found) >= 3
    matched = (iou_matrix(gt.boxes, found.boxes).max(axis=1) > 0.4).sum()
    assert matched >= 0.4 * len(gt)


def test_hog_region_returns_frame_coordinates(pets_dir: Path, pets_video: Path) -> None:
    frame = read_frame(pets_video, 100)
    gt = read_mot(pets_dir / "gt" / "gt.txt").in_frame(101)
    hog = HOGDetector()
    whole = hog.detect(frame)
    x, y, w, h = whole.boxes[0]
    region = hog.detect_region(frame, (int(x - 30), int(y - 30), int(w + 60), int(h + 60)), 2.0)
    assert len(region) >= 1
    assert iou_matrix(whole.boxes[:1], region.boxes).max() > 0.7
    assert len(gt) > 0


def test_combined_runs_hog_only_on_some_blobs(pets_video: Path) -> None:
    det = make_detector("combined")
    det.prime([f for _, f in VideoReader(pets_video, stride=20, stop=200)])
    n = 0
    for _, frame in VideoReader(pets_video, stop=80):
        det.detect(frame)
        n += 1
    regions = det.hog_regions_  # type: ignore[attr-defined]
    assert 0 < regions < 2 * n


def test_factory_names_and_errors(tmp_path: Path) -> None:
    assert make_detector("knn").name == "knn"
    assert make_detector("bgsub").name == "bgsub"
    with pytest.raises(TrackingError, match="unknown detector"):
        make_detector("yolo")
    with pytest.raises(TrackingError, match="model file"):
        make_detector("onnx:")
    with pytest.raises(TrackingError, match="no such ONNX"):
        make_detector(f"onnx:{tmp_path / 'missing.onnx'}")
    junk = tmp_path / "junk.onnx"
    junk.write_bytes(b"\x00garbage" * 10)
    with pytest.raises(TrackingError, match="cannot load"):
        ONNXDetector(junk)
    with pytest.raises(TrackingError, match="frame"):
        make_detector("bgsub").detect(np.zeros((10, 10), np.uint8))


def test_onnx_output_layouts() -> None:
    # YOLOv5: (1, N, 5 + C), person = class 0; input 640x640, frame 320x240.
    v5 = np.zeros((1, 3, 7))
    v5[0, 0] = [320, 320, 64, 128, 0.9, 0.9, 0.1]  # a person
    v5[0, 1] = [100, 100, 64, 64, 0.9, 0.1, 0.9]  # a car
    v5[0, 2] = [500, 500, 64, 128, 0.1, 0.9, 0.0]  # too weak
    d = decode_output(v5, input_size=(640, 640), frame_size=(320, 240), person_class=0, score_threshold=0.25)
    assert len(d) == 1
    np.testing.assert_allclose(d.boxes[0], [144, 96, 32, 48])
    # YOLOv8: (1, 4 + C, N).
    v8 = np.zeros((1, 6, 10))
    v8[0, :, 3] = [320, 320, 64, 128, 0.8, 0.1]
    d8 = decode_output(v8, input_size=(640, 640), frame_size=(640, 640), person_class=0, score_threshold=0.25)
    assert len(d8) == 1 and d8.scores[0] == pytest.approx(0.8)
    # SSD: (1, 1, N, 7), normalised corners, class 1 = person.
    ssd = np.array([[[[0, 1, 0.7, 0.1, 0.2, 0.3, 0.6], [0, 3, 0.9, 0, 0, 1, 1]]]])
    ds = decode_output(ssd, input_size=(300, 300), frame_size=(100, 50), person_class=1, score_threshold=0.5)
    np.testing.assert_allclose(ds.boxes, [[10, 10, 20, 20]])
    with pytest.raises(TrackingError, match="unsupported"):
        decode_output(
            np.zeros((2, 3)), input_size=(1, 1), frame_size=(1, 1), person_class=0, score_threshold=0.5
        )


def test_onnx_detector_runs_a_real_model(tmp_path: Path, walkers_video: SyntheticVideo) -> None:
    from motionmodel.tracking.pipeline import track_video
    from tests.motionmodel.tracking.onnx_tiny import write_constant_detector

    rows = np.array([[32, 32, 16, 32, 0.9, 0.95], [10, 10, 8, 8, 0.9, 0.05]])  # a person, and a non-person
    model = write_constant_detector(tmp_path / "tiny.onnx", rows, (64, 64))
    det = ONNXDetector(model, input_size=(64, 64))
    found = det.detect(np.zeros((96, 128, 3), np.uint8))
    np.testing.assert_allclose(found.boxes, [[48, 24, 32, 48]], atol=1e-4)
    assert found.scores[0] == pytest.approx(0.855, abs=1e-3)
    # Through the pipeline by name, as the CLI's --detector onnx:MODEL does. The constant model
    # gives the same box in every frame, which the offline pass drops as a fixed object...
    assert track_video(walkers_video.path, detector=f"onnx:{model}").tracks == []
    # ...unless told to keep frozen boxes.
    keep = OfflineConfig(frozen_jitter=0.0)
    result = track_video(walkers_video.path, detector=f"onnx:{model}", offline_config=keep)
    assert len(result.tracks) == 1 and result.detector == "onnx"
