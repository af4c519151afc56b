"""``motionmodel preview IN... -o OUT.png|OUT.gif|OUT.mp4``: look at motions before using them."""

from __future__ import annotations

import argparse
import logging
from pathlib import Path

from motionmodel.core.framerate import format_fps
from motionmodel.core.motion import Motion, Scene
from motionmodel.errors import MotionShapeError

log = logging.getLogger(__name__)

SUFFIXES = (".png", ".gif", ".mp4")


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "preview",
        help="render a motion or a multi-character scene as a PNG, GIF or MP4 preview",
        description=(
            "PNG: a strip of key poses from the side and a top view of the root paths. GIF/MP4: "
            "stick figures from the side and the front. Several inputs (or a GLB with several "
            "characters) are shown together as one scene."
        ),
    )
    p.add_argument("inputs", nargs="+", type=Path, metavar="IN", help="BVH, AMC or GLB files")
    p.add_argument("-o", "--output", required=True, type=Path, help="OUT.png, OUT.gif or OUT.mp4")
    p.add_argument("--poses", type=int, default=8, help="key poses in a PNG (default 8)")
    p.add_argument("--fps", type=float, default=15.0, help="frame rate of a GIF/MP4 (default 15)")
    p.add_argument("--size", type=int, default=320, help="pixels per view in a GIF/MP4 (default 320)")
    p.set_defaults(func=run)


def _load(paths: list[Path]) -> Motion | Scene:
    """One motion, or a scene of every character in the inputs (cut to the shortest)."""
    from motionmodel.io.formats import read_motion
    from motionmodel.io.glb_read import scene_from_glb

    motions: list[Motion] = []
    for path in paths:
        if path.suffix.lower() == ".glb":
            motions += scene_from_glb(path).motions
        else:
            motions.append(read_motion(path))
    if len(motions) == 1:
        return motions[0]
    rates = {round(m.fps, 6) for m in motions}
    if len(rates) > 1:
        shown = ", ".join(format_fps(r) for r in sorted(rates))
        raise MotionShapeError(f"inputs shown together must share one frame rate, got {shown} fps")
    n = min(m.n_frames for m in motions)
    if any(m.n_frames != n for m in motions):
        log.info("cutting every input to the shortest, %d frames", n)
    names = [m.name or f"character_{k + 1}" for k, m in enumerate(motions)]
    unique = [name if names.count(name) == 1 else f"{name}_{k + 1}" for k, name in enumerate(names)]
    return Scene.of([m[:n] for m in motions], unique)


def run(args: argparse.Namespace) -> int:
    out: Path = args.output
    suffix = out.suffix.lower()
    if suffix not in SUFFIXES:
        raise MotionShapeError(f"{out}: the preview must be one of {', '.join(SUFFIXES)}")
    source = _load(list(args.inputs))
    if suffix == ".png":
        from motionmodel.render.preview import write_preview_png

        write_preview_png(source, out, n_poses=args.poses)
    else:
        from motionmodel.render.animation import write_preview_animation

        write_preview_animation(source, out, fps=args.fps, size=args.size)
    log.info("wrote %s", out)
    return 0
