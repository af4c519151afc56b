"""Smoothing a track's boxes over time with Gaussian-weighted local line fits.

A detector's box jitters about the person from frame to frame; averaging neighbouring frames
removes most of that. A plain Gaussian average lags a moving person at the ends of a run (past
the last frame it can only repeat it), and a short clip is all ends. A line fitted at each frame
to its neighbours, weighted by a Gaussian, follows steady walking exactly, ends included, and
still averages the jitter away: local linear regression (a degree-one Savitzky-Golay filter with
Gaussian weights).
"""

from __future__ import annotations

import math

import numpy as np


def local_linear(values: np.ndarray, sigma: float) -> np.ndarray:
    """Each sample replaced by a Gaussian-weighted line fit to its neighbours, evaluated there.

    Parameters
    ----------
    values : array, shape (n, d), samples at consecutive, evenly spaced times.
    sigma : the weights' standard deviation, samples (weights beyond 4 sigma are dropped).

    Returns
    -------
    array, shape (n, d). A run too short for a line (one sample) is returned as it is; two samples
    lie on their line and are kept exactly; samples on any straight line are kept exactly.
    """
    y = np.asarray(values, dtype=np.float64)
    n = len(y)
    if sigma <= 0 or n < 3:
        return y.copy()
    reach = min(n - 1, math.ceil(4.0 * sigma))
    # Per sample the weighted sums of a line fit over offsets k: sum w, sum w k, sum w k^2,
    # sum w y, sum w k y (the offsets that fall outside the run are left out).
    s0 = np.zeros(n)
    s1 = np.zeros(n)
    s2 = np.zeros(n)
    t0 = np.zeros_like(y)
    t1 = np.zeros_like(y)
    for k in range(-reach, reach + 1):
        w = math.exp(-0.5 * (k / sigma) ** 2)
        lo, hi = max(0, -k), min(n, n - k)  # samples i whose neighbour i + k is in the run
        s0[lo:hi] += w
        s1[lo:hi] += w * k
        s2[lo:hi] += w * k * k
        t0[lo:hi] += w * y[lo + k : hi + k]
        t1[lo:hi] += w * k * y[lo + k : hi + k]
    det = s0 * s2 - s1 * s1
    return (s2[:, None] * t0 - s1[:, None] * t1) / det[:, None]


def smooth_boxes(frames: np.ndarray, boxes: np.ndarray, sigma: float, size_sigma: float) -> np.ndarray:
    """Box centres and sizes smoothed by :func:`local_linear` within each run of consecutive frames.

    Parameters
    ----------
    frames : array, shape (n,), increasing frame indices.
    boxes : array, shape (n, 4), (left, top, width, height) pixels.
    sigma, size_sigma : frames, for the centres and for width and height (0: not smoothed).

    Returns
    -------
    array, shape (n, 4), sizes at least a pixel.
    """
    centres = boxes[:, :2] + boxes[:, 2:] / 2.0
    sizes = boxes[:, 2:].astype(np.float64)
    breaks = np.flatnonzero(np.diff(frames) > 1) + 1
    for run in np.split(np.arange(len(frames)), breaks):
        centres[run] = local_linear(centres[run], sigma)
        sizes[run] = np.maximum(local_linear(sizes[run], size_sigma), 1.0)
    return np.concatenate([centres - sizes / 2.0, sizes], axis=1)
