"""`motionmodel synth MODEL [--knob speed=1.2] [--alpha ...] [--beta ...] [--seed N] [--cycles N]
[--to X,Z] [--heading DEG] -o OUT.bvh`."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from motionmodel.analysis.quality import QualityReport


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
        "--allow-unnatural",
        action="store_true",
        help="write the motion even when its quality report fails (by default that is an error)",
    )
    parser.add_argument(
        "--report", metavar="FILE.json", help="write the quality report (also when the request is refused)"
    )
    parser.add_argument(
        "-o",
        "--output",
        required=True,
        metavar="OUT.bvh",
        help="BVH to write (characters 2..K of a multi-character model get _2, _3, ... suffixes)",
    )
    parser.set_defaults(func=run)


def quality_lines(report: QualityReport) -> list[str]:
    """The quality report as the lines ``synth`` prints."""
    verdict = "natural" if report.natural else "NOT natural: " + "; ".join(report.problems)
    return [
        f"  quality       {verdict}",
        f"  speed         {report.speed_mps:.2f} m/s (ground distance over time, whole cycles)",
        f"  acceleration  pelvis p99 {report.pelvis_accel_p99:.1f} m/s2 = "
        f"{report.pelvis_accel_ratio:.2f}x the jerkiest take of its speed, "
        f"{report.pelvis_accel_ratio_to_median:.2f}x the takes' median",
        f"                all joints p99 {report.joint_accel_p99:.1f} m/s2 = "
        f"{report.joint_accel_ratio:.2f}x, {report.joint_accel_ratio_to_median:.2f}x the median",
        f"  feet          skating {report.skating:.1%} (allowed {report.skating_limit:.1%}), "
        f"largest plant drift {100 * report.foot_plant_residual_m:.1f} cm",
    ]


def _write_report(path: str | None, report: QualityReport | None) -> None:
    if path and report is not None:
        Path(path).write_text(json.dumps(report.to_dict(), indent=2) + "\n", encoding="utf-8")


def run(args: argparse.Namespace) -> int:
    import numpy as np

    from motionmodel.core.framerate import format_fps
    from motionmodel.errors import UnnaturalMotionError
    from motionmodel.io.bvh import write_bvh
    from motionmodel.model.generate import generate
    from motionmodel.model.storage import load_model

    model = load_model(args.model)
    try:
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
            allow_unnatural=args.allow_unnatural,
        )
    except UnnaturalMotionError as exc:
        from motionmodel.analysis.quality import QualityReport

        _write_report(args.report, exc.report if isinstance(exc.report, QualityReport) else None)
        raise
    out = Path(args.output)
    for k, motion in enumerate(result.motions):
        path = out if k == 0 else out.with_name(f"{out.stem}_{k + 1}{out.suffix}")
        write_bvh(motion, path)
    errors = result.meta.get("constraint_errors")
    print(
        f"{out}: {result.motions[0].n_frames} frames at {format_fps(model.fps)} fps, {len(result.pieces)} "
        f"pieces, Mahalanobis {result.meta['mahalanobis']:.2f}"
        + (f", constraint errors {errors}" if errors else "")
    )
    if result.quality is not None:
        print("\n".join(quality_lines(result.quality)))
    _write_report(args.report, result.quality)
    return 0
