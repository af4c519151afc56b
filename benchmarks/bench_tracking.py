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

    python benchmarks/bench_tracking.py [--quick]
"""

from __future__ import annotations

import os

# One core, as the target says: set before numpy and OpenCV start their thread pools.
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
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
    video: Path
    gt: Path
    fps: float
    det: Path | None = None


SEQUENCES = {
    "PETS09-S2L1": Sequence(
        CROWD / "video/PETS09-S2L1/PETS09-S2L1_480x360.mp4", CROWD / "video/PETS09-S2L1/gt/gt.txt", 7.0
    ),
    "TUD-Campus": Sequence(
        CROWD / "video/TUD-Campus/TUD-Campus.mp4",
        CROWD / "video/TUD-Campus/gt/gt.txt",
        25.0,
        CROWD / "video/TUD-Campus/det/det.txt",
    ),
}
TARGETS = {
    ("PETS09-S2L1", "combined"): {"mota": 0.65, "idf1": 0.60},
    ("TUD-Campus", "public det.txt"): {"mota": 0.60, "idf1": 0.60},
}
PEER_THRESHOLDS = (0.1, 0.3, 0.5)
METRICS = ["mota", "idf1", "num_switches", "precision", "recall", "num_false_positives", "num_misses", "motp"]

# (frame index 0-based, detections, appearance features or None)
Steps = list[tuple[int, Detections, np.ndarray | None]]


# ---------------------------------------------------------------- scoring


def score(gt: MOTTable, hyp: MOTTable, n_frames: int) -> dict[str, float]:
    """CLEAR MOT and identity metrics at IoU 0.5, with the IoU matrices computed here."""
    import motmetrics as mmetrics

    acc = mmetrics.MOTAccumulator(auto_id=True)
    for f in range(1, n_frames + 1):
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
    run: Callable[[Steps, float, float], MOTTable], steps: Steps, fps: float, gt: MOTTable, n_frames: int
) -> tuple[dict[str, float], float, float]:
    """The peer's scores at its best threshold (by MOTA), that threshold, and its seconds per run."""
    best: tuple[dict[str, float], float, float] | None = None
    for th in PEER_THRESHOLDS:
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            t0 = time.perf_counter()
            hyp = run(steps, fps, th)
            seconds = time.perf_counter() - t0
        s = score(gt, hyp, n_frames)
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


def public_detections(path: Path, n_frames: int) -> Steps:
    """A MOTChallenge ``det.txt`` as steps; scores squashed to (0, 1) by the file's own median.

    ``s / (s + median)`` puts the file's median detection at 0.5 whatever the detector's
    units (TUD-Campus' scores run 0.1 to 133); it uses no ground truth.
    """
    det = read_mot(path)
    med = float(np.median(det.scores))
    steps: Steps = []
    for f in range(1, n_frames + 1):
        d = det.in_frame(f)
        s = np.clip(d.scores, 0, None)
        steps.append((f - 1, Detections(d.boxes, s / (s + med)), None))
    return steps


def with_features(steps: Steps, video: Path) -> Steps:
    """The same detections with appearance features taken from the video's frames."""
    out: Steps = []
    frames = dict(VideoReader(video))
    for f, d, _ in steps:
        out.append((f, d, appearance_features(frames[f], d.boxes)))
    return out


# ---------------------------------------------------------------- rows


def ours(
    steps: Steps, gt: MOTTable, n_frames: int, config: TrackerConfig | None = None
) -> tuple[dict[str, float], dict[str, float]]:
    timings: dict[str, float] = {}
    tracks = track_detections(iter(steps), tracker_config=config, timings=timings)
    return score(gt, mot_from_trajectories(tracks), n_frames), timings


def ours_online(steps: Steps, gt: MOTTable, n_frames: int) -> dict[str, float]:
    tracks = track_detections(iter(steps), offline=False)
    return score(gt, mot_from_trajectories(tracks), n_frames)


