"""Where our tracker goes wrong on one benchmark row: per track, its false positives and where they
came from (a detection, the look-back, a filled gap), every identity switch, and misses per person.

Scored as ``bench_tracking.py`` scores (py-motmetrics at IoU 0.5, MOT17 distractors dropped).

    python benchmarks/tracking_errors.py "PETS09-S3MF1" bgsub
"""

from __future__ import annotations

import argparse
import sys
from collections import Counter

import numpy as np
from bench_tracking import HELD_OUT, TUNED, drop_distractor_hits, sources

from motionmodel.io.trajectories import Trajectory, mot_from_trajectories
from motionmodel.tracking.boxes import iou_matrix
from motionmodel.tracking.offline import OfflineConfig
from motionmodel.tracking.pipeline import track_detections


def box_origins(tracks: list[Trajectory], without_look_back: list[Trajectory]) -> dict[tuple[int, int], str]:
    """(track id, 1-based frame) -> ``detected``, ``look-back`` or ``filled``.

    The look-back only grows a track's start, so a track is found again without it by its last box.
    """
    by_end = {
        (int(t.frames[-1]), tuple(np.round(t.boxes[-1], 3))): t
        for t in without_look_back
        if t.boxes is not None
    }
    out = {}
    for t in tracks:
        assert t.boxes is not None and t.interpolated is not None
        plain = by_end.get((int(t.frames[-1]), tuple(np.round(t.boxes[-1], 3))))
        first = int(plain.frames[0]) if plain is not None else int(t.frames[0])
        for f, filled in zip(t.frames.tolist(), t.interpolated.tolist(), strict=True):
            out[(t.id, f + 1)] = "filled" if filled else ("look-back" if f < first else "detected")
    return out


def main(argv: list[str] | None = None) -> int:
    import motmetrics as mmetrics

    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("sequence", choices=sorted({**TUNED, **HELD_OUT}))
    parser.add_argument(
        "detections", help="bgsub, combined, 'public det.txt' or 'public det.txt, s/(s+median)'"
    )
    args = parser.parse_args(argv)
    seq = {**TUNED, **HELD_OUT}[args.sequence]
    rows = sources(args.sequence, seq, args.detections)
    if not rows:
        parser.error(f"{args.sequence} has no {args.detections!r} detections")
    _, steps, truth = rows[0]
    tracks = track_detections(iter(steps), fps=seq.rate)
    plain = track_detections(iter(steps), fps=seq.rate, offline_config=OfflineConfig(extension=None))
    origin = box_origins(tracks, plain)
    hyp = drop_distractor_hits(truth, mot_from_trajectories(tracks))
    acc = mmetrics.MOTAccumulator(auto_id=True)
    for f in range(1, truth.n_frames + 1):
        g, h = truth.scored.in_frame(f), hyp.in_frame(f)
        dist = 1.0 - iou_matrix(g.boxes, h.boxes)
        dist[dist > 0.5] = np.nan
        acc.update(g.ids.tolist(), h.ids.tolist(), dist)
    ev = acc.mot_events.reset_index()
    ev["frame"] = ev.FrameId + 1
    fp, miss = ev[ev.Type == "FP"], ev[ev.Type == "MISS"]
    matched = ev[ev.Type.isin(["MATCH", "SWITCH"])]
    print(f"{args.sequence} / {args.detections} at {seq.rate:g} frames/s: {len(tracks)} tracks")
    print("boxes by origin:", dict(Counter(origin.values())))
    print(
        "false positives by origin:",
        dict(Counter(origin.get((int(r.HId), int(r.frame)), "?") for r in fp.itertuples())),
    )
    for hid, g in fp.groupby("HId"):
        kinds = Counter(origin.get((int(hid), int(f)), "?") for f in g.frame)
        print(
            f"  track {int(hid)}: {len(g)} false ({dict(kinds)}), {int((matched.HId == hid).sum())} matched, "
            f"frames {int(g.frame.min())}-{int(g.frame.max())}"
        )
    print("identity switches:")
    last: dict[int, int] = {}
    for r in matched.sort_values("FrameId").itertuples():
        if r.Type == "SWITCH":
            before = last.get(int(r.OId))
            print(f"  frame {int(r.frame)}: person {int(r.OId)} from track {before} to {int(r.HId)}")
        last[int(r.OId)] = int(r.HId)
    print("misses per person:")
    for oid, g in miss.groupby("OId"):
        n_seen = int((truth.scored.ids == oid).sum())
        print(f"  person {int(oid)}: {len(g)} of {n_seen}, frames {g.frame.tolist()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
