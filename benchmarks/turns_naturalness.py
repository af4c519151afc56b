"""Turning on the spot and a wave for a duration, measured as a user would: the CLI trains the
turn, bow and wave models and acts scripts out to BVH, and an independent parser (bvhio, via
``naturalness_table.figures``) gives the pelvis speed and acceleration p99s beside the takes.

    cd benchmarks && ../.venv/bin/python turns_naturalness.py
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

from bench_bvh import DATA
from naturalness_table import figures

BIN = Path(sys.executable).parent
SCRIPTS = ("turn around", "bow, then turn left, then wave for 3 seconds", "向右转135度")
TAKES = (
    "misc/guide/dataset-1_guide_active_001.bvh",
    "misc/bow/dataset-1_bow_active_001.bvh",
    "misc/wave/dataset-2_wave-right-hand_normal_002.bvh",
)


def cli(*args: str) -> str:
    done = subprocess.run([str(BIN / "motionmodel"), *args], capture_output=True, text=True, check=False)
    if done.returncode:
        raise SystemExit(done.stderr[-2000:])
    return done.stdout


def main() -> int:
    mocap = DATA / "mocap"
    takes = {
        "turn_left": sorted(mocap.glob("misc/guide/dataset-1_guide_*.bvh")),
        "turn_right": sorted(mocap.glob("misc/guide/dataset-1_guide_*.bvh")),
        "bow": sorted(mocap.glob("misc/bow/*.bvh")),
        "wave_right": sorted(mocap.glob("misc/wave/dataset-2_wave-right-hand_*.bvh")),
    }
    with tempfile.TemporaryDirectory() as tmp:
        models = []
        for name, files in takes.items():
            models.append(str(Path(tmp) / f"{name}.npz"))
            cli("train", "--action", name, *map(str, files), "-o", models[-1])
        print("| motion | pelvis speed max (m/s) | pelvis accel p99 (m/s2) | all joints p99 (m/s2) |")
        print("|---|---|---|---|")
        for k, script in enumerate(SCRIPTS):
            out = Path(tmp) / f"out{k}.bvh"
            cli("do", *models, script, "-o", str(out))
            f = figures(out)
            print(
                f"| `do {script!r}` | {f['speed_hi']:.2f} | {f['pelvis_p99']:.2f} | {f['joints_p99']:.2f} |"
            )
    for take in TAKES:
        f = figures(mocap / take)
        row = f"{f['speed_hi']:.2f} | {f['pelvis_p99']:.2f} | {f['joints_p99']:.2f}"
        print(f"| take {Path(take).stem} | {row} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
