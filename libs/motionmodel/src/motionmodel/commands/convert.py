"""`motionmodel convert IN OUT` or `convert IN... --out-dir DIR --to glb`: motion files between formats."""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path
from typing import Any

from motionmodel.commands.progress import ProgressBar
from motionmodel.core.motion import Motion
from motionmodel.core.ops import resample
from motionmodel.errors import MotionModelError
from motionmodel.io.formats import WRITE_SUFFIXES, read_motion, write_motion

FBX = ".fbx"
TARGETS = tuple(s.lstrip(".") for s in (*WRITE_SUFFIXES, FBX))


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
        help="convert motion files (BVH, ASF/AMC or GLB in; BVH, GLB or FBX out)",
        description="Read IN (.bvh, .glb, or .amc with one .asf beside it), optionally resample it, "
        "and write OUT in the format its suffix names. With --out-dir, convert every IN into DIR "
        "(named after IN, suffix from --to), with a progress bar when stderr is a terminal; a file "
        "that fails is reported and the others go on. FBX is written by Blender (headless).",
    )
    parser.add_argument("paths", nargs="+", metavar="IN [OUT]", help="IN OUT, or several IN with --out-dir")
    parser.add_argument("--out-dir", type=Path, help="convert every IN into this folder (created if missing)")
    parser.add_argument(
        "--to", choices=TARGETS, default="bvh", help="output format with --out-dir (default bvh)"
    )
    parser.add_argument("--fps", type=_positive_fps, help="resample to this frame rate (slerp)")
    parser.add_argument(
        "--rotation-order",
        type=_rotation_order,
        help="Euler order for every joint's rotation channels in BVH output (default: the source's)",
    )
    parser.set_defaults(func=run)


def convert_file(source: Path, target: Path, *, fps: float | None, rotation_order: str | None) -> Motion:
    """Read ``source``, resample it to ``fps`` if given, write ``target`` by its suffix."""
    motion = read_motion(source)
    if fps is not None:
        motion = resample(motion, fps)
    if target.suffix.lower() == FBX:
        from motionmodel.io.fbx import write_fbx

        write_fbx(motion, target)
    else:
        write_motion(motion, target, rotation_order=rotation_order)
    return motion


def _targets(sources: list[Path], out_dir: Path, suffix: str) -> list[Path]:
    targets = [out_dir / (s.stem + suffix) for s in sources]
    first: dict[Path, Path] = {}
    for source, target in zip(sources, targets, strict=True):
        if target in first:
            raise MotionModelError(f"{first[target]} and {source} would both be written to {target}")
        first[target] = source
    return targets


def run(args: argparse.Namespace) -> int:
    paths = [Path(p) for p in args.paths]
    if args.out_dir is None:
        if len(paths) != 2:
            raise MotionModelError(
                f"convert takes IN OUT, or several IN with --out-dir DIR; got {len(paths)} paths"
            )
        convert_file(paths[0], paths[1], fps=args.fps, rotation_order=args.rotation_order)
        return 0

    targets = _targets(paths, args.out_dir, f".{args.to}")
    args.out_dir.mkdir(parents=True, exist_ok=True)
    failed = 0
    with ProgressBar("convert", total=len(paths), unit="files") as bar:
        for source, target in zip(paths, targets, strict=True):
            try:
                convert_file(source, target, fps=args.fps, rotation_order=args.rotation_order)
            except (MotionModelError, OSError) as exc:
                failed += 1
                message = str(exc) if str(source) in str(exc) else f"{source}: {exc}"
                # On a line of its own above the bar (which redraws below it).
                sys.stderr.write(("\r\x1b[K" if bar.enabled else "") + f"motionmodel convert: {message}\n")
            bar.advance()
    done = len(paths) - failed
    print(
        f"converted {done} of {len(paths)} files into {args.out_dir}"
        + (f"; {failed} failed" if failed else "")
    )
    return 2 if failed else 0
