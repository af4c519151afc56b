"""Pedestrian tracking: motionmodel beside the PyPI trackers motpy and norfair, on PETS09-S2L1 and TUD-Campus.

Scored with py-motmetrics at IoU 0.5 (MOTA, IDF1, ID switches, precision, recall). The IoU
distance matrices are computed here, because motmetrics 1.4's own helper calls ``np.asfarray``,
which numpy 2 removed. Every tracker in a row is fed the same detections: those of one
motionmodel detector run (background subtraction, HOG, or background subtraction with HOG on
ambiguous blobs), or, on TUD-Campus, the sequence's public detections (the tracker alone).
The peers get the detections at or above a score threshold; each is shown at its best of
{0.1, 0.3, 0.5}, so their numbers are not held down by a threshold chosen for ours.

Speed is one core (OpenCV and BLAS pinned to one thread): frames per second per stage, and for
the whole pipeline from decoding to finished paths (wall time over all stages).

Ground plane: PETS09-S2L1 tracks mapped through the Tsai calibration (``View_001.xml``, at the
mp4's 0.625 scale) and through a homography from four image-to-ground pairs taken from it; the
median walking speed at the true 7 frames/s. The ETH/UCY homographies are loaded and checked.

Held out (``--held-out``, or ``--held-out-only`` for accuracy alone): PETS09-S3MF1 (public
detections and ours) and the MOT17-mini sequences (FRCNN public detections, MOT17's class and
distractor rules), scored the same way with the parameters untouched.

    python benchmarks/bench_tracking.py [--quick] [--held-out | --held-out-only]
"""

from __future__ import annotations

import os

# One core, as the target says: set before numpy and OpenCV start their thread pools.
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import configparser  # noqa: E402
import contextlib  # noqa: E402
import io  # noqa: E402
import json  # noqa: E402
import platform  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable  # noqa: E402
from dataclasses import dataclass  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import cv2  # noqa: E402
import numpy as np  # noqa: E402
from scipy.optimize import linear_sum_assignment  # noqa: E402

from motionmodel.io.trajectories import MOTTable, Trajectory, mot_from_trajectories, read_mot  # noqa: E402
from motionmodel.tracking.appearance import appearance_features  # noqa: E402
from motionmodel.tracking.boxes import Detections, iou_matrix  # noqa: E402
from motionmodel.tracking.detectors.factory import make_detector  # noqa: E402
from motionmodel.tracking.ground import (  # noqa: E402
    Homography,
    homography_from_vsp,
    load_homography,
    read_tsai_calibration,
)
from motionmodel.tracking.paths import path_kinematics  # noqa: E402
from motionmodel.tracking.pipeline import map_tracks_to_ground, track_detections, track_video  # noqa: E402
from motionmodel.tracking.tracker import TrackerConfig  # noqa: E402
from motionmodel.tracking.video import VideoReader  # noqa: E402

cv2.setNumThreads(1)

DATA = Path(os.environ.get("MOTIONMODEL_DATA_DIR", Path(__file__).resolve().parents[2] / "shared" / "data"))
CROWD = DATA / "crowd"
RESULTS = Path(__file__).resolve().parent / "results"


@dataclass(frozen=True)
class Sequence:
    """One scored sequence: its frames (a video, or a folder of images), ground truth, frame rate.

    ``mot17`` marks MOT17's 9-column ground truth, scored as MOTChallenge does (see
    :func:`mot17_ground_truth`).
    """

    video: Path | None
    gt: Path
    fps: float
    det: Path | None = None
    images: Path | None = None
    mot17: bool = False


PETS_S2L1_VIDEO = CROWD / "video/PETS09-S2L1/PETS09-S2L1_480x360.mp4"
SEQUENCES = {
    "PETS09-S2L1": Sequence(PETS_S2L1_VIDEO, CROWD / "video/PETS09-S2L1/gt/gt.txt", 7.0),
    "TUD-Campus": Sequence(
        CROWD / "video/TUD-Campus/TUD-Campus.mp4",
        CROWD / "video/TUD-Campus/gt/gt.txt",
        25.0,
        CROWD / "video/TUD-Campus/det/det.txt",
    ),
}


