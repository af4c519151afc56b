"""Every action of the vocabulary trained from the shared Bandai takes, and the chained command's joins.

For each action: the takes and units it was trained from, whether it has few takes, its
components, and the quality report (``analysis.quality``) of one and of two units played from
the mean. Then "walk to A, then wave with the right hand, then run to B, then bow" on all of
them: every segment's and every join's quality figures (pelvis and joint acceleration p99 as
ratios to the jerkiest speed-matched training take, skating), the end at B.

    python benchmarks/actions_table.py [--out benchmarks/results/actions_table.md]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from bench_bvh import DATA

from motionmodel.analysis.quality import QualityReport
from motionmodel.core import ops
from motionmodel.io.bvh import read_bvh
from motionmodel.model.actions import train_action
from motionmodel.model.generate import generate
from motionmodel.semantics import parse
from motionmodel.semantics.planner import ModelSet, plan_motion

TAKES = {
    "walk": "walk/bandai2/*.bvh",
    "run": "run/bandai2/*.bvh",
    "dash": "run/bandai1/*dash*.bvh",
    "walk_backward": "walk/bandai1_directions/*walk-back_*.bvh",
    "sidestep_left": "walk/bandai1_directions/*walk-left_*.bvh",
    "sidestep_right": "walk/bandai1_directions/*walk-right_*.bvh",
    "walk_turn_left": "walk/bandai2_turns/*turn-left*.bvh",
    "walk_turn_right": "walk/bandai2_turns/*turn-right*.bvh",
    "stand": "misc/[bgcs]*/dataset-1_*.bvh",
    "walk_start": "walk/bandai2/*.bvh",
    "wave_right": "misc/wave/dataset-2_wave-right-hand_*.bvh",
    "wave_left": "misc/wave/dataset-2_wave-left-hand_*.bvh",
    "wave_both": "misc/wave/dataset-2_wave-both-hands_*.bvh",
    "raise_hand_right": "misc/raise-hand/*right-hand*.bvh",
    "raise_hand_left": "misc/raise-hand/*left-hand*.bvh",
    "raise_hand_both": "misc/raise-hand/*both-hands*.bvh",
    "bow": "misc/bow/*.bvh",
    "guide": "misc/guide/*.bvh",
    "respond": "misc/respond/*.bvh",
    "call": "misc/call/*.bvh",
    "bye": "misc/wave/dataset-1_bye*.bvh",
    "punch_right": "misc/punch/dataset-1_*.bvh",
    "punch_left": "misc/punch/dataset-1_*.bvh",
    "slash": "misc/slash/*.bvh",
    "kick_right": "misc/kick/*.bvh",
}
SCRIPT = "walk to A, then wave with the right hand, then run to B, then bow"
POINTS = {"A": (0.0, 3.0), "B": (4.0, 9.0)}


def row(first: str, q: QualityReport | None) -> str:
    """A table row: the given cells, then the report's verdict and figures."""
    if q is None:
        return f"| {first} | no report | | | | |"
    return (
        f"| {first} | {q.natural} | {q.pelvis_accel_ratio:.2f} | {q.joint_accel_ratio:.2f} | "
        f"{q.skating:.1%} | {q.foot_plant_residual_m:.3f} |"
    )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="benchmarks/results/actions_table.md")
    args = parser.parse_args()
    lines = [
        "| action | takes | units | few takes | m | n | one unit s "
        "| 1 unit: natural, pelvis, joints, skating | 2 units: natural, pelvis, joints |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    models = []
    for name, pattern in TAKES.items():
        clips = [read_bvh(f) for f in sorted((DATA / "mocap").glob(pattern))]
        model = train_action(clips, name)
        models.append(model)
        one, two = (generate(model, cycles=k, allow_unnatural=True).quality for k in (1, 2))
        assert one is not None and two is not None
        lines.append(
            f"| {name} | {len(clips)} | {model.info['units']} | {bool(model.info.get('few_takes'))} "
            f"| {model.m} | {model.n} | {model.duration():.2f} "
            f"| {one.natural}, {one.pelvis_accel_ratio:.2f}, {one.joint_accel_ratio:.2f}, {one.skating:.1%} "
            f"| {two.natural}, {two.pelvis_accel_ratio:.2f}, {two.joint_accel_ratio:.2f} |"
        )
        print(lines[-1], flush=True)
    model_set = ModelSet.of(models)
    plan = parse(SCRIPT, actions=model_set.playable, points=POINTS)
    (character,) = plan_motion(plan, model_set, points=POINTS).characters
    pos, _ = ops.pelvis_transforms(character.motion)
    run_end = character.timeline[2].end_frame
    lines += [
        "",
        f"{SCRIPT!r}, A = {POINTS['A']}, B = {POINTS['B']}: {character.motion.n_frames} frames; the run's "
        f"end {np.hypot(*(pos[run_end, [0, 2]] - POINTS['B'])) * 100:.1f} cm from B",
        "",
        "| segment | frames | steps | natural | pelvis | joints | skating | foot drift m |",
        "|---|---|---|---|---|---|---|---|",
    ]
    lines += [
        row(f"{e.label} | {e.start_frame}-{e.end_frame} | {e.steps}", e.quality) for e in character.timeline
    ]
    lines += [
        "",
        "| join | frame | natural | pelvis | joints | skating | foot drift m |",
        "|---|---|---|---|---|---|---|",
    ]
    lines += [row(f"{j.before} -> {j.after} | {j.frame}", j.quality) for j in character.joins]
    if character.quality is not None:
        q = character.quality
        lines.append(
            f"\nWhole output against all the models' takes: natural {q.natural}, "
            f"pelvis {q.pelvis_accel_ratio:.2f}, joints {q.joint_accel_ratio:.2f}, skating {q.skating:.1%} "
            f"(speed {q.speed_mps:.2f} m/s: "
            "the average of a run and of standing, matched to slow takes; see planner._one_kind_unnatural)"
        )
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text("\n".join(lines) + "\n")
    print("\n".join(lines[-(len(character.timeline) + len(character.joins) + 10) :]))
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
