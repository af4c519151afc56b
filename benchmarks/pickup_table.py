"""The pick-up's figures: the iClone take on the Bandai skeleton, its unit, and "pick up the
object at B" for places ahead, to either side and behind (hand miss before and after the reach,
the reach's added hand acceleration, the joins' and segments' quality ratios, skating).

    python benchmarks/pickup_table.py
"""

from __future__ import annotations

import glob
from typing import Any

import numpy as np
from bench_bvh import DATA

from motionmodel.analysis.measurements import skating_ratio
from motionmodel.analysis.semantic_keyframes import body_tracks, grasps, standing_pose
from motionmodel.core.kinematics import forward_kinematics
from motionmodel.core.motion import Motion
from motionmodel.core.ops import resample
from motionmodel.io.bvh import read_bvh
from motionmodel.model.actions import train_action
from motionmodel.model.generate import generate
from motionmodel.model.training import collect_units, train_units
from motionmodel.retarget import correspond, retarget
from motionmodel.retarget.check import effector_errors
from motionmodel.retarget.twists import twists_like
from motionmodel.semantics import parse, pickup
from motionmodel.semantics.planner import ModelSet, plan_motion

MOCAP = DATA / "mocap"
PLACES = {"ahead": (0.0, 3.0), "right": (-3.0, 0.5), "left": (3.0, 0.5), "behind": (-2.0, -4.0)}


def hand_accel(motion: Motion, hand: int) -> np.ndarray:
    p = forward_kinematics(motion)[:, hand]
    return np.linalg.norm(np.diff(p, 2, axis=0), axis=-1) * motion.fps**2


def main() -> None:
    walk = read_bvh(MOCAP / "walk/bandai2/dataset-2_walk_normal_001.bvh")
    source = read_bvh(MOCAP / "misc/pickup/002_06_iclone.bvh")
    moved = retarget(source, walk.skeleton)
    errors = effector_errors(source, moved, correspond(source.skeleton, walk.skeleton))
    print(
        "retarget, worst effector error (cm):", {k: round(100 * float(v.max()), 1) for k, v in errors.items()}
    )
    print(f"skating: source {skating_ratio(source):.4f}, on Bandai {skating_ratio(moved):.4f}")
    take = twists_like(resample(moved, walk.fps), walk).with_arrays(name="002_06_bandai")
    found = grasps(body_tracks(take))
    print("grasps (frame, side, wrist height m):", [(g.frame, g.side, round(g.value, 3)) for g in found])
    model = train_action([take], "pickup")
    played = generate(model)
    q = played.quality.to_dict() if played.quality else {}
    print(
        f"pick_up: {model.info['units']} unit, m={model.m}, n={model.n}, {model.duration():.2f} s, "
        f"few_takes={model.info['few_takes']}; played: pelvis {q.get('pelvis_accel_ratio')}, "
        f"joints {q.get('joint_accel_ratio')} of the takes', skating {q.get('skating')}"
    )
    walks = [read_bvh(f) for f in sorted(glob.glob(str(MOCAP / "walk/bandai2/*.bvh")))]
    stands = [read_bvh(f) for f in sorted(glob.glob(str(MOCAP / "misc/[bgcs]*/dataset-1_*.bvh")))]
    starts = [read_bvh(f) for f in sorted(glob.glob(str(MOCAP / "walk/bandai2/dataset-2_walk_normal_*.bvh")))]
    models = ModelSet.of(
        [
            train_units(collect_units(walks, "walk"), action="walk", takes=walks),
            train_action(stands, "stand"),
            train_action(starts, "walk_start"),
            model,
        ]
    )
    hand = walk.skeleton.index("Hand_R")
    solve = pickup.reach_object
    seen: dict[str, Any] = {}
    for where, place in PLACES.items():

        def spy(
            motion: Motion, grasp: pickup.Grasp, frame: int, lo: int, hi: int, target: np.ndarray
        ) -> Motion:
            out = solve(motion, grasp, frame, lo, hi, target)
            seen.update(before=motion, after=out, frame=frame, target=target)
            seen["window"] = pickup.reach_weights(motion.n_frames, frame, motion.fps, lo, hi) > 0
            return out

        pickup.reach_object = spy
        points = {"B": place}
        (character,) = plan_motion(
            parse("pick up the object at B", actions=models.playable, points=points), models, points=points
        ).characters
        pickup.reach_object = solve
        f, target = seen["frame"], seen["target"]
        miss = [
            float(np.linalg.norm(forward_kinematics(seen[k])[f, hand] - target)) for k in ("before", "after")
        ]
        inside = np.nonzero(seen["window"][1:-1])[0]
        added = (hand_accel(seen["after"], hand) - hand_accel(seen["before"], hand))[inside].max()
        pose = standing_pose(body_tracks(character.motion))
        joins = [
            (
                j.after[:12],
                j.quality.to_dict()["pelvis_accel_ratio"],
                j.quality.to_dict()["joint_accel_ratio"],
            )
            for j in character.joins
            if j.quality is not None
        ]
        print(
            f"{where} {place}: hand from B {100 * miss[0]:.1f} cm before the reach, "
            f"{100 * miss[1]:.2f} after; the reach adds at most {added:.2f} m/s2 to the hand; standing "
            f"at the ends {bool(pose[0])} {bool(pose[-1])}; skating {skating_ratio(character.motion):.4f}; "
            f"joins (pelvis, joints): {joins}"
        )


if __name__ == "__main__":
    main()
