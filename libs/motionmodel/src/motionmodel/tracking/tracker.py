"""Online multi-object tracking: Kalman prediction, Hungarian assignment in two passes, birth and death.

Pass one matches the confident detections to every live track on overlap and appearance; pass
two gives the remaining tracks a chance at the low-confidence detections (fragments,
half-occluded people) on overlap alone, so a person walking behind a pole keeps their track
without fragments ever starting tracks of their own (the idea of ByteTrack).
"""

from __future__ import annotations

import math
import statistics
from collections import deque
from collections.abc import Iterable
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.optimize import linear_sum_assignment

from motionmodel.errors import TrackingError
from motionmodel.tracking.appearance import N_FEATURES, appearance_distance
from motionmodel.tracking.boxes import Detections, boxes_from_cxcywh, cxcywh_from_boxes, iou_matrix
from motionmodel.tracking.kalman import BoxKalman

_INFEASIBLE = 1e6
_SPEED_WINDOW = 300  # frames of per-frame speed medians the measured speed is taken over
_SPEED_MIN_SAMPLES = 10  # frames with confirmed tracks before the measurement replaces the prior
_SPEED_SPAN = 5  # frames over which a track's speed is measured
_SPEED_EVERY = 5  # samples between two updates of the measured speed

REFERENCE_FPS = 7.0
"""The frame rate the frame-counted parameters were chosen at (PETS09-S2L1's 7 frames/s)."""

REFERENCE_STEP = 0.050
"""How far people move between frames where the parameters were chosen, in heights per frame: on
PETS09-S2L1 at 7 frames/s (combined detector), as :class:`OnlineTracker` measures it from its
confirmed tracks (0.096 on every second frame, 0.129 on every third; the ground truth's own
median per-frame displacement is 0.058). TUD-Campus at 25 frames/s measures 0.032."""


def prior_step(fps: float | None) -> float:
    """Expected per-frame displacement (heights) before any person has been measured: the reference
    people's speed at ``fps`` (``REFERENCE_STEP`` when the rate is unknown)."""
    if fps is None:
        return REFERENCE_STEP
    if not np.isfinite(fps) or fps <= 0:
        raise TrackingError(f"fps must be a positive number, got {fps}")
    return REFERENCE_STEP * REFERENCE_FPS / fps


@dataclass(frozen=True)
class TrackerConfig:
    """Tuning of :class:`OnlineTracker`.

    Attributes
    ----------
    high_score : detections at or above this take part in pass one and may start tracks.
    low_score : detections below this are ignored; between the two they only extend tracks.
    min_iou : least overlap of a prediction and a detection for a match in pass one.
    min_iou_low : least overlap in pass two.
    appearance_weight : weight of the appearance distance (0..1) in the pass-one cost.
    max_appearance : appearance distance above which a pass-one match is refused.
    n_init : consecutive matched frames before a track is confirmed.
    max_age : frames a confirmed track survives without a match.
    appearance_momentum : how much of a track's stored appearance each new match keeps.
    vel_noise, initial_velocity : the Kalman filter's velocity noise per frame and a new track's
        velocity spread, fractions of the person's height per frame (see :class:`BoxKalman`).
    """

    high_score: float = 0.5
    low_score: float = 0.1
    min_iou: float = 0.2
    min_iou_low: float = 0.3
    # Same-person distances between frames stay under about 0.23 (99th percentile, PETS09 and
    # TUD-Campus ground truth) while different people are 0.3 apart at the median: appearance
    # gates at 0.25 and outweighs small differences of overlap.
    appearance_weight: float = 2.0
    max_appearance: float = 0.25
    n_init: int = 3
    max_age: int = 15
    appearance_momentum: float = 0.9
    vel_noise: float = 1.0 / 160.0
    initial_velocity: float = 1.0 / 16.0

    def __post_init__(self) -> None:
        if not 0 <= self.low_score <= self.high_score:
            raise TrackingError(f"need 0 <= low_score <= high_score, got {self.low_score}, {self.high_score}")
        if self.n_init < 1 or self.max_age < 0:
            raise TrackingError(f"n_init must be >= 1 and max_age >= 0, got {self.n_init}, {self.max_age}")

    def scaled(self, s: float) -> TrackerConfig:
        """This tuning for people who move ``s`` times as far per frame as where it was chosen.

        ``s`` below 1 changes nothing (TUD-Campus, at 25 frames/s, was tuned with the same values
        as PETS09-S2L1 at 7). Above 1, as at a lower frame rate: a new track's velocity spread grows
        by s, velocity changes s^2 times as much per frame under the same acceleration (velocity
        noise by s^2), and the same time lost is 1/s of the frames (``max_age``). Confirmation
        counts detections, so ``n_init`` stays.
        """
        if s <= 1.0:
            return self
        return replace(
            self,
            max_age=max(1, round(self.max_age / s)),
            vel_noise=self.vel_noise * s * s,
            initial_velocity=self.initial_velocity * s,
        )


