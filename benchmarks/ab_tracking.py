"""Tracking (online loop + offline pass) of the working tree against an earlier commit, in one process.

Both versions track the same detections of PETS09-S2L1 (the combined detector, run once), timed
alternately with the order swapped every round; prints each one's median and the median of the
per-round ratios new / old, and each version's MOTA / IDF1 / HOTA on those detections.

    python benchmarks/ab_tracking.py REV [--rounds N]

REV's ``libs/motionmodel`` is extracted as ``motionmodel_rev`` (as in ``ab_bvh.py``).
"""

from __future__ import annotations

import argparse
import importlib
import statistics
import sys
import tempfile
from functools import partial
from pathlib import Path
from typing import Any

from ab_bvh import alternate, extract
from bench_tracking import TUNED, detect_video, load_ground_truth

from motionmodel.io.trajectories import mot_from_trajectories
from motionmodel.tracking import pipeline as current
from motionmodel.tracking.metrics import score_tracks


def main() -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("rev")
    parser.add_argument("--rounds", type=int, default=9)
    args = parser.parse_args()
    seq = TUNED["PETS09-S2L1"]
    truth = load_ground_truth(seq)
    steps, _ = detect_video(seq, "combined")
    with tempfile.TemporaryDirectory() as tmp:
        extract(args.rev, Path(tmp))
        sys.path.insert(0, tmp)
        old = importlib.import_module("motionmodel_rev.tracking.pipeline")
        kwargs: dict[str, Any] = {"fps": seq.rate}
        calls = {
            "old": partial(old.track_detections, steps),
            "new": partial(current.track_detections, steps, **kwargs),
        }
        print(
            f"old: {args.rev}, new: working tree; PETS09-S2L1 combined, {len(steps)} frames, "
            f"{args.rounds} rounds"
        )
        for name, call in calls.items():
            s = score_tracks(truth.scored, mot_from_trajectories(call()))
            print(f"{name}: MOTA {s.clear.mota:.4f}  IDF1 {s.clear.idf1:.4f}  HOTA {s.hota.hota:.4f}")
        times, ratio = alternate(calls, args.rounds)
        o, n = statistics.median(times["old"]), statistics.median(times["new"])
        print(
            f"old {o * 1e3:.0f} ms ({len(steps) / o:.0f} frames/s)   new {n * 1e3:.0f} ms "
            f"({len(steps) / n:.0f} frames/s)   new/old {ratio:.3f}"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
