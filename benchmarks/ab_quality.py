"""The quality report's cost beside the synthesis it judges and against an earlier commit's, in one process.

Issue 10 asks for a report under 0.2 of synthesis time. The machines here change speed 2-5x
within minutes, so every figure is a median of per-round ratios of calls timed alternately
(order reversed every round, ``ab_bvh.alternate``): synthesis of N cycles of a walk model's
mean, the working tree's ``quality_report`` of that output, and REV's (extracted as the
package ``motionmodel_rev`` by ``ab_bvh.extract``) on the same motions and the same
reference. Both reports are checked equal before timing.

    python benchmarks/ab_quality.py REV [--rounds N] [--takes GLOB]
"""

from __future__ import annotations

import argparse
import importlib
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path

import numpy as np
from ab_bvh import alternate, extract
from bench_bvh import DATA

from motionmodel.analysis.quality import quality_report
from motionmodel.io.bvh import read_bvh
from motionmodel.model.synthesis import Piece, synthesize_chain
from motionmodel.model.training import collect_units, train_units


def main() -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("rev", help="the commit whose quality_report is 'old'")
    parser.add_argument("--rounds", type=int, default=301)
    parser.add_argument("--takes", default="*.bvh", help="Bandai walks (walk/bandai2) to train on")
    args = parser.parse_args()
    files = sorted((DATA / "mocap" / "walk" / "bandai2").glob(args.takes))
    if not files:
        print(f"no takes match {args.takes} in {DATA / 'mocap' / 'walk' / 'bandai2'}", file=sys.stderr)
        return 1
    start = time.perf_counter()
    clips = [read_bvh(f) for f in files]
    model = train_units(collect_units(clips, "walk"), action="walk", takes=clips)
    reference = model.quality_reference
    assert reference is not None
    print(f"walk model from {len(clips)} takes in {time.perf_counter() - start:.0f} s; {args.rounds} rounds")
    alpha, beta = model.split(np.zeros(model.n_parameters))
    with tempfile.TemporaryDirectory() as tmp:
        extract(args.rev, Path(tmp))
        sys.path.insert(0, tmp)
        old = importlib.import_module("motionmodel_rev.analysis.quality")
        old_reference = old.QualityReference.from_dict(reference.to_dict())
        for cycles in (1, 4):
            pieces = [Piece(alpha, beta)] * cycles
            motions = synthesize_chain(model, pieces)
            new_report, old_report = (
                quality_report(motions, reference),
                old.quality_report(motions, old_reference),
            )
            if new_report.to_dict() != old_report.to_dict():
                print(
                    f"{cycles} cycles: reports differ:\n new {new_report}\n old {old_report}", file=sys.stderr
                )
                return 1
            calls: dict[str, Callable[[], object]] = {
                "synthesis": partial(synthesize_chain, model, pieces),
                "new": partial(quality_report, motions, reference),
                "old": partial(old.quality_report, motions, old_reference),
            }
            times, new_over_old = alternate(calls, args.rounds)
            s = times["synthesis"]
            per_round = {
                k: statistics.median(t / u for t, u in zip(times[k], s, strict=True)) for k in ("new", "old")
            }
            ms = {k: 1e3 * statistics.median(v) for k, v in times.items()}
            print(
                f"{cycles} cycle(s), {motions[0].n_frames} frames: synthesis {ms['synthesis']:.3f} ms, "
                f"report new {ms['new']:.3f} ms ({per_round['new']:.3f}x synthesis), "
                f"old {ms['old']:.3f} ms ({per_round['old']:.3f}x); new/old {new_over_old:.3f}"
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
