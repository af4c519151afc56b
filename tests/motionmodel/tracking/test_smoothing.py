"""Local-linear smoothing of box tracks: exact on straight lines, quieter on jittered ones."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.ndimage import gaussian_filter1d

from motionmodel.errors import TrackingError
from motionmodel.tracking.boxes import Detections
from motionmodel.tracking.offline import OfflineConfig, refine_tracks
from motionmodel.tracking.smoothing import local_linear, smooth_boxes
from motionmodel.tracking.tracker import Tracklet


def _line(n: int) -> np.ndarray:
    t = np.arange(n, dtype=np.float64)[:, None]
    return np.concatenate([5.0 + 3.0 * t, 100.0 - 0.5 * t], axis=1)


def test_a_straight_walk_is_kept_exactly_ends_included() -> None:
    walk = _line(4)  # a 4-frame clip: every frame is near an end
    np.testing.assert_allclose(local_linear(walk, 17.0), walk, atol=1e-9)
    np.testing.assert_allclose(local_linear(_line(50), 4.0), _line(50), atol=1e-9)
    # A Gaussian average with the ends repeated lags the walk at both ends: what this replaces.
    lagged = gaussian_filter1d(walk, 2.0, axis=0, mode="nearest")
    assert abs(lagged[-1, 0] - walk[-1, 0]) > 1.0


def test_jitter_about_a_walk_is_reduced() -> None:
    rng = np.random.default_rng(0)
    walk = _line(60)
    noisy = walk + rng.normal(0.0, 2.0, walk.shape)
    err_raw = np.sqrt(np.mean((noisy - walk) ** 2))
    err_smooth = np.sqrt(np.mean((local_linear(noisy, 4.0) - walk) ** 2))
    assert err_smooth < 0.5 * err_raw


def test_runs_too_short_or_no_width_are_left_alone() -> None:
    two = np.array([[0.0, 1.0], [7.0, -3.0]])
    np.testing.assert_array_equal(local_linear(two, 3.0), two)
    bent = np.array([[0.0], [5.0], [0.0], [5.0]])
    np.testing.assert_array_equal(local_linear(bent, 0.0), bent)


def test_boxes_are_smoothed_within_each_run_of_consecutive_frames() -> None:
    # Two runs, each a straight walk at its own pace: each is kept exactly, the gap is not bridged.
    frames = np.array([0, 1, 2, 3, 10, 11, 12])
    left = np.array([0.0, 2.0, 4.0, 6.0, 100.0, 90.0, 80.0])
    boxes = np.stack([left, np.full(7, 50.0), np.full(7, 20.0), np.linspace(60.0, 66.0, 7)], axis=1)
    np.testing.assert_allclose(smooth_boxes(frames, boxes, 3.0, 8.0), boxes, atol=1e-9)


def test_the_offline_pass_checks_its_smoothing_inputs() -> None:
    with pytest.raises(TrackingError, match="smooth_travel"):
        OfflineConfig(smooth_travel=-0.1)
    tr = Tracklet(1, list(range(6)), [np.array([10.0 * f, 0.0, 20.0, 50.0]) for f in range(6)], [1.0] * 6)
    with pytest.raises(TrackingError, match="step"):
        refine_tracks([tr], step=float("nan"))
    # Everyone standing measures a step of zero: the smoothing is bounded by walking pace, not infinite.
    (still,) = refine_tracks([tr], step=0.0, fps=7.0, free={0: (Detections.empty(), np.zeros((0, 64)))})
    assert still.boxes is not None and np.all(np.isfinite(still.boxes))