def seqinfo_fps(seq_dir: Path) -> float:
    """The ``frameRate`` a MOTChallenge ``seqinfo.ini`` states."""
    ini = configparser.ConfigParser()
    ini.read(seq_dir / "seqinfo.ini", encoding="utf8")
    return float(ini["Sequence"]["frameRate"])


def _mot17(name: str) -> Sequence:
    d = CROWD / "video/MOT17-mini" / name
    return Sequence(None, d / "gt/gt.txt", seqinfo_fps(d), d / "det/det.txt", images=d / "img1", mot17=True)


_S3MF1 = CROWD / "video/PETS09-S3MF1"
# Issue 12, declared before any parameter was touched: besides PETS09-S3MF1 (public detections
# and ours) and MOT17-mini, two frame-rate stress cases are held out: PETS09-S2L1 with the
# combined detector on every third frame (2.33 frames/s, people move three times as far per
# frame) and TUD-Campus public detections on every second frame (12.5 frames/s). Nothing is
# tuned on them; they show whether the frame-rate and speed adaptation generalises.
# Held out: never looked at while choosing any parameter of the tracker (those were chosen on the
# two sequences above). Scored with the defaults as they are; nothing is re-tuned per sequence.
HELD_OUT = {
    "PETS09-S3MF1": Sequence(
        _S3MF1 / "PETS09-S3MF1.mp4", _S3MF1 / "gt/gt.txt", seqinfo_fps(_S3MF1), _S3MF1 / "det/det.txt"
    ),
    **{n: _mot17(n) for n in ("MOT17-02-FRCNN", "MOT17-04-FRCNN", "MOT17-09-FRCNN")},
}
RAW_SOURCE = "public det.txt, raw scores (diagnostic)"
HELD_OUT_DETECTORS = {"PETS09-S3MF1": ["bgsub", "combined"]}
# MOT17 classes whose boxes are neither scored nor counted as false positives when hit.
MOT17_DISTRACTORS = (2, 7, 8, 12)  # person on vehicle, static person, distractor, reflection
TARGETS = {
    ("PETS09-S2L1", "combined"): {"mota": 0.65, "idf1": 0.60},
    ("TUD-Campus", "public det.txt"): {"mota": 0.60, "idf1": 0.60},
}
PEER_THRESHOLDS = (0.1, 0.3, 0.5)
_NO_PAIR = 1e6
METRICS = ["mota", "idf1", "num_switches", "precision", "recall", "num_false_positives", "num_misses", "motp"]

# (frame index 0-based, detections, appearance features or None)
Steps = list[tuple[int, Detections, np.ndarray | None]]


# ---------------------------------------------------------------- scoring


@dataclass(frozen=True)
class GroundTruth:
    """What a tracker is scored against.

    ``scored`` holds the boxes that count. ``ignore`` (MOT17) holds the boxes of distractor
    classes: a hypothesis matched to one of them is dropped before scoring.
    """

    scored: MOTTable
    n_frames: int
    every: MOTTable | None = None
    ignore_mask: np.ndarray | None = None


def load_ground_truth(seq: Sequence) -> GroundTruth:
    gt = read_mot(seq.gt)
    n_frames = int(gt.frames.max())
    if not seq.mot17:
        return GroundTruth(gt, n_frames)
    return mot17_ground_truth(gt, n_frames)


def mot17_ground_truth(gt: MOTTable, n_frames: int) -> GroundTruth:
    """MOT17's evaluation rule, as py-motmetrics' ``CLEAR_MOT_M`` and the MOTChallenge devkit apply it.

    Scored: rows with ``consider`` (column 7) = 1 and class (column 8) = 1, pedestrians, whatever
    their visibility. Every other row is not scored, and a hypothesis that the per-frame Hungarian
    match at IoU >= 0.5 against *all* rows pairs with a distractor (person on a vehicle, static
    person, distractor, reflection) is removed first, so hitting those is neither a hit nor a
    false positive. Hypotheses on occluders, vehicles or other non-person classes stay false positives.
    """
    cls = gt.extra[:, 0].astype(np.int64)
    scored = gt.select((gt.scores >= 0.99) & (cls == 1))
    return GroundTruth(scored, n_frames, gt, np.isin(cls, MOT17_DISTRACTORS))


