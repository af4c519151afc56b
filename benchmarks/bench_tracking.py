"""Pedestrian tracking: motionmodel beside ByteTrack, SORT, OC-SORT and BoT-SORT, on the same detections.

Peers (issue 12), each on its defaults with only its frame rate set, run by
``benchmarks/tracking_peers.py`` inside ``.venv-peers`` (``make bench-peers``; boxmot pulls in torch
and they pin an OpenCV that clashes with ours, so they are never installed beside the project):
supervision ByteTrack; ``trackers`` SORT, ByteTrack, OC-SORT, BoT-SORT; boxmot ByteTrack and
OcSort (motion only). Without ``.venv-peers`` the benchmark runs ours alone and says so.

Every tracker of a row gets the same detections: those of one motionmodel detector run (background
subtraction, or background subtraction with HOG on ambiguous blobs), or the sequence's public
``det.txt``. A file whose scores lie in [0, 1] is given as it is; TUD-Campus' scores (0.1 to 133)
are given twice, as two rows, to every tracker alike: as percentiles within the file, and as
``s / (s + median)`` (see :func:`public_detections`).

Scored with py-motmetrics at IoU 0.5 (MOTA, IDF1, ID switches, false positives, misses; the IoU
matrices computed here, because motmetrics 1.4 calls ``np.asfarray``, which numpy 2 removed) and
HOTA from ``motionmodel.tracking.metrics``, which is checked against trackeval 1.3's HOTA on every
row when ``.venv-peers`` is there (the largest difference is printed). Tuned sequences (PETS09-S2L1,
TUD-Campus: every parameter of ours was chosen on them) are reported apart from the held-out ones.

Speed, one core (OpenCV and BLAS pinned to one thread): frames per second of each tracker's loop on
the same detections, and of the whole pipeline from decoding to finished paths at 480x360 beside a
floor measured in the same run, alternating (decode + MOG2 alone).

    python benchmarks/bench_tracking.py [--quick] [--accuracy-only]
        [--sequence NAME ...] [--detections SOURCE] [--tuned-only]
"""

from __future__ import annotations

import os

# One core, as the target says: set before numpy and OpenCV start their thread pools.
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import configparser  # noqa: E402
import json  # noqa: E402
import operator  # noqa: E402
import platform  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from dataclasses import dataclass, replace  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

import cv2  # noqa: E402
import numpy as np  # noqa: E402
from scipy.optimize import linear_sum_assignment  # noqa: E402
from trackeval_reference import PEERS_PYTHON, payload, trackeval_hota  # noqa: E402

from motionmodel.io.trajectories import MOTTable, Trajectory, mot_from_trajectories, read_mot  # noqa: E402
from motionmodel.tracking.appearance import appearance_features  # noqa: E402
from motionmodel.tracking.boxes import Detections, iou_matrix, scores_as_percentiles  # noqa: E402
from motionmodel.tracking.detectors.factory import make_detector  # noqa: E402
from motionmodel.tracking.ground import (  # noqa: E402
    Homography,
    homography_from_vsp,
    load_homography,
    read_tsai_calibration,
)
from motionmodel.tracking.metrics import hota  # noqa: E402
from motionmodel.tracking.paths import path_kinematics  # noqa: E402
from motionmodel.tracking.pipeline import map_tracks_to_ground, track_detections, track_video  # noqa: E402
from motionmodel.tracking.video import VideoReader  # noqa: E402

cv2.setNumThreads(1)

ROOT = Path(__file__).resolve().parents[1]
DATA = Path(os.environ.get("MOTIONMODEL_DATA_DIR", ROOT.parent / "shared" / "data"))
CROWD = DATA / "crowd"
RESULTS = Path(__file__).resolve().parent / "results"
PEERS_SCRIPT = Path(__file__).resolve().parent / "tracking_peers.py"


