"""The "walk N steps to A" grid: every cell played and passing, or refused with its reach.

For N = 1..10 and A at distances from 0.3 m to N x 0.9 m, straight ahead, 45 degrees to the
right and 90 degrees to the left, the planner (the library, in this process: 300 CLI start-ups
would cost more than the plays) writes each motion as BVH; the outside parser (bvhio) reads it
back and ``command_naturalness.Body`` measures it. A played cell passes when all of these hold
(``LIMIT`` = 1.2, the natural-motion issue's ratio):

- feet down (``Body.strikes``, not the project's detector) = N, and the pelvis ends <= 2 cm from A;
- standing at both ends: the fastest joint over the first and the last 0.3 s at most ``LIMIT``
  times walk_normal_001's opening stand (the one walk take that starts standing);
- pelvis ground speed (0.1 s mean) at most ``LIMIT`` times the normal walk takes' fastest,
  all joints' speed p99 at most ``LIMIT`` times the takes' largest;
- acceleration p99 (pelvis, all joints) over the whole output at most ``LIMIT`` times the
  takes' largest, and in the 1 s window around every join at most ``LIMIT`` times the jerkiest
  such window of the walk and standing takes.
- toe slide (``Body.foot_slide``: the farthest a planted toe moves over the ground) at most
  ``LIMIT`` times the normal walk takes' farthest by the same measure.

A refused cell must say its reach ("N steps reach a-b m ..."); one refused without it, or
refused at a distance inside the reach it states for other cells, is a failure too. The same
script in Chinese ("走N步到达点A") must give the identical plan and the identical refusal.
"""

from __future__ import annotations

import glob
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from command_naturalness import DATA, TAKES, Body, p99, window_p99

LIMIT = 1.2
NEAREST_M = 0.3
FARTHEST_PER_STEP_M = 0.9
DISTANCES_PER_N = 10
DIRECTIONS = {"ahead": 0.0, "45 right": 45.0, "90 left": -90.0}
"""Degrees from the heading (+Z), positive to the right (+X)."""
REACH = re.compile(r"(\d+) steps? reach(?:es)? (\d+\.\d+)-(\d+\.\d+) m")
CHINESE_COUNTS = "一二三四五六七八九十"


@dataclass
class Real:
    """The real takes' figures a played cell is held to."""

    peak_speed: float
    joint_speed: float
    pelvis_acc: float
    joint_acc: float
    join_window: tuple[float, float]
    still_start: float
    toe_slide: float

    @classmethod
    def of(cls, walks: list[Body], standing: list[Body], window: int) -> Real:
        speeds = [np.linalg.norm(np.diff(b.pos, axis=0), axis=-1) * b.fps for b in walks]
        limits = [window_p99(b, window) for b in walks + standing]
        return cls(
            peak_speed=max(float(b.smoothed_speed().max()) for b in walks),
            joint_speed=max(p99(v) for v in speeds),
            pelvis_acc=max(p99(b.accel()[:, b.pelvis]) for b in walks),
            joint_acc=max(p99(b.accel()) for b in walks),
            join_window=(max(lp for lp, _ in limits), max(lj for _, lj in limits)),
            still_start=walks[0].still_at_ends()[0],
            toe_slide=max(b.foot_slide() for b in walks),
        )


def distances(n: int) -> list[float]:
    return [round(float(d), 2) for d in np.linspace(NEAREST_M, FARTHEST_PER_STEP_M * n, DISTANCES_PER_N)]


def chinese(n: int) -> str:
    return "走" + ("十" if n == 10 else CHINESE_COUNTS[n - 1]) + "步到达点A"


def cell_failures(body: Body, n: int, goal: np.ndarray, joins: list[int], real: Real) -> list[str]:
    """What a played cell fails of the module docstring's measures (empty: it passes)."""
    out = []
    strikes = len(body.strikes())
    if strikes != n:
        out.append(f"{strikes} feet down")
    end = float(np.linalg.norm(body.pos[-1, body.pelvis][[0, 2]] - goal))
    if end > 0.02:
        out.append(f"{100 * end:.1f} cm from A")
    first, last = body.still_at_ends()
    for name, value in (("start", first), ("end", last)):
        if value > LIMIT * real.still_start:
            out.append(f"not standing at the {name} ({value:.2f} m/s)")
    speed = np.linalg.norm(np.diff(body.pos, axis=0), axis=-1) * body.fps
    acc = body.accel()
    ratios = {
        "pelvis speed": float(body.smoothed_speed().max()) / real.peak_speed,
        "joint speed": p99(speed) / real.joint_speed,
        "pelvis p99": p99(acc[:, body.pelvis]) / real.pelvis_acc,
        "joints p99": p99(acc) / real.joint_acc,
        "toe slide": body.foot_slide() / real.toe_slide,
    }
    half = round(0.5 * body.fps)
    for f in joins:
        w = acc[max(0, f - half) : f + half]
        ratios[f"join {f} pelvis"] = p99(w[:, body.pelvis]) / real.join_window[0]
        ratios[f"join {f} joints"] = p99(w) / real.join_window[1]
    out += [f"{k} {v:.2f}x" for k, v in ratios.items() if v > LIMIT]
    return out


