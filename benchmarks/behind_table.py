"""'walk N steps to A' with A behind, by the project's own measures (the issue's terms): for
every N x angle x distance of ``command_naturalness.behind_sweep``, the plants the project's
contact detector counts, the pelvis's miss, how the walk ends (``standing_ends.ENDS``), whether
it stands at both ends and is natural over the whole output and every join; or the refusal.

    python benchmarks/behind_table.py --models DIR   # the models command_naturalness --models trains

In-process (seconds, where the CLI sweep takes a process per row), so a change can be compared
with its base on the same models: run it again with ``PYTHONPATH`` on the base's
``libs/motionmodel/src`` (a ``git archive`` of it).
"""

from __future__ import annotations

import argparse
import glob
import math
from collections import Counter
from pathlib import Path

import numpy as np
from command_naturalness import BEHIND_ANGLES, BEHIND_DISTANCES, BEHIND_STEP_REACH_M, BEHIND_STEPS

from motionmodel.analysis.contacts import detect_contacts
from motionmodel.analysis.keyframes import foot_plants
from motionmodel.analysis.semantic_keyframes import body_tracks, standing_pose
from motionmodel.core import ops
from motionmodel.errors import CommandError
from motionmodel.semantics import parse
from motionmodel.semantics.planner import ModelSet, plan_motion


def row(models: ModelSet, n: int, angle: float, d: float) -> tuple[str, str]:
    """(kind, markdown row): kind "played" (N plants, within 2 cm, standing at both ends,
    natural), "flawed" (played but not all of that) or "refused"."""
    place = (d * math.sin(math.radians(angle)), d * math.cos(math.radians(angle)))
    head = f"| {n} | {angle:g} | {d:g} |"
    try:
        planned = plan_motion(
            parse(f"walk {n} steps to A", actions=models.playable), models, points={"A": place}
        )
    except CommandError as exc:
        return "refused", f"{head} refused: {exc.message} |"
    (character,) = planned.characters
    motion = character.motion
    plants = len(foot_plants(detect_contacts(motion)))
    pelvis, _ = ops.pelvis_transforms(motion)
    miss = float(np.hypot(*(pelvis[-1, [0, 2]] - place)))
    pose = standing_pose(body_tracks(motion))
    reports = [character.quality, *(j.quality for j in character.joins)]
    natural = all(r is None or r.natural for r in reports)
    good = plants == n and miss < 0.02 and bool(pose[0] and pose[-1]) and natural
    ratio = character.quality.pelvis_accel_ratio if character.quality is not None else float("nan")
    standing = "yes" if pose[0] and pose[-1] else "no"
    return ("played" if good else "flawed"), (
        f"{head} {plants} | {100 * miss:.1f} | {character.ends} | {standing} | "
        f"{'yes' if natural else 'no'} | {ratio:.2f} |"
    )


def main() -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("--models", required=True, help="a directory of trained models (*.npz)")
    args = parser.parse_args()
    paths = sorted(glob.glob(str(Path(args.models) / "*.npz")))
    if not paths:
        raise SystemExit(f"no models (*.npz) in {args.models}")
    models = ModelSet.load(paths)
    lines = [
        "| N | degrees | m | plants | cm from A | ends | standing at both ends | natural | pelvis p99 ratio "
        "|",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    kinds: Counter[str] = Counter()
    by_n: dict[int, Counter[str]] = {}
    for n in BEHIND_STEPS:
        for angle in BEHIND_ANGLES:
            for d in (d for d in BEHIND_DISTANCES if d <= n * BEHIND_STEP_REACH_M):
                kind, line = row(models, n, angle, d)
                kinds[kind] += 1
                by_n.setdefault(n, Counter())[kind] += 1
                lines.append(line)
    lines += ["", f"all: {dict(kinds)}"] + [f"N = {n}: {dict(c)}" for n, c in by_n.items()]
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
