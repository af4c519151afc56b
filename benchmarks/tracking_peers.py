"""The peer trackers of bench_tracking.py, run inside .venv-peers (``make bench-peers``) on given detections.

Reads one JSON document on standard input::

    {"cases": [{"key": str, "fps": float, "width": int, "height": int, "n_frames": int,
                "frames": [0-based frame per box], "boxes": [[left, top, width, height]], "scores": [...]}]}

and writes ``{"versions": {...}, "results": {key: {peer: {"rows": [[frame, id, l, t, w, h]],
"seconds": float}}}}`` to standard output. Every peer is built on its defaults with only its frame
rate set (where it has one), and is given every frame's detections in order, the same for all.
``seconds`` is the tracking loop alone (the calls to ``update``), not building the tracker.

Static cameras: BoT-SORT's camera-motion compensation needs the image and is skipped when none is
given (trackers 2.6.1 says so in its docstring); the boxmot trackers get a black image of the
frame's size, which motion-only ByteTrack and OC-SORT use for nothing but its dimensions.
"""

from __future__ import annotations

import contextlib
import io
import json
import logging
import sys
import time
import warnings
from collections.abc import Callable
from importlib.metadata import version
from typing import Any

import numpy as np

Rows = list[list[float]]


def _xyxy(boxes: np.ndarray) -> np.ndarray:
    return np.concatenate([boxes[:, :2], boxes[:, :2] + boxes[:, 2:]], axis=1)


def _per_frame(case: dict[str, Any]) -> list[tuple[np.ndarray, np.ndarray]]:
    frames = np.asarray(case["frames"], dtype=np.int64)
    boxes = np.asarray(case["boxes"], dtype=np.float64).reshape(-1, 4)
    scores = np.asarray(case["scores"], dtype=np.float64)
    return [(boxes[frames == f], scores[frames == f]) for f in range(case["n_frames"])]


def _run_supervision_like(make: Callable[[], Any], method: str, case: dict[str, Any]) -> tuple[Rows, float]:
    import supervision as sv

    tracker = make()
    update = getattr(tracker, method)
    rows: Rows = []
    seconds = 0.0
    for f, (boxes, scores) in enumerate(_per_frame(case)):
        dets = sv.Detections(
            xyxy=_xyxy(boxes).astype(np.float32),
            confidence=scores.astype(np.float32),
            class_id=np.zeros(len(boxes), dtype=int),
        )
        t0 = time.perf_counter()
        out = update(dets)
        seconds += time.perf_counter() - t0
        if out.tracker_id is None:
            continue
        for xyxy, tid in zip(out.xyxy, out.tracker_id, strict=True):
            if tid < 0:
                continue
            x1, y1, x2, y2 = (float(v) for v in xyxy)
            rows.append([f, int(tid), x1, y1, x2 - x1, y2 - y1])
    return rows, seconds


def _run_boxmot(make: Callable[[], Any], case: dict[str, Any]) -> tuple[Rows, float]:
    tracker = make()
    image = np.zeros((case["height"], case["width"], 3), dtype=np.uint8)
    rows: Rows = []
    seconds = 0.0
    for f, (boxes, scores) in enumerate(_per_frame(case)):
        dets = np.concatenate([_xyxy(boxes), scores[:, None], np.zeros((len(boxes), 1))], axis=1)
        t0 = time.perf_counter()
        out = np.asarray(tracker.update(dets.astype(np.float32), image))
        seconds += time.perf_counter() - t0
        # (M, 8) rows: x1, y1, x2, y2, id, confidence, class, detection index.
        for r in out.reshape(-1, out.shape[-1]) if out.size else ():
            x1, y1, x2, y2, tid = (float(v) for v in r[:5])
            rows.append([f, int(tid), x1, y1, x2 - x1, y2 - y1])
    return rows, seconds


def peers(fps: float) -> dict[str, Callable[[dict[str, Any]], tuple[Rows, float]]]:
    """Name -> runner, each tracker on its defaults with its frame rate set."""
    import supervision as sv
    import trackers
    from boxmot import ByteTrack as BoxmotByteTrack
    from boxmot import OcSort as BoxmotOcSort

    sv_v, tr_v, bx_v = version("supervision"), version("trackers"), version("boxmot")

    def tr(cls: Any) -> Callable[[dict[str, Any]], tuple[Rows, float]]:
        return lambda case: _run_supervision_like(lambda: cls(frame_rate=fps), "update", case)

    return {
        f"supervision {sv_v} ByteTrack": lambda case: _run_supervision_like(
            lambda: sv.ByteTrack(frame_rate=round(fps)), "update_with_detections", case
        ),
        f"trackers {tr_v} SORT": tr(trackers.SORTTracker),
        f"trackers {tr_v} ByteTrack": tr(trackers.ByteTrackTracker),
        f"trackers {tr_v} OC-SORT": tr(trackers.OCSORTTracker),
        f"trackers {tr_v} BoT-SORT": tr(trackers.BoTSORTTracker),
        f"boxmot {bx_v} ByteTrack": lambda case: _run_boxmot(
            lambda: BoxmotByteTrack(frame_rate=round(fps)), case
        ),
        # boxmot's OcSort has no frame-rate setting: its defaults count frames.
        f"boxmot {bx_v} OcSort": lambda case: _run_boxmot(BoxmotOcSort, case),
    }


def main() -> int:
    logging.disable(logging.WARNING)
    warnings.simplefilter("ignore")
    request = json.load(sys.stdin)
    results: dict[str, Any] = {}
    for case in request["cases"]:
        out: dict[str, Any] = {}
        for name, run in peers(float(case["fps"])).items():
            with contextlib.redirect_stdout(io.StringIO()):
                rows, seconds = run(case)
            out[name] = {"rows": rows, "seconds": seconds}
        results[case["key"]] = out
    versions = {p: version(p) for p in ("supervision", "trackers", "boxmot", "trackeval", "numpy")}
    json.dump({"versions": versions, "results": results}, sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main())
