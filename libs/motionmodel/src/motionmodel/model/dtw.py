"""Dynamic time warping between feature sequences, whole or segment by segment between keyframes."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from motionmodel.errors import MotionShapeError


def cost_matrix(a: np.ndarray, b: np.ndarray, weights: np.ndarray | None = None) -> np.ndarray:
    """Weighted squared Euclidean distance between every frame of ``a`` and every frame of ``b``.

    Parameters
    ----------
    a : array, shape (N, D)
    b : array, shape (M, D)
    weights : array, shape (D,), non-negative, or None for all ones

    Returns
    -------
    array, shape (N, M)
    """
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    if a.ndim != 2 or b.ndim != 2 or a.shape[1] != b.shape[1]:
        raise MotionShapeError(f"a and b must be (N, D) and (M, D), got {a.shape} and {b.shape}")
    if weights is not None:
        w = np.sqrt(np.asarray(weights, dtype=np.float64))
        if w.shape != (a.shape[1],):
            raise MotionShapeError(f"weights must be ({a.shape[1]},), got {w.shape}")
        a, b = a * w, b * w
    d = np.sum(a * a, axis=1)[:, None] + np.sum(b * b, axis=1)[None, :] - 2.0 * a @ b.T
    return np.maximum(d, 0.0)


def accumulated_cost(cost: np.ndarray) -> np.ndarray:
    """DTW accumulated cost with steps (1,1), (1,0), (0,1), path from (0,0) to (N-1,M-1).

    Each row is computed at once: within a row ``D[i,j] = c[i,j] + min(a_j, D[i,j-1])`` with
    ``a_j = min(D[i-1,j-1], D[i-1,j])`` unrolls to ``S_j + min_{k<=j}(a_k - S_{k-1})`` where S is
    the running sum of the row's costs, so a minimum-accumulate replaces the inner loop.
    """
    n, m = cost.shape
    acc = np.empty((n, m))
    acc[0] = np.cumsum(cost[0])
    for i in range(1, n):
        prev = acc[i - 1]
        a = np.empty(m)
        a[0] = prev[0]
        a[1:] = np.minimum(prev[:-1], prev[1:])
        s = np.cumsum(cost[i])
        s_before = np.concatenate(([0.0], s[:-1]))
        acc[i] = s + np.minimum.accumulate(a - s_before)
    return acc


def dtw_path(cost: np.ndarray) -> tuple[np.ndarray, float]:
    """The optimal DTW path through a cost matrix.

    Parameters
    ----------
    cost : array, shape (N, M), non-negative

    Returns
    -------
    path : array, shape (L, 2), int: (i, j) pairs from (0, 0) to (N-1, M-1), non-decreasing in
        both, each step advancing i, j or both by one
    total : float, the summed cost along the path

    Ties prefer the diagonal, so a sequence against itself gives the diagonal path.
    """
    cost = np.asarray(cost, dtype=np.float64)
    if cost.ndim != 2 or min(cost.shape) < 1:
        raise MotionShapeError(f"cost must be a non-empty (N, M) matrix, got {cost.shape}")
    acc = accumulated_cost(cost)
    i, j = cost.shape[0] - 1, cost.shape[1] - 1
    path = [(i, j)]
    while i > 0 or j > 0:
        if i == 0:
            j -= 1
        elif j == 0:
            i -= 1
        else:
            diag, up, left = acc[i - 1, j - 1], acc[i - 1, j], acc[i, j - 1]
            if diag <= up and diag <= left:
                i, j = i - 1, j - 1
            elif up <= left:
                i -= 1
            else:
                j -= 1
        path.append((i, j))
    return np.array(path[::-1], dtype=np.int64), float(acc[-1, -1])


def segmented_dtw(
    ref: np.ndarray,
    ref_keys: Sequence[int],
    clip: np.ndarray,
    clip_keys: Sequence[int],
    weights: np.ndarray | None = None,
) -> tuple[list[np.ndarray], float]:
    """DTW segment by segment between matching keyframes, so keyframes map onto keyframes.

    Parameters
    ----------
    ref : array, shape (N, D), the reference's features
    ref_keys : increasing frame indices into ``ref`` (first 0, last N-1)
    clip : array, shape (M, D)
    clip_keys : the same number of increasing frame indices into ``clip``
    weights : array, shape (D,), or None

    Returns
    -------
    paths : per segment an array (L, 2) of absolute (ref frame, clip frame) pairs, each from
        (ref_keys[s], clip_keys[s]) to (ref_keys[s+1], clip_keys[s+1])
    total : float, the summed cost over all segments, divided by the total path length
    """
    if len(ref_keys) != len(clip_keys) or len(ref_keys) < 2:
        raise MotionShapeError(
            "need the same number (>= 2) of keyframes on both sides, "
            f"got {len(ref_keys)} and {len(clip_keys)}"
        )
    for name, keys, n in (("ref_keys", ref_keys, len(ref)), ("clip_keys", clip_keys, len(clip))):
        k = np.asarray(keys)
        if np.any(np.diff(k) <= 0) or k[0] < 0 or k[-1] > n - 1:
            raise MotionShapeError(f"{name} must increase strictly within 0..{n - 1}, got {list(k)}")
    full = cost_matrix(ref, clip, weights)
    paths, total, length = [], 0.0, 0
    for s in range(len(ref_keys) - 1):
        r0, r1, c0, c1 = ref_keys[s], ref_keys[s + 1], clip_keys[s], clip_keys[s + 1]
        path, cost = dtw_path(full[r0 : r1 + 1, c0 : c1 + 1])
        paths.append(path + np.array([r0, c0]))
        total += cost
        length += len(path)
    return paths, total / max(length, 1)
