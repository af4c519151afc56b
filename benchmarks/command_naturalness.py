"""Chained commands measured as a user would: the CLI trains and performs a script, an independent
parser (bvhio) reads the BVH back, and finite differences, foot heights and speeds give every
figure. Nothing of motionmodel's measurement code (quality reports, contact detector) is used
on the outputs; only the timeline's frame ranges are read from ``--report``.

Every segment is compared with the real takes of its action (the same measures over each whole
take), every join with the real takes' windows of the same length (the jerkiest window of any
take of either action it joins). Steps are counted as feet coming down at a new place (see
``Body.strikes``: the detector a reader would write, not the project's).

    python benchmarks/command_naturalness.py [--out benchmarks/results/command_naturalness.md]
                                             [--plot benchmarks/results/figures/command_speed.png]
                                             [--only steps|behind] [--models DIR] [--no-sweep]

``--only steps`` runs the "walk N steps to A" sweep alone (and plots it), ``--only grid`` its grid
of every N, distance and direction (``steps_reach_grid``), ``--only behind`` the sweep of places
behind (``behind_sweep``), ``--no-sweep`` the scripts alone; ``--models DIR``
keeps the trained models there and reuses them on the next run (train once while iterating).
"""

from __future__ import annotations

import argparse
import glob
import itertools
import json
import subprocess
import sys
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from bench_bvh import DATA
from naturalness_table import CM, positions

BIN = Path(sys.executable).parent
JOIN_WINDOW_S = 1.0
FLOOR_TOLERANCE_M = 0.04
PLANT_SPEED_MPS = 0.4
NEW_PLACE_M = 0.10

TAKES = {
    "walk": "walk/bandai2/*.bvh",
    "walk_start": "walk/bandai2/dataset-2_walk_normal_*.bvh",
    "run": "run/bandai2/*.bvh",
    "stand": "misc/[bgcs]*/dataset-1_*.bvh",
    "wave_right": "misc/wave/dataset-2_wave-right-hand_*.bvh",
    "bow": "misc/bow/*.bvh",
    "turn_left": "misc/guide/dataset-1_guide_active_001.bvh",
    "turn_right": "misc/guide/dataset-1_guide_active_001.bvh",
}
"""The takes each model is trained from (as the CLI user of README's commands flow would)."""
COMPARE = {
    "walk": "walk/bandai2/dataset-2_walk_normal_00*.bvh",
    "run": "run/bandai2/dataset-2_run_normal_*.bvh",
}
COMPARE |= {"wave": TAKES["wave_right"], "bow": TAKES["bow"], "turn": TAKES["turn_left"]}
"""The real takes each segment's action is compared with."""

SCRIPTS: tuple[tuple[str, str, dict[str, str]], ...] = (
    ("chain", "walk to A, then wave with the right hand, then run to B, then bow", {"A": "3,4", "B": "-2,8"}),
    ("four steps", "walk four steps to A", {"A": "1,2.2"}),
    ("four steps behind", "walk four steps to A", {"A": "-0.6,-2.0"}),
    ("十步", "走十步到达点A", {"A": "4,4.5"}),
    ("eight steps behind", "walk eight steps to A", {"A": "-0.6,-2.0"}),
    ("八步 behind", "走八步到达点A", {"A": "-0.6,-2.0"}),
    ("ten steps behind", "walk ten steps to A", {"A": "0.5,-5"}),
    ("six steps to the left", "walk six steps to A", {"A": "-3,0.5"}),
    ("two steps behind", "walk two steps to A", {"A": "-0.2,-0.6"}),
    ("turn around", "turn around", {}),
    ("wave 3 s then bow", "wave for 3 seconds, then bow", {}),
)


