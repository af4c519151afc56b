"""Compiled loops (numba) for the quality report: foot contacts, skating, drift, cycle speeds, jerks.

The quality report runs on every synthesis, and its numpy path (``contacts.foot_points``,
``contacts_from_points``, ``measurements.skating_from_points``, the plant drift and the cycle
speeds) is some two hundred array operations on arrays of 30-130 frames, each dominated by
numpy's call overhead, plus Python loops over contact runs. Here the same arithmetic runs as
one pass per foot point, in the same order of floating-point operations as numpy's (sums of
three squares left to right as ``np.linalg.norm`` does, ``np.sum``'s pairwise summation,
einsum's (x0 + x2) + x1), so the masks are identical and the figures equal
(tests/motionmodel/analysis/test_contact_kernels.py compares both paths on every shared BVH
clip and on synthesised outputs).

Compiled on first use and cached on disk like core/kernels.py; imported lazily by its callers
(numba's import costs a second).
"""

from __future__ import annotations

import numpy as np
from numba import njit

# Rows of the ``figures`` output of `foot_figures`.
SKATING, DRIFT, SPEED = 0, 1, 2


@njit(cache=True)
def _block_sum(a: np.ndarray, start: int, n: int) -> float:  # pragma: no cover - compiled
    """numpy's pairwise summation of ``a[start : start + n]`` for ``n <= 128``: a plain loop
    under 8, else eight accumulators combined as a tree, then the rest."""
    if n < 8:
        res = 0.0
        for i in range(n):
            res += a[start + i]
        return res
    r0, r1, r2, r3 = a[start], a[start + 1], a[start + 2], a[start + 3]
    r4, r5, r6, r7 = a[start + 4], a[start + 5], a[start + 6], a[start + 7]
    i = 8
    while i < n - (n % 8):
        r0 += a[start + i]
        r1 += a[start + i + 1]
        r2 += a[start + i + 2]
        r3 += a[start + i + 3]
        r4 += a[start + i + 4]
        r5 += a[start + i + 5]
        r6 += a[start + i + 6]
        r7 += a[start + i + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        res += a[start + i]
        i += 1
    return res


@njit(cache=True)
def pairwise_sum(a: np.ndarray, n: int) -> float:  # pragma: no cover - compiled
    """``np.sum(a[:n])`` to the last bit: numpy's pairwise summation, which halves (to a
    multiple of 8) down to blocks of 128. Without recursion (numba's disk cache does not load
    recursive functions): an explicit stack walks the same tree, left half first."""
    starts = np.empty(64, dtype=np.int64)
    sizes = np.empty(64, dtype=np.int64)
    stage = np.empty(64, dtype=np.int64)
    values = np.empty(64)
    sp, vp = 0, 0
    starts[0], sizes[0], stage[0] = 0, n, 0
    while sp >= 0:
        s, m = starts[sp], sizes[sp]
        if m <= 128:
            values[vp] = _block_sum(a, s, m)
            vp += 1
            sp -= 1
            continue
        half = m // 2
        half -= half % 8
        if stage[sp] == 0:
            stage[sp] = 1
            sp += 1
            starts[sp], sizes[sp], stage[sp] = s, half, 0
        elif stage[sp] == 1:
            stage[sp] = 2
            sp += 1
            starts[sp], sizes[sp], stage[sp] = s + half, m - half, 0
        else:
            values[vp - 2] = values[vp - 2] + values[vp - 1]
            vp -= 1
            sp -= 1
    return values[0]


@njit(cache=True)
def _select(a: np.ndarray, n: int, k: int) -> float:  # pragma: no cover - compiled
    """The ``k``-th smallest (from 0) of ``a[:n]``, reordering ``a[:n]`` so that nothing after
    position ``k`` is smaller. Quickselect with a three-way partition (so a run of equal
    values, the zeros of a still joint, stays linear), written out rather than
    ``np.partition``, whose numba version made the first compile of `acceleration_p99` take
    38 s instead of 5 on this loaded machine."""
    lo, hi = 0, n - 1
    while hi > lo:
        x, y, z = a[lo], a[(lo + hi) // 2], a[hi]
        pivot = max(min(x, y), min(max(x, y), z))
        lt, i, gt = lo, lo, hi
        while i <= gt:
            if a[i] < pivot:
                a[lt], a[i] = a[i], a[lt]
                lt += 1
                i += 1
            elif a[i] > pivot:
                a[i], a[gt] = a[gt], a[i]
                gt -= 1
            else:
                i += 1
        if k < lt:
            hi = lt - 1
        elif k > gt:
            lo = gt + 1
        else:
            return pivot
    return a[k]


@njit(cache=True)
def _two_smallest_from(a: np.ndarray, n: int, k: int) -> tuple[float, float]:  # pragma: no cover
    """The ``k``-th and ``k + 1``-th smallest of ``a[:n]`` (``k + 1 < n``), reordering it."""
    low = _select(a, n, k)
    high = a[k + 1]
    for i in range(k + 2, n):
        if a[i] < high:
            high = a[i]
    return low, high


@njit(cache=True)
def _running_extreme(src: np.ndarray, dst: np.ndarray, size: int, lowest: bool) -> None:  # pragma: no cover
    """scipy's ``minimum_filter1d`` / ``maximum_filter1d`` (``mode="nearest"``, odd ``size``)
    of a (T,) array: the extreme over the centred window, clipped to the ends."""
    n = src.shape[0]
    r = size // 2
    for t in range(n):
        lo = max(t - r, 0)
        hi = min(t + r, n - 1)
        v = src[lo]
        for u in range(lo + 1, hi + 1):
            if lowest:
                if src[u] < v:
                    v = src[u]
            elif src[u] > v:
                v = src[u]
        dst[t] = v


@njit(cache=True)
def _clean(raw: np.ndarray, out: np.ndarray, min_on: int, min_off: int) -> None:  # pragma: no cover
    """``contacts.clean_mask``: close inner gaps shorter than ``min_off``, then drop runs
    shorter than ``min_on``."""
    n = raw.shape[0]
    for t in range(n):
        out[t] = raw[t]
    t = 0
    while t < n:
        if raw[t]:
            t += 1
            continue
        a = t
        while t < n and not raw[t]:
            t += 1
        if a > 0 and t < n and t - a < min_off:
            for u in range(a, t):
                out[u] = True
    t = 0
    while t < n:
        if not out[t]:
            t += 1
            continue
        a = t
        while t < n and out[t]:
            t += 1
        if t - a < min_on:
            for u in range(a, t):
                out[u] = False


@njit(cache=True)
def foot_figures(
    positions: np.ndarray,
    joints: np.ndarray,
    pelvis: int,
    fps: float,
    speed_window: int,
    floor_window: int,
    smooth_window: int,
    min_on: int,
    min_off: int,
    thresholds: np.ndarray,
    skate: np.ndarray,
    skate_scale: float,
    heights: np.ndarray,
    speeds: np.ndarray,
    masks: np.ndarray,
    cycles: np.ndarray,
    figures: np.ndarray,
) -> int:  # pragma: no cover - compiled; exercised through quality and its tests
    """Contacts, skating, plant drift and cycle speeds of one motion's feet.

    Parameters
    ----------
    positions : (T, J, 3) float64, metres, world joint positions
    joints : (2, 2) int64, [kind (heel, toe), side (left, right)] joint, -1 where absent
    pelvis : the pelvis joint
    fps : frames per second
    speed_window : frames each side of the central difference (``point_speeds``)
    floor_window : odd frames of the floor envelope's opening (``lower_envelope``)
    smooth_window : frames of the moving mean of ``smoothed_path_length``
    min_on, min_off : frames of the shortest contact and of the shortest gap kept
    thresholds : (5,) height_on, height_off, speed_on, speed_off, max_offset (m, m/s)
    skate : (2,) skating height (m) and step (m per 1/30 s)
    skate_scale : fps / 30, a frame step in 1/30 s steps
    heights, speeds : (2, 2, T) float64 to fill: each point's height above its planted
        height (m) and speed (m/s), as ``contacts.foot_points``; untouched where absent
    masks : (2, 2, T) bool to fill: contact of each point, all False where absent
    cycles : (T,) float64 to fill with the ground speed of each whole cycle (m/s)
    figures : (3,) float64 to fill: skating ratio, largest plant drift (m), cycle speed
        (``measurements.cycle_speed``, m/s)

    Returns
    -------
    the number of cycle speeds written, or -1 when a position is not finite (nothing
    else is then meaningful: the caller takes the numpy path)
    """
    n = positions.shape[0]
    for kind in range(2):
        for side in range(2):
            j = joints[kind, side]
            if j < 0:
                continue
            for t in range(n):
                for c in range(3):
                    if not np.isfinite(positions[t, j, c]):
                        return -1
    for t in range(n):
        for c in range(3):
            if not np.isfinite(positions[t, pelvis, c]):
                return -1
    height_on, height_off, speed_on, speed_off, max_offset = (
        thresholds[0],
        thresholds[1],
        thresholds[2],
        thresholds[3],
        thresholds[4],
    )
    lowest = np.empty(n)
    median = np.empty(n)
    opened = np.empty(n)
    envelope = np.empty(n)
    kept = np.empty(n)
    raw = np.empty(n, dtype=np.bool_)
    for kind in range(2):
        present = 0
        for side in range(2):
            if joints[kind, side] >= 0:
                present += 1
        for side in range(2):
            for t in range(n):
                masks[kind, side, t] = False
        if present == 0:
            continue
        # Speeds by central differences (point_speeds).
        for side in range(2):
            j = joints[kind, side]
            if j < 0:
                continue
            for t in range(n):
                hi = min(t + speed_window, n - 1)
                lo = max(t - speed_window, 0)
                dx = positions[hi, j, 0] - positions[lo, j, 0]
                dy = positions[hi, j, 1] - positions[lo, j, 1]
                dz = positions[hi, j, 2] - positions[lo, j, 2]
                dt = max(hi - lo, 1) / fps
                speeds[kind, side, t] = np.sqrt(dx * dx + dy * dy + dz * dz) / dt
        # The floor envelope pooled over the kind's points (floor_envelope, lower_envelope).
        for t in range(n):
            first = True
            v = 0.0
            for side in range(2):
                j = joints[kind, side]
                if j >= 0 and (first or positions[t, j, 1] < v):
                    v = positions[t, j, 1]
                    first = False
            lowest[t] = v
        for t in range(n):
            a = lowest[max(t - 1, 0)]
            b = lowest[t]
            c = lowest[min(t + 1, n - 1)]
            median[t] = max(min(a, b), min(max(a, b), c))
        _running_extreme(median, opened, floor_window, True)
        _running_extreme(opened, envelope, floor_window, False)
        for side in range(2):
            j = joints[kind, side]
            if j < 0:
                continue
            # The point's own offset: 10th percentile of its height above the envelope while
            # still (point_floors, percentile_where), capped.
            count = 0
            for t in range(n):
                if speeds[kind, side, t] < speed_on:
                    kept[count] = positions[t, j, 1] - envelope[t]
                    count += 1
            offset = 0.0
            if count > 0:
                last = count - 1
                at = 10.0 / 100.0 * last
                lo = int(np.floor(at))
                if lo + 1 <= last:
                    low, high = _two_smallest_from(kept, count, lo)
                else:
                    low = _select(kept, count, lo)
                    high = low
                offset = low + (at - lo) * (high - low)
            offset = min(max(offset, 0.0), max_offset)
            for t in range(n):
                heights[kind, side, t] = positions[t, j, 1] - (envelope[t] + offset)
            # Hysteresis: in contact from an entering frame until "stay" first fails.
            last_enter = -1
            last_break = -1
            for t in range(n):
                h = heights[kind, side, t]
                s = speeds[kind, side, t]
                if h < height_on and s < speed_on:
                    last_enter = t
                if not (h < height_off and s < speed_off):
                    last_break = t
                raw[t] = last_enter > last_break
            _clean(raw, masks[kind, side], min_on, min_off)

    # Skating (skating_from_points) and the largest drift from a contact's start (quality).
    skating = 0
    drift = 0.0
    for t in range(n - 1):
        slides = False
        for kind in range(2):
            for side in range(2):
                j = joints[kind, side]
                if j < 0 or slides:
                    continue
                if not (masks[kind, side, t] and masks[kind, side, t + 1]):
                    continue
                if not max(heights[kind, side, t + 1], heights[kind, side, t]) < skate[0]:
                    continue
                dx = positions[t + 1, j, 0] - positions[t, j, 0]
                dz = positions[t + 1, j, 2] - positions[t, j, 2]
                if np.sqrt(dx * dx + dz * dz) * skate_scale > skate[1]:
                    slides = True
        if slides:
            skating += 1
    figures[0] = skating / (n - 1) if n >= 2 else 0.0
    for kind in range(2):
        for side in range(2):
            j = joints[kind, side]
            if j < 0:
                continue
            begun = 0
            worst = -1.0
            for t in range(n):
                if not masks[kind, side, t]:
                    continue
                if t == 0 or not masks[kind, side, t - 1]:
                    begun = t
                dx = positions[t, j, 0] - positions[begun, j, 0]
                dz = positions[t, j, 2] - positions[begun, j, 2]
                d = dx * dx + dz * dz
                if d > worst:
                    worst = d
            if worst >= 0.0:
                drift = max(drift, np.sqrt(worst))
    figures[1] = drift

    # Landings (keyframes.foot_plants), then cycle_speed and quality._cycle_speeds.
    landings = np.empty(n, dtype=np.int64)
    steps = np.empty(n)
    best_span = -1.0
    best_distance = 0.0
    written = 0
    for side in range(2):
        count = 0
        for t in range(1, n):
            now = masks[0, side, t] or masks[1, side, t]
            before = masks[0, side, t - 1] or masks[1, side, t - 1]
            if now and not before:
                landings[count] = t
                count += 1
        if count < 2:
            continue
        for i in range(count - 1):
            a, b = landings[i], landings[i + 1]
            dx = positions[b, pelvis, 0] - positions[a, pelvis, 0]
            dz = positions[b, pelvis, 2] - positions[a, pelvis, 2]
            steps[i] = np.sqrt(dx * dx + dz * dz)
            cycles[written] = steps[i] * fps / (b - a)
            written += 1
        span = (landings[count - 1] - landings[0]) / fps
        if best_span < 0.0 or span > best_span:
            best_span = span
            best_distance = pairwise_sum(steps, count - 1)
    if best_span > 0.0:
        figures[2] = best_distance / best_span
    else:
        duration = (n - 1) / fps
        figures[2] = (
            _smoothed_path_length(positions, pelvis, smooth_window, steps) / duration if duration > 0 else 0.0
        )
    return written


@njit(cache=True)
def _smoothed_path_length(
    positions: np.ndarray, pelvis: int, window: int, scratch: np.ndarray
) -> float:  # pragma: no cover
    """``measurements.smoothed_path_length`` of the pelvis's ground track: a moving mean over
    ``window`` frames (by a running sum, as numpy's cumsum), its length, joined to the track's
    true end points. ``scratch`` holds (T,) floats."""
    n = positions.shape[0]
    w = min(n, window)
    if n < 2:
        return 0.0
    if w <= 1:
        for t in range(n - 1):
            dx = positions[t + 1, pelvis, 0] - positions[t, pelvis, 0]
            dz = positions[t + 1, pelvis, 2] - positions[t, pelvis, 2]
            scratch[t] = np.sqrt(dx * dx + dz * dz)
        return pairwise_sum(scratch, n - 1)
    cx = np.empty(n + 1)
    cz = np.empty(n + 1)
    cx[0], cz[0] = 0.0, 0.0
    for t in range(n):
        cx[t + 1] = cx[t] + positions[t, pelvis, 0]
        cz[t + 1] = cz[t] + positions[t, pelvis, 2]
    m = n + 1 - w
    sx = np.empty(m)
    sz = np.empty(m)
    for i in range(m):
        sx[i] = (cx[w + i] - cx[i]) / w
        sz[i] = (cz[w + i] - cz[i]) / w
    for i in range(m - 1):
        dx = sx[i + 1] - sx[i]
        dz = sz[i + 1] - sz[i]
        scratch[i] = np.sqrt(dx * dx + dz * dz)
    inner = pairwise_sum(scratch, m - 1)
    ax = sx[0] - positions[0, pelvis, 0]
    az = sz[0] - positions[0, pelvis, 2]
    bx = positions[n - 1, pelvis, 0] - sx[m - 1]
    bz = positions[n - 1, pelvis, 2] - sz[m - 1]
    return inner + (np.sqrt(ax * ax + az * az) + np.sqrt(bx * bx + bz * bz))


@njit(cache=True)
def _p99(values: np.ndarray) -> float:  # pragma: no cover - compiled
    """``quality.percentile_99``: numpy's linear 99th percentile from two order statistics
    (reorders ``values``)."""
    n = values.shape[0]
    pos = 0.99 * (n - 1)
    k = int(pos)
    if k + 1 >= n:
        return values.max()
    low, high = _two_smallest_from(values, n, k)
    return low + (pos - k) * (high - low)


@njit(cache=True)
def acceleration_p99(
    positions: np.ndarray, pelvis: int, scale: float
) -> tuple[float, float, bool]:  # pragma: no cover
    """(pelvis, all joints) 99th percentile of the magnitudes of the second differences of
    (T, J, 3) positions, T >= 3, times ``scale`` (fps squared: m/s2), as
    ``quality.acceleration_p99``'s numpy did (einsum's sum order, (x0 + x2) + x1), and
    whether they are all finite (NaN orders differently in a compiled partition than in
    numpy's: the caller takes numpy's path then)."""
    n, joints = positions.shape[0] - 2, positions.shape[1]
    every = np.empty(n * joints)
    root = np.empty(n)
    for t in range(n):
        for j in range(joints):
            d0 = positions[t + 2, j, 0] - 2.0 * positions[t + 1, j, 0] + positions[t, j, 0]
            d1 = positions[t + 2, j, 1] - 2.0 * positions[t + 1, j, 1] + positions[t, j, 1]
            d2 = positions[t + 2, j, 2] - 2.0 * positions[t + 1, j, 2] + positions[t, j, 2]
            a = np.sqrt((d0 * d0 + d2 * d2) + d1 * d1) * scale
            if not np.isfinite(a):
                return np.nan, np.nan, False
            every[t * joints + j] = a
            if j == pelvis:
                root[t] = a
    return _p99(root), _p99(every), True


@njit(cache=True)
def nearest_takes(
    lo: np.ndarray,
    hi: np.ndarray,
    mean: np.ndarray,
    pelvis: np.ndarray,
    joints: np.ndarray,
    speed: float,
    k: int,
) -> tuple[float, float]:  # pragma: no cover - compiled
    """The largest ``pelvis`` and ``joints`` among the ``k`` takes nearest ``speed``: by the
    gap to each take's range [``lo``, ``hi``] of cycle speeds, then by the distance to its
    ``mean`` (``np.lexsort``'s order; ties by index, which a maximum does not see)."""
    n = lo.shape[0]
    gap = np.empty(n)
    dist = np.empty(n)
    taken = np.zeros(n, dtype=np.bool_)
    for i in range(n):
        gap[i] = max(lo[i] - speed, 0.0) + max(speed - hi[i], 0.0)
        dist[i] = abs(mean[i] - speed)
    worst_pelvis, worst_joints = -np.inf, -np.inf
    for _ in range(k):
        best = -1
        for i in range(n):
            if taken[i]:
                continue
            if best < 0 or gap[i] < gap[best] or (gap[i] == gap[best] and dist[i] < dist[best]):
                best = i
        taken[best] = True
        worst_pelvis = max(worst_pelvis, pelvis[best])
        worst_joints = max(worst_joints, joints[best])
    return worst_pelvis, worst_joints


def warm_up() -> None:
    """Compile (or load from the disk cache) the kernels, so a first report does not pay it."""
    positions = np.zeros((4, 3, 3))
    joints = np.array([[1, 2], [-1, -1]], dtype=np.int64)
    scratch = np.empty((2, 2, 4))
    foot_figures(
        positions,
        joints,
        0,
        30.0,
        1,
        31,
        30,
        2,
        2,
        np.zeros(5),
        np.zeros(2),
        1.0,
        scratch,
        scratch.copy(),
        np.empty((2, 2, 4), dtype=np.bool_),
        np.empty(4),
        np.empty(3),
    )
    acceleration_p99(positions, 0, 900.0)
    nearest_takes(np.zeros(3), np.ones(3), np.ones(3), np.ones(3), np.ones(3), 1.0, 3)
    pairwise_sum(np.zeros(3), 3)
