"""Video in, one clean path per pedestrian out: decode, detect, track, refine offline, map to ground."""

from __future__ import annotations

import logging
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from motionmodel.errors import TrackingError, VideoError
from motionmodel.io.trajectories import Trajectory
from motionmodel.tracking.appearance import appearance_features
from motionmodel.tracking.boxes import Detections
from motionmodel.tracking.detectors.base import Detector
from motionmodel.tracking.detectors.factory import make_detector
from motionmodel.tracking.ground import GroundMapper
from motionmodel.tracking.offline import OfflineConfig, refine_tracks
from motionmodel.tracking.tracker import OnlineTracker, TrackerConfig, Tracklet
from motionmodel.tracking.video import DEFAULT_MAX_PIXELS, VideoInfo, VideoReader

log = logging.getLogger(__name__)

ProgressCallback = Callable[[int, int], None]
"""Called as ``progress(frames_done, frames_expected)``; ``frames_expected`` is 0 when unknown."""


@dataclass
class TrackingResult:
    """The outcome of :func:`track_video`.

    Attributes
    ----------
    tracks : one Trajectory per pedestrian: 0-based video frames, boxes, feet (``image``), and
        ``ground`` metres when a ground mapper was given.
    info : the video's properties (``info.fps`` is the rate used, after any override).
    frames_processed : frames that went through detection.
    stride : the frame stride used.
    timings : seconds spent per stage: ``decode``, ``detect``, ``appearance``, ``track``,
        ``offline``, ``ground``.
    detector : the detector's name.
    """

    tracks: list[Trajectory]
    info: VideoInfo
    frames_processed: int
    stride: int
    detector: str
    timings: dict[str, float] = field(default_factory=dict)

    @property
    def seconds(self) -> float:
        return float(sum(self.timings.values()))

    def frames_per_second(self) -> float:
        """Processed frames per second of wall time over all stages."""
        return self.frames_processed / self.seconds if self.seconds > 0 else float("inf")