def drop_distractor_hits(truth: GroundTruth, hyp: MOTTable) -> MOTTable:
    """``hyp`` without the boxes matched (Hungarian, IoU >= 0.5) to a distractor row of ``truth.every``."""
    if truth.every is None or truth.ignore_mask is None:
        return hyp
    keep = np.ones(len(hyp), dtype=bool)
    for f in np.unique(hyp.frames):
        in_g = np.flatnonzero(truth.every.frames == f)
        in_h = np.flatnonzero(hyp.frames == f)
        if in_g.size == 0:
            continue
        iou = iou_matrix(truth.every.boxes[in_g], hyp.boxes[in_h])
        r, c = linear_sum_assignment(np.where(iou >= 0.5, 1.0 - iou, _NO_PAIR))
        for i, j in zip(r, c, strict=True):
            if iou[i, j] >= 0.5 and truth.ignore_mask[in_g[i]]:
                keep[in_h[j]] = False
    return hyp.select(keep)


def score(truth: GroundTruth, hyp: MOTTable) -> dict[str, float]:
    """CLEAR MOT and identity metrics at IoU 0.5, with the IoU matrices computed here."""
    import motmetrics as mmetrics

    gt = truth.scored
    hyp = drop_distractor_hits(truth, hyp)
    acc = mmetrics.MOTAccumulator(auto_id=True)
    for f in range(1, truth.n_frames + 1):
        g = gt.in_frame(f)
        h = hyp.in_frame(f)
        dist = 1.0 - iou_matrix(g.boxes, h.boxes)
        dist[dist > 0.5] = np.nan
        acc.update(g.ids.tolist(), h.ids.tolist(), dist)
    summary = mmetrics.metrics.create().compute(acc, metrics=METRICS, name="seq")
    return {k: float(summary[k].iloc[0]) for k in METRICS}


def mot_from_boxes(rows: list[tuple[int, int, np.ndarray]]) -> MOTTable:
    """MOT table from (0-based frame, id, (left, top, width, height)) rows."""
    if not rows:
        z = np.zeros(0)
        return MOTTable(z.astype(np.int64), z.astype(np.int64), np.zeros((0, 4)), z, np.zeros((0, 3)))
    frames = np.array([r[0] + 1 for r in rows], dtype=np.int64)
    ids = np.array([r[1] for r in rows], dtype=np.int64)
    boxes = np.stack([r[2] for r in rows])
    return MOTTable(frames, ids, boxes, np.ones(len(rows)), np.full((len(rows), 3), -1.0))


# ---------------------------------------------------------------- peers


def run_motpy(steps: Steps, fps: float, threshold: float) -> MOTTable:
    from motpy import Detection as MotpyDetection
    from motpy import MultiObjectTracker

    tracker = MultiObjectTracker(
        dt=1.0 / fps,
        tracker_kwargs={"max_staleness": 12},
        matching_fn_kwargs={"min_iou": 0.25},
        active_tracks_kwargs={"min_steps_alive": 3, "max_staleness": 3},
    )
    ids: dict[str, int] = {}
    rows = []
    for f, dets, _ in steps:
        keep = dets.scores >= threshold
        b = dets.boxes[keep]
        xyxy = np.concatenate([b[:, :2], b[:, :2] + b[:, 2:]], axis=1)
        tracker.step(
            [MotpyDetection(box=x, score=float(s)) for x, s in zip(xyxy, dets.scores[keep], strict=True)]
        )
        for t in tracker.active_tracks():
            tid = ids.setdefault(t.id, len(ids) + 1)
            box = np.asarray(t.box, dtype=np.float64)
            rows.append((f, tid, np.array([box[0], box[1], box[2] - box[0], box[3] - box[1]])))
    return mot_from_boxes(rows)


