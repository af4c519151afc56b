"""Path units: cut ground paths into stand / walk / run / turn segments and group alike ones across people.

The crowd half of the method drives one character per path with the motion state machine,
one motion unit per path segment; these are those segments, labelled by speed and curvature,
and grouped (as the paper groups similar path behaviours) so that one unit model serves each group.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.cluster.hierarchy import fcluster, linkage

from motionmodel.errors import TrackingError
from motionmodel.io.trajectories import Trajectory
from motionmodel.tracking.paths import PathKinematics, path_kinematics

LABELS = ("stand", "walk", "run", "turn-left", "turn-right")


@dataclass(frozen=True)
class SegmentRules:
    """Thresholds that label a frame.

    Attributes
    ----------
    stand_speed : below this (m/s) a person stands.
    run_speed : above this (m/s) a person runs (brisk walking tops out near 2.2 m/s).
    turn_rate : above this (rad/s, about 30 degrees per second) a moving person turns.
    min_duration : segments shorter than this (s) are absorbed by their longer neighbour.
    """

    stand_speed: float = 0.3
    run_speed: float = 2.5
    turn_rate: float = 0.5
    min_duration: float = 0.6


@dataclass(frozen=True)
class PathSegment:
    """One labelled stretch of one pedestrian's path.

    Attributes
    ----------
    track_id, label : whose path and which of :data:`LABELS`.
    start, stop : index range ``[start, stop)`` into the track's frames.
    first_frame, last_frame : video frames it spans.
    duration : seconds.   distance : metres walked.   mean_speed : m/s.
    turn_angle : signed heading change over the segment, radians (positive = left).
    curvature : mean turn per metre, radians per metre.
    group : the behaviour group across pedestrians (-1 before :func:`group_path_units`).
    """

    track_id: int
    label: str
    start: int
    stop: int
    first_frame: int
    last_frame: int
    duration: float
    distance: float
    mean_speed: float
    turn_angle: float
    curvature: float
    group: int = -1


def label_frames(kin: PathKinematics, rules: SegmentRules | None = None) -> np.ndarray:
    """Per-frame label indices into :data:`LABELS` from speed and turn rate."""
    r = rules or SegmentRules()
    labels = np.full(kin.speed.shape[0], LABELS.index("walk"), dtype=np.int64)
    labels[kin.speed >= r.run_speed] = LABELS.index("run")
    moving = kin.speed >= r.stand_speed
    labels[moving & (kin.turn_rate > r.turn_rate)] = LABELS.index("turn-left")
    labels[moving & (kin.turn_rate < -r.turn_rate)] = LABELS.index("turn-right")
    labels[~moving] = LABELS.index("stand")
    return labels


def _runs(labels: np.ndarray) -> list[list[int]]:
    """[label, start, stop] of each run of equal labels."""
    if labels.size == 0:
        return []
    cuts = np.flatnonzero(np.diff(labels)) + 1
    bounds = np.concatenate([[0], cuts, [labels.size]])
    return [[int(labels[a]), int(a), int(b)] for a, b in itertools.pairwise(bounds)]


def _absorb_short(runs: list[list[int]], times: np.ndarray, min_duration: float) -> list[list[int]]:
    """Merge runs shorter than ``min_duration`` into their longer neighbour, shortest first."""
    runs = [r[:] for r in runs]

    def duration(r: list[int]) -> float:
        return float(times[min(r[2], len(times) - 1)] - times[r[1]]) if r[2] > r[1] else 0.0

    while len(runs) > 1:
        k = min(range(len(runs)), key=lambda i: duration(runs[i]))
        if duration(runs[k]) >= min_duration:
            break
        left = runs[k - 1] if k > 0 else None
        right = runs[k + 1] if k + 1 < len(runs) else None
        into = left if right is None or (left is not None and duration(left) >= duration(right)) else right
        assert into is not None
        into[1] = min(into[1], runs[k][1])
        into[2] = max(into[2], runs[k][2])
        del runs[k]
        # Neighbours that now carry the same label become one run.
        merged: list[list[int]] = []
        for r in runs:
            if merged and merged[-1][0] == r[0]:
                merged[-1][2] = r[2]
            else:
                merged.append(r)
        runs = merged
    return runs


def segment_path(
    track: Trajectory, fps: float, *, rules: SegmentRules | None = None, smooth_seconds: float = 0.3
) -> list[PathSegment]:
    """Cut one track's ground path into labelled segments.

    Parameters
    ----------
    track : needs ``ground`` (n, 2) metres.
    fps : the video's true frame rate.
    """
    r = rules or SegmentRules()
    if track.ground is None:
        raise TrackingError(f"track {track.id} has no ground positions; give the tracker a homography")
    if len(track) < 2:
        return []
    kin = path_kinematics(track.frames, track.ground, fps, smooth_seconds=smooth_seconds)
    runs = _absorb_short(_runs(label_frames(kin, r)), kin.times, r.min_duration)
    step = np.linalg.norm(np.diff(kin.positions, axis=0), axis=1)
    heading = np.unwrap(kin.heading)
    out = []
    for lab, a, b in runs:
        last = min(b, len(track)) - 1
        dist = float(step[a:last].sum())
        dur = float(kin.times[last] - kin.times[a])
        turn = float(heading[last] - heading[a]) if LABELS[lab] != "stand" else 0.0
        out.append(
            PathSegment(
                track_id=track.id,
                label=LABELS[lab],
                start=a,
                stop=b,
                first_frame=int(track.frames[a]),
                last_frame=int(track.frames[last]),
                duration=dur,
                distance=dist,
                mean_speed=dist / dur if dur > 0 else 0.0,
                turn_angle=turn,
                curvature=turn / dist if dist > 1e-6 else 0.0,
            )
        )
    return out


def group_path_units(
    segments: Sequence[PathSegment], *, distance_threshold: float = 2.0
) -> list[PathSegment]:
    """Group alike segments across pedestrians, within each label, by Ward clustering.

    Features are mean speed (m/s), turn angle (rad) and log duration, each divided by a fixed
    natural scale (0.3 m/s, 0.5 rad, log 2) so that ``distance_threshold = 1`` means "about one
    such step apart". Group ids are unique across labels, numbered by label then size.

    Returns
    -------
    The segments in the given order, each with ``group`` set.
    """
    groups = np.full(len(segments), -1, dtype=np.int64)
    next_group = 0
    for label in LABELS:
        idx = [i for i, s in enumerate(segments) if s.label == label]
        if not idx:
            continue
        feats = np.array(
            [
                [
                    segments[i].mean_speed / 0.3,
                    segments[i].turn_angle / 0.5,
                    np.log(max(segments[i].duration, 1e-3)) / np.log(2.0),
                ]
                for i in idx
            ]
        )
        if len(idx) == 1:
            local = np.array([1])
        else:
            local = fcluster(
                linkage(feats, method="ward"), t=distance_threshold * np.sqrt(2), criterion="distance"
            )
        # Number groups by size, largest first, for stable, readable ids.
        ids, counts = np.unique(local, return_counts=True)
        order = ids[np.argsort(-counts, kind="stable")]
        remap = {int(g): next_group + k for k, g in enumerate(order)}
        next_group += len(order)
        for i, g in zip(idx, local, strict=True):
            groups[i] = remap[int(g)]
    from dataclasses import replace

    return [replace(s, group=int(g)) for s, g in zip(segments, groups, strict=True)]


def path_units(
    tracks: Sequence[Trajectory],
    fps: float,
    *,
    rules: SegmentRules | None = None,
    distance_threshold: float = 2.0,
) -> list[PathSegment]:
    """Segments of every track with ground positions, grouped across pedestrians."""
    segments = [s for t in tracks if t.ground is not None for s in segment_path(t, fps, rules=rules)]
    return group_path_units(segments, distance_threshold=distance_threshold)
