"""Planted toes that skate, in command outputs beside the real takes, as an outside reader sees them.

Every played cell of the "walk N steps to A" grid (``steps_reach_grid``), of the sweep behind
(``command_naturalness.behind_sweep``) and every script of ``command_naturalness.SCRIPTS`` is
planned by the library in this process, written as BVH, read back by bvhio and measured by
``command_naturalness.Body.plant_slides``: per plant of either toe (within 4 cm of its floor and
slower than 0.4 m/s), the farthest it moves over the ground from where the plant began. The
real takes the segments come from get the same measure. Each group reports its plants' median,
p90 and worst, so one figure cannot hide the rest; each synthesised plant is put down to the
piece of the output it begins in (the start, the gait, the closing onto the idle, the turn on
the spot) or to a join when it is planted across one.

    python benchmarks/plant_slides.py --models DIR [--only grid|behind|scripts|real]
                                      [--out benchmarks/results/plant_slides.md]
"""

from __future__ import annotations

import argparse
import glob
import math
from collections import defaultdict
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from command_naturalness import (
    BEHIND_ANGLES,
    BEHIND_DISTANCES,
    BEHIND_STEP_REACH_M,
    BEHIND_STEPS,
    COMPARE,
    DATA,
    SCRIPTS,
    TAKES,
    Body,
    train,
    write_report,
)
from steps_reach_grid import DIRECTIONS, distances

if TYPE_CHECKING:
    from motionmodel.semantics.planner import CharacterMotion, ModelSet

REAL = {
    "walk": COMPARE["walk"],
    "run": COMPARE["run"],
    "turning walks": "walk/bandai2_turns/*normal*.bvh",
    "guide (turn)": TAKES["turn_left"],
    "standing": TAKES["stand"],
    "wave": TAKES["wave_right"],
    "bow": TAKES["bow"],
}
"""The real takes the segments come from, by what they are."""


LEGS = ("LowerLeg_L", "Foot_L", "Toes_L", "LowerLeg_R", "Foot_R", "Toes_R")
"""The joints the leg clean-up moves: a pop of the knee IK shows in their acceleration."""


@dataclass(frozen=True)
class Output:
    """One played output: its plants and its legs' acceleration (m/s2, finite differences)."""

    plants: list[Plant]
    leg_acc: np.ndarray


def leg_acceleration(body: Body, path: Path) -> np.ndarray:
    """Per frame and ``LEGS`` joint, the acceleration of ``body`` (read from ``path``), m/s2."""
    lines = path.read_text().splitlines()
    names = [line.split()[-1] for line in lines if line.strip().startswith(("ROOT", "JOINT"))]
    return body.accel()[:, [names.index(n) for n in LEGS]]


def legs_line(accelerations: list[np.ndarray]) -> str:
    """The legs' acceleration p99 and largest, pooled over outputs or takes."""
    acc = np.concatenate([a.ravel() for a in accelerations])
    p = np.percentile(acc, 99)
    return f"legs (knees, ankles, toes) acceleration p99 {p:.1f} m/s2, largest {acc.max():.0f}"


@dataclass(frozen=True)
class Plant:
    """One planted toe of one output: its slide (m) and the piece it is put down to."""

    where: str
    piece: str
    frame: int
    slide: float


def real_takes(pattern: str) -> tuple[list[float], list[np.ndarray]]:
    """The takes' plant slides (m) and legs' accelerations."""
    paths = [Path(p) for p in sorted(glob.glob(str(DATA / "mocap" / pattern)))]
    bodies = [Body.read(p) for p in paths]
    slides = [s for b in bodies for *_, s in b.plant_slides()]
    return slides, [leg_acceleration(b, p) for b, p in zip(bodies, paths, strict=True)]


def piece_kind(label: str) -> str:
    """The kind of piece a timeline or join label names."""
    if label.startswith("start to"):
        return "start"
    if "turning toward" in label or label.startswith("turn"):
        return "turn on the spot"
    if label == "stand":
        return "closing / idle"
    if "last steps" in label:
        return "run slowing to a walk"
    return "gait / action: " + label.split(" ")[0]


def pieces_of(character: CharacterMotion) -> list[tuple[int, str]]:
    """(first frame, kind) of each piece of a played character, in order."""
    if not character.joins:
        return [(0, piece_kind(character.timeline[0].label))]
    first = character.joins[0].before
    short = len(character.joins) == 1 and (character.timeline[0].steps or 0) <= 3
    # One to three steps are played from the start model alone, then close onto the idle.
    out = [(0, "start: one to three steps" if short else piece_kind(first))]
    out += [(j.frame, piece_kind(j.after)) for j in character.joins]
    return out


def plants_of(character: CharacterMotion, body: Body, where: str, near_s: float = 0.2) -> list[Plant]:
    """Every plant of ``body`` (the character's output read back), with the piece it begins in,
    or "join" when it is planted across a join or within ``near_s`` of one."""
    pieces = pieces_of(character)
    near = round(near_s * body.fps)
    joins = [j.frame for j in character.joins]
    out = []
    for _, a, b, slide in body.plant_slides():
        across = [f for f in joins if a - near <= f < b + near]
        if across:
            kind = f"join {pieces_of_join(character, across[0])}"
        else:
            kind = [k for f, k in pieces if f <= a][-1]
        out.append(Plant(where, kind, a, slide))
    return out


