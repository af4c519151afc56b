"""The planner's cost: "walk four steps to A" through parse + plan_motion beside the same motion
asked of ``generate`` directly, and parse alone.

Walk and run models are trained from walk/bandai2 and run/bandai2 (or loaded with ``--models``).
The two paths are timed alternately in one process, warm, ``--repeats`` pairs; medians and the
median of the per-pair ratios are printed. A chained script (walk, then run) is timed too.

    python benchmarks/bench_planner.py [--repeats 30] [--models WALK.npz RUN.npz]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from pathlib import Path

from motionmodel.io.bvh import read_bvh
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.generate import generate
from motionmodel.model.storage import load_model
from motionmodel.model.training import collect_units, train_units
from motionmodel.semantics import parse
from motionmodel.semantics.planner import ModelSet, plan_motion

POINTS = {"A": (0.8, 2.2), "B": (4.0, 7.0)}


def _train(action: str, folder: Path) -> DeformableModel:
    clips = [read_bvh(f) for f in sorted(folder.glob("*.bvh"))]
    return train_units(collect_units(clips, action), action=action, takes=clips)


def _seconds(fn: object) -> float:
    t = time.perf_counter()
    fn()  # type: ignore[operator]
    return time.perf_counter() - t


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=30)
    parser.add_argument("--models", nargs=2, metavar=("WALK.npz", "RUN.npz"))
    args = parser.parse_args()
    if args.models:
        models = ModelSet.of([load_model(p) for p in args.models])
    else:
        mocap = Path(os.environ.get("MOTIONMODEL_DATA_DIR", "../shared/data")) / "mocap"
        models = ModelSet.of(
            [_train("walk", mocap / "walk" / "bandai2"), _train("run", mocap / "run" / "bandai2")]
        )
    script, chained = "walk four steps to A", "walk to A, then run to B"
    walk = models["walk"]

    def planned() -> None:
        plan_motion(parse(script, actions=models.playable, points=POINTS), models, points=POINTS)

    def raw() -> None:
        generate(walk, steps=4, to=POINTS["A"])

    def parsed() -> None:
        parse(script, actions=models.playable, points=POINTS)

    def chain() -> None:
        plan_motion(parse(chained, actions=models.playable, points=POINTS), models, points=POINTS)

    for fn in (planned, raw, chain):  # warm: caches of the foot search and the quality report
        fn()
    rows: dict[str, list[float]] = {"plan": [], "generate": [], "parse": [], "chain": []}
    for _ in range(args.repeats):
        rows["plan"].append(_seconds(planned))
        rows["generate"].append(_seconds(raw))
        rows["parse"].append(_seconds(parsed))
        rows["chain"].append(_seconds(chain))
    ratios = [p / g for p, g in zip(rows["plan"], rows["generate"], strict=True)]
    print(f"{args.repeats} alternating pairs, warm, medians:")
    print(f"  {script!r} through parse + plan_motion  {1e3 * statistics.median(rows['plan']):8.2f} ms")
    print(f"  the same as generate(steps=4, to=A)     {1e3 * statistics.median(rows['generate']):8.2f} ms")
    print(f"  ratio plan / generate (median of pairs) {statistics.median(ratios):8.3f}")
    print(f"  parse alone                             {1e3 * statistics.median(rows['parse']):8.3f} ms")
    print(f"  {chained!r}               {1e3 * statistics.median(rows['chain']):8.2f} ms")


if __name__ == "__main__":
    main()
