"""Offline: a final track's start carried back in time over the detections no kept track took.

Online, a track starts only from confident detections, and the weak detections a person gets
before that (entering, half hidden, small) are lost: no track was there yet to take them in
pass two. With the whole video at hand, each final track looks back from its first frame along
its own velocity and takes the free detection its constant-velocity prediction overlaps best,
frame by frame, until it finds none for more than ``max_miss`` frames: the online tracker's pass
two, run backwards in time. (Forwards, pass two already had its chance at a track's end.)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from motionmodel.tracking.appearance import N_FEATURES, appearance_distance
from motionmodel.tracking.boxes import Detections, iou_matrix


@dataclass(frozen=True)
class ExtensionConfig:
    """Tuning of :func:`extend_track`.

    Attributes
    ----------
    min_iou : least overlap of the prediction and a free detection for it to be taken.
    max_miss : frames in a row with no such detection before the start stops growing.
    velocity_frames : first frames of the track whose box centres give its velocity (a line fit).
    max_overlap_kept : a free detection overlapping a kept track's box in its frame by more than
        this is that person's duplicate or fragment, not someone else's weak detection: never taken.
    max_appearance : appearance distance from the track's first frames above which a free
        detection is not taken (the tracker's and the linking's gate).
    """

    # Chosen on the tuned rows (PETS09-S2L1, TUD-Campus, S2L1 every 2nd frame): 0.5, the overlap
    # at which a box counts as the same person (births, scoring); 0.3 takes clutter on S2L1.
    # One frame's miss is bridged: TUD-Campus' weak detections flicker.
    min_iou: float = 0.5
    max_miss: int = 1
    velocity_frames: int = 8
    max_overlap_kept: float = 0.5
    max_appearance: float = 0.25


class FreeDetections:
    """Detections per frame index that no track has taken yet; :func:`extend_track` takes them."""

    def __init__(self, by_frame: dict[int, tuple[Detections, np.ndarray]]) -> None:
        self._dets = {f: d for f, (d, _) in by_frame.items()}
        self._feats = {f: x for f, (_, x) in by_frame.items()}
        self._taken = {f: np.zeros(len(d), dtype=bool) for f, d in self._dets.items()}

    def exclude_overlaps(self, frames: np.ndarray, boxes: np.ndarray, max_iou: float) -> None:
        """Mark taken every detection overlapping one of ``boxes`` (in its frame) by more than ``max_iou``."""
        for f in np.unique(frames):
            dets = self._dets.get(int(f))
            if dets is None:
                continue
            iou = iou_matrix(boxes[frames == f], dets.boxes)
            self._taken[int(f)] |= iou.max(axis=0) > max_iou

    def best(
        self, frame: int, box: np.ndarray, min_iou: float, feature: np.ndarray, max_appearance: float
    ) -> int | None:
        """Index of the untaken detection of ``frame`` that overlaps ``box`` most, if by ``min_iou``,
        among those that look like ``feature`` (appearance distance at most ``max_appearance``;
        a detection or a track without appearance passes)."""
        dets = self._dets.get(frame)
        if dets is None:
            return None
        iou = iou_matrix(box[None, :], dets.boxes)[0]
        iou[self._taken[frame]] = 0.0
        feats = self._feats[frame]
        if np.any(feature > 0):
            app = appearance_distance(feature, feats)[0]
            iou[(app > max_appearance) & np.any(feats > 0, axis=1)] = 0.0
        j = int(np.argmax(iou))
        return j if iou[j] >= min_iou else None

    def take(self, frame: int, j: int) -> tuple[np.ndarray, float]:
        self._taken[frame][j] = True
        d = self._dets[frame]
        return d.boxes[j], float(d.scores[j])


def _start_velocity(frames: np.ndarray, boxes: np.ndarray, n: int) -> np.ndarray:
    """Centre velocity (px/frame) over the first ``n`` frames; zero from a single frame."""
    f = frames[:n].astype(np.float64)
    if len(f) < 2 or np.ptp(f) == 0:
        return np.zeros(2)
    centres = boxes[:n, :2] + boxes[:n, 2:] / 2.0
    return np.asarray(np.polyfit(f, centres, 1)[0])


def extend_track(
    frames: np.ndarray,
    boxes: np.ndarray,
    scores: np.ndarray,
    free: FreeDetections,
    config: ExtensionConfig | None = None,
    feature: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One track's frames, boxes and scores with its start grown back over ``free`` detections.

    Parameters
    ----------
    frames : array, shape (n,), increasing 0-based frame indices of the track's detections.
    boxes : array, shape (n, 4), (left, top, width, height) pixels.
    scores : array, shape (n,).
    free : detections nobody took; those this track takes are marked taken.
    feature : array, shape (64,), the track's appearance over its first frames, if known.

    Returns
    -------
    frames, boxes, scores with the taken detections put in front (gaps of up to ``max_miss``
    frames between them are left for interpolation).
    """
    cfg = config or ExtensionConfig()
    look = np.zeros(N_FEATURES, dtype=np.float32) if feature is None else feature
    velocity = _start_velocity(frames, boxes, cfg.velocity_frames)
    anchor_frame = int(frames[0])
    anchor = boxes[0].copy()
    added_f: list[int] = []
    added_b: list[np.ndarray] = []
    added_s: list[float] = []
    f = anchor_frame - 1
    miss = 0
    while f >= 0 and miss <= cfg.max_miss:
        pred = anchor.copy()
        pred[:2] += velocity * (f - anchor_frame)
        j = free.best(f, pred, cfg.min_iou, look, cfg.max_appearance)
        if j is None:
            miss += 1
        else:
            box, score = free.take(f, j)
            added_f.append(f)
            added_b.append(box)
            added_s.append(score)
            anchor_frame, anchor, miss = f, box.copy(), 0
        f -= 1
    if not added_f:
        return frames, boxes, scores
    # Taken backwards in time: reversed, they come before the track's own frames.
    return (
        np.concatenate([np.asarray(added_f[::-1], dtype=frames.dtype), frames]),
        np.concatenate([np.asarray(added_b[::-1]).reshape(-1, 4), boxes]),
        np.concatenate([np.asarray(added_s[::-1]), scores]),
    )