def run_norfair(steps: Steps, fps: float, threshold: float) -> MOTTable:
    from norfair import Detection as NorfairDetection
    from norfair import Tracker

    del fps  # norfair counts frames, not seconds
    tracker = Tracker(
        distance_function="iou", distance_threshold=0.75, hit_counter_max=12, initialization_delay=2
    )
    rows = []
    for f, dets, _ in steps:
        keep = dets.scores >= threshold
        b = dets.boxes[keep]
        nd = [
            NorfairDetection(points=np.array([[x, y], [x + w, y + h]]), scores=np.array([s, s]))
            for (x, y, w, h), s in zip(b, dets.scores[keep], strict=True)
        ]
        for obj in tracker.update(detections=nd):
            est = np.asarray(obj.estimate, dtype=np.float64)
            rows.append(
                (
                    f,
                    int(obj.id),
                    np.array([est[0, 0], est[0, 1], est[1, 0] - est[0, 0], est[1, 1] - est[0, 1]]),
                )
            )
    return mot_from_boxes(rows)


def best_of_thresholds(
    run: Callable[[Steps, float, float], MOTTable], steps: Steps, fps: float, truth: GroundTruth
) -> tuple[dict[str, float], float, float]:
    """The peer's scores at its best threshold (by MOTA), that threshold, and its seconds per run."""
    best: tuple[dict[str, float], float, float] | None = None
    for th in PEER_THRESHOLDS:
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            t0 = time.perf_counter()
            hyp = run(steps, fps, th)
            seconds = time.perf_counter() - t0
        s = score(truth, hyp)
        if best is None or s["mota"] > best[0]["mota"]:
            best = (s, th, seconds)
    assert best is not None
    return best


# ---------------------------------------------------------------- detections