def _prime_detector(det: Detector, path: str | Path, fps: float | None, max_pixels: int, n: int) -> float:
    """Give the detector ``n`` frames spread over the first few hundred; returns seconds spent."""
    if n <= 0:
        return 0.0
    t0 = time.perf_counter()
    reader = VideoReader(path, fps=fps, max_pixels=max_pixels, strict=False)
    span = reader.info.n_frames_in_file or 300
    span = min(span, 400)
    reader = VideoReader(
        path, fps=fps, stride=max(1, span // n), stop=span, max_pixels=max_pixels, strict=False
    )
    frames = [f for _, f in reader]
    det.prime(frames)
    return time.perf_counter() - t0


def track_detections(
    steps: Iterable[tuple[int, Detections, np.ndarray | None]],
    *,
    tracker_config: TrackerConfig | None = None,
    offline_config: OfflineConfig | None = None,
    offline: bool = True,
    fps: float | None = None,
    timings: dict[str, float] | None = None,
) -> list[Trajectory]:
    """Track given per-frame detections (e.g. a MOTChallenge ``det.txt``): the tracker alone.

    Parameters
    ----------
    steps : ``(frame_index, detections, features or None)`` per frame, frames consecutive and increasing.
    offline : run the offline pass (linking, gap filling, smoothing); otherwise return the raw tracklets.
    fps : frames per second of the steps, if known: the tracker and offline pass adapt to it.
    timings : if given, ``track`` and ``offline`` seconds are added to it.
    """
    tracker = OnlineTracker(tracker_config, fps=fps)
    t0 = time.perf_counter()
    n_steps = 0
    for frame_index, dets, feats in steps:
        tracker.update(frame_index, dets, feats)
        n_steps += 1
    t1 = time.perf_counter()
    tracks = (
        refined_tracks(tracker, offline_config, n_frames=n_steps, fps=fps)
        if offline
        else tracks_from_tracklets(tracker.tracklets())
    )
    t2 = time.perf_counter()
    if timings is not None:
        timings["track"] = timings.get("track", 0.0) + (t1 - t0)
        timings["offline"] = timings.get("offline", 0.0) + (t2 - t1)
    return tracks


def refined_tracks(
    tracker: OnlineTracker, config: OfflineConfig | None, *, n_frames: int, fps: float | None
) -> list[Trajectory]:
    """The offline pass (:func:`refine_tracks`) over everything ``tracker`` saw in ``n_frames`` frames."""
    tracklets = tracker.tracklets(at_end=True)
    return refine_tracks(
        tracklets,
        config,
        n_frames=n_frames,
        free=tracker.free_detections(tracklets),
        step=tracker.step,
        fps=fps,
    )


def tracks_from_tracklets(tracklets: list[Tracklet]) -> list[Trajectory]:
    """The online tracker's raw output as trajectories (no linking, filling or smoothing)."""
    from motionmodel.tracking.boxes import feet_points

    out = []
    for tr in tracklets:
        boxes = np.asarray(tr.boxes).reshape(-1, 4)
        out.append(
            Trajectory(
                tr.id,
                np.asarray(tr.frames),
                image=feet_points(boxes),
                boxes=boxes,
                scores=np.asarray(tr.scores),
            )
        )
    return out


def track_video(
    path: str | Path,
    *,
    detector: str | Detector = "bgsub",
    fps: float | None = None,
    stride: int = 1,
    start: int = 0,
    stop: int | None = None,
    ground: GroundMapper | None = None,
    tracker_config: TrackerConfig | None = None,
    offline_config: OfflineConfig | None = None,
    prime_frames: int = 20,
    max_pixels: int = DEFAULT_MAX_PIXELS,
    progress: ProgressCallback | None = None,
    progress_every: int = 25,
) -> TrackingResult:
    """Track every pedestrian in a fixed-camera video.

    Parameters
    ----------
    path : the video file.
    detector : a :class:`Detector`, or a name for :func:`make_detector` (``bgsub``, ``knn``, ``hog``,
        ``combined``, ``onnx:MODEL.onnx``).
    fps : frame rate to use instead of the container's.
    stride, start, stop : which frames to process (``[start, stop)`` every ``stride``-th).
    ground : maps feet points (pixels) to the ground plane (metres); sets each track's ``ground``.
    prime_frames : sample frames given to the detector first (the background plate); 0 for none.
    progress : called every ``progress_every`` processed frames and at the end.

    Raises
    ------
    VideoError : the video cannot be read (see :class:`VideoReader`).
    TrackingError : the options do not fit together.
    """
    det = make_detector(detector) if isinstance(detector, str) else detector
    reader = VideoReader(path, fps=fps, stride=stride, start=start, stop=stop, max_pixels=max_pixels)
    expected = reader.n_frames_expected
    timings = {"decode": 0.0, "detect": 0.0, "appearance": 0.0, "track": 0.0, "offline": 0.0, "ground": 0.0}
    timings["detect"] += _prime_detector(det, path, fps, max_pixels, prime_frames)
    # The tracker counts processed frames: its rate is the video's over the stride.
    rate = reader.info.fps / stride if reader.info.fps and reader.info.fps > 0 else None
    tracker = OnlineTracker(tracker_config, fps=rate)
    step = 0
    t_mark = time.perf_counter()
    for _index, frame in reader:
        t0 = time.perf_counter()
        timings["decode"] += t0 - t_mark
        dets = det.detect(frame)
        t1 = time.perf_counter()
        feats = appearance_features(frame, dets.boxes)
        t2 = time.perf_counter()
        # The tracker counts processed frames, so its motion model and ages are per step of the stride.
        tracker.update(step, dets, feats)
        t_mark = time.perf_counter()
        timings["detect"] += t1 - t0
        timings["appearance"] += t2 - t1
        timings["track"] += t_mark - t2
        step += 1
        if progress is not None and step % progress_every == 0:
            progress(step, expected)
    if step == 0:
        raise VideoError(f"{path}: no frame in the requested range")
    t0 = time.perf_counter()
    tracks = refined_tracks(tracker, offline_config, n_frames=step, fps=rate)
    tracks = [_to_video_frames(t, start, stride) for t in tracks]
    t1 = time.perf_counter()
    timings["offline"] += t1 - t0
    if ground is not None:
        tracks = map_tracks_to_ground(tracks, ground)
    timings["ground"] += time.perf_counter() - t1
    if progress is not None:
        progress(step, expected)
    log.info(
        "%s: %d frames, %d tracks, %.1f frames/s",
        path,
        step,
        len(tracks),
        step / max(sum(timings.values()), 1e-9),
    )
    return TrackingResult(
        tracks, reader.info, step, stride, getattr(det, "name", type(det).__name__), timings
    )


def _to_video_frames(t: Trajectory, start: int, stride: int) -> Trajectory:
    return Trajectory(t.id, start + t.frames * stride, t.image, t.ground, t.boxes, t.scores, t.interpolated)


def map_tracks_to_ground(tracks: list[Trajectory], ground: GroundMapper) -> list[Trajectory]:
    """Each track with ``ground`` = its feet points mapped to metres."""
    out = []
    for t in tracks:
        if t.image is None:
            raise TrackingError(f"track {t.id} has no image points to map to the ground")
        out.append(t.with_ground(ground.image_to_ground(t.image)))
    return out
