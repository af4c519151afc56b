"""DTW, time warps and PCA: the invariants the model rests on."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from motionmodel.errors import ModelError, MotionShapeError
from motionmodel.model.dtw import accumulated_cost, cost_matrix, dtw_path, segmented_dtw
from motionmodel.model.pca import PCA
from motionmodel.model.warps import (
    SLOPE_RANGE,
    is_strictly_increasing,
    log_increments_from_warp,
    reference_times,
    smooth_warp,
    warp_from_log_increments,
    warp_from_paths,
)


def _brute_force_accumulated(cost: np.ndarray) -> np.ndarray:
    n, m = cost.shape
    acc = np.full((n, m), np.inf)
    for i in range(n):
        for j in range(m):
            if i == 0 and j == 0:
                acc[i, j] = cost[0, 0]
                continue
            best = min(
                acc[i - 1, j - 1] if i and j else np.inf,
                acc[i - 1, j] if i else np.inf,
                acc[i, j - 1] if j else np.inf,
            )
            acc[i, j] = cost[i, j] + best
    return acc


def test_dtw_of_a_sequence_with_itself_is_the_diagonal() -> None:
    rng = np.random.default_rng(1)
    x = np.cumsum(rng.standard_normal((40, 5)), axis=0)
    path, total = dtw_path(cost_matrix(x, x))
    np.testing.assert_array_equal(path, np.stack([np.arange(40), np.arange(40)], axis=1))
    assert total == pytest.approx(0.0, abs=1e-9)


@settings(max_examples=40, deadline=None)
@given(st.integers(1, 12), st.integers(1, 12), st.integers(0, 10_000))
def test_row_scan_equals_the_textbook_recurrence(n: int, m: int, seed: int) -> None:
    cost = np.random.default_rng(seed).random((n, m))
    np.testing.assert_allclose(accumulated_cost(cost), _brute_force_accumulated(cost), rtol=1e-12)


def test_dtw_path_is_monotone_and_its_cost_is_the_optimum() -> None:
    rng = np.random.default_rng(2)
    cost = rng.random((15, 22))
    path, total = dtw_path(cost)
    steps = np.diff(path, axis=0)
    assert np.all(steps >= 0) and np.all(steps.sum(axis=1) >= 1) and np.all(steps <= 1)
    assert tuple(path[0]) == (0, 0) and tuple(path[-1]) == (14, 21)
    assert total == pytest.approx(cost[path[:, 0], path[:, 1]].sum())
    assert total == pytest.approx(_brute_force_accumulated(cost)[-1, -1])


def test_dtw_recovers_a_known_time_stretch() -> None:
    t_ref = np.linspace(0, 1, 30)
    ref = np.stack([np.sin(2 * np.pi * t_ref), np.cos(2 * np.pi * t_ref)], axis=1)
    u = np.linspace(0, 1, 45)
    t_clip = u + 0.08 * np.sin(2 * np.pi * u)  # a fast first half, a slow second half
    clip = np.stack([np.sin(2 * np.pi * t_clip), np.cos(2 * np.pi * t_clip)], axis=1)
    paths, _ = segmented_dtw(ref, [0, 29], clip, [0, 44])
    warp = warp_from_paths(paths, [0, 29], [0, 44])
    expected = np.interp(t_ref, t_clip, np.arange(45))
    linear = np.linspace(0, 44, 30)
    assert is_strictly_increasing(warp)
    # The smoothing trades a little of the fit for continuous slopes: within two frames, and
    # far closer than a linear re-timing.
    assert np.abs(warp - expected).max() < 2.0
    assert np.abs(warp - expected).max() < 0.6 * np.abs(linear - expected).max()


def test_segmented_dtw_lands_keyframes_on_keyframes() -> None:
    rng = np.random.default_rng(3)
    ref, clip = rng.random((30, 4)), rng.random((41, 4))
    ref_keys, clip_keys = [0, 9, 20, 29], [0, 15, 24, 40]
    paths, _ = segmented_dtw(ref, ref_keys, clip, clip_keys)
    warp = warp_from_paths(paths, ref_keys, clip_keys)
    assert is_strictly_increasing(warp)
    # The ends exactly; inner keyframes within a frame (they are detected to a frame, and
    # pinning them exactly would kink the warp there), even on random features.
    assert warp[0] == clip_keys[0] and warp[-1] == pytest.approx(clip_keys[-1])
    np.testing.assert_allclose(warp[ref_keys[1:-1]], clip_keys[1:-1], atol=1.0)


def test_a_dtw_staircase_becomes_a_smooth_warp() -> None:
    # The path a DTW of a 2x slower clip gives: each reference frame pairs with two clip
    # frames, then a flat run and a jump; a piecewise fit keeps the kinks, ours does not.
    ref = np.repeat(np.arange(40), 2)
    path = np.stack([ref, np.arange(80)], axis=1)
    path = np.concatenate([path[:30], [[14, 30], [15, 30], [16, 30]], path[33:]])
    path = path[np.lexsort((path[:, 1], path[:, 0]))]
    warp = smooth_warp(
        np.array([path[path[:, 0] == r, 1].mean() for r in range(40)]), [0, 20, 39], [0, 40, 79]
    )
    slopes = np.diff(warp)
    assert is_strictly_increasing(warp)
    assert np.abs(np.diff(slopes)).max() < 0.25  # the raw path's slope jumps by 2
    rate = 79 / 39
    assert slopes.min() >= SLOPE_RANGE[0] * rate - 1e-9 and slopes.max() <= SLOPE_RANGE[1] * rate + 1e-9


def test_segmented_dtw_rejects_mismatched_keyframes() -> None:
    with pytest.raises(MotionShapeError, match="same number"):
        segmented_dtw(np.zeros((5, 2)), [0, 4], np.zeros((6, 2)), [0, 2, 5])
    with pytest.raises(MotionShapeError, match="increase strictly"):
        segmented_dtw(np.zeros((5, 2)), [0, 4, 4], np.zeros((6, 2)), [0, 2, 5])


def test_flat_dtw_runs_still_give_a_strictly_increasing_warp() -> None:
    # A path that holds clip frame 0 for five reference frames, then jumps.
    path = np.array([[0, 0], [1, 0], [2, 0], [3, 0], [4, 0], [5, 1], [6, 2], [7, 3], [8, 4], [9, 9]])
    warp = warp_from_paths([path], [0, 9], [0, 9])
    assert is_strictly_increasing(warp)
    assert warp[0] == 0 and warp[-1] == pytest.approx(9)


@settings(max_examples=50, deadline=None)
@given(st.integers(2, 60), st.integers(0, 10_000), st.floats(0.1, 2.0))
def test_any_log_increments_give_a_strictly_increasing_warp(n: int, seed: int, scale: float) -> None:
    z = np.random.default_rng(seed).standard_normal(n) * scale
    warp = warp_from_log_increments(z)
    assert warp[0] == 0.0 and is_strictly_increasing(warp)
    # Round trip through a cumulative sum: exact up to cancellation in the differences.
    np.testing.assert_allclose(log_increments_from_warp(warp), z, atol=1e-6)


def test_reference_times_inverts_the_warp() -> None:
    warp = warp_from_log_increments(np.log(np.linspace(0.5, 2.0, 20)))
    u = reference_times(warp, warp)
    np.testing.assert_allclose(u, np.arange(21), atol=1e-12)


def test_log_increments_reject_a_flat_warp() -> None:
    with pytest.raises(MotionShapeError):
        log_increments_from_warp(np.array([0.0, 1.0, 1.0, 2.0]))


def test_pca_with_all_components_reconstructs_exactly() -> None:
    X = np.random.default_rng(4).standard_normal((12, 300))
    pca = PCA(variance=1.0).fit(X)
    assert pca.n_components_ == 11  # rank of 12 centred rows
    np.testing.assert_allclose(pca.inverse_transform(pca.transform(X)), X, atol=1e-10)
    np.testing.assert_allclose(pca.components_ @ pca.components_.T, np.eye(11), atol=1e-10)


def test_pca_keeps_the_fewest_components_reaching_the_variance() -> None:
    rng = np.random.default_rng(5)
    scales = np.array([10.0, 5.0, 2.0, 1.0, 0.5])
    X = rng.standard_normal((200, 5)) * scales @ np.linalg.qr(rng.standard_normal((5, 5)))[0]
    pca = PCA(variance=0.95).fit(X)
    curve = pca.cumulative_variance()
    m = pca.n_components_
    assert curve[m - 1] >= 0.95 and (m == 1 or curve[m - 2] < 0.95)
    assert curve[-1] == pytest.approx(1.0)


def test_pca_rejects_a_bad_threshold() -> None:
    with pytest.raises(ModelError, match="variance"):
        PCA(variance=1.5)