@dataclass(frozen=True)
class Sequence:
    """One scored sequence: its frames (a video, or a folder of images), ground truth, frame rate.

    ``mot17`` marks MOT17's 9-column ground truth, scored as MOTChallenge does (see
    :func:`mot17_ground_truth`). ``stride`` > 1 keeps every ``stride``-th frame only (frames,
    detections and ground truth alike), at ``fps / stride``: a lower frame rate of the same scene.
    """

    video: Path | None
    gt: Path
    fps: float
    det: Path | None = None
    images: Path | None = None
    mot17: bool = False
    detectors: tuple[str, ...] = ()
    stride: int = 1
    size: tuple[int, int] = (0, 0)

    @property
    def rate(self) -> float:
        return self.fps / self.stride


def seqinfo_fps(seq_dir: Path) -> float:
    """The ``frameRate`` a MOTChallenge ``seqinfo.ini`` states."""
    ini = configparser.ConfigParser()
    ini.read(seq_dir / "seqinfo.ini", encoding="utf8")
    return float(ini["Sequence"]["frameRate"])


def _mot17(name: str) -> Sequence:
    d = CROWD / "video/MOT17-mini" / name
    return Sequence(
        None,
        d / "gt/gt.txt",
        seqinfo_fps(d),
        d / "det/det.txt",
        images=d / "img1",
        mot17=True,
        size=(1920, 1080),
    )


PETS_S2L1_VIDEO = CROWD / "video/PETS09-S2L1/PETS09-S2L1_480x360.mp4"
_S2L1 = Sequence(
    PETS_S2L1_VIDEO,
    CROWD / "video/PETS09-S2L1/gt/gt.txt",
    7.0,
    detectors=("bgsub", "combined"),
    size=(480, 360),
)
_TUD = Sequence(
    CROWD / "video/TUD-Campus/TUD-Campus.mp4",
    CROWD / "video/TUD-Campus/gt/gt.txt",
    25.0,
    CROWD / "video/TUD-Campus/det/det.txt",
    size=(640, 480),
)
# PETS09-S2L1 on every second frame (3.5 frames/s) is a tuned case too: the frame-rate adaptation
# was chosen on it, with the two sequences at their own rates.
TUNED = {
    "PETS09-S2L1": _S2L1,
    "TUD-Campus": _TUD,
    "PETS09-S2L1 every 2nd frame": replace(_S2L1, detectors=("combined",), stride=2),
}

_S3MF1 = CROWD / "video/PETS09-S3MF1"
# Issue 12, declared before any parameter was touched: besides PETS09-S3MF1 (public detections
# and ours) and MOT17-mini, two frame-rate stress cases are held out: PETS09-S2L1 with the
# combined detector on every third frame (2.33 frames/s, people move three times as far per
# frame) and TUD-Campus public detections on every second frame (12.5 frames/s). Nothing is
# tuned on them; they show whether the frame-rate and speed adaptation generalises.
HELD_OUT = {
    "PETS09-S3MF1": Sequence(
        _S3MF1 / "PETS09-S3MF1.mp4",
        _S3MF1 / "gt/gt.txt",
        seqinfo_fps(_S3MF1),
        _S3MF1 / "det/det.txt",
        detectors=("bgsub", "combined"),
        size=(768, 576),
    ),
    **{n: _mot17(n) for n in ("MOT17-02-FRCNN", "MOT17-04-FRCNN", "MOT17-09-FRCNN")},
    "PETS09-S2L1 every 3rd frame": replace(_S2L1, detectors=("combined",), stride=3),
    "TUD-Campus every 2nd frame": replace(_TUD, stride=2),
}
# MOT17 classes whose boxes are neither scored nor counted as false positives when hit.
MOT17_DISTRACTORS = (2, 7, 8, 12)  # person on vehicle, static person, distractor, reflection
PUBLIC = "public det.txt"
PUBLIC_SQUASHED = "public det.txt, s/(s+median)"
OURS = "motionmodel"
OURS_ONLINE = "motionmodel (online only)"
_NO_PAIR = 1e6
METRICS = ["mota", "idf1", "num_switches", "num_false_positives", "num_misses"]

