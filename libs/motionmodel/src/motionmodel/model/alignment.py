"""Time alignment of a unit's instances to a reference (METHOD.md section 4).

Each instance is aligned to the reference segment by segment between matching keyframes with
DTW on its pose vectors, the path turned into a strictly increasing warp ``W_n`` with
``W_n(ref keyframe) = keyframe``, and its pose vectors resampled at ``W_n(t)``: the instance
becomes a shape on the reference axis plus a timing.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from motionmodel.analysis.keyframes import Keyframe
from motionmodel.errors import ModelError
from motionmodel.model.dtw import segmented_dtw
from motionmodel.model.encoding import SceneLayout
from motionmodel.model.small_arrays import clamp
from motionmodel.model.units import MotionUnit
from motionmodel.model.warps import warp_from_paths

MEDOID_CANDIDATES = 6
"""Reference candidates scored by full DTW cost; the rest are ruled out by a cheap distance."""


def matched_keyframes(
    ref: MotionUnit | Sequence[Keyframe], unit: MotionUnit | Sequence[Keyframe]
) -> tuple[list[int], list[int]]:
    """Pairs of frames of two units' same-labelled keyframes, strictly increasing in both.

    Keyframes that share a frame in one unit but not in the other are dropped, so DTW runs
    between distinct frames on both sides; the first and last frames always pair.
    """
    ref_keys = ref.keyframes if isinstance(ref, MotionUnit) else tuple(ref)
    unit_keys = unit.keyframes if isinstance(unit, MotionUnit) else tuple(unit)
    ref_labels = [k.label for k in ref_keys]
    unit_labels = [k.label for k in unit_keys]
    if ref_labels != unit_labels:
        where = f" from {unit.source!r} (frame {unit.start})" if isinstance(unit, MotionUnit) else ""
        raise ModelError(
            f"unit{where} has keyframes {unit_labels}, the reference {ref_labels}; "
            "align only units of one label sequence"
        )
    pairs = [(a.frame, b.frame) for a, b in zip(ref_keys, unit_keys, strict=True)]
    last = pairs[-1]
    kept = [pairs[0]]
    for r, c in pairs[1:-1]:
        if r > kept[-1][0] and c > kept[-1][1] and r < last[0] and c < last[1]:
            kept.append((r, c))
    kept.append(last)
    return [p[0] for p in kept], [p[1] for p in kept]


def dtw_columns(layout: SceneLayout) -> np.ndarray:
    """The pose-vector columns DTW compares: all but the ground-plane position, which grows
    along the unit and would align clips by distance walked instead of by pose."""
    keep = np.ones(layout.width, dtype=bool)
    for start in layout.offsets[:-1]:
        keep[start : start + 2] = False
    return np.flatnonzero(keep)


def sample_rows(values: np.ndarray, positions: np.ndarray) -> np.ndarray:
    """Rows of ``values`` (T, D) linearly interpolated at fractional ``positions`` (N,).

    Pose vectors hold log-map rotations relative to the training mean; between neighbouring
    frames (a few degrees apart) linear interpolation there equals slerp to well below 0.01
    degrees, and it keeps resampling a single array operation.
    """
    last = len(values) - 1
    i0 = clamp(np.floor(positions).astype(np.int64), 0, max(last - 1, 0))
    frac = clamp(positions - i0, 0.0, 1.0)[:, None]
    i1 = np.minimum(i0 + 1, last)
    return (1.0 - frac) * values[i0] + frac * values[i1]


@dataclass(frozen=True, eq=False)
class Alignment:
    """Instances of a unit on the reference axis.

    Attributes
    ----------
    reference : index of the reference instance
    shapes : array (N, n_ref, width), pose vectors resampled on the reference axis
    warps : array (N, n_ref), clip frame at each reference frame, strictly increasing
    costs : array (N,), mean DTW cost of each instance against the reference
    """

    reference: int
    shapes: np.ndarray
    warps: np.ndarray
    costs: np.ndarray


def _normalised(poses: np.ndarray, keys: Sequence[int], template: Sequence[int]) -> np.ndarray:
    """Pose vectors linearly re-timed so the keyframes sit at ``template`` frames."""
    positions = np.interp(np.arange(template[-1] + 1), template, keys)
    return sample_rows(poses, positions)


def choose_reference(units: Sequence[MotionUnit], poses: Sequence[np.ndarray], weights: np.ndarray) -> int:
    """The medoid under DTW cost, among the instances nearest the linearly re-timed mean.

    Scoring every pair costs N^2 DTWs; the candidates come from the cheap distance to the mean
    of linearly re-timed instances, and only they are scored against every instance.
    """
    if len(units) == 1:
        return 0
    # Keyframe frames shared by every unit: the median frame of each label.
    key_sets = [matched_keyframes(units[0], u)[1] for u in units]
    lengths = {len(k) for k in key_sets}
    if len(lengths) == 1:
        template = np.round(np.median(np.array(key_sets), axis=0)).astype(int)
        for i in range(1, len(template)):
            template[i] = max(template[i], template[i - 1] + 1)
        normed = np.stack([_normalised(p, k, template) for p, k in zip(poses, key_sets, strict=True)])
    else:
        n = int(np.median([len(p) for p in poses]))
        normed = np.stack([sample_rows(p, np.linspace(0, len(p) - 1, n)) for p in poses])
    w = np.sqrt(weights)
    dist = np.sum(((normed - normed.mean(axis=0)) * w) ** 2, axis=(1, 2))
    candidates = np.argsort(dist)[:MEDOID_CANDIDATES]
    best, best_cost = int(candidates[0]), np.inf
    for c in candidates:
        total = 0.0
        for u, p in zip(units, poses, strict=True):
            rk, ck = matched_keyframes(units[c], u)
            total += segmented_dtw(poses[c], rk, p, ck, weights)[1]
        if total < best_cost:
            best, best_cost = int(c), total
    return best


def align_units(
    units: Sequence[MotionUnit],
    layout: SceneLayout,
    *,
    reference: int | None = None,
    linear: bool = False,
) -> Alignment:
    """Align every instance to the reference (given, or the medoid).

    Parameters
    ----------
    units : instances of one unit (one label sequence), K characters each
    layout : the pose-vector layout
    reference : index of the reference instance, or None for the medoid
    linear : re-time each instance linearly onto the reference's length instead of by DTW
        (the baseline a warp model is measured against: PCA on time-normalised cycles)

    Returns
    -------
    Alignment
    """
    if not units:
        raise ModelError("no units to align")
    poses = [layout.encode(u.motions) for u in units]
    cols = dtw_columns(layout)
    if reference is None:
        reference = choose_reference(units, [p[:, cols] for p in poses], layout.weights[cols] ** 2)
    elif not 0 <= reference < len(units):
        raise ModelError(f"reference index {reference} out of range for {len(units)} units")
    ref = units[reference]
    n_ref = ref.n_frames
    shapes = np.empty((len(units), n_ref, layout.width))
    warps = np.empty((len(units), n_ref))
    costs = np.empty(len(units))
    for i, (u, p) in enumerate(zip(units, poses, strict=True)):
        if linear:
            warps[i] = np.linspace(0.0, len(p) - 1.0, n_ref)
            shapes[i], costs[i] = sample_rows(p, warps[i]), 0.0
            continue
        shapes[i], warps[i], costs[i] = align_poses(layout, poses[reference], ref.keyframes, p, u.keyframes)
    return Alignment(reference, shapes, warps, costs)


def align_poses(
    layout: SceneLayout,
    ref_poses: np.ndarray,
    ref_keys: Sequence[Keyframe],
    poses: np.ndarray,
    keys: Sequence[Keyframe],
) -> tuple[np.ndarray, np.ndarray, float]:
    """One instance's pose vectors (T, width) aligned to the reference's (n_ref, width).

    Returns
    -------
    shape : array (n_ref, width), the pose vectors at ``W(t)``
    warp : array (n_ref,), strictly increasing, W[0] = 0, W[-1] = T - 1
    cost : mean DTW cost
    """
    cols = dtw_columns(layout)
    weights = layout.weights[cols] ** 2
    rk, ck = matched_keyframes(ref_keys, keys)
    paths, cost = segmented_dtw(ref_poses[:, cols], rk, poses[:, cols], ck, weights)
    # A unit that opens and closes on the same keyframe (a gait cycle) is a cycle.
    cyclic = len(keys) > 1 and keys[0].label == keys[-1].label
    warp = warp_from_paths(paths, rk, ck, periodic=cyclic)
    return sample_rows(poses, warp), warp, cost
