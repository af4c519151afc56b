"""Online tracker and offline pass on exact synthetic detections."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pytest

from motionmodel.errors import MotionShapeError, TrackingError
from motionmodel.tracking.boxes import Detections, iou_matrix, non_max_suppression, scores_as_percentiles
from motionmodel.tracking.extension import ExtensionConfig, FreeDetections, extend_track
from motionmodel.tracking.offline import OfflineConfig, refine_tracks
from motionmodel.tracking.pipeline import track_detections
from motionmodel.tracking.tracker import REFERENCE_STEP, OnlineTracker, TrackerConfig


def test_iou_matrix_exact() -> None:
    a = np.array([[0.0, 0.0, 10.0, 10.0]])
    b = np.array([[5.0, 0.0, 10.0, 10.0], [20.0, 20.0, 5.0, 5.0], [0.0, 0.0, 10.0, 10.0]])
    np.testing.assert_allclose(iou_matrix(a, b), [[50.0 / 150.0, 0.0, 1.0]])
    assert iou_matrix(np.zeros((0, 4)), b).shape == (0, 3)


def test_scores_beyond_the_unit_range_become_percentiles() -> None:
    unit = np.array([0.2, 0.9, 0.0, 1.0])
    np.testing.assert_array_equal(scores_as_percentiles(unit), unit)  # already confidences: kept
    margins = np.array([44.0, 0.1, 133.0, 13.0, 44.0])  # a DPM det.txt's raw margins
    np.testing.assert_allclose(scores_as_percentiles(margins), [0.7, 0.2, 1.0, 0.4, 0.7])
    with pytest.raises(MotionShapeError, match="finite"):
        scores_as_percentiles(np.array([1.0, np.nan, 3.0]))


def test_non_max_suppression_keeps_the_best_of_overlaps() -> None:
    boxes = np.array([[0.0, 0.0, 10.0, 10.0], [1.0, 0.0, 10.0, 10.0], [50.0, 50.0, 10.0, 10.0]])
    keep = non_max_suppression(boxes, np.array([0.5, 0.9, 0.7]), 0.5)
    assert keep.tolist() == [1, 2]


def _walk(start: tuple[float, float], velocity: tuple[float, float], n: int) -> np.ndarray:
    t = np.arange(n)[:, None]
    xy = np.asarray(start) + t * np.asarray(velocity)
    return np.concatenate([xy, np.tile([20.0, 50.0], (n, 1))], axis=1)


def _steps(
    paths: list[np.ndarray],
    scores: list[np.ndarray] | None = None,
    drop: frozenset[tuple[int, int]] | set[tuple[int, int]] = frozenset(),
) -> Iterator[tuple[int, Detections, None]]:
    n = len(paths[0])
    for f in range(n):
        boxes = [p[f] for k, p in enumerate(paths) if (k, f) not in drop]
        sc = [1.0 if scores is None else scores[k][f] for k, _ in enumerate(paths) if (k, f) not in drop]
        yield f, Detections(np.array(boxes).reshape(-1, 4), np.array(sc)), None


def test_two_crossing_walkers_keep_their_ids() -> None:
    a = _walk((0.0, 100.0), (4.0, 0.0), 60)
    b = _walk((240.0, 110.0), (-4.0, 0.0), 60)
    tracks = track_detections(_steps([a, b]), offline=False)
    assert len(tracks) == 2
    for t in tracks:
        assert t.boxes is not None
        # Each track follows one walker all the way: its x keeps moving one way.
        dx = np.diff(t.boxes[:, 0])
        assert np.all(dx > 0) or np.all(dx < 0)
        assert len(t) == 60


def test_a_single_spurious_detection_starts_no_track() -> None:
    a = _walk((0.0, 100.0), (3.0, 0.0), 20)
    tracker = OnlineTracker()
    for f, dets, _ in _steps([a]):
        if f == 10:
            dets = Detections(np.vstack([dets.boxes, [[300.0, 10.0, 20.0, 50.0]]]), np.array([1.0, 1.0]))
        tracker.update(f, dets)
    assert len(tracker.tracklets()) == 1


def test_low_confidence_detections_extend_but_never_start_tracks() -> None:
    a = _walk((0.0, 100.0), (3.0, 0.0), 30)
    scores = np.ones(30)
    scores[12:18] = 0.2  # half-hidden: weak detections
    tracks = track_detections(_steps([a], [scores]), offline=False)
    assert len(tracks) == 1 and len(tracks[0]) == 30
    # The same weak detections alone make nothing.
    assert track_detections(_steps([a], [np.full(30, 0.2)]), offline=False) == []
    # Without the second pass the track would break there.
    no_second = TrackerConfig(min_iou_low=1.1)
    broken = track_detections(_steps([a], [scores]), tracker_config=no_second, offline=False)
    assert sum(len(t) for t in broken) < 30


def test_offline_pass_links_a_gap_and_fills_it() -> None:
    a = _walk((0.0, 100.0), (3.0, 0.5), 60)
    hidden = {(0, f) for f in range(25, 37)}  # behind a pole for 12 frames: the online track dies
    cfg = TrackerConfig(max_age=5)
    online = track_detections(_steps([a], drop=hidden), tracker_config=cfg, offline=False)
    assert len(online) == 2
    (track,) = track_detections(
        _steps([a], drop=hidden), tracker_config=cfg, offline_config=OfflineConfig(max_gap=20)
    )
    assert track.frames.tolist() == list(range(60))
    assert track.interpolated[25:37].all() and not track.interpolated[:25].any()
    assert track.boxes is not None
    np.testing.assert_allclose(track.boxes[30], a[30], atol=1.0)


def test_offline_pass_does_not_link_far_apart_tracklets() -> None:
    a = _walk((0.0, 100.0), (3.0, 0.0), 20)
    b = _walk((200.0, 300.0), (3.0, 0.0), 20)
    tracker = OnlineTracker()
    for f in range(20):
        tracker.update(f, Detections(a[f : f + 1], np.ones(1)))
    for f in range(25, 45):
        tracker.update(f, Detections(b[f - 25 : f - 24], np.ones(1)))
    assert len(refine_tracks(tracker.tracklets())) == 2


def test_offline_pass_keeps_people_seen_throughout_a_clip_shorter_than_min_length() -> None:
    a = _walk((0.0, 100.0), (3.0, 0.0), 4)
    (track,) = track_detections(_steps([a]))
    assert track.frames.tolist() == [0, 1, 2, 3]
    empty = Detections(np.zeros((0, 4)), np.zeros(0))
    # A 4-frame stub inside a longer video is still dropped...
    middle = [(f, empty, None) for f in range(10)]
    middle += [(f + 10, d, x) for f, d, x in _steps([a])] + [(f, empty, None) for f in range(14, 30)]
    assert track_detections(iter(middle)) == []
    # ...but one cut by the clip's first or last frame may go on outside it, and stays.
    first = list(_steps([a])) + [(f, empty, None) for f in range(4, 30)]
    assert [t.frames.tolist() for t in track_detections(iter(first))] == [[0, 1, 2, 3]]
    last = [(f, empty, None) for f in range(26)] + [(f + 26, d, x) for f, d, x in _steps([a])]
    assert [t.frames.tolist() for t in track_detections(iter(last))] == [[26, 27, 28, 29]]


def test_a_track_born_near_the_end_is_kept_unconfirmed_and_takes_weak_boxes() -> None:
    # Four frames (a MOT17-mini-like clip): a person seen confidently twice, then fading. Pass
    # two extends the track although it is not confirmed yet, and at the end of the clip it is
    # kept although it never reached n_init.
    a = _walk((0.0, 100.0), (3.0, 0.0), 4)
    scores = [np.array([1.0, 0.93, 0.48, 0.29])]
    (track,) = track_detections(_steps([a], scores))
    assert track.frames.tolist() == [0, 1, 2, 3]
    # Seen confidently once, then only weakly where it goes: the weak boxes confirm it...
    (weak,) = track_detections(_steps([a], [np.array([1.0, 0.4, 0.4, 0.4])]), offline=False)
    assert weak.frames.tolist() == [0, 1, 2, 3]
    # ...but weak boxes elsewhere do not, and one confident box alone is no track.
    elsewhere = a.copy()
    elsewhere[1:, 0] += 200.0
    assert track_detections(_steps([elsewhere], [np.array([1.0, 0.4, 0.4, 0.4])])) == []
    # The tracker alone reports only confirmed tracks: none yet after two confident frames.
    tracker = OnlineTracker()
    for f, d, _ in _steps([a[:2]]):
        tracker.update(f, d)
    assert tracker.tracklets() == [] and len(tracker.tracklets(at_end=True)) == 1


def test_a_frozen_box_is_dropped_as_a_fixed_object() -> None:
    # A walker, and a detector's false alarm on a sign: the same box, flickering in and out.
    a = _walk((0.0, 100.0), (3.0, 0.0), 60)
    sign = np.tile([[300.0, 40.0, 20.0, 50.0]], (60, 1))
    off = {(1, f) for f in range(60) if f % 5 == 3}
    tracks = track_detections(_steps([a, sign], drop=off))
    assert len(tracks) == 1 and tracks[0].boxes is not None and tracks[0].boxes[0, 0] < 10
    kept = track_detections(_steps([a, sign], drop=off), offline_config=OfflineConfig(frozen_jitter=0.0))
    assert len(kept) == 2
    # A person standing still still sways by more than 2 % of their height: kept.
    rng = np.random.default_rng(3)
    standing = sign + np.column_stack([rng.normal(0, 2.0, (60, 2)), np.zeros((60, 2))])
    assert len(track_detections(_steps([a, standing], drop=off))) == 2


def test_measured_speed_sets_the_motion_model() -> None:
    # 50 px tall people moving 6 px per frame: 0.12 heights per frame, 2.4x the reference.
    a = _walk((0.0, 100.0), (6.0, 0.0), 40)
    b = _walk((0.0, 300.0), (0.0, -6.0), 40)
    tracker = OnlineTracker(fps=7.0)
    assert tracker.step == pytest.approx(REFERENCE_STEP)
    for f, d, _ in _steps([a, b]):
        tracker.update(f, d)
    assert tracker.step == pytest.approx(0.12, rel=0.02)
    base = TrackerConfig()
    s = 0.12 / REFERENCE_STEP
    assert tracker.config.max_age == round(base.max_age / s)
    assert tracker.kf.vel_noise == pytest.approx(base.vel_noise * s * s, rel=0.05)
    # Before any measurement the frame rate sets the expected speed; slower people change nothing.
    assert OnlineTracker(fps=3.5).step == pytest.approx(2 * REFERENCE_STEP)
    assert OnlineTracker(fps=25.0).config == base
    with pytest.raises(TrackingError, match="fps"):
        OnlineTracker(fps=0.0)


def test_bad_config_and_features() -> None:
    with pytest.raises(TrackingError):
        TrackerConfig(low_score=0.9, high_score=0.5)
    tracker = OnlineTracker()
    with pytest.raises(TrackingError, match="features"):
        tracker.update(0, Detections(np.zeros((2, 4)) + 1, np.ones(2)), np.zeros((1, 64)))


def test_a_track_start_grows_back_over_the_weak_detections_before_it() -> None:
    # A person entering: weak detections for 8 frames (one of them missed), then confident ones.
    # Online, weak boxes never start a track; offline, the track looks back and takes them.
    a = _walk((0.0, 100.0), (3.0, 0.0), 30)
    scores = np.ones(30)
    scores[:8] = 0.3
    missed = {(0, 4)}
    online = track_detections(_steps([a], [scores], drop=missed), offline=False)
    assert [t.frames[0] for t in online] == [8]
    (track,) = track_detections(_steps([a], [scores], drop=missed))
    assert track.frames.tolist() == list(range(30))
    assert track.interpolated.tolist() == [f == 4 for f in range(30)]
    assert track.scores is not None and track.scores[:4].tolist() == [0.3] * 4
    # Two missed frames in a row end the look back; without the extension nothing is taken.
    (short,) = track_detections(_steps([a], [scores], drop={(0, 4), (0, 5)}))
    assert short.frames[0] == 6
    (plain,) = track_detections(_steps([a], [scores]), offline_config=OfflineConfig(extension=None))
    assert plain.frames[0] == 8


def test_the_look_back_takes_no_duplicate_of_another_kept_track() -> None:
    # Track a starts at frame 5 walking right; free weak boxes lie on its backward path in frames
    # 0-4. In frames 0-1 walker b's track passes there too, and the free box there overlaps b's own
    # box by more than half: b's duplicate, not a's weak detection, so a's look back stops at 2.
    a = _walk((0.0, 100.0), (3.0, 0.0), 20)[5:]
    path = _walk((0.0, 100.0), (3.0, 0.0), 5)
    b_boxes = path[:2] + np.array([4.0, 0.0, 0.0, 0.0])
    free = {f: (Detections(path[f : f + 1], np.array([0.3])), np.zeros((1, 64))) for f in range(5)}
    pool = FreeDetections(free)
    pool.exclude_overlaps(np.array([0, 1]), b_boxes, ExtensionConfig().max_overlap_kept)
    frames, boxes, scores = extend_track(np.arange(5, 20), a, np.ones(15), pool)
    assert frames.tolist() == list(range(2, 20))
    np.testing.assert_allclose(boxes[:3], path[2:5])
    assert scores[:3].tolist() == [0.3] * 3
    # Taken boxes are gone from the pool: a second track on the same path finds nothing.
    again, _, _ = extend_track(np.arange(5, 20), a, np.ones(15), pool)
    assert again[0] == 5


def test_the_look_back_takes_no_detection_that_looks_like_someone_else() -> None:
    # The same weak boxes on the track's backward path, but the first two in another colour.
    a = _walk((0.0, 100.0), (3.0, 0.0), 20)[5:]
    path = _walk((0.0, 100.0), (3.0, 0.0), 5)
    red, blue = np.zeros(64), np.zeros(64)
    red[[0, 32]] = 1.0
    blue[[5, 37]] = 1.0
    free = {
        f: (Detections(path[f : f + 1], np.array([0.3])), (blue if f < 2 else red)[None, :]) for f in range(5)
    }
    frames, _, _ = extend_track(np.arange(5, 20), a, np.ones(15), FreeDetections(free), feature=red)
    assert frames.tolist() == list(range(2, 20))
    # A track without appearance (features not given) takes them all.
    frames, _, _ = extend_track(np.arange(5, 20), a, np.ones(15), FreeDetections(free))
    assert frames.tolist() == list(range(20))
