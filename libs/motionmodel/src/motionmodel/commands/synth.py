"""`motionmodel synth MODEL [--knob speed=1.2] [--alpha ...] [--beta ...] [--seed N] [--cycles N]
[--to X,Z] [--heading DEG] -o OUT.bvh`."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any


def _knob(text: str) -> tuple[str, float]:
    name, sep, value = text.partition("=")
    try:
        if not sep or not name:
            raise ValueError
        return name.strip(), float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"--knob must look like name=value (e.g. speed=1.2), got {text!r}"
        ) from None


def _numbers(text: str) -> list[float]:
    try:
        return [float(v) for v in text.replace(" ", ",").split(",") if v]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated numbers, got {text!r}") from None


def _point(text: str) -> tuple[float, float]:
    values = _numbers(text)
    if len(values) != 2:
        raise argparse.ArgumentTypeError(f"expected X,Z (two numbers, metres), got {text!r}")
    return values[0], values[1]


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive whole number, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive whole number, got {text!r}")
    return value


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "synth",
        help="synthesise motion from a trained model (knobs, raw parameters, a prior sample, constraints)",
        description="Play a model's cycles as BVH. The root starts above the origin facing +Z (world "
        "axes of the training clips; in the Bandai and CMU data +X is the character's left) unless "
        "--start / --start-heading say otherwise.",
    )
    parser.add_argument("model", metavar="MODEL", help="model file from `motionmodel train`")
    parser.add_argument(
        "--knob",
        type=_knob,
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="a named knob, e.g. speed=1.2 or stride=1.3 (repeatable)",
    )
    parser.add_argument(
        "--alpha", type=_numbers, help="geometry parameters, comma-separated (leading components)"
    )
    parser.add_argument(
        "--beta", type=_numbers, help="timing parameters, comma-separated (leading components)"
    )
    parser.add_argument("--seed", type=int, help="draw the parameters from the prior with this seed")
    group = parser.add_mutually_exclusive_group()
    group.add_argument(
        "--cycles", type=_positive_int, help="number of cycles (default 1, or enough to reach --to)"
    )
    group.add_argument("--steps", type=_positive_int, help="number of steps (half cycles), right foot first")
    parser.add_argument(
        "--to", type=_point, metavar="X,Z", help="world ground point (metres) where the root ends"
    )
    parser.add_argument(
        "--heading",
        type=float,
        metavar="DEG",
        help="walking direction at the end, degrees (0 faces +Z, 90 faces +X)",
    )
    parser.add_argument("--duration", type=float, metavar="S", help="total duration in seconds")
    parser.add_argument(
        "--start", type=_point, default=(0.0, 0.0), metavar="X,Z", help="start point (default 0,0)"
    )
    parser.add_argument(
        "--start-heading", type=float, default=0.0, metavar="DEG", help="start heading (default 0)"
    )
    parser.add_argument(
        "-o",
        "--output",
        required=True,
        metavar="OUT.bvh",
        help="BVH to write (characters 2..K of a multi-character model get _2, _3, ... suffixes)",
    )
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    import numpy as np

    from motionmodel.io.bvh import write_bvh
    from motionmodel.model.generate import generate
    from motionmodel.model.storage import load_model

    model = load_model(args.model)
    result = generate(
        model,
        knobs=dict(args.knob) or None,
        alpha=args.alpha,
        beta=args.beta,
        rng=np.random.default_rng(args.seed) if args.seed is not None else None,
        cycles=args.cycles,
        steps=args.steps,
        to=args.to,
        end_heading_deg=args.heading,
        duration=args.duration,
        start=args.start,
        start_heading_deg=args.start_heading,
    )
    out = Path(args.output)
    for k, motion in enumerate(result.motions):
        path = out if k == 0 else out.with_name(f"{out.stem}_{k + 1}{out.suffix}")
        write_bvh(motion, path)
    errors = result.meta.get("constraint_errors")
    print(
        f"{out}: {result.motions[0].n_frames} frames at {model.fps:g} fps, {len(result.pieces)} pieces, "
        f"Mahalanobis {result.meta['mahalanobis']:.2f}" + (f", constraint errors {errors}" if errors else "")
    )
    return 0
