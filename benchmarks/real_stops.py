"""Every real deceleration from walking to standing in the shared takes, measured as a reader
would (bvhio, finite differences): the reference a synthesised walk-to-stop is held to.

For each stop: the steady speed before it (a real take's: the median over the first 0.5 s of
its stretch, which starts walking; a synthesised walk's: the median of its moving frames), the
time from the last frame at 90% and at 70% of it to the first under 0.1 m/s (70%:
``Body.stop_seconds``'s convention), the feet coming down from the 90% frame to 0.5 s after rest
(``Body.strikes``), the peak deceleration of the 0.1 s-averaged pelvis ground speed, and the
closing stance (toe to toe on the ground 0.5 s after rest) and how far a toe skates in the
plants that begin from the 90% frame on.

    python benchmarks/real_stops.py [--out benchmarks/results/real_stops.md]
        [--plot benchmarks/results/figures/stop_speed.png] [--models DIR] [--before BVH]

With ``--plot`` it also performs "walk six steps to A" (A 6 x 0.62 m ahead) with the CLI
(models trained as ``command_naturalness`` trains them, kept in ``--models``), measures its
stop the same way and plots its pelvis speed beside the real stops', aligned at rest (and
``--before``'s, the same command performed by another version).
"""

from __future__ import annotations

import argparse
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from bench_bvh import DATA
from command_naturalness import STEP_M, Body, cli, train, write_report

CMU_METRES = 0.0254 / 0.45
"""CMU units: 1 = 1/0.45 inch (mocap/SOURCES.md)."""
REST_MPS = 0.1
FAST_SHARE = 0.7


@dataclass(frozen=True)
class Take:
    """A stretch of a take that walks and comes to rest, and why it is (or is not) a reference."""

    name: str
    path: str
    span_s: tuple[float, float]
    metres_per_unit: float
    toes: tuple[str, str]
    note: str


TAKES = (
    Take(
        "CMU 18_01 A (handshake approach)",
        "pairs/cmu_18_01_subjectA_120fps.bvh",
        (0.05, 1.6),
        CMU_METRES,
        ("LeftToeBase", "RightToeBase"),
        "walks toward B and stops to offer a hand",
    ),
    Take(
        "CMU 19_01 B (handshake approach)",
        "pairs/cmu_19_01_subjectB_120fps.bvh",
        (0.05, 1.6),
        CMU_METRES,
        ("LeftToeBase", "RightToeBase"),
        "walks toward A and stops to offer a hand",
    ),
    Take(
        "CMU 131_01 (start, walk, stop)",
        "walk/cmu_3dsmax/131_01.bvh",
        (4.7, 8.2),
        CMU_METRES,
        ("LeftToe", "RightToe"),
        "Michael-Jackson-styled; its closing foot kicks up",
    ),
    Take(
        "Bandai kick_normal_001, 1st approach",
        "misc/kick/dataset-1_kick_normal_001.bvh",
        (1.9, 3.5),
        0.01,
        ("Toes_L", "Toes_R"),
        "steps in and stops in a fighting stance (Bandai skeleton)",
    ),
    Take(
        "Bandai kick_normal_001, 2nd approach",
        "misc/kick/dataset-1_kick_normal_001.bvh",
        (6.3, 7.8),
        0.01,
        ("Toes_L", "Toes_R"),
        "steps in and stops in a fighting stance (Bandai skeleton)",
    ),
)
"""Every take in the shared data that walks faster than 0.5 m/s and then comes to rest under
0.1 m/s (a scan of all 220 files' pelvis speed, 0.1 s average). Not here: CMU 131_02 never
walks faster than 0.47 m/s; the punches, slashes and the guide step but at most 2 steps and
under 1 m/s into a pose; the Bandai walks and runs all end mid-stride."""


STEADY_SECONDS = 0.5
SETTLE_SECONDS = 0.5
"""Feet that come down up to this long after the pelvis is at rest close the stop."""


@dataclass(frozen=True)
class Stop:
    steady_mps: float
    from_steady_s: float
    seconds: float
    steps: int
    peak_decel: float
    stance_m: float
    closing_slide_m: float


def measure_stop(body: Body, steady: float | None = None) -> Stop:
    """The last stop of ``body`` from ``steady`` m/s (default: the median of its moving
    frames): see the module's docstring."""
    v = body.smoothed_speed()
    steady = float(np.median(v[v > 0.3])) if steady is None else steady
    cruising = int(np.flatnonzero(v > 0.9 * steady)[-1])
    fast = int(np.flatnonzero(v > FAST_SHARE * steady)[-1])
    slow = np.flatnonzero(v[fast:] < REST_MPS)
    rest = fast + int(slow[0]) if slow.size else len(v) - 1
    decel = -np.gradient(v, 1.0 / body.fps)
    settled = rest + round(SETTLE_SECONDS * body.fps)
    strikes = [s for s in body.strikes() if cruising <= s <= settled]
    left, right = (body.pos[min(settled, len(body.pos) - 1), j, :][[0, 2]] for j in body.feet)
    return Stop(
        steady,
        (rest - cruising) / body.fps,
        (rest - fast) / body.fps,
        len(strikes),
        float(decel[cruising : rest + 1].max()),
        float(np.linalg.norm(left - right)),
        closing_slide(body, cruising),
    )


