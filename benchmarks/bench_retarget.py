"""Retargeting speed: time per frame of ``retarget`` beside the forward kinematics of its output.

The floor is one ``forward_kinematics_full`` of the retargeted motion (what any consumer of
the result pays to place its joints), timed alternately with ``retarget`` in one process so a
slow spell of the shared machine lands on both. Each case also reports where the time goes
(matching, pose transfer, limb IK, foot hold), measured the same alternating way against the
same floor, and the accuracy the tests hold it to: the worst hand, foot or head distance from
the source's scaled (`retarget.check.effector_errors`), in % of the target's leg length.

No Python library on PyPI retargets BVH motion between human skeleton families (the
"retarget" packages there are robot-hand and robot-arm solvers), so the floor is the peer.

    python benchmarks/bench_retarget.py [--repeat N]
"""

from __future__ import annotations

import argparse
import json
import os
from functools import partial
from typing import Any

import numpy as np
from bench_bvh import DATA, RESULTS, paired_median_ms

from motionmodel.core.kinematics import forward_kinematics_full
from motionmodel.core.motion import Motion
from motionmodel.io.bvh import read_bvh
from motionmodel.retarget import correspond, read_rig, retarget
from motionmodel.retarget.check import effector_errors
from motionmodel.retarget.cleanup import keep_planted, reach_effectors
from motionmodel.retarget.rig import Rig
from motionmodel.retarget.transfer import RestFrames, transfer

WALK = "mocap/walk/bandai2/dataset-2_walk_normal_001.bvh"
CASES = {
    "Bandai walk -> CMU (31 j)": (WALK, "mocap/walk/cmu_cgspeed/02_01.bvh"),
    "Bandai walk -> iClone (100 j)": (WALK, "mocap/walk/cmu07_iclone/007_02.bvh"),
    "Bandai walk -> Mixamo (55 j)": (WALK, "mocap/misc/parser_tests/test_freebvh.bvh"),
    "iClone pick-up -> Bandai (22 j)": ("mocap/misc/pickup/002_06_iclone.bvh", WALK),
}


def stages(source: Motion, rig: Rig) -> dict[str, Any]:
    """The four stages of `retarget` as separate calls, each with what it needs precomputed."""
    match = correspond(source.skeleton, rig.skeleton)
    moved = transfer(source, rig, match)
    reached = reach_effectors(moved, match, source.skeleton, rig)
    return {
        "match": partial(correspond, source.skeleton, rig.skeleton),
        "transfer": partial(transfer, source, rig, match),
        "limb IK": partial(reach_effectors, moved, match, source.skeleton, rig),
        "foot hold": partial(keep_planted, reached, source, match, moved.source_positions),
    }


def measure(label: str, source_path: str, rig_path: str, repeat: int) -> dict[str, Any]:
    source, rig = read_bvh(DATA / source_path), read_rig(DATA / rig_path)
    out = retarget(source, rig)
    floor = partial(forward_kinematics_full, out)
    floor_ms, total_ms = paired_median_ms(floor, partial(retarget, source, rig), repeat)
    parts = {name: paired_median_ms(floor, fn, repeat) for name, fn in stages(source, rig).items()}
    match = correspond(source.skeleton, rig.skeleton)
    leg = RestFrames.of(rig, {r: t for r, (_, t) in match.roles.items()}).leg_length
    worst = max(float(e.max()) for e in effector_errors(source, out, match, rig).values()) / leg
    n = source.n_frames
    return {
        "case": label,
        "frames": n,
        "target_joints": rig.skeleton.n_joints,
        "retarget_ms": total_ms,
        "fk_floor_ms": floor_ms,
        "retarget_us_per_frame": total_ms * 1e3 / n,
        "fk_us_per_frame": floor_ms * 1e3 / n,
        "retarget_vs_fk": total_ms / floor_ms,
        "stages_vs_fk": {name: ms / fl for name, (fl, ms) in parts.items()},
        "worst_effector_pct_of_leg": 100.0 * worst,
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("--repeat", type=int, default=9)
    args = parser.parse_args()
    print(f"cores: {os.cpu_count()}, repeat: {args.repeat}, numpy {np.__version__}")
    rows = [measure(label, src, rig, args.repeat) for label, (src, rig) in CASES.items()]
    header = f"{'case':34s} {'frames':>6s} {'us/frame':>9s} {'FK us/fr':>9s} {'x FK':>6s}"
    print(f"{header}  stages (x FK)  worst end")
    for r in rows:
        stage_text = " ".join(f"{k} {v:.1f}" for k, v in r["stages_vs_fk"].items())
        print(
            f"{r['case']:34s} {r['frames']:6d} {r['retarget_us_per_frame']:9.1f} {r['fk_us_per_frame']:9.1f} "
            f"{r['retarget_vs_fk']:6.1f}  {stage_text}  {r['worst_effector_pct_of_leg']:.2f}% of leg"
        )
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "retarget.json").write_text(json.dumps(rows, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