def pieces_of_join(character: CharacterMotion, frame: int) -> str:
    j = next(j for j in character.joins if j.frame == frame)
    return f"{piece_kind(j.before).split(':')[0]} -> {piece_kind(j.after).split(':')[0]}"


def played(
    models: ModelSet, script: str, points: dict[str, tuple[float, float]], out: Path
) -> Iterator[Output]:
    """Each character's output of one played script (none when it is refused)."""
    from motionmodel.errors import CommandError
    from motionmodel.io.formats import write_motion
    from motionmodel.semantics import parse
    from motionmodel.semantics.planner import plan_motion

    plan = parse(script, actions=models.playable, points=points)
    try:
        result = plan_motion(plan, models, points=points)
    except CommandError:
        return
    for character in result.characters:
        write_motion(character.motion, out)
        body = Body.read(out)
        yield Output(plants_of(character, body, f"{script} {points}"), leg_acceleration(body, out))


def grid(models: ModelSet, work: Path) -> Iterator[Output]:
    for n in range(1, 11):
        for angle in DIRECTIONS.values():
            for d in distances(n):
                a = math.radians(angle)
                yield from played(
                    models, f"walk {n} steps to A", {"A": (d * math.sin(a), d * math.cos(a))}, work / "g.bvh"
                )


def behind(models: ModelSet, work: Path) -> Iterator[Output]:
    for n in BEHIND_STEPS:
        for angle in BEHIND_ANGLES:
            for d in (d for d in BEHIND_DISTANCES if d <= n * BEHIND_STEP_REACH_M):
                a = math.radians(angle)
                yield from played(
                    models, f"walk {n} steps to A", {"A": (d * math.sin(a), d * math.cos(a))}, work / "b.bvh"
                )


def scripts(models: ModelSet, work: Path) -> Iterator[Output]:
    for _, script, points in SCRIPTS:
        xz = {k: (float(v.split(",")[0]), float(v.split(",")[1])) for k, v in points.items()}
        yield from played(models, script, xz, work / "s.bvh")


def figures(slides: list[float]) -> str:
    cm = 100 * np.asarray(slides)
    if not cm.size:
        return "| 0 | - | - | - |"
    return f"| {cm.size} | {np.median(cm):.1f} | {np.percentile(cm, 90):.1f} | {cm.max():.1f} |"


def report(name: str, outputs: list[Output], real_worst: float) -> list[str]:
    plants = [p for o in outputs for p in o.plants]
    lines = [
        f"### {name}",
        "",
        f"{len(outputs)} outputs played; {legs_line([o.leg_acc for o in outputs])}.",
        "",
        "| piece | plants | median (cm) | p90 (cm) | worst (cm) |",
        "|---|---|---|---|---|",
    ]
    lines.append("| all " + figures([p.slide for p in plants]))
    by_piece: dict[str, list[float]] = defaultdict(list)
    for p in plants:
        by_piece[p.piece].append(p.slide)
    for piece, slides in sorted(by_piece.items(), key=lambda kv: -max(kv[1])):
        lines.append(f"| {piece} " + figures(slides))
    over = sorted((p for p in plants if p.slide > real_worst), key=lambda p: -p.slide)
    lines += ["", f"{len(over)} plants slide farther than the real walks' worst ({100 * real_worst:.1f} cm)"]
    lines += [f"- {100 * p.slide:.1f} cm: {p.where}, frame {p.frame}, {p.piece}" for p in over[:8]]
    return [*lines, ""]


def main() -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument(
        "--models", required=True, help="train the models into this directory, or reuse those there"
    )
    parser.add_argument("--only", choices=("grid", "behind", "scripts", "real"), action="append")
    parser.add_argument("--out", default=str(Path(__file__).parent / "results" / "plant_slides.md"))
    args = parser.parse_args()
    from motionmodel.semantics.planner import ModelSet

    kept = Path(args.models)
    kept.mkdir(parents=True, exist_ok=True)
    models = ModelSet.load(train(kept))
    groups = args.only or ["real", "grid", "behind", "scripts"]
    lines = ["# Planted toe slides (bvhio, command_naturalness.Body.plant_slides)", ""]
    real = {name: real_takes(pattern) for name, pattern in REAL.items()}
    walk_worst = max(real["walk"][0])
    if "real" in groups:
        lines += [
            "## Real takes",
            "",
            "| takes | plants | median (cm) | p90 (cm) | worst (cm) | legs |",
            "|---|---|---|---|---|---|",
        ]
        lines += [f"| {name} " + figures(s) + f" {legs_line(a)} |" for name, (s, a) in real.items()]
        lines.append("")
    work = kept / "plant_slides_work"
    work.mkdir(exist_ok=True)
    for name, run in (("grid", grid), ("behind", behind), ("scripts", scripts)):
        if name in groups:
            lines += report(name, list(run(models, work)), walk_worst)
            print("\n".join(lines), flush=True)
    write_report(lines, Path(args.out))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