@dataclass
class Body:
    """A motion's world positions in metres, its frame rate and the joints a reader names."""

    pos: np.ndarray
    fps: float
    pelvis: int
    feet: tuple[int, int]

    @classmethod
    def read(
        cls, path: Path, metres_per_unit: float = CM, toes: tuple[str, str] = ("Toes_L", "Toes_R")
    ) -> Body:
        pos, pelvis, fps = positions(path)  # in metres if the file is in centimetres
        lines = path.read_text().splitlines()
        names = [line.split()[-1] for line in lines if line.strip().startswith(("ROOT", "JOINT"))]
        feet = (names.index(toes[0]), names.index(toes[1]))
        return cls(pos * (metres_per_unit / CM), fps, pelvis, feet)

    def accel(self) -> np.ndarray:
        p = self.pos
        return np.linalg.norm(p[2:] - 2 * p[1:-1] + p[:-2], axis=-1) * self.fps**2

    def ground_speed(self) -> np.ndarray:
        ground = self.pos[:, self.pelvis][:, [0, 2]]
        return np.linalg.norm(np.diff(ground, axis=0), axis=1) * self.fps

    def plants(self, joint: int) -> list[tuple[int, int]]:
        """Spans [a, b) where a toe is planted: within 4 cm of its floor height (its 5th
        percentile) and slower than 0.4 m/s."""
        p = self.pos[:, joint]
        floor = np.percentile(p[:, 1], 5)
        speed = np.r_[np.inf, np.linalg.norm(np.diff(p, axis=0), axis=1) * self.fps]
        planted = (p[:, 1] < floor + FLOOR_TOLERANCE_M) & (speed < PLANT_SPEED_MPS)
        edges = np.flatnonzero(np.diff(np.r_[0, planted.astype(int), 0]))
        return [(int(a), int(b)) for a, b in zip(edges[::2], edges[1::2], strict=True)]

    def strikes(self) -> list[int]:
        """Frames where a foot comes down at a new place: a plant (``plants``) at least 10 cm
        from where that foot was last planted."""
        out = []
        for j in self.feet:
            last = None
            for a, b in self.plants(j):
                where = self.pos[a:b, j][:, [0, 2]].mean(axis=0)
                if last is not None and np.linalg.norm(where - last) > NEW_PLACE_M:
                    out.append(a)
                last = where
        return sorted(out)

    def plant_slides(self) -> list[tuple[int, int, int, float]]:
        """Every plant of both toes (``plants``) as (toe, first frame, end frame, slide): the
        farthest the toe moves over the ground from where the plant began, in metres."""
        out = []
        for j in self.feet:
            p = self.pos[:, j, :]
            for a, b in self.plants(j):
                out.append((j, a, b, float(np.linalg.norm(p[a:b, [0, 2]] - p[a, [0, 2]], axis=1).max())))
        return out

    def foot_slide(self) -> float:
        """The farthest a toe moves over the ground while planted (``plant_slides``), in metres:
        a planted foot that skates."""
        return max((s for *_, s in self.plant_slides()), default=0.0)

    def first_lift(self) -> tuple[float, float]:
        """The first step's toe: its highest above the floor and its ground distance moved, metres."""
        s = self.strikes()
        if not s:
            return 0.0, 0.0
        lift = 0.0
        moved = 0.0
        for j in self.feet:
            p = self.pos[: s[0] + 1, j]
            lift = max(lift, float(p[:, 1].max() - np.percentile(self.pos[:, j, 1], 5)))
            moved = max(moved, float(np.linalg.norm(p[-1, [0, 2]] - p[0, [0, 2]])))
        return lift, moved

    def smoothed_speed(self) -> np.ndarray:
        """Pelvis ground speed averaged over 0.1 s (a lurch survives it; frame noise does not)."""
        from scipy.ndimage import uniform_filter1d

        return uniform_filter1d(self.ground_speed(), max(1, round(0.1 * self.fps)))

    def stop_seconds(self) -> float:
        """How long the last stop takes: from the last frame at 70% of the walking speed (the
        median over the moving frames) to the first after it under 0.1 m/s."""
        v = self.smoothed_speed()
        moving = v[v > 0.3]
        if not moving.size:
            return float("nan")
        fast = np.flatnonzero(v > 0.7 * np.median(moving))[-1]
        slow = np.flatnonzero(v[fast:] < 0.1)
        return float(slow[0] / self.fps) if slow.size else float("nan")

    def still_at_ends(self) -> tuple[float, float]:
        """The fastest joint speed over the first and the last 0.3 s."""
        n = max(2, int(0.3 * self.fps))
        v = np.linalg.norm(np.diff(self.pos, axis=0), axis=-1) * self.fps
        return float(v[:n].max()), float(v[-n:].max())


def p99(a: np.ndarray) -> float:
    return float(np.percentile(a, 99)) if a.size else 0.0


