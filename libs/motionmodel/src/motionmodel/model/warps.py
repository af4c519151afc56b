"""Time warps: strictly increasing maps from the reference's frames to a clip's frames.

A warp ``W`` has one value per reference frame, in clip frames, ``W[0] == 0``. Its timing model
works on ``Z(t) = ln(W(t) - W(t-1))`` (Min, Chen & Chai 2009): any Z maps back to a valid warp.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from motionmodel.errors import MotionShapeError

MIN_SLOPE = 0.05
"""The smallest clip-frames-per-reference-frame slope a fitted warp may have: DTW paths hold
one clip frame for several reference frames, and a zero slope has no logarithm."""


def _isotonic(values: np.ndarray) -> np.ndarray:
    """Least-squares non-decreasing fit (pool adjacent violators)."""
    means: list[float] = []
    counts: list[int] = []
    for v in values:
        means.append(float(v))
        counts.append(1)
        while len(means) > 1 and means[-2] > means[-1]:
            c = counts[-2] + counts[-1]
            means[-2] = (means[-2] * counts[-2] + means[-1] * counts[-1]) / c
            counts[-2] = c
            means.pop()
            counts.pop()
    return np.repeat(means, counts)


def _segment_warp(path: np.ndarray, r0: int, r1: int, c0: int, c1: int, min_slope: float) -> np.ndarray:
    """Clip time for reference frames r0..r1 from one segment's DTW path, ends pinned."""
    ref = np.arange(r0, r1 + 1)
    sums = np.zeros(len(ref))
    counts = np.zeros(len(ref))
    np.add.at(sums, path[:, 0] - r0, path[:, 1])
    np.add.at(counts, path[:, 0] - r0, 1.0)
    mean_clip = sums / counts
    # Monotone fit with a minimum slope: fit a non-decreasing curve to the values minus the
    # slope ramp, then put the ramp back.
    ramp = min_slope * (ref - r0)
    fitted = _isotonic(mean_clip - ramp) + ramp
    span = fitted[-1] - fitted[0]
    slopes = np.diff(fitted) / span if span > 0 else np.full(len(ref) - 1, 1.0 / (len(ref) - 1))
    # A DTW staircase gives slopes jumping between 0, 1 and 2; a light [1 2 1] smoothing of the
    # slopes keeps the timing model from learning the staircase. The total is kept exactly.
    if len(slopes) > 2:
        padded = np.concatenate(([slopes[0]], slopes, [slopes[-1]]))
        slopes = 0.25 * padded[:-2] + 0.5 * padded[1:-1] + 0.25 * padded[2:]
    slopes = np.maximum(slopes, min_slope * 1e-3)
    slopes *= (c1 - c0) / slopes.sum()
    return c0 + np.concatenate(([0.0], np.cumsum(slopes)))


def warp_from_paths(
    paths: Sequence[np.ndarray],
    ref_keys: Sequence[int],
    clip_keys: Sequence[int],
    *,
    min_slope: float = MIN_SLOPE,
) -> np.ndarray:
    """A strictly increasing warp from segment DTW paths, with ``W[ref_keys] == clip_keys``.

    Parameters
    ----------
    paths : per segment, (L, 2) absolute (ref frame, clip frame) pairs, as from ``segmented_dtw``
    ref_keys, clip_keys : the keyframes the segments run between

    Returns
    -------
    array, shape (ref_keys[-1] + 1,), clip frames (float)
    """
    if len(paths) != len(ref_keys) - 1 or len(ref_keys) != len(clip_keys):
        raise MotionShapeError("need one path per segment between consecutive keyframes")
    pieces = []
    for s, path in enumerate(paths):
        seg = _segment_warp(
            np.asarray(path), ref_keys[s], ref_keys[s + 1], clip_keys[s], clip_keys[s + 1], min_slope
        )
        pieces.append(seg if s == 0 else seg[1:])
    return np.concatenate(pieces)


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
