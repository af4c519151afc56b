"""The offline pass over a whole video's tracklets: link broken ones, fill short gaps, smooth, drop stubs.

A tracker that sees one frame at a time loses people behind a pole and starts them again on the
other side. With the whole video at hand, a tracklet that ends can be joined to one that starts
soon after where the first was heading, looking alike; the frames between are filled in.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import linear_sum_assignment

from motionmodel.errors import TrackingError
from motionmodel.io.trajectories import Trajectory
from motionmodel.tracking.appearance import appearance_distance
from motionmodel.tracking.boxes import Detections, feet_points
from motionmodel.tracking.extension import ExtensionConfig, FreeDetections, extend_track
from motionmodel.tracking.smoothing import smooth_boxes
from motionmodel.tracking.tracker import Tracklet, prior_step

_INFEASIBLE = 1e6
_LOOK_FRAMES = 10  # frames at a tracklet's end whose mean appearance stands for that end


@dataclass(frozen=True)
class OfflineConfig:
    """Tuning of :func:`refine_tracks`.

    Attributes
    ----------
    max_gap : longest gap (frames) bridged when linking and filled by interpolation.
    max_link_distance : largest gap between where a tracklet was heading and where the next one
        starts, in person heights (the mean of both predictions' misses).
    appearance_weight : weight of the appearance distance in the link cost.
    max_appearance : appearance distance above which two tracklets are never linked.
    min_length : tracks with fewer detected frames than this are dropped.
    min_mean_score : tracks whose mean detection score is below this are dropped. Weak detections
        alone never make a track: on the tuned rows (issue 12), of 19 chains of three or more
        consecutive weak detections (scores 0.1 to 0.5) that no track took, 17 lay on nobody and 2
        on a person already tracked. Made tracklets and linked, they raised TUD-Campus' IDF1 by
        0.045 but cost MOTA 0.002 on PETS09-S2L1 and 0.03 / 0.09 on TUD-Campus' two score scales.
    smooth_travel : smoothing of box centres (:func:`smooth_boxes`), as the distance people walk
        within one standard deviation of its weights, in heights: at ``step`` heights per frame,
        ``smooth_travel / step`` frames. Detector jitter is averaged over a stretch of walk, not a
        count of frames, so one value holds at any frame rate (0 = none).
    size_travel : the same for box width and height, which change more slowly than position.
    velocity_frames : frames at each end used to estimate the heading for linking.
    frozen_jitter : a track whose detected boxes (centre and size) never stray further than this
        fraction of its height from their medians, over at least ``frozen_frames`` detections, is
        dropped: a detector's false alarm on a fixed object (a sign, a bin) gives the same box
        frame after frame, while a person, even standing, moves by more (0 keeps every track).
    frozen_frames : detections needed before a track can be called frozen.
    extension : how a final track's start grows back over detections no track took (None: not);
        needs the free detections given to :func:`refine_tracks`.
    """

    max_gap: int = 20
    max_link_distance: float = 1.0
    appearance_weight: float = 2.0
    max_appearance: float = 0.25
    min_length: int = 5
    min_mean_score: float = 0.3
    smooth_travel: float = 0.2
    size_travel: float = 0.5
    velocity_frames: int = 8
    frozen_jitter: float = 0.02
    frozen_frames: int = 10
    extension: ExtensionConfig | None = field(default_factory=ExtensionConfig)

    def __post_init__(self) -> None:
        if not (self.smooth_travel >= 0 and self.size_travel >= 0):
            raise TrackingError(
                f"smooth_travel and size_travel must be >= 0, got {self.smooth_travel}, {self.size_travel}"
            )


@dataclass
class _Piece:
    frames: np.ndarray
    boxes: np.ndarray
    scores: np.ndarray
    feature_start: np.ndarray
    feature_end: np.ndarray


def _piece(tr: Tracklet) -> _Piece:
    k = _LOOK_FRAMES
    start = Tracklet(tr.id, features=tr.features[:k]).mean_feature()
    end = Tracklet(tr.id, features=tr.features[-k:]).mean_feature()
    return _Piece(np.asarray(tr.frames), np.asarray(tr.boxes), np.asarray(tr.scores), start, end)


def _end_state(p: _Piece, at_end: bool, n: int) -> tuple[np.ndarray, np.ndarray, float, int]:
    """Centre, velocity (px/frame), height and frame at one end of a piece, from its last/first n frames."""
    sel = slice(-n, None) if at_end else slice(0, n)
    f = p.frames[sel].astype(np.float64)
    c = p.boxes[sel, :2] + p.boxes[sel, 2:] / 2.0
    vel = np.polyfit(f, c, 1)[0] if len(f) >= 2 and np.ptp(f) > 0 else np.zeros(2)
    idx = -1 if at_end else 0
    centre = p.boxes[idx, :2] + p.boxes[idx, 2:] / 2.0
    return centre, vel, float(np.median(p.boxes[sel, 3])), int(p.frames[idx])


def _link_costs(pieces: list[_Piece], cfg: OfflineConfig) -> np.ndarray:
    """Cost of appending piece j after piece i (INFEASIBLE where not allowed)."""
    n = len(pieces)
    cost = np.full((n, n), _INFEASIBLE)
    ends = [_end_state(p, True, cfg.velocity_frames) for p in pieces]
    starts = [_end_state(p, False, cfg.velocity_frames) for p in pieces]
    feats_end = np.stack([p.feature_end for p in pieces])
    feats_start = np.stack([p.feature_start for p in pieces])
    app = appearance_distance(feats_end, feats_start)
    for i in range(n):
        c_end, v_end, h_end, f_end = ends[i]
        for j in range(n):
            if i == j:
                continue
            c_start, v_start, h_start, f_start = starts[j]
            gap = f_start - f_end
            if gap < 1 or gap > cfg.max_gap:
                continue
            if not 0.67 < h_start / max(h_end, 1.0) < 1.5:
                continue
            forward = np.linalg.norm(c_end + v_end * gap - c_start)
            backward = np.linalg.norm(c_start - v_start * gap - c_end)
            # A longer gap allows a larger miss: people change pace while hidden.
            scale = 0.5 * (h_end + h_start) * (1.0 + gap / cfg.max_gap)
            dist = 0.5 * (forward + backward) / scale
            if dist > cfg.max_link_distance:
                continue
            a = app[i, j] if np.any(feats_end[i] > 0) and np.any(feats_start[j] > 0) else 0.0
            if a > cfg.max_appearance:
                continue
            cost[i, j] = dist + cfg.appearance_weight * a + 0.1 * gap / cfg.max_gap
    return cost


def link_tracklets(tracklets: list[Tracklet], config: OfflineConfig | None = None) -> list[list[int]]:
    """Chains of tracklet indices, each one person, joined where a tracklet plausibly continues another.

    Solves one assignment of ends to starts (each tracklet gets at most one successor and one
    predecessor) over all pairs, so the best links win rather than the first found.
    """
    cfg = config or OfflineConfig()
    if not tracklets:
        return []
    pieces = [_piece(t) for t in tracklets]
    cost = _link_costs(pieces, cfg)
    r, c = linear_sum_assignment(cost)
    nxt = {int(i): int(j) for i, j in zip(r, c, strict=True) if cost[i, j] < _INFEASIBLE}
    has_prev = set(nxt.values())
    chains = []
    for i in range(len(tracklets)):
        if i in has_prev:
            continue
        chain = [i]
        while chain[-1] in nxt:
            chain.append(nxt[chain[-1]])
        chains.append(chain)
    return chains


def _interpolate(
    frames: np.ndarray, boxes: np.ndarray, scores: np.ndarray, max_gap: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Fill gaps up to ``max_gap`` frames by linear interpolation; longer gaps stay gaps."""
    gaps = np.diff(frames)
    pieces_f = [frames[:1]]
    pieces_b = [boxes[:1]]
    pieces_s = [scores[:1]]
    pieces_i = [np.zeros(1, dtype=bool)]
    for k, g in enumerate(gaps):
        if 1 < g <= max_gap + 1:
            fill = np.arange(frames[k] + 1, frames[k + 1])
            t = (fill - frames[k]) / g
            pieces_f.append(fill)
            pieces_b.append(boxes[k] + t[:, None] * (boxes[k + 1] - boxes[k]))
            pieces_s.append(np.full(len(fill), np.nan))
            pieces_i.append(np.ones(len(fill), dtype=bool))
        pieces_f.append(frames[k + 1 : k + 2])
        pieces_b.append(boxes[k + 1 : k + 2])
        pieces_s.append(scores[k + 1 : k + 2])
        pieces_i.append(np.zeros(1, dtype=bool))
    return (
        np.concatenate(pieces_f),
        np.concatenate(pieces_b),
        np.concatenate(pieces_s),
        np.concatenate(pieces_i),
    )


def _frozen(boxes: np.ndarray, cfg: OfflineConfig) -> bool:
    """Whether (n, 4) detected boxes stay put to within ``cfg.frozen_jitter`` of their height."""
    if cfg.frozen_jitter <= 0 or len(boxes) < cfg.frozen_frames:
        return False
    h = float(np.median(boxes[:, 3]))
    centres = boxes[:, :2] + boxes[:, 2:] / 2.0
    parts = np.concatenate([centres, boxes[:, 2:]], axis=1)
    return bool(np.abs(parts - np.median(parts, axis=0)).max() <= cfg.frozen_jitter * h)


def refine_tracks(
    tracklets: list[Tracklet],
    config: OfflineConfig | None = None,
    *,
    n_frames: int | None = None,
    free: dict[int, tuple[Detections, np.ndarray]] | None = None,
    step: float | None = None,
    fps: float | None = None,
) -> list[Trajectory]:
    """Link, fill, smooth and filter tracklets into final tracks with ids 1..K by first appearance.

    Parameters
    ----------
    tracklets : the online tracker's confirmed tracklets.
    config : the offline pass's tuning.
    n_frames : frames the tracker saw, if known. ``min_length`` is capped at it: in a clip
        shorter than ``min_length`` a person seen in every frame is not a stub.
    free : per frame index, the detections none of ``tracklets`` took and their appearance
        (:meth:`OnlineTracker.free_detections`); with ``config.extension``, the kept tracks'
        starts grow back over them (:func:`extend_track`), longest tracks first.
    step : how far people move per frame, in heights (the online tracker's measured ``step``);
        sets the smoothing's width in frames.
    fps : the frames' rate, if known. The smoothing's step is at least the reference people's
        at that rate (:func:`prior_step`): where everyone stands, the measured step nears zero,
        and the smoothing spans no more time than at walking pace (0.57 s at the defaults).

    Returns
    -------
    list of Trajectory with ``boxes`` (n, 4) and ``image`` = feet points (n, 2), pixels,
    ``scores`` (NaN on filled frames) and ``interpolated``.
    """
    cfg = config or OfflineConfig()
    if step is not None and not (np.isfinite(step) and step >= 0):
        raise TrackingError(f"step must be a number of heights per frame >= 0, got {step}")
    smooth_step = max(step or 0.0, prior_step(fps))
    min_length = cfg.min_length if n_frames is None else min(cfg.min_length, max(n_frames, 1))
    chains = link_tracklets(tracklets, cfg)
    kept: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
    looks: list[np.ndarray] = []  # each kept track's appearance over its first frames
    for chain in chains:
        frames = np.concatenate([np.asarray(tracklets[i].frames) for i in chain])
        boxes = np.concatenate([np.asarray(tracklets[i].boxes).reshape(-1, 4) for i in chain])
        scores = np.concatenate([np.asarray(tracklets[i].scores) for i in chain])
        order = np.argsort(frames, kind="stable")
        frames, boxes, scores = frames[order], boxes[order], scores[order]
        keep = np.concatenate([[True], np.diff(frames) > 0])
        frames, boxes, scores = frames[keep], boxes[keep], scores[keep]
        # A track cut by the clip's first or last frame may go on outside it: short there is no
        # stub, but one box is no evidence of a person.
        cut = n_frames is not None and len(frames) >= 2 and (frames[0] == 0 or frames[-1] == n_frames - 1)
        if (len(frames) < min_length and not cut) or float(np.mean(scores)) < cfg.min_mean_score:
            continue
        if _frozen(boxes, cfg):
            continue
        kept.append((frames, boxes, scores))
        first = tracklets[chain[0]]
        looks.append(Tracklet(first.id, features=first.features[:_LOOK_FRAMES]).mean_feature())
    if free is not None and cfg.extension is not None:
        pool = FreeDetections(free)
        if kept:
            pool.exclude_overlaps(
                np.concatenate([k[0] for k in kept]),
                np.concatenate([k[1] for k in kept]),
                cfg.extension.max_overlap_kept,
            )
        for k in sorted(range(len(kept)), key=lambda k: -len(kept[k][0])):
            kept[k] = extend_track(*kept[k], pool, cfg.extension, looks[k])
    merged = []
    for frames, boxes, scores in kept:
        frames, boxes, scores, interp = _interpolate(frames, boxes, scores, cfg.max_gap)
        boxes = smooth_boxes(frames, boxes, cfg.smooth_travel / smooth_step, cfg.size_travel / smooth_step)
        merged.append((frames, boxes, scores, interp))
    merged.sort(key=lambda m: int(m[0][0]))
    return [
        Trajectory(k + 1, f, image=feet_points(b), boxes=b, scores=s, interpolated=i)
        for k, (f, b, s, i) in enumerate(merged)
    ]
