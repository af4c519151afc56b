"""`motionmodel convert IN OUT [--fps N] [--rotation-order ZXY]`: BVH or ASF/AMC to BVH."""

from __future__ import annotations

import argparse
import re
from typing import Any

from motionmodel.core.ops import resample
from motionmodel.io.formats import read_motion, write_motion


def _positive_fps(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--fps must be a number, got {text!r}") from None
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"--fps must be a positive number, got {text!r}")
    return value


def _rotation_order(text: str) -> str:
    order = text.upper()
    if not re.fullmatch(r"[XYZ]{3}", order) or len(set(order)) != 3:
        raise argparse.ArgumentTypeError(
            f"--rotation-order must be three distinct letters of X, Y, Z (e.g. ZXY), got {text!r}"
        )
    return order


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "convert",
        help="convert a motion file (BVH or ASF/AMC in; the output format follows OUT's suffix)",
        description="Read IN (.bvh, or .amc with one .asf beside it), optionally resample it, "
        "and write OUT in the format its suffix names.",
    )
    parser.add_argument("input", metavar="IN", help="the source motion file")
    parser.add_argument("output", metavar="OUT", help="the file to write, e.g. out.bvh")
    parser.add_argument("--fps", type=_positive_fps, help="resample to this frame rate (slerp)")
    parser.add_argument(
        "--rotation-order",
        type=_rotation_order,
        help="Euler order for every joint's rotation channels in the output (default: the source's)",
    )
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    motion = read_motion(args.input)
    if args.fps is not None:
        motion = resample(motion, args.fps)
    write_motion(motion, args.output, rotation_order=args.rotation_order)
    return 0