def detect_video(video: Path, detector: str, fps: float) -> tuple[Steps, dict[str, float], int]:
    """Run one detector over the video; returns per-frame steps with appearance, stage seconds, frames."""
    det = make_detector(detector)
    timings = {"decode": 0.0, "detect": 0.0, "appearance": 0.0}
    t0 = time.perf_counter()
    reader = VideoReader(video, fps=fps)
    span = min(reader.info.n_frames_in_file or 300, 400)
    det.prime([f for _, f in VideoReader(video, fps=fps, stride=max(1, span // 20), stop=span)])
    timings["detect"] += time.perf_counter() - t0
    steps: Steps = []
    mark = time.perf_counter()
    for i, frame in reader:
        t1 = time.perf_counter()
        timings["decode"] += t1 - mark
        dets = det.detect(frame)
        t2 = time.perf_counter()
        feats = appearance_features(frame, dets.boxes)
        mark = time.perf_counter()
        timings["detect"] += t2 - t1
        timings["appearance"] += mark - t2
        steps.append((i, dets, feats))
    return steps, timings, len(steps)


def public_detections(path: Path, n_frames: int, *, squash: bool = True) -> Steps:
    """A MOTChallenge ``det.txt`` as steps; scores squashed to (0, 1) by the file's own median.

    ``s / (s + median)`` puts the file's median detection at 0.5 whatever the detector's
    units (TUD-Campus' scores run 0.1 to 133); it uses no ground truth. ``squash=False``
    passes the file's scores as they are (for files already in [0, 1]).
    """
    det = read_mot(path)
    med = float(np.median(det.scores))
    steps: Steps = []
    for f in range(1, n_frames + 1):
        d = det.in_frame(f)
        s = np.clip(d.scores, 0, None)
        steps.append((f - 1, Detections(d.boxes, s / (s + med) if squash else s), None))
    return steps


def scores_in_unit_range(path: Path) -> bool:
    scores = read_mot(path).scores
    return bool(np.all((scores >= 0) & (scores <= 1)))


def sequence_frames(seq: Sequence) -> dict[int, np.ndarray]:
    """Every frame of the sequence by 0-based index: decoded from its video, or read from its images."""
    if seq.video is not None:
        return dict(VideoReader(seq.video, fps=seq.fps))
    assert seq.images is not None
    frames = {}
    for i, path in enumerate(sorted(seq.images.glob("*.jpg"))):
        image = cv2.imread(str(path))
        if image is None:
            raise OSError(f"{path}: not an image OpenCV can read")
        frames[i] = image
    return frames


def with_features(steps: Steps, seq: Sequence) -> Steps:
    """The same detections with appearance features taken from the sequence's frames."""
    out: Steps = []
    frames = sequence_frames(seq)
    for f, d, _ in steps:
        out.append((f, d, appearance_features(frames[f], d.boxes)))
    return out


# ---------------------------------------------------------------- rows


def ours(
    steps: Steps, truth: GroundTruth, config: TrackerConfig | None = None
) -> tuple[dict[str, float], dict[str, float]]:
    timings: dict[str, float] = {}
    tracks = track_detections(iter(steps), tracker_config=config, timings=timings)
    return score(truth, mot_from_trajectories(tracks)), timings


def ours_online(steps: Steps, truth: GroundTruth) -> dict[str, float]:
    tracks = track_detections(iter(steps), offline=False)
    return score(truth, mot_from_trajectories(tracks))


def evaluate_sequence(
    name: str,
    detectors: list[str],
    rows: list[dict[str, Any]],
    speed: list[dict[str, Any]],
    seq: Sequence | None = None,
    raw_scores: bool = False,
) -> None:
    """Score every tracker on ``name`` (from :data:`SEQUENCES` unless ``seq`` is given).

    ``raw_scores`` adds the public detections once more with their own scores, unsquashed.
    """
    seq = seq or SEQUENCES[name]
    truth = load_ground_truth(seq)
    n_frames = truth.n_frames
    fps = seq.fps
    sources: list[tuple[str, Steps, dict[str, float], int]] = []
    for detector in detectors:
        assert seq.video is not None, f"{name}: our detectors run on a video"
        steps, timings, n = detect_video(seq.video, detector, fps)
        sources.append((detector, steps, timings, n))
    if seq.det is not None:
        pub = with_features(public_detections(seq.det, n_frames), seq)
        sources.append(("public det.txt", pub, {}, n_frames))
        if raw_scores:
            raw = with_features(public_detections(seq.det, n_frames, squash=False), seq)
            sources.append((RAW_SOURCE, raw, {}, n_frames))
    for source, steps, timings, n in sources:
        s, t = ours(steps, truth)
        rows.append(
            {"sequence": name, "detections": source, "tracker": "motionmodel (online + offline)", **s}
        )
        rows.append(
            {
                "sequence": name,
                "detections": source,
                "tracker": "motionmodel (online only)",
                **ours_online(steps, truth),
            }
        )
        for peer, fn in (("motpy 0.0.10", run_motpy), ("norfair 2.1.1", run_norfair)):
            ps, th, secs = best_of_thresholds(fn, steps, fps, truth)
            rows.append({"sequence": name, "detections": source, "tracker": f"{peer} (score >= {th})", **ps})
            speed.append({"sequence": name, "detections": source, "stage": f"track: {peer}", "fps": n / secs})
        if timings:
            for stage in ("decode", "detect", "appearance"):
                speed.append(
                    {"sequence": name, "detections": source, "stage": stage, "fps": n / timings[stage]}
                )
        speed.append(
            {
                "sequence": name,
                "detections": source,
                "stage": "track: motionmodel online",
                "fps": n / t["track"],
            }
        )
        speed.append(
            {
                "sequence": name,
                "detections": source,
                "stage": "offline pass (whole video)",
                "seconds": t["offline"],
            }
        )


def whole_pipeline_speed(detector: str, repeat: int) -> dict[str, Any]:
    """Median frames/s of ``track_video`` on PETS09-S2L1 (480x360), decoding to finished paths."""
    runs = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = track_video(PETS_S2L1_VIDEO, detector=detector, fps=7.0)
        wall = time.perf_counter() - t0
        runs.append((result.frames_processed / wall, result))
    runs.sort(key=lambda r: r[0])
    fps, result = runs[len(runs) // 2]
    return {
        "detector": detector,
        "fps": fps,
        "frames": result.frames_processed,
        "stages_s": {k: round(v, 3) for k, v in result.timings.items()},
        "tracks": len(result.tracks),
    }


def hog_full_frame_fps(n: int = 30) -> float:
    det = make_detector("hog", upscale=2.0)
    frames = [f for _, f in VideoReader(PETS_S2L1_VIDEO, stop=n)]
    t0 = time.perf_counter()
    for f in frames:
        det.detect(f)
    return n / (time.perf_counter() - t0)


def ground_plane() -> dict[str, Any]:
    cam = read_tsai_calibration(CROWD / "video/PETS09-S2L1/annotations/View_001.xml", image_scale=0.625)
    # Four image points near the corners of the walking area, their ground points from the calibration.
    img4 = np.array([[60.0, 130.0], [420.0, 110.0], [460.0, 330.0], [40.0, 340.0]])
    h4 = Homography.from_points(img4, cam.image_to_ground(img4))
    result = track_video(PETS_S2L1_VIDEO, detector="combined", fps=7.0)
    out: dict[str, Any] = {}
    for name, mapper in (("Tsai calibration", cam), ("homography from 4 point pairs", h4)):
        tracks: list[Trajectory] = map_tracks_to_ground(result.tracks, mapper)
        speeds = [
            path_kinematics(t.frames, t.ground, 7.0).speed
            for t in tracks
            if t.ground is not None and len(t) >= 15
        ]
        sp = np.concatenate(speeds)
        moving = sp[sp > 0.3]
        out[name] = {
            "median_speed_all": float(np.median(sp)),
            "median_walking_speed": float(np.median(moving)),
            "at_file_fps_10": float(np.median(moving) * 10 / 7),
            "tracks": len(speeds),
        }
    traj = CROWD / "trajectories"
    out["ETH/UCY homographies"] = {
        "eth H.txt (row, col)": load_homography(traj / "eth/H.txt", order="rowcol").matrix.round(6).tolist(),
        "hotel H.txt (row, col)": load_homography(traj / "hotel/H.txt", order="rowcol")
        .matrix.round(6)
        .tolist(),
        "UCY vsp->world as pixels": homography_from_vsp(np.loadtxt(traj / "H_ucy_vsp_to_world.txt"))
        .matrix.round(6)
        .tolist(),
    }
    return out


ACCURACY_HEADER = [
    "| sequence | detections | tracker | MOTA | IDF1 | IDsw | precision | recall | FP | FN |",
    "|---|---|---|---|---|---|---|---|---|---|",
]


def accuracy_rows(rows: list[dict[str, Any]]) -> list[str]:
    return [
        f"| {r['sequence']} | {r['detections']} | {r['tracker']} | {r['mota']:.3f} | {r['idf1']:.3f} | "
        f"{r['num_switches']:.0f} | {r['precision']:.3f} | {r['recall']:.3f} | "
        f"{r['num_false_positives']:.0f} | {r['num_misses']:.0f} |"
        for r in rows
    ]


HELD_OUT_NOTES = [
    "Held out: the tracker's parameters (appearance weight and gate, IoU gates, ages) were chosen on",
    "PETS09-S2L1 and TUD-Campus; these sequences were not looked at, and nothing is re-tuned for them.",
    "Public detections go through the same score squashing (`s / (s + median)`, no ground truth).",
    "Where a file's scores already lie in [0, 1] the same detections are also given with their raw",
    "scores, as a diagnostic of the squashing (MOT17's FRCNN scores are mostly exactly 1, so the",
    "squash puts its median on the 0.5 line and a 0.999 box below it); the headline stays squashed.",
    "Peers are shown at their best score threshold of {0.1, 0.3, 0.5} chosen on each sequence's own",
    "ground truth, an advantage ours does not get.",
    "",
    "- PETS09-S3MF1: 107 frames at 7 frames/s (seqinfo.ini), 768x576; our detectors run on the mp4.",
    "  GT conf is -1, so no confidence filter is applied to it.",
    "- MOT17-mini: only the first 4 / 8 / 4 frames of MOT17-02/04/09 (1920x1080, 30 frames/s), with their",
    "  FRCNN public detections: too short for identity metrics to mean much (and for a background",
    "  model), so ours run on the public detections only. Evaluated as py-motmetrics' `CLEAR_MOT_M`",
    "  and the MOTChallenge devkit do: only rows with consider=1 and class 1 (pedestrian) are",
    "  scored, at any visibility; hypotheses matched (Hungarian, IoU >= 0.5, against all GT rows)",
    "  to a person on a vehicle, static person, distractor or reflection (classes 2, 7, 8, 12) are",
    "  dropped first; boxes on occluders or vehicles stay false positives.",
    "- TownCentre-clip: not scored, it has no ground truth (SOURCES.md).",
]


def generalisation(report: dict[str, Any]) -> list[str]:
    """Per held-out row: ours (online + offline) against the better peer on the same detections."""
    out = []
    rows = report["held_out"]["accuracy"]
    for r in rows:
        if not r["tracker"].startswith("motionmodel (online +"):
            continue
        peers = [
            p
            for p in rows
            if p["sequence"] == r["sequence"]
            and p["detections"] == r["detections"]
            and not p["tracker"].startswith("motionmodel")
        ]
        best = max(peers, key=lambda p: p["mota"])
        out.append(
            f"- {r['sequence']} / {r['detections']}: ours MOTA {r['mota']:.3f}, IDF1 {r['idf1']:.3f}; "
            f"best peer {best['tracker']} MOTA {best['mota']:.3f}, IDF1 {best['idf1']:.3f}"
        )
    return out


def held_out_markdown(report: dict[str, Any]) -> list[str]:
    tuned = [r for r in report["accuracy"] if r["sequence"] in SEQUENCES and r["detections"] != "hog"]
    return [
        "## Held-out sequences (py-motmetrics, IoU 0.5)",
        "",
        *HELD_OUT_NOTES,
        "",
        *ACCURACY_HEADER,
        *accuracy_rows(report["held_out"]["accuracy"]),
        "",
        "For comparison, the sequences the parameters were chosen on:",
        "",
        *ACCURACY_HEADER,
        *accuracy_rows(tuned),
        "",
        "Ours against the best peer on the same detections:",
        "",
        *generalisation(report),
        "",
        "The public detections alone (every box its own track, all scores), for the recall ceiling:",
        "",
        *(
            f"- {name}: recall {c['recall']:.3f}, precision {c['precision']:.3f} "
            f"over {c['detections']:.0f} boxes"
            for name, c in report["held_out"]["public_detections_alone"].items()
        ),
        "",
    ]


def markdown(report: dict[str, Any]) -> str:
    lines = [
        "# Tracking benchmark",
        "",
        f"Machine: {report['machine']}",
        "",
        "## Accuracy (py-motmetrics, IoU 0.5)",
        "",
        *ACCURACY_HEADER,
        *accuracy_rows(report["accuracy"]),
    ]
    if "held_out" in report:
        lines += ["", *held_out_markdown(report)]
    if "speed" not in report:
        return "\n".join(lines) + "\n"
    lines += [
        "",
        "## Speed, one core",
        "",
        "| sequence | detections | stage | frames/s |",
        "|---|---|---|---|",
    ]
    for r in report["speed"]:
        val = f"{r['fps']:.0f}" if "fps" in r else f"{r['seconds'] * 1e3:.0f} ms total"
        lines.append(f"| {r['sequence']} | {r['detections']} | {r['stage']} | {val} |")
    lines += ["", "Whole pipeline on PETS09-S2L1 480x360 (decode to paths, median of runs):", ""]
    for r in report["pipeline"]:
        lines.append(
            f"- {r['detector']}: {r['fps']:.1f} frames/s over {r['frames']} frames; stages {r['stages_s']}"
        )
    lines.append(f"- HOG alone on whole frames (upscaled x2): {report['hog_full_frame_fps']:.1f} frames/s")
    lines += ["", "## Ground plane (PETS09-S2L1 at 7 frames/s)", ""]
    for k, v in report["ground"].items():
        if "median_walking_speed" in v:
            lines.append(
                f"- {k}: median walking speed {v['median_walking_speed']:.2f} m/s "
                f"(all frames {v['median_speed_all']:.2f}; at the file's 10 fps it would read "
                f"{v['at_file_fps_10']:.2f}) over {v['tracks']} tracks"
            )
    lines.append("- ETH/UCY homographies loaded: " + ", ".join(report["ground"]["ETH/UCY homographies"]))
    lines += ["", "## Targets (issue 5)", "", *targets(report)]
    return "\n".join(lines) + "\n"


def detection_ceiling(seq: Sequence) -> dict[str, float]:
    """Recall and precision of every public detection, each its own id: what no tracker can beat in recall
    without predicting boxes."""
    assert seq.det is not None
    det = read_mot(seq.det)
    hyp = MOTTable(det.frames, np.arange(len(det)), det.boxes, det.scores, det.extra)
    s = score(load_ground_truth(seq), hyp)
    return {"recall": s["recall"], "precision": s["precision"], "detections": float(len(det))}


def evaluate_held_out() -> dict[str, Any]:
    rows: list[dict[str, Any]] = []
    speed: list[dict[str, Any]] = []
    for name, seq in HELD_OUT.items():
        raw = seq.det is not None and scores_in_unit_range(seq.det)
        evaluate_sequence(name, HELD_OUT_DETECTORS.get(name, []), rows, speed, seq, raw_scores=raw)
    return {
        "accuracy": rows,
        "speed": speed,
        "public_detections_alone": {name: detection_ceiling(seq) for name, seq in HELD_OUT.items()},
        "not_scored": {"TownCentre-clip": "no ground truth"},
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="one pipeline run instead of three")
    parser.add_argument(
        "--hog-pets",
        action="store_true",
        help="also score whole-frame HOG on all of PETS09-S2L1 (about 5 minutes)",
    )
    parser.add_argument(
        "--held-out",
        action="store_true",
        help="also score the held-out sequences (PETS09-S3MF1, MOT17-mini; about 1 minute more)",
    )
    parser.add_argument(
        "--held-out-only",
        action="store_true",
        help="only accuracy: the held-out sequences beside PETS09-S2L1 and TUD-Campus public detections, "
        "written to bench_tracking_held_out.{json,md}",
    )
    args = parser.parse_args(argv)
    rows: list[dict[str, Any]] = []
    speed: list[dict[str, Any]] = []
    machine = (
        f"{platform.machine()}, Python {platform.python_version()}, numpy {np.__version__}, "
        f"OpenCV {cv2.__version__}, 1 thread"
    )
    RESULTS.mkdir(exist_ok=True)
    if args.held_out_only:
        evaluate_sequence("PETS09-S2L1", ["bgsub", "combined"], rows, speed)
        evaluate_sequence("TUD-Campus", [], rows, speed)
        report: dict[str, Any] = {"machine": machine, "accuracy": rows, "held_out": evaluate_held_out()}
        stem = "bench_tracking_held_out"
    else:
        pets = ["bgsub", "combined"] + (["hog"] if args.hog_pets else [])
        evaluate_sequence("PETS09-S2L1", pets, rows, speed)
        evaluate_sequence("TUD-Campus", ["bgsub", "combined", "hog"], rows, speed)
        repeat = 1 if args.quick else 3
        report = {
            "machine": machine,
            "accuracy": rows,
            "speed": speed,
            "pipeline": [whole_pipeline_speed(d, repeat) for d in ("bgsub", "combined")],
            "hog_full_frame_fps": hog_full_frame_fps(),
            "ground": ground_plane(),
        }
        if args.held_out:
            report["held_out"] = evaluate_held_out()
        stem = "bench_tracking"
    (RESULTS / f"{stem}.json").write_text(json.dumps(report, indent=1))
    text = markdown(report)
    (RESULTS / f"{stem}.md").write_text(text)
    sys.stdout.write(text)
    return 0


def targets(report: dict[str, Any]) -> list[str]:
    """One line per target of issue 5, with the measured value and whether it is met."""
    out = []
    for (seq, det), goal in TARGETS.items():
        row = next(
            r
            for r in report["accuracy"]
            if r["sequence"] == seq
            and r["detections"] == det
            and r["tracker"].startswith("motionmodel (online +")
        )
        for k, v in goal.items():
            verdict = "met" if row[k] >= v else "NOT met"
            out.append(f"- {seq} / {det}: {k.upper()} {row[k]:.3f} (target >= {v}): {verdict}")
    fps = next(r["fps"] for r in report["pipeline"] if r["detector"] == "combined")
    verdict = "met" if fps >= 25 else "NOT met"
    out.append(
        f"- whole pipeline (combined), 480x360, one core: {fps:.1f} frames/s (target >= 25): {verdict}"
    )
    for k, v in report["ground"].items():
        if "median_walking_speed" in v:
            s = v["median_walking_speed"]
            out.append(
                f"- PETS09 median walking speed via {k}: {s:.2f} m/s (target 0.8-1.8): "
                f"{'met' if 0.8 <= s <= 1.8 else 'NOT met'}"
            )
    return out


if __name__ == "__main__":
    sys.exit(main())