# (frame index 0-based, detections, appearance features or None)
Steps = list[tuple[int, Detections, np.ndarray | None]]


# ---------------------------------------------------------------- scoring


@dataclass(frozen=True)
class GroundTruth:
    """What a tracker is scored against.

    ``scored`` holds the boxes that count. ``every`` and ``ignore_mask`` (MOT17) hold all rows and
    which of them are distractors: a hypothesis matched to one of those is dropped before scoring.
    """

    scored: MOTTable
    n_frames: int
    every: MOTTable | None = None
    ignore_mask: np.ndarray | None = None


def _subsample(table: MOTTable, stride: int) -> MOTTable:
    """Rows of every ``stride``-th frame (1, 1 + stride, ...), renumbered 1, 2, ..."""
    keep = (table.frames - 1) % stride == 0
    t = table.select(keep)
    return MOTTable((t.frames - 1) // stride + 1, t.ids, t.boxes, t.scores, t.extra)


def load_ground_truth(seq: Sequence) -> GroundTruth:
    gt = _subsample(read_mot(seq.gt), seq.stride)
    n_frames = int(gt.frames.max())
    if not seq.mot17:
        return GroundTruth(gt, n_frames)
    return mot17_ground_truth(gt, n_frames)


def mot17_ground_truth(gt: MOTTable, n_frames: int) -> GroundTruth:
    """MOT17's evaluation rule, as py-motmetrics' ``CLEAR_MOT_M`` and the MOTChallenge devkit apply it.

    Scored: rows with ``consider`` (column 7) = 1 and class (column 8) = 1, pedestrians, whatever
    their visibility. A hypothesis that the per-frame Hungarian match at IoU >= 0.5 against *all*
    rows pairs with a distractor (person on a vehicle, static person, distractor, reflection) is
    removed first. Hypotheses on occluders, vehicles or other classes stay false positives.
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
    """py-motmetrics' CLEAR MOT and identity metrics at IoU 0.5, and our HOTA, on the same boxes."""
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
    out = {k: float(summary[k].iloc[0]) for k in METRICS}
    out["hota"] = hota(gt, hyp).hota
    return out


def mot_from_rows(rows: list[list[float]]) -> MOTTable:
    """MOT table from [0-based frame, id, left, top, width, height] rows."""
    a = np.asarray(rows, dtype=np.float64).reshape(-1, 6)
    n = len(a)
    return MOTTable(
        a[:, 0].astype(np.int64) + 1, a[:, 1].astype(np.int64), a[:, 2:6], np.ones(n), np.full((n, 3), -1.0)
    )


# ---------------------------------------------------------------- detections


def detect_video(seq: Sequence, detector: str) -> tuple[Steps, dict[str, float]]:
    """Run one of our detectors over the sequence's video; per-frame steps with appearance, stage seconds."""
    assert seq.video is not None
    det = make_detector(detector)
    timings = {"decode": 0.0, "detect": 0.0, "appearance": 0.0}
    t0 = time.perf_counter()
    reader = VideoReader(seq.video, fps=seq.fps, stride=seq.stride)
    span = min(reader.info.n_frames_in_file or 300, 400)
    det.prime([f for _, f in VideoReader(seq.video, fps=seq.fps, stride=max(1, span // 20), stop=span)])
    timings["detect"] += time.perf_counter() - t0
    steps: Steps = []
    mark = time.perf_counter()
    for k, (_, frame) in enumerate(reader):
        t1 = time.perf_counter()
        timings["decode"] += t1 - mark
        dets = det.detect(frame)
        t2 = time.perf_counter()
        feats = appearance_features(frame, dets.boxes)
        mark = time.perf_counter()
        timings["detect"] += t2 - t1
        timings["appearance"] += mark - t2
        steps.append((k, dets, feats))
    return steps, timings


def public_detections(seq: Sequence, n_frames: int) -> list[tuple[str, Steps]]:
    """The sequence's ``det.txt`` as steps, with appearance features from its frames, per score scale.

    Scores already in [0, 1] are kept (one source, ``PUBLIC``). Others (TUD-Campus: 0.1 to 133) are
    given two ways, each to every tracker alike: as percentiles within the file
    (:func:`scores_as_percentiles`, ``PUBLIC``), so a peer's default thresholds (trackers 2.6.1
    starts tracks at 0.7) keep the share of detections they are meant to; and as
    ``s / (s + median)`` (``PUBLIC_SQUASHED``), the mapping of earlier runs, which puts the median
    at 0.5 but no detection above 0.75 (trackers 2.6.1 ByteTrack and BoT-SORT started almost no
    track on it). Neither uses ground truth.
    """
    assert seq.det is not None
    det = _subsample(read_mot(seq.det), seq.stride)
    raw = np.clip(det.scores, 0, None)
    scales = {PUBLIC: scores_as_percentiles(raw)}
    if not np.all(raw <= 1):
        scales[PUBLIC_SQUASHED] = raw / (raw + float(np.median(raw)))
    frames = sequence_frames(seq)
    out = []
    for label, scores in scales.items():
        steps: Steps = []
        for f in range(1, n_frames + 1):
            sel = det.frames == f
            d = Detections(det.boxes[sel], scores[sel])
            steps.append((f - 1, d, appearance_features(frames[f - 1], d.boxes)))
        out.append((label, steps))
    return out


def sequence_frames(seq: Sequence) -> dict[int, np.ndarray]:
    """Every kept frame of the sequence by 0-based step: decoded from its video, or read from its images."""
    if seq.video is not None:
        return {k: f for k, (_, f) in enumerate(VideoReader(seq.video, fps=seq.fps, stride=seq.stride))}
    assert seq.images is not None
    frames = {}
    for i, path in enumerate(sorted(seq.images.glob("*.jpg"))[:: seq.stride]):
        image = cv2.imread(str(path))
        if image is None:
            raise OSError(f"{path}: not an image OpenCV can read")
        frames[i] = image
    return frames


# ---------------------------------------------------------------- trackers


CEILING = "detections' ceiling"
"""A tracker that knows the truth: every detection the per-frame Hungarian match (IoU >= 0.5)
pairs with a scored box, labelled with that box's id, and nothing else. A tracker that reports
the boxes it is given where they are can score no more MOTA or IDF1. One that fills gaps can,
where a person's detections skip a frame (``fillable`` counts those boxes), and one that moves
boxes (smoothing) can lift a box over IoU 0.5 or improve HOTA's localisation."""


def detections_ceiling(steps: Steps, truth: GroundTruth) -> tuple[MOTTable, int]:
    """The ceiling's boxes, and how many scored boxes lie in a gap inside one id's matched frames."""
    rows: list[list[float]] = []
    frames_of: dict[int, list[int]] = {}
    for k, dets, _ in steps:
        g = truth.scored.in_frame(k + 1)
        if len(g.ids) == 0 or len(dets.boxes) == 0:
            continue
        iou = iou_matrix(g.boxes, dets.boxes)
        r, c = linear_sum_assignment(np.where(iou >= 0.5, 1.0 - iou, _NO_PAIR))
        for i, j in zip(r, c, strict=True):
            if iou[i, j] >= 0.5:
                rows.append([k, float(g.ids[i]), *dets.boxes[j]])
                frames_of.setdefault(int(g.ids[i]), []).append(k)
    fillable = sum(max(f) - min(f) + 1 - len(f) for f in frames_of.values())
    return mot_from_rows(rows), fillable


def ours(steps: Steps, fps: float, *, offline: bool = True) -> tuple[MOTTable, float]:
    """Our tracks (0-based frames become MOT's 1-based) and the seconds of the online loop."""
    timings: dict[str, float] = {}
    tracks = track_detections(iter(steps), fps=fps, offline=offline, timings=timings)
    return mot_from_trajectories(tracks), timings["track"]


def peer_case(key: str, seq: Sequence, steps: Steps) -> dict[str, Any]:
    frames, boxes, scores = [], [], []
    for f, d, _ in steps:
        frames += [f] * len(d)
        boxes += d.boxes.tolist()
        scores += d.scores.tolist()
    w, h = seq.size
    return {
        "key": key,
        "fps": seq.rate,
        "width": w,
        "height": h,
        "n_frames": len(steps),
        "frames": frames,
        "boxes": boxes,
        "scores": scores,
    }


def run_peers(cases: list[dict[str, Any]]) -> dict[str, Any] | None:
    """Every peer on every case, in .venv-peers; None when that environment is missing."""
    if not PEERS_PYTHON.exists():
        return None
    out = subprocess.run(
        [str(PEERS_PYTHON), str(PEERS_SCRIPT)],
        input=json.dumps({"cases": cases}),
        capture_output=True,
        text=True,
        check=True,
    )
    result: dict[str, Any] = json.loads(out.stdout)
    return result


# ---------------------------------------------------------------- accuracy


def sources(name: str, seq: Sequence, only: str | None = None) -> list[tuple[str, Steps, GroundTruth]]:
    """Each detection source of the sequence (``only``: that one alone), its steps and ground truth."""
    truth = load_ground_truth(seq)
    out = []
    for detector in seq.detectors:
        if only is None or only == detector:
            steps, _ = detect_video(seq, detector)
            out.append((detector, steps[: truth.n_frames], truth))
    if seq.det is not None and (only is None or only.startswith(PUBLIC)):
        out += [
            (label, steps, truth)
            for label, steps in public_detections(seq, truth.n_frames)
            if only is None or only == label
        ]
    return out


def evaluate(
    sequences: dict[str, Sequence], group: str, detections: str | None = None
) -> tuple[list[dict[str, Any]], list[Any]]:
    """Accuracy and tracking-loop speed of ours and every peer on each sequence's detections
    (``detections``: that source alone)."""
    scored: list[tuple[dict[str, Any], GroundTruth, MOTTable]] = []
    peer_inputs: list[tuple[dict[str, Any], GroundTruth]] = []
    cases = []
    for name, seq in sequences.items():
        for source, steps, truth in sources(name, seq, detections):
            base = {
                "group": group,
                "sequence": name,
                "detections": source,
                "fps": seq.rate,
                "frames": len(steps),
            }
            for label, offline in ((OURS, True), (OURS_ONLINE, False)):
                hyp, seconds = ours(steps, seq.rate, offline=offline)
                row = {**base, "tracker": label, **score(truth, hyp), "track_fps": len(steps) / seconds}
                scored.append((row, truth, hyp))
            ceiling, fillable = detections_ceiling(steps, truth)
            scored.append(
                (
                    {
                        **base,
                        "tracker": CEILING,
                        **score(truth, ceiling),
                        "track_fps": 0.0,
                        "fillable": fillable,
                    },
                    truth,
                    ceiling,
                )
            )
            key = f"{name} / {source}"
            cases.append(peer_case(key, seq, steps))
            peer_inputs.append(({**base, "key": key}, truth))
    peers = run_peers(cases) if cases else None
    if peers is not None:
        for base, truth in peer_inputs:
            for peer, res in peers["results"][base["key"]].items():
                hyp = mot_from_rows(res["rows"])
                row = {k: v for k, v in base.items() if k != "key"}
                row.update(
                    tracker=peer, **score(truth, hyp), track_fps=base["frames"] / max(res["seconds"], 1e-9)
                )
                scored.append((row, truth, hyp))
    payloads = [payload(truth.scored, drop_distractor_hits(truth, hyp)) for _, truth, hyp in scored]
    ref = trackeval_hota(payloads)
    if ref is not None:
        for (row, _, _), value in zip(scored, ref, strict=True):
            row["hota_trackeval"] = value["HOTA"]
    return [row for row, _, _ in scored], [] if peers is None else [peers["versions"]]


# ---------------------------------------------------------------- speed


def mog2_floor_fps(video: Path, n: int) -> float:
    """Decode + OpenCV MOG2 alone over the first ``n`` frames: what any bgsub pipeline costs at least."""
    sub = cv2.createBackgroundSubtractorMOG2()
    t0 = time.perf_counter()
    k = 0
    for _, frame in VideoReader(video, stop=n):
        sub.apply(frame)
        k += 1
    return k / (time.perf_counter() - t0)


def whole_pipeline_speed(detector: str, repeat: int) -> dict[str, Any]:
    """``track_video`` on PETS09-S2L1 (480x360), decoding to finished paths, alternating with the floor.

    Returns medians of ``repeat`` runs of each and their ratio per pair, and the pipeline's frames
    per CPU-second of this process (``time.process_time``: what one core costs, whoever else runs).
    """
    pipe, floor, cpu = [], [], []
    result = None
    for _ in range(repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        result = track_video(PETS_S2L1_VIDEO, detector=detector, fps=7.0)
        pipe.append(result.frames_processed / (time.perf_counter() - t0))
        cpu.append(result.frames_processed / (time.process_time() - c0))
        floor.append(mog2_floor_fps(PETS_S2L1_VIDEO, result.frames_processed))
    assert result is not None
    return {
        "detector": detector,
        "fps": float(np.median(pipe)),
        "cpu_fps": float(np.median(cpu)),
        "floor_fps": float(np.median(floor)),
        "ratio": float(np.median(np.asarray(pipe) / np.asarray(floor))),
        "frames": result.frames_processed,
        "stages_s": {k: round(v, 3) for k, v in result.timings.items()},
        "tracks": len(result.tracks),
    }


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


# ---------------------------------------------------------------- report

HEADER = [
    "| sequence | detections | tracker | MOTA | IDF1 | HOTA | IDsw | FP | FN | track f/s |",
    "|---|---|---|---|---|---|---|---|---|---|",
]


def table(rows: list[dict[str, Any]]) -> list[str]:
    return HEADER + [
        f"| {r['sequence']} | {r['detections']} | {r['tracker']} | {r['mota']:.3f} | {r['idf1']:.3f} | "
        f"{r['hota']:.3f} | {r['num_switches']:.0f} | {r['num_false_positives']:.0f} | "
        f"{r['num_misses']:.0f} | {'-' if r['tracker'] == CEILING else format(r['track_fps'], '.0f')} |"
        for r in rows
    ]


def verdicts(rows: list[dict[str, Any]]) -> list[str]:
    """Per (sequence, detections): ours against the best peer on each metric (the best peer per metric)."""
    out = []
    keys = dict.fromkeys((r["group"], r["sequence"], r["detections"]) for r in rows)
    for group, seq, source in keys:
        same = [r for r in rows if (r["group"], r["sequence"], r["detections"]) == (group, seq, source)]
        mine = next(r for r in same if r["tracker"] == OURS)
        ceiling = next((r for r in same if r["tracker"] == CEILING), None)
        peers = [r for r in same if not r["tracker"].startswith(OURS) and r["tracker"] != CEILING]
        if not peers:
            continue
        parts = []
        for m in ("mota", "idf1", "hota"):
            best = max(peers, key=operator.itemgetter(m))
            mark = (
                "ahead" if mine[m] > best[m] + 1e-9 else ("equal" if mine[m] >= best[m] - 1e-9 else "BEHIND")
            )
            at_ceiling = ceiling is not None and ceiling["fillable"] == 0 and mine[m] >= ceiling[m] - 1e-9
            if m != "hota" and at_ceiling:
                mark += ", at the detections' ceiling"
            parts.append(f"{m.upper()} {mine[m]:.3f} vs {best[m]:.3f} ({best['tracker']}): {mark}")
        out.append(f"- {group} / {seq} / {source}: " + "; ".join(parts))
    return out


def markdown(report: dict[str, Any]) -> str:
    rows = report["accuracy"]
    lines = ["# Tracking benchmark", "", f"Machine: {report['machine']}", ""]
    if report["peer_versions"]:
        lines.append(f"Peers (in .venv-peers): {report['peer_versions'][0]}")
    else:
        lines.append("Peers: NOT run (no .venv-peers; `make bench-peers` builds it)")
    lines += [
        "",
        "## Tuned on (every parameter of ours was chosen on these)",
        "",
        *table([r for r in rows if r["group"] == "tuned"]),
        "",
        "## Held out (no parameter was chosen on these; three faults were diagnosed on them: the",
        "offline pass's frozen-box false alarm on PETS09-S3MF1's public detections, the weak",
        "boxes a two-hit tentative track could not take on MOT17-09 (that guard is gone since), and",
        "ground lit differently reported as people by bgsub on PETS09-S3MF1, whose texture threshold",
        "was set on PETS09-S2L1)",
        "",
        *table([r for r in rows if r["group"] == "held out"]),
        "",
        "## Ours against the best peer, per metric",
        "",
        *verdicts(rows),
        "",
    ]
    checked = [r for r in rows if "hota_trackeval" in r]
    if checked:
        diff = max(abs(r["hota"] - r["hota_trackeval"]) for r in checked)
        lines.append(
            f"HOTA checked against trackeval 1.3 on {len(checked)} rows: largest difference {diff:.2e}"
        )
        lines.append("")
    for p in report.get("pipeline", []):
        lines.append(
            f"- whole pipeline ({p['detector']}), PETS09-S2L1 480x360, one core: {p['fps']:.1f} frames/s "
            f"(wall), {p['cpu_fps']:.1f} frames per CPU-second, "
            f"floor (decode + MOG2) {p['floor_fps']:.1f} frames/s in the same run, pipeline/floor "
            f"{p['ratio']:.2f} (medians of alternating runs); stages {p['stages_s']}"
        )
    for k, v in report.get("ground", {}).items():
        if "median_walking_speed" in v:
            lines.append(
                f"- PETS09 median walking speed via {k}: {v['median_walking_speed']:.2f} m/s "
                f"over {v['tracks']} tracks"
            )
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="one pipeline run of each instead of five")
    parser.add_argument("--accuracy-only", action="store_true", help="no pipeline speed, no ground plane")
    parser.add_argument(
        "--sequence",
        action="append",
        metavar="NAME",
        help="only sequences whose name contains NAME (repeatable; e.g. 'TUD', 'every 2nd')",
    )
    parser.add_argument("--detections", help="only this source: bgsub, combined, 'public det.txt', ...")
    parser.add_argument("--tuned-only", action="store_true", help="no held-out row (while tuning)")
    args = parser.parse_args(argv)

    def chosen(group: dict[str, Sequence]) -> dict[str, Sequence]:
        return {n: s for n, s in group.items() if not args.sequence or any(w in n for w in args.sequence)}

    machine = (
        f"{platform.machine()}, Python {platform.python_version()}, numpy {np.__version__}, "
        f"OpenCV {cv2.__version__}, 1 thread"
    )
    tuned, versions = evaluate(chosen(TUNED), "tuned", args.detections)
    held, held_versions = (
        ([], []) if args.tuned_only else evaluate(chosen(HELD_OUT), "held out", args.detections)
    )
    versions = versions or held_versions
    report: dict[str, Any] = {"machine": machine, "peer_versions": versions, "accuracy": tuned + held}
    if not args.accuracy_only:
        repeat = 1 if args.quick else 5
        report["pipeline"] = [whole_pipeline_speed(d, repeat) for d in ("bgsub", "combined")]
        report["ground"] = ground_plane()
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "bench_tracking.json").write_text(json.dumps(report, indent=1))
    text = markdown(report)
    (RESULTS / "bench_tracking.md").write_text(text)
    sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