def closing_slide(body: Body, after: int) -> float:
    """The farthest a toe skates over the ground in a plant that begins after frame ``after``
    (``Body.plants``), metres: the closing steps' foot slide."""
    worst = 0.0
    for j in body.feet:
        p = body.pos[:, j][:, [0, 2]]
        for a, b in body.plants(j):
            if a >= after:
                worst = max(worst, float(np.linalg.norm(p[a:b] - p[a], axis=1).max()))
    return worst


def read_take(take: Take) -> Body:
    body = Body.read(DATA / "mocap" / take.path, take.metres_per_unit, take.toes)
    a, b = (round(s * body.fps) for s in take.span_s)
    return Body(body.pos[a:b], body.fps, body.pelvis, body.feet)


def steady_of(body: Body) -> float:
    """A real stretch's steady speed: its first ``STEADY_SECONDS`` walk."""
    return float(np.median(body.smoothed_speed()[: round(STEADY_SECONDS * body.fps)]))


def table(rows: dict[str, Stop]) -> list[str]:
    lines = [
        "| stop | steady (m/s) | 90% to < 0.1 m/s (s) | 70% to < 0.1 m/s (s) "
        "| feet down from 90% to rest + 0.5 s | peak decel (m/s2) | stance 0.5 s after rest (m) "
        "| toe slide in the closing plants (cm) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for name, s in rows.items():
        lines.append(
            f"| {name} | {s.steady_mps:.2f} | {s.from_steady_s:.2f} | {s.seconds:.2f} | {s.steps} "
            f"| {s.peak_decel:.1f} | {s.stance_m:.2f} | {100 * s.closing_slide_m:.1f} |"
        )
    return lines


def synthesised_six_steps(models_dir: Path, out: Path) -> Body:
    """ "walk six steps to A" with A straight ahead, performed by the CLI and read back."""
    models = train(models_dir)
    run = cli("do", *models, "walk six steps to A", "--point", f"A=0,{6 * STEP_M:.2f}", "-o", str(out))
    if run.returncode != 0:
        raise SystemExit(f"motionmodel do: {run.stderr or run.stdout}")
    return Body.read(out)


def rest_index(body: Body) -> int:
    """The first frame of the last stop under ``REST_MPS`` (as ``measure_stop`` finds it)."""
    v = body.smoothed_speed()
    fast = int(np.flatnonzero(v > FAST_SHARE * float(np.median(v[v > 0.3])))[-1])
    return fast + int(np.flatnonzero(v[fast:] < REST_MPS)[0])


def plot_stops(path: Path, bodies: dict[str, Body], synthesised: str) -> None:
    """Pelvis ground speed (0.1 s average) of every stop, time 0 where it comes to rest."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(10, 4.5))
    for name, body in bodies.items():
        v = body.smoothed_speed()
        t = (np.arange(len(v)) - rest_index(body)) / body.fps
        if name == synthesised:
            ax.plot(t, v, label=name, lw=2.2, color="k")
        elif name.startswith("before: "):
            ax.plot(t, v, label=name, lw=1.4, color="grey")
        else:
            ax.plot(t, v, label=name, lw=1.1, ls="--")
    ax.axhline(REST_MPS, color="grey", lw=0.6)
    ax.set_xlim(-2.0, 1.0)
    ax.set_ylim(0, 2.0)
    ax.set_xlabel("time from rest (s): pelvis ground speed first under 0.1 m/s at 0")
    ax.set_ylabel("pelvis ground speed, 0.1 s mean (m/s)")
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)


def main() -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("--out", default=str(Path(__file__).parent / "results" / "real_stops.md"))
    parser.add_argument("--plot", help="also perform walk six steps to A and plot it beside the real stops")
    parser.add_argument("--models", help="train the models into this directory, or reuse those there")
    parser.add_argument(
        "--before", help="a BVH of the same command from another version, measured and plotted too"
    )
    args = parser.parse_args()
    bodies = {t.name: read_take(t) for t in TAKES}
    rows = {name: measure_stop(body, steady_of(body)) for name, body in bodies.items()}
    if args.plot:
        with tempfile.TemporaryDirectory() as tmp:
            models_dir = Path(args.models or tmp)
            models_dir.mkdir(parents=True, exist_ok=True)
            six = synthesised_six_steps(models_dir, Path(tmp) / "six.bvh")
        name = "synthesised: walk six steps to A"
        rows[name], bodies[name] = measure_stop(six), six
        if args.before:
            before = Body.read(Path(args.before))
            rows["before: " + Path(args.before).name], bodies["before: " + Path(args.before).name] = (
                measure_stop(before),
                before,
            )
        plot_stops(Path(args.plot), bodies, name)
    notes = [f"- {t.name} ({t.path}, {t.span_s[0]:g}-{t.span_s[1]:g} s): {t.note}" for t in TAKES]
    title = "# Real stops: walking to standing (bvhio; pelvis ground speed, 0.1 s average)"
    write_report([title, "", *table(rows), "", *notes], Path(args.out))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
