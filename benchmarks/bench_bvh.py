"""BVH load and forward kinematics: motionmodel beside pybvh, bvhsdk, bvhio, bvh and np.loadtxt.

For each file: the median load time (to rotations as quaternions, or the peer's own
structure), the median forward-kinematics time, and whether the result is correct (joint and
frame counts, and world positions against motionmodel's within 1e-4 of the file's unit, which
the test suite checks against an independent matrix chain). Ratios are against the floor: a
bare ``np.loadtxt`` of the MOTION block, timed alternately with motionmodel's load.

    python benchmarks/bench_bvh.py [--repeat N]
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import statistics
import sys
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

import motionmodel as mm
from motionmodel.core.kinematics import forward_kinematics

DATA = Path(os.environ.get("MOTIONMODEL_DATA_DIR", Path(__file__).resolve().parents[2] / "shared" / "data"))
FILES = {
    "CMU 01_01 (2752 f x 31 j)": "mocap/jump/cmu/01_01_cgspeed.bvh",
    "Bandai walk (22 j x 6 ch)": "mocap/walk/bandai2/dataset-2_walk_normal_001.bvh",
    "iClone walk (100 j)": "mocap/walk/cmu07_iclone/007_03.bvh",
}
RESULTS = Path(__file__).resolve().parent / "results"


def median_ms(fn: Callable[[], Any], repeat: int) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times) * 1e3


@contextlib.contextmanager
def quiet() -> Any:
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        yield


def floor_load(path: Path) -> Any:
    lines = path.read_text().splitlines()
    start = next(i for i, line in enumerate(lines) if line.strip().startswith("Frame Time")) + 1
    return np.loadtxt(lines[start:])


# -- peers: (load, fk or None, positions-in-file-units or None) -----------------------------
def pybvh_peer() -> tuple[Callable[[Path], Any], Callable[[Any], Any], Callable[[Any], np.ndarray]]:
    import pybvh

    # Bvh.joint_positions() caches its result, so time the uncached FK it calls.
    return (
        lambda p: pybvh.read_bvh_file(p, warn_on_world_up_disagreement=False),
        lambda b: pybvh.frames_to_node_positions(b),
        lambda b: np.asarray(b.joint_positions()),
    )


def bvhsdk_peer() -> tuple[Callable[[Path], Any], Callable[[Any], Any], Callable[[Any], np.ndarray]]:
    import bvhsdk

    def positions(anim: Any) -> np.ndarray:
        joints = anim.getlistofjoints()
        return np.stack([[j.getPosition(f) for j in joints] for f in range(len(anim.frames))])

    return (lambda p: bvhsdk.ReadFile(str(p)), positions, positions)


def bvhio_peer() -> tuple[Callable[[Path], Any], Callable[[Any], Any], Callable[[Any], np.ndarray]]:
    import bvhio

    def positions(root: Any) -> np.ndarray:
        # bvhio poses one frame at a time; world positions of every joint at every frame.
        joints = [j for j, _, _ in root.layout()]
        out = []
        for frame in range(root.getKeyframeRange()[1] + 1):
            root.loadPose(frame)
            out.append([tuple(j.PositionWorld) for j in joints])
        return np.array(out)

    return (lambda p: bvhio.readAsHierarchy(str(p)), positions, positions)


def bvh_peer() -> tuple[Callable[[Path], Any], None, None]:
    from bvh import Bvh

    def load(p: Path) -> Any:
        mocap = Bvh(p.read_text())
        # The package keeps strings; converting to numbers is part of loading a motion.
        return np.array(mocap.frames, dtype=np.float64)

    return (load, None, None)


PEERS: dict[str, Callable[[], tuple[Any, Any, Any]]] = {
    "pybvh 0.9": pybvh_peer,
    "bvhsdk 0.2.1": bvhsdk_peer,
    "bvhio 1.5.4": bvhio_peer,
    "bvh 0.3": bvh_peer,
}


def check(reference: mm.Motion, loaded: Any, positions_of: Callable[[Any], np.ndarray] | None) -> str:
    if positions_of is None:
        return "no FK to check"
    try:
        with quiet():
            pos = np.asarray(positions_of(loaded), dtype=np.float64)
    except Exception as exc:  # a peer failing is a result, not a crash of the benchmark
        return f"FK failed: {type(exc).__name__}"
    expected = forward_kinematics(reference) / reference.skeleton.metres_per_unit
    if pos.shape != expected.shape:
        return f"wrong shape {pos.shape}, expected {expected.shape}"
    err = float(np.abs(pos - expected).max())
    return "correct" if err < 1e-4 else f"wrong: positions off by {err:.3g} file units"


def paired_median_ms(first: Callable[[], Any], second: Callable[[], Any], repeat: int) -> tuple[float, float]:
    """Medians of two functions timed alternately, so that a slow spell of a shared machine
    lands on both and their ratio stays fair."""
    times: tuple[list[float], list[float]] = ([], [])
    for _ in range(repeat):
        for fn, out in zip((first, second), times, strict=True):
            start = time.perf_counter()
            fn()
            out.append(time.perf_counter() - start)
    return statistics.median(times[0]) * 1e3, statistics.median(times[1]) * 1e3


def measure_ours(label: str, path: Path, repeat: int) -> tuple[list[dict[str, Any]], mm.Motion]:
    """The floor and motionmodel on one file: load timed alternately with the floor, then FK."""
    floor, load = paired_median_ms(partial(floor_load, path), partial(mm.read_bvh, path), repeat)
    ours = mm.read_bvh(path)
    rows: list[dict[str, Any]] = [
        {"file": label, "library": "np.loadtxt (floor)", "load_ms": floor, "fk_ms": None, "status": "-"},
        {
            "file": label,
            "library": "motionmodel",
            "load_ms": load,
            "fk_ms": median_ms(partial(forward_kinematics, ours), repeat),
            "status": "correct",
        },
    ]
    return rows, ours


def measure_peers(label: str, path: Path, repeat: int, ours: mm.Motion) -> list[dict[str, Any]]:
    rows = []
    for name, make in PEERS.items():
        row: dict[str, Any] = {"file": label, "library": name, "load_ms": None, "fk_ms": None}
        try:
            load_fn, fk_fn, positions_of = make()
            with quiet():
                loaded = load_fn(path)
            row["load_ms"] = median_ms(partial(_quietly, load_fn, path), max(3, repeat // 3))
            row["status"] = check(ours, loaded, positions_of)
            if fk_fn is not None and not row["status"].startswith(("FK failed", "wrong shape")):
                reps = 1 if name.startswith("bvhio") else max(3, repeat // 3)
                row["fk_ms"] = median_ms(partial(_quietly, fk_fn, loaded), reps)
        except Exception as exc:  # a peer refusing a file is a result
            row["status"] = f"refused: {type(exc).__name__}: {str(exc)[:60]}"
        rows.append(row)
    return rows


def main() -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("--repeat", type=int, default=9)
    args = parser.parse_args()
    print(f"cores: {os.cpu_count()}, repeat: {args.repeat}, numpy {np.__version__}")
    # The floor and motionmodel run on every file before any peer does: bvhio builds
    # millions of Python objects, and the heap it leaves makes later large allocations
    # page-fault (287 faults a load of the iClone clip after it, 27 before), which would
    # tax whichever library is timed next. Peers run after, in the same order for all.
    ours = {label: measure_ours(label, DATA / rel, args.repeat) for label, rel in FILES.items()}
    rows = []
    for label, rel in FILES.items():
        file_rows, motion = ours[label]
        file_rows = file_rows + measure_peers(label, DATA / rel, args.repeat, motion)
        floor = file_rows[0]["load_ms"]
        for row in file_rows:
            row["load_vs_floor"] = None if row["load_ms"] is None else row["load_ms"] / floor
        rows += file_rows
    _report(rows)
    _report_targets(rows)
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "bench_bvh.json").write_text(json.dumps({"cores": os.cpu_count(), "rows": rows}, indent=2))
    return 0


def _quietly(fn: Callable[[Any], Any], arg: Any) -> Any:
    with quiet():
        return fn(arg)


# Issue 2's targets: every load within 1.5x of the floor, FK of the CMU clip under 5 ms.
LOAD_TARGET = 1.5
FK_TARGET_MS = 5.0
# ../shared/docs/MEASURED.md: np.loadtxt of the CMU 01_01 MOTION block on the reference machine.
REFERENCE_FLOOR_MS = 14.5


def _report_targets(rows: list[dict[str, Any]]) -> None:
    def verdict(ok: bool) -> str:
        return "met" if ok else "NOT met"

    for r in rows:
        if r["library"] != "motionmodel":
            continue
        ratio = r["load_vs_floor"]
        print(
            f"target load <= {LOAD_TARGET}x floor, {r['file']}: {ratio:.2f}x {verdict(ratio <= LOAD_TARGET)}"
        )
        if r["file"].startswith("CMU"):
            fk = r["fk_ms"]
            print(f"target FK < {FK_TARGET_MS:g} ms, {r['file']}: {fk:.1f} ms {verdict(fk < FK_TARGET_MS)}")
            # The FK target is absolute, and a shared machine's speed varies by 2x from hour
            # to hour: say how fast this run's machine was against MEASURED.md's reference.
            floor = r["load_ms"] / ratio
            scaled = fk * REFERENCE_FLOOR_MS / floor
            print(
                f"  this run's floor is {floor:.1f} ms against MEASURED.md's {REFERENCE_FLOOR_MS} ms; "
                f"FK at the reference machine's speed: {scaled:.1f} ms {verdict(scaled < FK_TARGET_MS)}"
            )


def _report(rows: list[dict[str, Any]]) -> None:
    def fmt(v: float | None, suffix: str = "") -> str:
        return "-" if v is None else f"{v:.1f}{suffix}"

    print(f"{'file':28s} {'library':20s} {'load ms':>9s} {'x floor':>8s} {'FK ms':>8s}  result")
    for r in rows:
        print(
            f"{r['file']:28s} {r['library']:20s} {fmt(r['load_ms']):>9s} "
            f"{fmt(r.get('load_vs_floor'), 'x'):>8s} {fmt(r['fk_ms']):>8s}  {r['status']}"
        )


if __name__ == "__main__":
    sys.exit(main())
