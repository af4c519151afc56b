"""Command-language speed: parsing a script beside reading the same plan sent as JSON.

For each script (English and Chinese, one segment, a chained four, three characters), in
turn within every round: ``parse`` (text -> checked plan), ``Plan.from_json`` (the same plan
as JSON -> checked plan, what a client sending the plan costs), ``json.loads`` of that JSON
(the floor: no checks, no objects) and ``describe`` (plan -> text). Medians in microseconds,
and the per-round median of parse / from_json.

    python benchmarks/bench_language.py [--rounds N]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

from motionmodel.semantics import Plan, describe, parse

RESULTS = Path(__file__).resolve().parent / "results"
SCRIPTS = {
    "en, one segment": "walk four steps to A",
    "zh, one segment": "走四步到达点A",
    "en, four chained": "walk to A, then wave with the right hand, then run to B, then bow",
    "zh, four chained": "走到A，然后用右手挥手，然后跑到B，然后鞠躬",
    "en, three characters": (
        "A: slowly walk four steps to P; B: wave twice at Q; C: turn left, then run to (3, 4)"
    ),
}


def alternate(calls: dict[str, Callable[[], Any]], rounds: int, inner: int) -> dict[str, list[float]]:
    """Seconds per call of each function, ``inner`` calls per round, the order reversed every round."""
    names = list(calls)
    times: dict[str, list[float]] = {n: [] for n in names}
    for r in range(rounds):
        for name in names if r % 2 == 0 else names[::-1]:
            fn = calls[name]
            start = time.perf_counter()
            for _ in range(inner):
                fn()
            times[name].append((time.perf_counter() - start) / inner)
    return times


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=40)
    ap.add_argument("--inner", type=int, default=50)
    args = ap.parse_args(argv)
    rows = []
    columns = ("parse", "from_json", "json.loads", "describe", "parse/from_json")
    print(f"{'script':22s} " + " ".join(f"{c:>10s}" for c in columns))
    for label, script in SCRIPTS.items():
        plan = parse(script)
        text = plan.to_json()
        language = "zh" if label.startswith("zh") else "en"
        calls: dict[str, Callable[[], Any]] = {
            "parse": partial(parse, script),
            "from_json": partial(Plan.from_json, text),
            "json.loads": partial(json.loads, text),
            "describe": partial(describe, plan, language),
        }
        times = alternate(calls, args.rounds, args.inner)
        us = {name: statistics.median(t) * 1e6 for name, t in times.items()}
        ratio = statistics.median(p / j for p, j in zip(times["parse"], times["from_json"], strict=True))
        rows.append({"script": script, "label": label, "median_us": us, "parse_over_from_json": ratio})
        print(f"{label:22s} " + " ".join(f"{us[c]:8.1f}us" for c in columns[:4]) + f" {ratio:10.2f}")
    RESULTS.mkdir(exist_ok=True)
    out = {"cores": os.cpu_count(), "rounds": args.rounds, "inner": args.inner, "rows": rows}
    (RESULTS / "bench_language.json").write_text(json.dumps(out, indent=2, ensure_ascii=False))
    return 0


if __name__ == "__main__":
    sys.exit(main())