def evaluate_sequence(
    name: str, detectors: list[str], rows: list[dict[str, Any]], speed: list[dict[str, Any]]
) -> None:
    seq = SEQUENCES[name]
    gt = read_mot(seq.gt)
    n_frames = int(gt.frames.max())
    fps = seq.fps
    sources: list[tuple[str, Steps, dict[str, float], int]] = []
    for detector in detectors:
        steps, timings, n = detect_video(seq.video, detector, fps)
        sources.append((detector, steps, timings, n))
    if seq.det is not None:
        pub = with_features(public_detections(seq.det, n_frames), seq.video)
        sources.append(("public det.txt", pub, {}, n_frames))
    for source, steps, timings, n in sources:
        s, t = ours(steps, gt, n_frames)
        rows.append(
            {"sequence": name, "detections": source, "tracker": "motionmodel (online + offline)", **s}
        )
        rows.append(
            {
                "sequence": name,
                "detections": source,
                "tracker": "motionmodel (online only)",
                **ours_online(steps, gt, n_frames),
            }
        )
        for peer, fn in (("motpy 0.0.10", run_motpy), ("norfair 2.1.1", run_norfair)):
            ps, th, secs = best_of_thresholds(fn, steps, fps, gt, n_frames)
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
    seq = SEQUENCES["PETS09-S2L1"]
    runs = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = track_video(seq.video, detector=detector, fps=7.0)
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
    frames = [f for _, f in VideoReader(SEQUENCES["PETS09-S2L1"].video, stop=n)]
    t0 = time.perf_counter()
    for f in frames:
        det.detect(f)
    return n / (time.perf_counter() - t0)


def ground_plane() -> dict[str, Any]:
    seq = SEQUENCES["PETS09-S2L1"]
    cam = read_tsai_calibration(CROWD / "video/PETS09-S2L1/annotations/View_001.xml", image_scale=0.625)
    # Four image points near the corners of the walking area, their ground points from the calibration.
    img4 = np.array([[60.0, 130.0], [420.0, 110.0], [460.0, 330.0], [40.0, 340.0]])
    h4 = Homography.from_points(img4, cam.image_to_ground(img4))
    result = track_video(seq.video, detector="combined", fps=7.0)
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


def markdown(report: dict[str, Any]) -> str:
    lines = [
        "# Tracking benchmark",
        "",
        f"Machine: {report['machine']}",
        "",
        "## Accuracy (py-motmetrics, IoU 0.5)",
        "",
        "| sequence | detections | tracker | MOTA | IDF1 | IDsw | precision | recall | FP | FN |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in report["accuracy"]:
        lines.append(
            f"| {r['sequence']} | {r['detections']} | {r['tracker']} | {r['mota']:.3f} | {r['idf1']:.3f} | "
            f"{r['num_switches']:.0f} | {r['precision']:.3f} | {r['recall']:.3f} | "
            f"{r['num_false_positives']:.0f} | {r['num_misses']:.0f} |"
        )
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


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="one pipeline run instead of three")
    parser.add_argument(
        "--hog-pets",
        action="store_true",
        help="also score whole-frame HOG on all of PETS09-S2L1 (about 5 minutes)",
    )
    args = parser.parse_args(argv)
    rows: list[dict[str, Any]] = []
    speed: list[dict[str, Any]] = []
    evaluate_sequence("PETS09-S2L1", ["bgsub", "combined"] + (["hog"] if args.hog_pets else []), rows, speed)
    evaluate_sequence("TUD-Campus", ["bgsub", "combined", "hog"], rows, speed)
    repeat = 1 if args.quick else 3
    report = {
        "machine": f"{platform.machine()}, Python {platform.python_version()}, numpy {np.__version__}, "
        f"OpenCV {cv2.__version__}, 1 thread",
        "accuracy": rows,
        "speed": speed,
        "pipeline": [whole_pipeline_speed(d, repeat) for d in ("bgsub", "combined")],
        "hog_full_frame_fps": hog_full_frame_fps(),
        "ground": ground_plane(),
    }
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "bench_tracking.json").write_text(json.dumps(report, indent=1))
    text = markdown(report)
    (RESULTS / "bench_tracking.md").write_text(text)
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
