"""`motionmodel inspect FILE [--json]`: what a motion file holds (joints, frames, steps, speed)."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from motionmodel.analysis.summary import MotionSummary, summarize_motion
from motionmodel.core.framerate import format_fps, nominal_fps
from motionmodel.io.formats import read_motion


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "inspect",
        help="summarise a motion file (BVH, or AMC beside its ASF)",
        description="Joints, frames, fps, duration, detected unit, figure height, step count, "
        "median speed, foot-skating ratio and keyframes of one motion file.",
    )
    parser.add_argument("file", help="a .bvh file, or an .amc file with one .asf beside it")
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    parser.set_defaults(func=run)


def format_summary(summary: MotionSummary, source: str) -> str:
    """The human-readable report."""
    skating = "n/a (no feet found)" if summary.skating_ratio is None else f"{summary.skating_ratio:.3f}"
    lines = [
        f"{source}",
        f"  joints        {summary.joints}",
        f"  frames        {summary.frames} at {format_fps(summary.fps)} fps ({summary.duration_s:.2f} s)",
        f"  unit          {summary.unit}",
        f"  height        {summary.height_m:.2f} m",
        f"  steps         {summary.steps}",
        f"  speed         {summary.speed_mps:.2f} m/s (pelvis ground distance over time, whole cycles)",
        f"  skating ratio {skating}",
        f"  keyframes     {len(summary.keyframes)}",
    ]
    lines += [f"    {k.frame:6d}  {k.label}" for k in summary.keyframes]
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    summary = summarize_motion(read_motion(args.file))
    if args.json:
        # The file's nominal rate (30.0, not the 30.00003 its six-decimal frame time gives).
        json.dump({**summary.to_dict(), "fps": float(nominal_fps(summary.fps))}, sys.stdout)
        sys.stdout.write("\n")
    else:
        print(format_summary(summary, args.file))
    return 0