def sweep(model_files: list[str], work: Path, real_walks: list[Body]) -> list[str]:
    """The grid's table and its verdict lines."""
    from motionmodel.errors import CommandError
    from motionmodel.io.formats import write_motion
    from motionmodel.semantics import parse
    from motionmodel.semantics.planner import ModelSet, plan_motion

    models = ModelSet.load(model_files)
    standing = [Body.read(Path(p)) for p in sorted(glob.glob(str(DATA / "mocap" / TAKES["stand"])))]
    real = Real.of(real_walks, standing, round(1.0 * real_walks[0].fps))
    first_up, first_on = real_walks[0].first_lift()
    lines = [
        "## walk N steps to A: the grid",
        "",
        f"Held to (x{LIMIT}): the normal walks' fastest pelvis {real.peak_speed:.2f} m/s, joint speed p99 "
        f"{real.joint_speed:.2f} m/s, pelvis / joints acceleration p99 {real.pelvis_acc:.1f} / "
        f"{real.joint_acc:.1f} m/s2, jerkiest 1 s window {real.join_window[0]:.1f} / "
        f"{real.join_window[1]:.0f}, planted toe slide {100 * real.toe_slide:.1f} cm; "
        f"standing: fastest joint {real.still_start:.2f} m/s over walk_normal_001's first 0.3 s. The first "
        f"step's toe height and travel are shown, not judged (walk_normal_001's: {100 * first_up:.0f} cm up, "
        f"{100 * first_on:.0f} cm on).",
        "",
        "| N | direction | m | answer | feet | cm from A | still at start / end (m/s) "
        "| first step up / on (cm) | toe slide (cm) | pelvis speed | joint speed | pelvis / joints p99 "
        "| joins (pelvis / joints p99, worst) | verdict |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    played = passed = refused = bad_refusals = 0
    reaches: dict[int, tuple[float, float]] = {}
    cells: list[tuple[int, float, float, str]] = []
    for n in range(1, 11):
        for where, angle in DIRECTIONS.items():
            for d in distances(n):
                a = math.radians(angle)
                goal = np.array([d * math.sin(a), d * math.cos(a)])
                points = {"A": (float(goal[0]), float(goal[1]))}
                script = f"walk {n} steps to A"
                plan = parse(script, actions=models.playable, points=points)
                zh = parse(chinese(n), actions=models.playable, points=points)
                same_plan = zh.characters == plan.characters
                row = f"| {n} | {where} | {d:.2f} |"
                try:
                    result = plan_motion(plan, models, points=points)
                except CommandError as exc:
                    try:
                        plan_motion(zh, models, points=points)
                        zh_message = "(played)"
                    except CommandError as zh_exc:
                        zh_message = zh_exc.message
                    refused += 1
                    stated = REACH.search(exc.message)
                    ok = stated is not None and same_plan and zh_message == exc.message
                    if stated is not None:
                        reaches.setdefault(n, (float(stated.group(2)), float(stated.group(3))))
                    cells.append((n, angle, d, "refused"))
                    bad_refusals += not ok
                    verdict = "refused" if ok else "FAIL: refused without its reach, or not as in Chinese"
                    lines.append(f"{row} refused: {exc.message} | | | | | | | | | | {verdict} |")
                    continue
                character = result.characters[0]
                out = work / f"grid_{n}_{angle:g}_{d:g}.bvh"
                write_motion(character.motion, out)
                body = Body.read(out)
                joins = [j.frame for j in character.joins]
                fails = cell_failures(body, n, goal, joins, real)
                if not same_plan:
                    fails.append("the Chinese plan differs")
                if character.ends == "none":
                    fails.append("played mid-stride")
                played += 1
                passed += not fails
                cells.append((n, angle, d, "played"))
                speed = np.linalg.norm(np.diff(body.pos, axis=0), axis=-1) * body.fps
                acc = body.accel()
                half = round(0.5 * body.fps)
                windows = [acc[max(0, f - half) : f + half] for f in joins]
                worst = "-"
                if windows:
                    pelvis_worst = max(p99(w[:, body.pelvis]) for w in windows)
                    joints_worst = max(p99(w) for w in windows)
                    worst = f"{pelvis_worst:.1f} / {joints_worst:.0f}"
                end = float(np.linalg.norm(body.pos[-1, body.pelvis][[0, 2]] - goal))
                still, lift = body.still_at_ends(), body.first_lift()
                lines.append(
                    f"{row} played ({character.ends}) | {len(body.strikes())} | {100 * end:.1f} | "
                    f"{still[0]:.2f} / {still[1]:.2f} | {100 * lift[0]:.0f} / {100 * lift[1]:.0f} | "
                    f"{100 * body.foot_slide():.1f} | "
                    f"{float(body.smoothed_speed().max()) / real.peak_speed:.2f}x | "
                    f"{p99(speed) / real.joint_speed:.2f}x | "
                    f"{p99(acc[:, body.pelvis]):.1f} / {p99(acc):.0f} | "
                    f"{worst} | {'pass' if not fails else 'FAIL: ' + '; '.join(fails)} |"
                )
    # A refusal of a place ahead (within the start's 45 degrees, where the planner states a reach)
    # inside the reach it states for that N at other places.
    inside = [
        (n, angle, d)
        for n, angle, d, what in cells
        if what == "refused" and abs(angle) <= 45 and n in reaches and reaches[n][0] <= d <= reaches[n][1]
    ]
    lines += [
        "",
        f"{played} played, {passed} pass, {played - passed} fail; {refused} refused, "
        f"{bad_refusals} without their reach or unlike the Chinese; "
        f"{len(inside)} refused inside their stated reach {inside if inside else ''}",
        "",
        "Stated reach: " + "; ".join(f"{n}: {lo:.2f}-{hi:.2f} m" for n, (lo, hi) in sorted(reaches.items())),
        "",
    ]
    return lines
