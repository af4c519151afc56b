"""Issue 10's table, re-measured as a new user would: the CLI trains and writes BVH, an
independent parser (bvhio) reads the files back, and finite differences give the pelvis ground
speed and the accelerations. Nothing of motionmodel's measurement code is used on the outputs.

    python benchmarks/naturalness_table.py [--out benchmarks/results/naturalness_table.md]
"""

from __future__ import annotations

import argparse
import glob
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from bench_bvh import DATA

BIN = Path(sys.executable).parent
CM = 0.01  # the Bandai files are in centimetres


def positions(path: Path) -> tuple[np.ndarray, int, float]:
    """World joint positions (T, J, 3) in metres, the pelvis's index and the frame rate."""
    import bvhio

    root = bvhio.readAsHierarchy(str(path))
    joints = [j for j, _, _ in root.layout()]
    pelvis = next(k for k, j in enumerate(joints) if j.Name == "Hips")
    out = []
    for frame in range(root.getKeyframeRange()[1] + 1):
        root.loadPose(frame)
        out.append([tuple(j.PositionWorld) for j in joints])
    text = path.read_text()
    frame_time = float(text.split("Frame Time:")[1].split()[0])
    return np.array(out) * CM, pelvis, 1.0 / frame_time


def figures(path: Path) -> dict[str, float]:
    pos, pelvis, fps = positions(path)
    ground = pos[:, pelvis][:, [0, 2]]
    speed = np.linalg.norm(np.diff(ground, axis=0), axis=1) * fps
    acc = np.linalg.norm(pos[2:] - 2 * pos[1:-1] + pos[:-2], axis=-1) * fps**2
    duration = (len(pos) - 1) / fps
    # Within-cycle range: away from the first and last second (takes start and stop).
    inner = speed[int(fps) : len(speed) - int(fps)] if len(speed) > 3 * fps else speed
    return {
        "speed_lo": float(inner.min()),
        "speed_hi": float(inner.max()),
        "chord": float(np.linalg.norm(ground[-1] - ground[0]) / duration),
        "pelvis_p99": float(np.percentile(acc[:, pelvis], 99)),
        "joints_p99": float(np.percentile(acc, 99)),
    }


def cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(BIN / "motionmodel"), *args], capture_output=True, text=True, check=False)


def main() -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("--out", default=str(Path(__file__).parent / "results" / "naturalness_table.md"))
    args = parser.parse_args()
    mocap = DATA / "mocap"
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        real = [
            figures(Path(p))
            for p in sorted(glob.glob(str(mocap / "walk/bandai2/dataset-2_walk_normal_00*.bvh")))
        ]
        rows.append(
            (
                "real takes (walk/bandai2 normal 001-008)",
                f"{min(r['speed_lo'] for r in real):.2f}-{max(r['speed_hi'] for r in real):.2f} m/s",
                f"{min(r['pelvis_p99'] for r in real):.1f}-{max(r['pelvis_p99'] for r in real):.1f}",
                f"{min(r['joints_p99'] for r in real):.0f}-{max(r['joints_p99'] for r in real):.0f}",
                "",
            )
        )
        walks = sorted(glob.glob(str(mocap / "walk/bandai2/dataset-2_walk_*.bvh")))
        runs = sorted(glob.glob(str(mocap / "run/bandai2/*.bvh")))
        for action, files in (("walk", walks), ("run", runs)):
            done = cli("train", "--action", action, *files, "-o", str(work / f"{action}.npz"))
            if done.returncode:
                raise SystemExit(done.stderr)
        cases = [
            ("`synth --cycles 4` (the mean)", "walk", ["--cycles", "4"]),
            ("`synth --knob speed=1.0 --cycles 4`", "walk", ["--knob", "speed=1.0", "--cycles", "4"]),
            ("`synth --seed 3 --cycles 4` (a prior draw)", "walk", ["--seed", "3", "--cycles", "4"]),
            ("`synth --steps 8 --to=0,2`", "walk", ["--steps", "8", "--to=0,2"]),
            ("`synth --steps 8 --to=1,4.5`", "walk", ["--steps", "8", "--to=1,4.5"]),
            ("`synth --steps 4 --to=3,4`", "walk", ["--steps", "4", "--to=3,4"]),
            ("run model, mean (`--cycles 4`)", "run", ["--cycles", "4"]),
        ]
        for label, action, extra in cases:
            out = work / "out.bvh"
            done = cli("synth", str(work / f"{action}.npz"), *extra, "-o", str(out))
            if done.returncode:
                reason = done.stderr.strip().splitlines()[-1] if done.stderr.strip() else "refused"
                rows.append((label, "refused: " + reason, "", "", ""))
                continue
            f = figures(out)
            steps = next((line for line in done.stdout.splitlines() if "steps" in line), "")
            rows.append(
                (
                    label,
                    f"{f['speed_lo']:.2f}-{f['speed_hi']:.2f} m/s; covers {f['chord']:.2f} m/s",
                    f"{f['pelvis_p99']:.1f}",
                    f"{f['joints_p99']:.0f}",
                    steps.strip(),
                )
            )
        run_real = [figures(Path(p)) for p in runs if "_normal_" in p]
        rows.append(
            (
                "real runs (run/bandai2 normal)",
                f"{min(r['speed_lo'] for r in run_real):.2f}-{max(r['speed_hi'] for r in run_real):.2f} m/s",
                f"{min(r['pelvis_p99'] for r in run_real):.1f}-{max(r['pelvis_p99'] for r in run_real):.1f}",
                f"{min(r['joints_p99'] for r in run_real):.0f}-{max(r['joints_p99'] for r in run_real):.0f}",
                "",
            )
        )
    lines = [
        "| output | pelvis ground speed (within cycles) | pelvis acceleration p99 (m/s2) "
        "| all joints p99 (m/s2) | |",
        "|---|---|---|---|---|",
    ]
    lines += [f"| {' | '.join(r)} |" for r in rows]
    text = "\n".join(lines) + "\n"
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
