"""`motionmodel train --action NAME FILES... -o MODEL [--variance 0.95] [--report REPORT.json]`.

NAME is any action of the vocabulary with takes: a gait (cut into cycles) or a non-cyclic
action, optionally with its side ("wave_right", "bow", "stand", "walk_start"; see
``model.actions``)."""

from __future__ import annotations

import argparse
import json
import logging
from pathlib import Path
from typing import Any

logger = logging.getLogger(__name__)


def _variance(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--variance must be a number in (0, 1], got {text!r}") from None
    if not 0.0 < value <= 1.0:
        raise argparse.ArgumentTypeError(f"--variance must be in (0, 1], got {text!r}")
    return value


def _gaits() -> tuple[str, ...]:
    from motionmodel.model.units import GAIT_ACTIONS

    return GAIT_ACTIONS


def _action(text: str) -> str:
    from motionmodel.model.actions import model_name, split_name
    from motionmodel.semantics.trainable import trainable_actions

    if model_name(*split_name(text)) in trainable_actions():  # "pickup" is "pick_up"
        return text
    raise argparse.ArgumentTypeError(
        f"--action {text!r} is not an action with takes: one of {', '.join(trainable_actions())}"
    )


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "train",
        help="train a deformable motion model of any action (walk, run, wave_right, bow, ...)",
        description="Cut the clips into gait cycles (left foot landing to left foot landing), align "
        "them to a reference by segment-wise DTW, and fit the geometry and timing PCA and the "
        "named knobs. Writes one model file (.npz).",
    )
    parser.add_argument(
        "files", nargs="+", metavar="FILES", help="motion files (.bvh, or .amc with one .asf beside it)"
    )
    parser.add_argument(
        "--action",
        default="walk",
        type=_action,
        help="the unit's action (default walk): a gait (" + ", ".join(_gaits()) + "), stand, walk_start, "
        "run_start, turn_left, turn_right (turning on the spot), or a gesture with its side "
        "where it has one (wave_right, raise_hand_both, bow, "
        "punch_left, ...)",
    )
    parser.add_argument(
        "-o", "--output", required=True, metavar="MODEL", help="model file to write, e.g. walk.npz"
    )
    parser.add_argument(
        "--variance", type=_variance, default=0.95, help="kept-variance fraction (default 0.95)"
    )
    parser.add_argument(
        "--report",
        metavar="REPORT.json",
        help="write a report: units, m and n, variance curves, knobs (R^2, ranges), training-set and "
        "leave-one-take-out reconstruction error (cm); the latter retrains once per take",
    )
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from motionmodel.commands.progress import ProgressBar
    from motionmodel.io.formats import read_motion
    from motionmodel.model.report import training_report
    from motionmodel.model.storage import save_model
    from motionmodel.model.training import check_clips, select_gait_units, train_units

    with ProgressBar("read", unit="clips") as bar:
        clips = []
        for k, f in enumerate(args.files):
            clips.append(read_motion(f))
            bar(k + 1, len(args.files))
    check_clips(clips)
    if args.action not in _gaits():
        return _run_action(args, clips)
    selection = select_gait_units(clips, args.action)
    units = selection.units
    with ProgressBar("train", unit="%") as bar:
        model = train_units(
            units,
            action=args.action,
            variance=args.variance,
            takes=clips,
            progress=lambda _stage, fraction: bar(round(100 * fraction), 100),
        )
    model.info["clips"] = [Path(f).name for f in args.files]
    model.info["groups"] = selection.groups
    model.info["left_out"] = selection.left_out
    save_model(model, args.output)
    print(
        f"{args.output}: {args.action} model from {len(units)} cycles of {len(clips)} clips, "
        f"m={model.m} geometry and n={model.n} timing components at {args.variance:.0%} variance"
    )
    for group in selection.groups:
        labels = ", ".join(str(label) for label in group["labels"])  # type: ignore[attr-defined]
        kept = "kept" if group["kept"] else "left out"
        print(f"  {group['units']:4d} cycles {kept}: {labels}")
    for row in selection.left_out[:10]:
        print(f"  left out {row['source']} frame {row['start']}: {row['reason']}")
    if args.report:
        logger.info("computing the leave-one-take-out error (one retraining per take)")
        report = training_report(model, units)
        Path(args.report).write_text(json.dumps(report, indent=2))
        loto = report["reconstruction_error_cm"]["leave_one_take_out"]
        train = report["reconstruction_error_cm"]["train"]["at_m"]
        print(
            f"{args.report}: training-set error {train['aligned_cm']:.2f} cm at m; leave-one-take-out "
            + (
                f"{loto['at_m']['aligned_cm']:.2f} cm at m, {loto['all']['aligned_cm']:.2f} cm with all"
                if loto
                else "n/a"
            )
        )
    return 0


def _run_action(args: argparse.Namespace, clips: list[Any]) -> int:
    """A non-cyclic action: one unit per take (``model.actions.train_action``)."""
    from motionmodel.commands.progress import ProgressBar
    from motionmodel.model.actions import train_action
    from motionmodel.model.report import action_report
    from motionmodel.model.storage import save_model

    with ProgressBar("train", unit="%") as bar:
        model = train_action(
            clips,
            args.action,
            variance=args.variance,
            progress=lambda _stage, fraction: bar(round(100 * fraction), 100),
        )
    model.info["clips"] = [Path(f).name for f in args.files]
    save_model(model, args.output)
    print(
        f"{args.output}: {args.action} model from {model.info['units']} units of {model.info['takes']} "
        f"takes, m={model.m} geometry and n={model.n} timing components, {model.duration():.2f} s"
    )
    if model.info.get("few_takes"):
        print(f"  few takes: {model.info['note']}")
    for name in model.info["left_out"]:
        print(f"  left out {name}: no {args.action} between two standing poses")
    if args.report:
        report = action_report(model)
        Path(args.report).write_text(json.dumps(report, indent=2))
        print(f"{args.report}: training report")
    return 0