@dataclass
class Tracklet:
    """What one track saw: per matched frame its detection box, score and appearance."""

    id: int
    frames: list[int] = field(default_factory=list)
    boxes: list[np.ndarray] = field(default_factory=list)
    scores: list[float] = field(default_factory=list)
    features: list[np.ndarray] = field(default_factory=list)
    confirmed: bool = False

    def __len__(self) -> int:
        return len(self.frames)

    def mean_feature(self, last: int | None = None) -> np.ndarray:
        """Average appearance (renormalised per half) over all or the last ``last`` frames."""
        feats = np.asarray(self.features[-last:] if last else self.features, dtype=np.float32)
        if feats.size == 0:
            return np.zeros(N_FEATURES, dtype=np.float32)
        mean = feats.mean(axis=0)
        half = N_FEATURES // 2
        for k in (0, half):
            norm = float(np.linalg.norm(mean[k : k + half]))
            if norm > 0:
                mean[k : k + half] /= norm
        return mean


class OnlineTracker:
    """Kalman + Hungarian tracker, fed one frame's detections at a time.

    ``update(frame_index, detections, features)`` returns the ids of the confirmed tracks
    matched in that frame; ``tracklets()`` returns everything every confirmed track saw.

    The motion model and the track age adapt to how far people move between frames
    (:meth:`TrackerConfig.scaled`): first from ``fps`` (the reference people's speed at that
    rate), then, once confirmed tracks have been followed for a while, from their measured speed
    (``step``: the running median of their per-frame displacement in heights).
    """

    def __init__(self, config: TrackerConfig | None = None, *, fps: float | None = None) -> None:
        self.base_config = config or TrackerConfig()
        self.kf = BoxKalman()
        self._speeds: deque[float] = deque(maxlen=_SPEED_WINDOW)
        self.step = prior_step(fps)
        self._adapt(self.step)
        self._mean = np.zeros((0, 8))
        self._cov = np.zeros((0, 8, 8))
        self._feat = np.zeros((0, N_FEATURES), dtype=np.float32)
        self._hits = np.zeros(0, dtype=np.int64)
        self._misses = np.zeros(0, dtype=np.int64)
        self._tracks: list[Tracklet] = []
        self._finished: list[Tracklet] = []
        self._next_id = 1
        # Per frame, every kept detection and the id of the track that took it (0: none), so the
        # offline pass can hand a final track the boxes nobody kept used (see :meth:`free_detections`).
        # Appearance is kept in half precision: it is compared at a 0.25 gate, and long videos pile up.
        self._seen: list[tuple[int, np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = []

    def _adapt(self, step: float) -> None:
        self.config = self.base_config.scaled(step / REFERENCE_STEP)
        self.kf.vel_noise = self.config.vel_noise
        self.kf.initial_velocity = self.config.initial_velocity

    def _measure_speed(self, frame_index: int, matched: np.ndarray) -> None:
        """Add this frame's median speed (heights per frame) of the confirmed tracks matched in it; re-adapt.

        Each speed is the displacement of the track's detection boxes over its last few matched
        frames (up to ``_SPEED_SPAN`` back), divided by the frames between: the detector's jitter
        shrinks with the span, and the filter's own velocity is not used because it lags behind.
        """
        steps = []
        for t in matched:
            tr = self._tracks[t]
            n = len(tr.frames)
            if not tr.confirmed or n < 2:
                continue
            j = max(0, n - 1 - _SPEED_SPAN)
            while frame_index - tr.frames[j] > _SPEED_SPAN:
                j += 1
            span = frame_index - tr.frames[j]
            if span < 1:
                continue
            # Plain floats: numpy scalar arithmetic costs microseconds a call, per track per frame.
            a0, a1, a2, a3 = tr.boxes[j].tolist()
            b0, b1, b2, b3 = tr.boxes[-1].tolist()
            d = math.hypot(b0 + b2 / 2 - a0 - a2 / 2, b1 + b3 / 2 - a1 - a3 / 2)
            steps.append(d / span / max(0.5 * (a3 + b3), 1.0))
        if not steps:
            return
        self._speeds.append(statistics.median(steps))
        n_samples = len(self._speeds)
        # The median over the window moves slowly: re-take it every few samples, not every frame.
        if (
            n_samples >= _SPEED_MIN_SAMPLES and n_samples % _SPEED_EVERY == 0
        ) or n_samples == _SPEED_MIN_SAMPLES:
            self.step = statistics.median(self._speeds)
            self._adapt(self.step)

    @property
    def n_live(self) -> int:
        return len(self._tracks)

    def predicted_boxes(self) -> np.ndarray:
        """(T, 4) boxes of the live tracks after the last prediction."""
        return boxes_from_cxcywh(self._mean[:, :4])

    def update(
        self, frame_index: int, detections: Detections, features: np.ndarray | None = None
    ) -> list[int]:
        """Advance one frame with its detections (boxes, scores) and their (N, 64) appearance features."""
        cfg = self.config
        n_det = len(detections)
        feats = (
            np.zeros((n_det, N_FEATURES), dtype=np.float32)
            if features is None
            else np.asarray(features, dtype=np.float32)
        )
        if feats.shape != (n_det, N_FEATURES):
            raise TrackingError(f"features must be ({n_det}, {N_FEATURES}), got {feats.shape}")
        keep = detections.scores >= cfg.low_score
        boxes, scores, feats = detections.boxes[keep], detections.scores[keep], feats[keep]
        if len(self._tracks):
            self._mean, self._cov = self.kf.predict(self._mean, self._cov)
        pred = self.predicted_boxes()
        high = np.flatnonzero(scores >= cfg.high_score)
        low = np.flatnonzero(scores < cfg.high_score)
        all_tracks = np.arange(len(self._tracks))

        iou = iou_matrix(pred, boxes)
        # Pass one: confident detections, overlap and appearance; tracks with a has-feature history.
        cost = 1.0 - iou[np.ix_(all_tracks, high)]
        if cfg.appearance_weight > 0 and len(all_tracks) and len(high):
            app = appearance_distance(self._feat[all_tracks], feats[high])
            has_feat = (
                np.any(self._feat[all_tracks] > 0, axis=1)[:, None] & np.any(feats[high] > 0, axis=1)[None, :]
            )
            app = np.where(has_feat, app, 0.0)
            cost = cost + cfg.appearance_weight * app
            cost[app > cfg.max_appearance] = _INFEASIBLE
        cost[iou[np.ix_(all_tracks, high)] < cfg.min_iou] = _INFEASIBLE
        matches1, t_left, d_left = _assign(cost, all_tracks, high)

        # Pass two: every track still unmatched, low-confidence detections, overlap only. A
        # tentative track is live only while matched in every frame since its confident birth, so
        # a person detected weakly after one confident frame is confirmed on weak boxes that
        # follow it (TUD-Campus' people in groups score under the median for frames on end)
        # instead of dying and leaving those boxes to nobody.
        cost2 = 1.0 - iou[np.ix_(t_left, low)]
        cost2[iou[np.ix_(t_left, low)] < cfg.min_iou_low] = _INFEASIBLE
        matches2, _, _ = _assign(cost2, t_left, low)

        matches = matches1 + matches2
        matched_tracks = np.array([t for t, _ in matches], dtype=np.int64)
        matched_dets = np.array([d for _, d in matches], dtype=np.int64)
        if matches:
            z = cxcywh_from_boxes(boxes[matched_dets])
            m, c = self.kf.update(self._mean[matched_tracks], self._cov[matched_tracks], z)
            self._mean[matched_tracks] = m
            self._cov[matched_tracks] = c
            self._hits[matched_tracks] += 1
            self._misses[matched_tracks] = 0
            for t, d in matches:
                self._record(t, frame_index, boxes[d], scores[d], feats[d])
            self._measure_speed(frame_index, matched_tracks)

        owner = np.zeros(len(boxes), dtype=np.int64)
        for t, d in matches:
            owner[d] = self._tracks[t].id
        unmatched = np.setdiff1d(all_tracks, matched_tracks)
        self._misses[unmatched] += 1
        self._hits[unmatched] = 0
        self._prune()

        # Birth: confident detections no track took, unless they sit on a live track (a duplicate).
        births = [int(d) for d in d_left]
        if births and len(self._tracks):
            overlap = iou_matrix(self.predicted_boxes(), boxes[births]).max(axis=0)
            births = [d for d, o in zip(births, overlap, strict=True) if o < 0.5]
        if births:
            owner[births] = np.arange(self._next_id, self._next_id + len(births))
            self._spawn(frame_index, boxes[births], scores[births], feats[births])
        self._seen.append((frame_index, boxes, scores, feats.astype(np.float16), owner))
        return [tr.id for tr in self._tracks if tr.confirmed and tr.frames and tr.frames[-1] == frame_index]

    def _record(self, t: int, frame_index: int, box: np.ndarray, score: float, feat: np.ndarray) -> None:
        tr = self._tracks[t]
        tr.frames.append(frame_index)
        tr.boxes.append(box.copy())
        tr.scores.append(float(score))
        tr.features.append(feat.copy())
        if np.any(feat > 0):
            if np.any(self._feat[t] > 0):
                mom = self.config.appearance_momentum
                self._feat[t] = mom * self._feat[t] + (1 - mom) * feat
            else:
                self._feat[t] = feat
        if not tr.confirmed and self._hits[t] >= self.config.n_init:
            tr.confirmed = True

    def _spawn(self, frame_index: int, boxes: np.ndarray, scores: np.ndarray, feats: np.ndarray) -> None:
        mean, cov = self.kf.initiate(cxcywh_from_boxes(boxes))
        start = len(self._tracks)
        self._mean = np.concatenate([self._mean, mean])
        self._cov = np.concatenate([self._cov, cov])
        self._feat = np.concatenate([self._feat, np.zeros((len(boxes), N_FEATURES), dtype=np.float32)])
        self._hits = np.concatenate([self._hits, np.ones(len(boxes), dtype=np.int64)])
        self._misses = np.concatenate([self._misses, np.zeros(len(boxes), dtype=np.int64)])
        for k in range(len(boxes)):
            self._tracks.append(Tracklet(self._next_id))
            self._next_id += 1
            self._record(start + k, frame_index, boxes[k], scores[k], feats[k])

    def _prune(self) -> None:
        cfg = self.config
        dead = np.array(
            [
                (not tr.confirmed and self._misses[t] > 0) or self._misses[t] > cfg.max_age
                for t, tr in enumerate(self._tracks)
            ],
            dtype=bool,
        )
        if not dead.any():
            return
        for t in np.flatnonzero(dead):
            if self._tracks[t].confirmed:
                self._finished.append(self._tracks[t])
        alive = ~dead
        self._mean, self._cov, self._feat = self._mean[alive], self._cov[alive], self._feat[alive]
        self._hits, self._misses = self._hits[alive], self._misses[alive]
        self._tracks = [tr for tr, a in zip(self._tracks, alive, strict=True) if a]

    def tracklets(self, *, at_end: bool = False) -> list[Tracklet]:
        """Every confirmed track so far (finished and live), by id.

        ``at_end``: the video is over, so also the tentative tracks still live (matched in every
        frame since they started): they lack confirmation only because no frame came after.
        """
        out = self._finished + [tr for tr in self._tracks if tr.confirmed or at_end]
        return sorted(out, key=lambda tr: tr.id)

    def free_detections(self, kept: Iterable[Tracklet]) -> dict[int, tuple[Detections, np.ndarray]]:
        """Per frame index, the detections (at or above ``low_score``) that none of ``kept`` took,
        with their (N, 64) appearance features (zeros where none were given).

        Those of tentative tracks that died are free again, and so are the low-confidence ones no
        track was there to take: a person is often detected weakly for a few frames before the
        detections are confident enough to start a track, which the offline pass can look back for.
        """
        ids = np.array(sorted({tr.id for tr in kept}), dtype=np.int64)
        out = {}
        for frame_index, boxes, scores, feats, owner in self._seen:
            free = ~np.isin(owner, ids)
            if free.any():
                out[frame_index] = (Detections(boxes[free], scores[free]), feats[free].astype(np.float32))
        return out


def _assign(
    cost: np.ndarray, rows: np.ndarray, cols: np.ndarray
) -> tuple[list[tuple[int, int]], np.ndarray, np.ndarray]:
    """Hungarian assignment; returns matches as (row id, col id) and the unmatched row and col ids."""
    if cost.size == 0:
        return [], rows, cols
    r, c = linear_sum_assignment(cost)
    ok = cost[r, c] < _INFEASIBLE
    matches = [(int(rows[i]), int(cols[j])) for i, j in zip(r[ok], c[ok], strict=True)]
    used_r = {m[0] for m in matches}
    used_c = {m[1] for m in matches}
    return (
        matches,
        np.array([x for x in rows if int(x) not in used_r], dtype=np.int64),
        np.array([x for x in cols if int(x) not in used_c], dtype=np.int64),
    )
