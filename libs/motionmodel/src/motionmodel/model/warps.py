"""Time warps: strictly increasing maps from the reference's frames to a clip's frames.

A warp ``W`` has one value per reference frame, in clip frames, ``W[0] == 0``. Its timing model
works on ``Z(t) = ln(W(t) - W(t-1))`` (Min, Chen & Chai 2009): any Z maps back to a valid warp.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from motionmodel.errors import MotionShapeError

SLOPE_RANGE = (0.5, 2.0)
"""Bounds on a fitted warp's slope, as multiples of the clip's mean rate (clip frames per
reference frame over the whole unit). The smooth fits of the 231 Bandai walk cycles stay within
0.75-1.45 of their mean rate (``make figures``: warps_walk.png); the bounds only stop a
degenerate path from folding time."""
SMOOTHNESS = 300.0
"""Weight of the slope-change penalty against the fit to the DTW path (per reference frame,
in frames squared). Chosen by how the synthesised pelvis moves (METHOD.md section 4), on
Gaussian prior draws of the Bandai walk model (straight walks), counting the draws whose
acceleration p99 exceeded 1.2x the median of the takes nearest their speed: 4 of 8 at 30, 4 of
12 at 100, 2 of 12 at 300, 0 of 20 at 300 once cycles are fitted as periodic. Leave-one-take-out
error at m: 1.39 cm at 300."""
KEY_WEIGHT = 3.0
"""Weight of the inner keyframes against one reference frame's fit to the path. Contact
keyframes are detected to a frame; pinning the warp exactly on them puts a kink of up to a
frame's worth at every keyframe (measured: slopes 0.3-4x the mean rate beside the Bandai
walks' right-foot strikes). With this weight an inner keyframe lands within half a frame of
its partner; the first and last always land exactly."""


def _mean_clip_frame(paths: Sequence[np.ndarray], n_ref: int) -> np.ndarray:
    """Per reference frame, the mean clip frame the DTW paths pair with it, shape (n_ref,)."""
    sums, counts = np.zeros(n_ref), np.zeros(n_ref)
    for path in paths:
        path = np.asarray(path)
        np.add.at(sums, path[:, 0], path[:, 1])
        np.add.at(counts, path[:, 0], 1.0)
    if np.any(counts == 0):
        raise MotionShapeError("the DTW paths must cover every reference frame")
    return sums / counts


def smooth_warp(
    targets: np.ndarray,
    ref_keys: Sequence[int],
    clip_keys: Sequence[int],
    *,
    smoothness: float = SMOOTHNESS,
    slope_range: tuple[float, float] = SLOPE_RANGE,
    periodic: bool = False,
) -> np.ndarray:
    """The smooth, strictly increasing warp closest to ``targets``, keyframes near keyframes.

    Solves ``min sum_t (W(t) - targets(t))^2 + smoothness * sum_t (dW(t+1) - dW(t))^2
    + KEY_WEIGHT^2 sum_k (W(ref_k) - clip_k)^2`` over the slopes ``dW``, every slope within
    ``slope_range`` times the mean rate: a penalised monotone spline on the whole unit, so the
    slope is continuous across keyframes (a piecewise fit per segment puts kinks there that the
    timing model learns and synthesis plays as lurches). A bounded linear least-squares problem
    (scipy's ``lsq_linear``); the slopes are then scaled by one factor so the last keyframe
    lands exactly (the first does by construction).

    Parameters
    ----------
    targets : array, shape (n_ref,), clip frame paired with each reference frame (from DTW)
    ref_keys, clip_keys : matching keyframes, strictly increasing, first 0 and n_ref - 1 / last
    periodic : the unit is a cycle (it ends where its next instance begins), so its last slope
        is also smoothed against its first: chained cycles then keep their pace across the
        join instead of ending on whatever slope DTW's boundary left

    Returns
    -------
    array, shape (n_ref,), clip frames, W[0] = clip_keys[0]
    """
    from scipy.optimize import lsq_linear

    y = np.asarray(targets, dtype=np.float64)
    n = len(y)
    rk, ck = np.asarray(ref_keys), np.asarray(clip_keys, dtype=np.float64)
    if n < 2 or rk[0] != 0 or rk[-1] != n - 1 or len(rk) != len(ck) or np.any(np.diff(ck) <= 0):
        raise MotionShapeError("keyframes must run from the first to the last reference frame, increasing")
    rate = (ck[-1] - ck[0]) / (n - 1)
    # W(t) = c0 + L d, with L the lower-triangular cumulative-sum matrix over slopes d (n - 1).
    cum = np.tril(np.ones((n - 1, n - 1)))
    data = cum
    smooth = np.sqrt(smoothness) * (np.eye(n - 2, n - 1, 1) - np.eye(n - 2, n - 1))
    if periodic and n > 2:
        wrap = np.zeros((1, n - 1))
        wrap[0, 0], wrap[0, -1] = np.sqrt(smoothness), -np.sqrt(smoothness)
        smooth = np.vstack((smooth, wrap))
    # The last keyframe is weighted like a hundred inner ones: the final scaling then hardly
    # changes a slope.
    key_w = np.full(len(rk) - 1, KEY_WEIGHT)
    key_w[-1] = 100.0 * KEY_WEIGHT
    keys = key_w[:, None] * cum[rk[1:] - 1]
    A = np.vstack((data, smooth, keys))
    b = np.concatenate((y[1:] - ck[0], np.zeros(len(smooth)), key_w * (ck[1:] - ck[0])))
    lo, hi = slope_range
    d = lsq_linear(A, b, bounds=(lo * rate, hi * rate), method="bvls").x
    d *= (ck[-1] - ck[0]) / d.sum()
    return ck[0] + np.concatenate(([0.0], np.cumsum(d)))


def warp_from_paths(
    paths: Sequence[np.ndarray],
    ref_keys: Sequence[int],
    clip_keys: Sequence[int],
    *,
    smoothness: float = SMOOTHNESS,
    periodic: bool = False,
) -> np.ndarray:
    """A smooth, strictly increasing warp from segment DTW paths, ``W[ref_keys] == clip_keys``.

    Parameters
    ----------
    paths : per segment, (L, 2) absolute (ref frame, clip frame) pairs, as from ``segmented_dtw``
    ref_keys, clip_keys : the keyframes the segments run between
    smoothness, periodic : see ``smooth_warp``

    Returns
    -------
    array, shape (ref_keys[-1] + 1,), clip frames (float)
    """
    if len(paths) != len(ref_keys) - 1 or len(ref_keys) != len(clip_keys):
        raise MotionShapeError("need one path per segment between consecutive keyframes")
    targets = _mean_clip_frame(paths, ref_keys[-1] + 1)
    return smooth_warp(targets, ref_keys, clip_keys, smoothness=smoothness, periodic=periodic)


def log_increments_from_warp(warp: np.ndarray) -> np.ndarray:
    """``Z(t) = ln(W(t) - W(t-1))`` for t = 1..T-1, shape (T-1,)."""
    d = np.diff(np.asarray(warp, dtype=np.float64))
    if np.any(d <= 0):
        raise MotionShapeError("a warp must increase strictly to have log increments")
    return np.log(d)


def warp_from_log_increments(z: np.ndarray) -> np.ndarray:
    """``W(t) = sum_{i<=t} exp(Z(i))`` with ``W(0) = 0``; works on (..., T-1) batches."""
    z = np.asarray(z, dtype=np.float64)
    zeros = np.zeros((*z.shape[:-1], 1))
    return np.concatenate((zeros, np.cumsum(np.exp(z), axis=-1)), axis=-1)


def is_strictly_increasing(warp: np.ndarray) -> bool:
    return bool(np.all(np.diff(np.asarray(warp)) > 0))


def reference_times(warp: np.ndarray, times: np.ndarray) -> np.ndarray:
    """``W^-1(times)``: the fractional reference frame playing at each clip time (frames)."""
    return np.interp(times, warp, np.arange(len(warp), dtype=np.float64))
