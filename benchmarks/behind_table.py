"""'walk N steps to A' with A behind, by the project's own measures (the issue's terms): for
every N x angle x distance of ``command_naturalness.behind_sweep``, the plants the project's
contact detector counts, the pelvis's miss, how the walk ends (``standing_ends.ENDS``), whether
it stands at both ends and is natural over the whole output and every join, and how still its
first 0.3 s is (the grid's measure, ``steps_reach_grid``); or the refusal.

    python benchmarks/behind_table.py --models DIR   # the models command_naturalness --models trains

In-process (seconds, where the CLI sweep takes a process per row), so a change can be compared
with its base on the same models: run it again with ``PYTHONPATH`` on the base's
``libs/motionmodel/src`` (a ``git archive`` of it).
"""

from __future__ import annotations

import argparse
import glob
import math
import tempfile
from collections import Counter
from pathlib import Path

import numpy as np
from command_naturalness import BEHIND_ANGLES, BEHIND_DISTANCES, BEHIND_STEP_REACH_M, BEHIND_STEPS, Body

from motionmodel.analysis.contacts import detect_contacts
from motionmodel.analysis.keyframes import foot_plants
from motionmodel.analysis.semantic_keyframes import body_tracks, standing_pose
from motionmodel.core import ops
from motionmodel.core.motion import Motion
from motionmodel.errors import CommandError
from motionmodel.io.formats import write_motion
from motionmodel.semantics import parse
from motionmodel.semantics.planner import ModelSet, plan_motion


def row(models: ModelSet, n: int, angle: float, d: float) -> tuple[str, str, float | None]:
    """(kind, markdown row, fastest joint over the first 0.3 s): kind "played" (N plants,
    within 2 cm, standing at both ends, natural), "flawed" (played but not all of that) or
    "refused" (no speed)."""
    place = (d * math.sin(math.radians(angle)), d * math.cos(math.radians(angle)))
    head = f"| {n} | {angle:g} | {d:g} |"
    try:
        planned = plan_motion(
            parse(f"walk {n} steps to A", actions=models.playable), models, points={"A": place}
        )
    except CommandError as exc:
        return "refused", f"{head} refused: {exc.message} |", None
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
    still = still_at_start(motion)
    line = (
        f"{head} {plants} | {100 * miss:.1f} | {character.ends} | {standing} | "
        f"{'yes' if natural else 'no'} | {ratio:.2f} | {still:.2f} |"
    )
    return ("played" if good else "flawed"), line, still


def still_at_start(motion: Motion) -> float:
    """The fastest joint over the first 0.3 s, m/s, as the grid measures it (the BVH read back
    by bvhio, ``command_naturalness.Body.still_at_ends``)."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "behind.bvh"
        write_motion(motion, out)
        return Body.read(out).still_at_ends()[0]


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
        "| fastest joint over the first 0.3 s (m/s) |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    kinds: Counter[str] = Counter()
    by_n: dict[int, Counter[str]] = {}
    stills: list[float] = []
    for n in BEHIND_STEPS:
        for angle in BEHIND_ANGLES:
            for d in (d for d in BEHIND_DISTANCES if d <= n * BEHIND_STEP_REACH_M):
                kind, line, still = row(models, n, angle, d)
                stills += [still] if kind == "played" and still is not None else []
                kinds[kind] += 1
                by_n.setdefault(n, Counter())[kind] += 1
                lines.append(line)
    lines += ["", f"all: {dict(kinds)}"] + [f"N = {n}: {dict(c)}" for n, c in by_n.items()]
    if stills:
        lines.append(
            f"played: fastest joint over the first 0.3 s {min(stills):.2f}-{max(stills):.2f} m/s, "
            f"median {float(np.median(stills)):.2f}"
        )
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
