"""Synthesis time of the working tree against an earlier commit, in one process.

Trains the same walk model (100 cycles of the Bandai walks and their mirror images) with
each version, then times both versions' ``synthesize_chain`` of 1 and 4 cycles alternately
(order swapped every round), foot clean-up included, and reports the medians and the median
per-round ratio new / old. See ab_bvh.py for why one process.

    python benchmarks/ab_synthesis.py REV [--rounds N]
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

import numpy as np
from ab_bvh import alternate, extract
from bench_bvh import DATA

CLIPS = "mocap/walk/bandai2"


def _model(package: str) -> Any:
    bvh = importlib.import_module(f"{package}.io.bvh")
    training = importlib.import_module(f"{package}.model.training")
    walk = [bvh.read_bvh(f) for f in sorted((DATA / CLIPS).glob("*.bvh"))]
    units = training.collect_units(walk + training.mirrored(walk), "walk")[:100]
    return training.train_units(units, action="walk")


def main() -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("rev")
    parser.add_argument("--rounds", type=int, default=400)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        extract(args.rev, Path(tmp))
        sys.path.insert(0, tmp)
        versions = {}
        for name, package in (("old", "motionmodel_rev"), ("new", "motionmodel")):
            synthesis = importlib.import_module(f"{package}.model.synthesis")
            versions[name] = (synthesis, _model(package))
        # Each version's own sample from the same seed (the two models are trained alike).
        samples = {name: model.sample(np.random.default_rng(0)) for name, (_, model) in versions.items()}
        print(f"old: {args.rev}, new: working tree; {args.rounds} rounds")
        for cycles in (1, 4):
            calls = {
                name: partial(synthesis.synthesize_chain, model, [synthesis.Piece(*samples[name])] * cycles)
                for name, (synthesis, model) in versions.items()
            }
            times, ratio = alternate(calls, args.rounds)
            print(
                f"{cycles} cycle(s): old {statistics.median(times['old']) * 1e3:.3f} ms"
                f"   new {statistics.median(times['new']) * 1e3:.3f} ms   new/old {ratio:.3f}"
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
