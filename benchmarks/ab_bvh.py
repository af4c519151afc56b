"""BVH load (or, with ``--write``, write) time of the working tree against an earlier commit, in one process.

The machines here change speed by 2x within minutes, so two benchmark runs of two versions
do not compare; this times both versions' ``read_bvh`` alternately (order swapped every
round) beside the floor, and reports each one's median ratio to the floor and the median of
the per-round ratios new / old.

    python benchmarks/ab_bvh.py REV [--rounds N] [--write]

With ``--write`` it times ``format_bvh`` of each file as read and rewritten in XYZ order, and
checks that both versions write the same text (the floor is then Python's ``"%.6f"`` template
over the motion block alone).

REV's ``libs/motionmodel`` is extracted into a temporary directory as the package
``motionmodel_rev`` (its absolute imports renamed), so both versions import side by side.
"""

from __future__ import annotations

import argparse
import importlib
import re
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from collections.abc import Callable, Mapping
from functools import partial
from io import BytesIO
from pathlib import Path
from typing import Any

from bench_bvh import DATA, FILES, floor_load

import motionmodel.io.bvh as current

ROOT = Path(__file__).resolve().parents[1]
_IMPORT = re.compile(rb"(from |import |\")motionmodel(\.|\b)")


def extract(rev: str, into: Path) -> None:
    """REV's motionmodel package as ``into/motionmodel_rev``."""
    archive = subprocess.run(
        ["git", "archive", rev, "libs/motionmodel/src/motionmodel"], cwd=ROOT, check=True, capture_output=True
    ).stdout
    prefix = "libs/motionmodel/src/motionmodel"
    with tarfile.open(fileobj=BytesIO(archive)) as tar:
        for member in tar.getmembers():
            if not member.isfile():
                continue
            target = into / "motionmodel_rev" / member.name[len(prefix) + 1 :]
            target.parent.mkdir(parents=True, exist_ok=True)
            data = tar.extractfile(member).read()  # type: ignore[union-attr]
            if target.suffix == ".py":
                # Module paths in import statements and in the lazy export table ("...").
                data = _IMPORT.sub(rb"\1motionmodel_rev\2", data)
            target.write_bytes(data)


def alternate(calls: Mapping[str, Callable[[], Any]], rounds: int) -> tuple[dict[str, list[float]], float]:
    """Seconds of each call per round, timed one after another with the order reversed every
    round, and the median per-round ratio of "new" to "old"."""
    times: dict[str, list[float]] = {name: [] for name in calls}
    names = list(calls)
    for i in range(rounds):
        for name in names if i % 2 else names[::-1]:
            start = time.perf_counter()
            calls[name]()
            times[name].append(time.perf_counter() - start)
    ratio = statistics.median(n / o for n, o in zip(times["new"], times["old"], strict=True))
    return times, ratio


def write_calls(old: Any, path: Path) -> dict[str, Callable[[], Any]]:
    """format_bvh of the clip as read, old and new (checked equal), beside the "%.6f" floor."""
    motion = current.read_bvh(path)
    for order in (None, "XYZ"):
        if old.format_bvh(motion, rotation_order=order) != current.format_bvh(motion, rotation_order=order):
            raise SystemExit(f"{path.name}: the two versions write different text (rotation_order={order})")
    values = current._channel_values(
        motion, current._write_plan(motion.skeleton, None, motion.source_euler is not None)
    )
    row = " ".join(["%.6f"] * values.shape[1]) + "\n"

    def floor() -> str:
        return (row * values.shape[0]) % tuple(values.ravel().tolist())

    return {
        "floor": floor,
        "old": lambda: (old.format_bvh(motion), old.format_bvh(motion, rotation_order="XYZ")),
        "new": lambda: (current.format_bvh(motion), current.format_bvh(motion, rotation_order="XYZ")),
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("rev")
    parser.add_argument("--rounds", type=int, default=101)
    parser.add_argument("--write", action="store_true", help="time format_bvh instead of read_bvh")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        extract(args.rev, Path(tmp))
        sys.path.insert(0, tmp)
        old = importlib.import_module("motionmodel_rev.io.bvh")
        print(f"old: {args.rev} ({old.__file__}), new: working tree; {args.rounds} rounds")
        for label, rel in FILES.items():
            path = DATA / rel
            rounds = max(11, args.rounds // 3) if label.startswith("CMU") else args.rounds
            if args.write:
                calls = write_calls(old, path)
            else:
                calls = {
                    "floor": partial(floor_load, path),
                    "old": partial(old.read_bvh, path),
                    "new": partial(current.read_bvh, path),
                }
            times, per_round = alternate(calls, rounds)
            f = statistics.median(times["floor"])
            print(
                f"{label:28s} floor {f * 1e3:6.2f} ms   old {statistics.median(times['old']) / f:.2f}x"
                f"   new {statistics.median(times['new']) / f:.2f}x   new/old {per_round:.3f}"
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