def window_p99(body: Body, length: int) -> tuple[float, float]:
    """The jerkiest window of ``length`` frames in a take: (pelvis p99, all joints p99)."""
    acc = body.accel()
    if len(acc) <= length:
        return p99(acc[:, body.pelvis]), p99(acc)
    step = max(1, length // 4)
    spans = [acc[s : s + length] for s in range(0, len(acc) - length, step)]
    return max(p99(w[:, body.pelvis]) for w in spans), max(p99(w) for w in spans)


STEP_SWEEP = tuple(range(1, 11))
"""``walk N steps to A`` with A straight ahead at N x 0.62 m (a normal step of these takes) and
45 degrees to the right at the same distance."""
STEP_M = 0.62
DISTANCES = {
    "n": lambda n: STEP_M * n,
    # Standing to standing, the feet together at both ends, the pelvis moves one step length
    # less than the steps: the last foot closes beside the other (one step: a split stance,
    # the pelvis over the front foot).
    "natural": lambda n: STEP_M * max(1, n - 1),
}


def step_sweep(
    models: list[str],
    work: Path,
    real_walks: list[Body],
    real_stop: Body,
    plot: Path | None = None,
    distance: str = "n",
) -> list[str]:
    peak = max(float(b.smoothed_speed().max()) for b in real_walks)
    lines = [
        "## walk N steps to A",
        "",
        f"A at {'N' if distance == 'n' else 'max(1, N - 1)'} x {STEP_M} m, ahead and 45 degrees right.",
        "",
        f"Real: the normal walk takes' fastest pelvis ground speed (0.1 s average) is {peak:.2f} m/s; "
        f"CMU 131_01 (a walk that ends standing) stops in {real_stop.stop_seconds():.2f} s.",
        "",
        f"Real walks: farthest planted toe slide {100 * max(b.foot_slide() for b in real_walks):.1f} cm, "
        "first step of walk_normal_001 (the start take) toe {:.0f} cm up, {:.0f} cm on; pelvis p99 "
        "{:.1f}-{:.1f} m/s2.".format(
            *(100 * v for v in real_walks[0].first_lift()),
            min(p99(b.accel()[:, b.pelvis]) for b in real_walks),
            max(p99(b.accel()[:, b.pelvis]) for b in real_walks),
        ),
        "",
        "| N | A | feet down | cm from A | fastest / real | stop (s) | still at start / end (m/s) "
        "| toe slide (cm) | first step up / on (cm) | pelvis p99 |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    plotted: dict[str, Body] = {}
    for n in STEP_SWEEP:
        for angle in (0.0, 45.0):
            d = DISTANCES[distance](n)
            goal = np.array([d * np.sin(np.radians(angle)), d * np.cos(np.radians(angle))])
            out = work / f"steps_{n}_{angle:g}.bvh"
            run = cli(
                "do",
                *models,
                f"walk {n} steps to A",
                "--point",
                f"A={goal[0]:.3f},{goal[1]:.3f}",
                "-o",
                str(out),
            )
            where = f"({goal[0]:.2f}, {goal[1]:.2f})"
            if run.returncode != 0:
                lines.append(
                    f"| {n} | {where} | refused: {(run.stderr or run.stdout).strip().splitlines()[-1]} |"
                )
                continue
            body = Body.read(out)
            end = np.linalg.norm(body.pos[-1, body.pelvis][[0, 2]] - goal)
            fastest = float(body.smoothed_speed().max())
            still = "{:.2f} / {:.2f}".format(*body.still_at_ends())
            lift = "{:.0f} / {:.0f}".format(*(100 * v for v in body.first_lift()))
            lines.append(
                f"| {n} | {where} | {len(body.strikes())} | {100 * end:.1f} | {fastest:.2f} / "
                f"{fastest / peak:.2f}x | {body.stop_seconds():.2f} | {still} | "
                f"{100 * body.foot_slide():.1f} | {lift} | {p99(body.accel()[:, body.pelvis]):.1f} |"
            )
            if (n, angle) in PLOTTED_STEPS:
                plotted[f"walk {n} steps to A at {angle:g} deg"] = body
    if plot is not None:
        plot_steps(plot, plotted, {"walk_normal_001": real_walks[0], "CMU 131_01 (stops)": real_stop})
    return [*lines, ""]


BEHIND_STEPS = (2, 3, 4, 5, 6, 8, 10)
BEHIND_ANGLES = (90.0, 135.0, 180.0, -135.0)
"""Degrees off the heading (positive toward +X, the character's left), 180 straight behind."""
BEHIND_DISTANCES = (0.5, 1.0, 1.5, 2.5)
BEHIND_STEP_REACH_M = 0.7
"""A place behind is swept out to N x this (farther, N steps cannot reach it walking)."""


def _real_turning_line() -> str:
    """The real turning walks' and the guide pivot's toe slide and pelvis p99, for the sweep's rows."""
    mocap = DATA / "mocap"
    turns = [Body.read(Path(p)) for p in sorted(glob.glob(str(mocap / "walk/bandai2_turns/*normal*.bvh")))]
    guide = Body.read(mocap / TAKES["turn_left"])
    slide = [100 * b.foot_slide() for b in turns]
    pelvis = [p99(b.accel()[:, b.pelvis]) for b in turns]
    return (
        "Real: the normal-style turning walks (walk/bandai2_turns) toe slide "
        f"{min(slide):.1f}-{max(slide):.1f} cm, "
        f"pelvis p99 {min(pelvis):.1f}-{max(pelvis):.1f} m/s2; the guide take's pivot toe slide "
        f"{100 * guide.foot_slide():.1f} cm."
    )


def behind_sweep(models: list[str], work: Path) -> list[str]:
    """``walk N steps to A`` with A behind: N x angle x distance, each played (with the
    independent measures and the project's own verdict from ``--report``) or refused (with
    the stated reason)."""
    lines = [
        "## walk N steps to A, A behind",
        "",
        f"A at {', '.join(f'{d:g}' for d in BEHIND_DISTANCES)} m (up to N x {BEHIND_STEP_REACH_M} m) and "
        f"{', '.join(f'{a:g}' for a in BEHIND_ANGLES)} degrees off the heading (+Z; positive toward +X). "
        "`feet down`, `cm from A`, `still`, `toe slide` and `pelvis p99` are this script's (bvhio); "
        "`ends` and `natural` are the project's report (whole output and every join).",
        "",
        _real_turning_line(),
        "",
        "| N | degrees | m | A | feet down | cm from A | ends | natural | still at start / end (m/s) "
        "| toe slide (cm) | pelvis p99 |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for n in BEHIND_STEPS:
        for angle in BEHIND_ANGLES:
            for d in (d for d in BEHIND_DISTANCES if d <= n * BEHIND_STEP_REACH_M):
                goal = np.array([d * np.sin(np.radians(angle)), d * np.cos(np.radians(angle))])
                out, report = work / f"behind_{n}_{angle:g}_{d:g}.bvh", work / "behind.json"
                point = f"A={goal[0]:.3f},{goal[1]:.3f}"
                run = cli(
                    "do",
                    *models,
                    f"walk {n} steps to A",
                    "--point",
                    point,
                    "-o",
                    str(out),
                    "--report",
                    str(report),
                )
                row = f"| {n} | {angle:g} | {d:g} | ({goal[0]:.2f}, {goal[1]:.2f}) |"
                if run.returncode != 0:
                    lines.append(f"{row} refused: {(run.stderr or run.stdout).strip().splitlines()[-1]} |")
                    continue
                character = json.loads(report.read_text())["characters"][0]
                reports = [character["quality"], *(j["quality"] for j in character["joins"])]
                natural = all(r is None or r["natural"] for r in reports)
                body = Body.read(out)
                end = np.linalg.norm(body.pos[-1, body.pelvis][[0, 2]] - goal)
                still = "{:.2f} / {:.2f}".format(*body.still_at_ends())
                lines.append(
                    f"{row} {len(body.strikes())} | {100 * end:.1f} | {character['ends']} | "
                    f"{'yes' if natural else 'no'} | {still} | {100 * body.foot_slide():.1f} | "
                    f"{p99(body.accel()[:, body.pelvis]):.1f} |"
                )
    return [*lines, ""]


def _speed_plot():
    """A figure and axes for pelvis speed over time (matplotlib without a display)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt.subplots(figsize=(11, 4))


def _save_speed_plot(fig, ax, path: Path, top: float) -> None:
    ax.set_xlabel("time (s)")
    ax.set_ylabel("pelvis ground speed (m/s)")
    ax.set_ylim(0, top)
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)


PLOTTED_STEPS = ((1, 0.0), (4, 0.0), (4, 45.0), (9, 0.0), (9, 45.0))


def plot_steps(path: Path, outputs: dict[str, Body], takes: dict[str, Body]) -> None:
    """Pelvis ground speed (0.1 s average) of some sweep outputs beside real takes."""
    fig, ax = _speed_plot()
    for name, body in outputs.items():
        ax.plot(np.arange(len(body.pos) - 1) / body.fps, body.smoothed_speed(), lw=1.4, label=name)
    for name, take in takes.items():
        t = np.arange(len(take.pos) - 1) / take.fps
        ax.plot(t, take.smoothed_speed(), lw=0.9, ls="--", color="grey", alpha=0.8, label=f"real: {name}")
    _save_speed_plot(fig, ax, path, 2.4)


def cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(BIN / "motionmodel"), *args], capture_output=True, text=True, check=False)


def train(work: Path, without: Sequence[str] = ()) -> list[str]:
    """Every model of ``TAKES`` but ``without`` trained by the CLI into ``work`` (a model already
    there is kept)."""
    mocap = DATA / "mocap"
    models = []
    for action, pattern in TAKES.items():
        if action in without:
            continue
        out = work / f"{action}.npz"
        models.append(str(out))
        if out.exists():
            continue
        run = cli("train", "--action", action, *sorted(glob.glob(str(mocap / pattern))), "-o", str(out))
        if run.returncode != 0:
            raise SystemExit(f"motionmodel train --action {action}: {run.stderr or run.stdout}")
    return models


def plot_speed(path: Path, body: Body, timeline: list[dict], takes: dict[str, Body]) -> None:
    fig, ax = _speed_plot()
    t = np.arange(len(body.pos) - 1) / body.fps
    ax.plot(t, body.ground_speed(), color="k", lw=1.4, label="command: " + SCRIPTS[0][1])
    for name, take in takes.items():
        tt = np.arange(len(take.pos) - 1) / take.fps
        ax.plot(tt, take.ground_speed(), lw=0.9, alpha=0.7, label=f"real take: {name}")
    for seg in timeline:
        ax.axvline(seg["start_frame"] / body.fps, color="grey", ls=":", lw=0.8)
        ax.text(seg["start_frame"] / body.fps + 0.05, 2.9, seg["label"], fontsize=7, rotation=0)
    _save_speed_plot(fig, ax, path, 3.2)


def write_report(lines: list[str], out: Path) -> None:
    """The report's lines written to ``out`` (its folder made) and printed."""
    text = "\n".join(lines) + "\n"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text, encoding="utf-8")
    print(text)


def main() -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    here = Path(__file__).parent / "results"
    parser.add_argument("--out", default=str(here / "command_naturalness.md"))
    parser.add_argument("--plot", default=str(here / "figures" / "command_speed.png"))
    parser.add_argument("--steps-plot", default=str(here / "figures" / "command_steps_speed.png"))
    parser.add_argument(
        "--only",
        choices=("steps", "grid", "behind"),
        help="run only the walk N steps to A sweep, or only its grid (steps_reach_grid: every N, "
        "distance and direction played and passing, or refused with its reach), or the sweep behind",
    )
    parser.add_argument("--no-sweep", action="store_true", help="only SCRIPTS, not the N = 1..10 sweep")
    parser.add_argument(
        "--distance",
        choices=tuple(DISTANCES),
        default="n",
        help="how far A is for N steps: N x 0.62 m, or natural: max(1, N - 1) x 0.62 m",
    )
    parser.add_argument("--models", help="train the models into this directory, or reuse those there")
    parser.add_argument(
        "--without", action="append", default=[], help="leave this model out of the set (e.g. walk_start)"
    )
    args = parser.parse_args()
    mocap = DATA / "mocap"
    real = {a: [Body.read(Path(p)) for p in sorted(glob.glob(str(mocap / g)))] for a, g in COMPARE.items()}
    lines = ["# Chained commands beside the real takes (bvhio, finite differences; m/s2)", ""]
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        kept = Path(args.models) if args.models else work
        kept.mkdir(parents=True, exist_ok=True)
        models = train(kept, args.without)
        if args.only == "grid":
            from steps_reach_grid import sweep as grid_sweep

            lines += grid_sweep(models, work, real["walk"])
        if args.only == "behind":
            lines += behind_sweep(models, work)
        for key, script, points in SCRIPTS if args.only is None else ():
            out, report = work / f"{len(lines)}.bvh", work / f"{len(lines)}.json"
            point_args = [a for n, xz in points.items() for a in ("--point", f"{n}={xz}")]
            lines += [f'## {key}: "{script}" ({", ".join(f"{n}=({xz})" for n, xz in points.items())})', ""]
            run = cli("do", *models, script, *point_args, "-o", str(out), "--report", str(report))
            if run.returncode != 0:
                lines += [f"- refused: {(run.stderr or run.stdout).strip().splitlines()[-1]}", ""]
                continue
            body = Body.read(out)
            timeline = json.loads(report.read_text())["characters"][0]["timeline"]
            acc = body.accel()
            ground = body.pos[:, body.pelvis][:, [0, 2]]
            if points:
                goal = np.array([float(v) for v in list(points.values())[-1].split(",")])
                arrive = max(s["end_frame"] for s in timeline if s["action"] in ("walk", "run"))
                reach = [np.linalg.norm(ground[f] - goal) for f in (arrive, -1)]
                where = (
                    f"pelvis {100 * reach[0]:.1f} cm from {list(points)[-1]} when it arrives (frame "
                    f"{arrive}), {100 * reach[1]:.1f} cm at the end"
                )
            else:
                drift = np.linalg.norm(ground - ground[0], axis=1)
                where = (
                    f"pelvis ends {100 * drift[-1]:.1f} cm from its start (at most {100 * drift.max():.1f})"
                )
            lines += [
                f"- {len(body.pos)} frames; feet coming down: {len(body.strikes())}; {where}; fastest "
                "joint over the first / last 0.3 s: {:.2f} / {:.2f} m/s".format(*body.still_at_ends()),
                f"- fastest pelvis ground speed (0.1 s mean): {float(body.smoothed_speed().max()):.2f} m/s",
                "",
                "| segment (away from joins) | frames | pelvis p99 | takes | joints p99 | takes |",
                "|---|---|---|---|---|---|",
            ]
            half = int(JOIN_WINDOW_S * body.fps / 2)
            for k, seg in enumerate(timeline):
                # Inside the segment, away from the join windows (those are compared below).
                a = seg["start_frame"] + (half if k > 0 else 0)
                b = min(seg["end_frame"], len(acc)) - (half if k < len(timeline) - 1 else 0)
                takes = real.get(seg["action"], [])
                seg_acc = acc[a:b]
                rp = [p99(t.accel()[:, t.pelvis]) for t in takes]
                rj = [p99(t.accel()) for t in takes]
                lines.append(
                    f"| {seg['label']} | {a}-{b} | {p99(seg_acc[:, body.pelvis]):.1f} | "
                    + (f"{min(rp):.1f}-{max(rp):.1f}" if rp else "-")
                    + f" | {p99(seg_acc):.1f} | "
                    + (f"{min(rj):.0f}-{max(rj):.0f}" if rj else "-")
                    + " |"
                )
            lines += [
                "",
                "| join | window | pelvis p99 | jerkiest take window | joints p99 | jerkiest take window |",
            ]
            lines.append("|---|---|---|---|---|---|")
            for before, after in itertools.pairwise(timeline):
                f = after["start_frame"]
                w = acc[max(0, f - half) : f + half]
                takes = real.get(before["action"], []) + real.get(after["action"], [])
                limits = [window_p99(t, 2 * half) for t in takes]
                lines.append(
                    f"| {before['label']} -> {after['label']} | {f - half}-{f + half} | "
                    f"{p99(w[:, body.pelvis]):.1f} | {max(lp for lp, _ in limits):.1f} | {p99(w):.1f} | "
                    f"{max(lj for _, lj in limits):.0f} |"
                )
            lines.append("")
            if key == "chain":
                plot_speed(
                    Path(args.plot),
                    body,
                    timeline,
                    {"walk_normal_001": real["walk"][0], "run_normal_001": real["run"][0]},
                )
        # CMU units: 1 = 1/0.45 inch (mocap/SOURCES.md).
        stop = Body.read(mocap / "walk/cmu_3dsmax/131_01.bvh", 0.0254 / 0.45, ("LeftToe", "RightToe"))
        if not args.no_sweep and args.only not in ("grid", "behind"):
            lines += step_sweep(models, work, real["walk"], stop, Path(args.steps_plot), args.distance)
    write_report(lines, Path(args.out))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
