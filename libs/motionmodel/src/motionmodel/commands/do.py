"""`motionmodel do MODEL... "walk four steps to A, then run to B" --point A=3,4 -o OUT.glb`: play a script."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

from motionmodel.commands.synth import _numbers, _point, quality_lines

if TYPE_CHECKING:
    from motionmodel.core.motion import Motion, Scene
    from motionmodel.semantics.planner import PlannedMotion


def _named_point(text: str) -> tuple[str, tuple[float, ...]]:
    """NAME=X,Z, or NAME=X,Y,Z for an object Y metres above the ground (to pick up)."""
    name, sep, where = text.partition("=")
    if not sep or not name.strip():
        raise argparse.ArgumentTypeError(
            f"--point must look like NAME=X,Z or NAME=X,Y,Z (e.g. A=3,4 or B=1,0.8,2), got {text!r}"
        )
    values = _numbers(where)
    if len(values) == 3:
        return name.strip(), (values[0], values[1], values[2])
    return name.strip(), _point(where)


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "do",
        help="act out a command script (English or Chinese) with gait and action models",
        description='Turn a script such as "walk four steps to A, then run to B" or "走四步到达点A" into '
        "motion: every segment is a constrained synthesis from where the previous one ended, joined "
        "smoothly. The last argument is the script, or a plan as a .json file; the others are model "
        "files (one per action, trained on one skeleton: `motionmodel train --action NAME`). Only "
        "actions with a model play; a turn between two gaits becomes the heading the first ends with, "
        "and with turn_left and turn_right models any other turns on the spot. With a stand "
        "(and walk_start) model, gaits begin and end standing.",
    )
    parser.add_argument(
        "inputs", nargs="+", metavar="MODEL.npz... SCRIPT", help="model files, then the script or PLAN.json"
    )
    parser.add_argument("--plan", metavar="FILE.json", help="read the plan from this file (then no script)")
    parser.add_argument(
        "--point",
        type=_named_point,
        action="append",
        default=[],
        metavar="NAME=X,Z",
        help="a named point of the scene, metres on the ground (repeatable)",
    )
    parser.add_argument(
        "--start", type=_point, default=(0.0, 0.0), metavar="X,Z", help="where the first character starts"
    )
    parser.add_argument(
        "--start-heading", type=float, default=0.0, metavar="DEG", help="start heading (0 faces +Z, 90 +X)"
    )
    parser.add_argument(
        "--allow-unnatural", action="store_true", help="write the motion even when a quality report fails"
    )
    parser.add_argument("--plan-json", metavar="PLAN.json", help="write the plan the script became")
    parser.add_argument(
        "--preview", metavar="OUT.png", help="also draw the key poses and a top view of the paths and points"
    )
    parser.add_argument("--report", metavar="REPORT.json", help="write the timeline and quality reports")
    parser.add_argument(
        "-o",
        "--output",
        required=True,
        metavar="OUT.glb|OUT.bvh",
        help="GLB (every character in one file) or BVH (one file per character after the first: _NAME)",
    )
    parser.set_defaults(func=run)


def _names(result: PlannedMotion) -> list[str]:
    return [c.name or f"character_{k + 1}" for k, c in enumerate(result.characters)]


def _shown(result: PlannedMotion) -> Motion | Scene:
    """One character's motion, or every character on one time axis (the shorter hold their end)."""
    from motionmodel.core.motion import Scene

    motions = [c.motion for c in result.characters]
    if len(motions) == 1:
        return motions[0]
    return Scene.held(motions, _names(result))


def write_planned(result: PlannedMotion, output: str) -> list[Path]:
    """The characters' motions as ``output`` says (see the ``-o`` help); the files written."""
    from motionmodel.errors import MotionParseError
    from motionmodel.io.formats import write_motion
    from motionmodel.io.gltf import write_glb

    out = Path(output)
    suffix = out.suffix.lower()
    if suffix not in (".glb", ".bvh"):
        raise MotionParseError(f"{out}: write .glb or .bvh, not {suffix or '(no suffix)'}", source=str(out))
    characters = result.characters
    names = _names(result)
    if len(characters) == 1:
        write_motion(characters[0].motion, out)
        return [out]
    if suffix == ".glb":
        write_glb(_shown(result), out)
        return [out]
    paths = [out] + [out.with_name(f"{out.stem}_{name}{out.suffix}") for name in names[1:]]
    for c, path in zip(characters, paths, strict=True):
        write_motion(c.motion, path)
    return paths


def run(args: argparse.Namespace) -> int:
    from motionmodel.errors import CommandError
    from motionmodel.semantics import Plan, parse
    from motionmodel.semantics.planner import ModelSet, plan_motion

    inputs = list(args.inputs)
    if args.plan is None:
        if len(inputs) < 2:
            raise CommandError("give the model files and then the script (or --plan FILE.json)")
        script = inputs.pop()
    points = dict(args.point)
    models = ModelSet.load(inputs)
    if args.plan is not None or script.lower().endswith(".json"):
        source = Path(args.plan if args.plan is not None else script)
        try:
            text = source.read_text(encoding="utf-8")
        except UnicodeDecodeError as exc:
            raise CommandError(f"{source}: the plan is not UTF-8 text ({exc.reason})") from None
        try:
            plan = Plan.from_json(text, actions=models.playable, points=points)
        except CommandError as exc:
            raise CommandError(f"{source}: {exc}") from None
    else:
        plan = parse(script, actions=models.playable, points=points)
    if args.plan_json:
        Path(args.plan_json).write_text(plan.to_json() + "\n", encoding="utf-8")
    result = plan_motion(
        plan,
        models,
        points=points,
        start=args.start,
        heading=args.start_heading,
        allow_unnatural=args.allow_unnatural,
    )
    written = write_planned(result, args.output)
    if args.preview:
        from motionmodel.render.preview import write_preview_png

        ground = {name: (p[0], p[-1]) for name, p in points.items()}
        write_preview_png(_shown(result), args.preview, points=ground)
    if args.report:
        Path(args.report).write_text(
            json.dumps(result.to_dict(), indent=2, ensure_ascii=False) + "\n", "utf-8"
        )
    for k, character in enumerate(result.characters):
        path = written[k] if len(written) == len(result.characters) else written[0]
        motion = character.motion
        who = f" ({character.name})" if character.name else ""
        print(f"{path}{who}: {motion.n_frames} frames at {motion.fps:g} fps")
        if character.ends == "none":
            print("  begins and ends mid-stride: standing ends could not reach the place this way")
        for entry in character.timeline:
            steps = f", {entry.steps} steps" if entry.steps is not None else ""
            print(f"  {entry.start_frame:5d}-{entry.end_frame:<5d} {entry.label}{steps}")
            if entry.quality is not None:
                print("\n".join("    " + line for line in quality_lines(entry.quality)))
        for j in character.joins:
            print(f"  join at frame {j.frame}: {j.before} -> {j.after}")
            if j.quality is not None:
                print("\n".join("    " + line for line in quality_lines(j.quality)))
        if character.quality is not None and len(character.timeline) > 1:
            if not character.judged_as_whole:
                # A walk and a bow average to a speed neither moves at: no whole-motion verdict.
                print("  the whole motion: not judged as one (it mixes gaits with standing or gestures:")
                print("    the segments and joins above decide)")
            else:
                print("  the whole motion, joins included (compared with the takes of its mean speed):")
                print("\n".join("    " + line for line in quality_lines(character.quality)))
    return 0
