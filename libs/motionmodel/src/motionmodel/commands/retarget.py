"""`motionmodel retarget IN OUT --rig RIG.bvh|.glb [--map FILE.json] [--fps FPS] [--twists-like TAKE]`:
a motion onto another skeleton."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from motionmodel.commands.convert import _positive_fps
from motionmodel.errors import RetargetError
from motionmodel.io.formats import read_motion, write_motion


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "retarget",
        help="move a motion onto another skeleton (a BVH or GLB rig)",
        description="Read IN, perform it on the skeleton of RIG (the joints matched by name, "
        "or by --map), and write OUT in the format its suffix names (.bvh or .glb).",
    )
    parser.add_argument("input", metavar="IN", help="the source motion (.bvh, .amc, .glb)")
    parser.add_argument("output", metavar="OUT", help="the file to write, e.g. out.bvh or out.glb")
    parser.add_argument(
        "--rig", required=True, metavar="RIG", help="the target skeleton: a .bvh or .glb file"
    )
    parser.add_argument(
        "--map",
        dest="joint_map",
        metavar="FILE.json",
        help='a JSON object of source joint name -> target joint name, e.g. {"Hips": "pelvis"}',
    )
    parser.add_argument(
        "--fps", type=_positive_fps, metavar="FPS", help="resample the output to this rate (e.g. 30)"
    )
    parser.add_argument(
        "--twists-like",
        metavar="TAKE",
        help="a take on the rig's skeleton whose first frame the output's bones twist like, so "
        "that the output joins that rig's own actions (the iClone pick-up before a Bandai walk); "
        "the output takes its frame rate unless --fps is given",
    )
    parser.set_defaults(func=run)


def read_joint_map(path: str | Path) -> dict[str, str]:
    """A joint map from a JSON file: one object whose keys and values are joint names."""
    p = Path(path)
    try:
        data = json.loads(p.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise RetargetError(
            f"{p}: line {exc.lineno}, column {exc.colno}: not valid JSON ({exc.msg})"
        ) from None
    except UnicodeDecodeError:
        raise RetargetError(f"{p}: not a UTF-8 text file") from None
    if not isinstance(data, dict):
        raise RetargetError(
            f"{p}: expected a JSON object of source joint -> target joint, got {type(data).__name__}"
        )
    bad = [f"{k!r}: {v!r}" for k, v in data.items() if not isinstance(v, str)]
    if bad:
        raise RetargetError(
            f"{p}: every value must be a target joint name (a string); not {', '.join(bad[:5])}"
        )
    return {str(k): str(v) for k, v in data.items()}


def run(args: argparse.Namespace) -> int:
    from motionmodel.retarget import read_rig, retarget

    joint_map = read_joint_map(args.joint_map) if args.joint_map else None
    rig = read_rig(args.rig)
    motion = read_motion(args.input)
    out = retarget(motion, rig, joint_map=joint_map)
    like = read_motion(args.twists_like) if args.twists_like else None
    fps = args.fps if args.fps is not None or like is None else like.fps
    if fps is not None:
        from motionmodel.core.ops import resample

        out = resample(out, fps)
    if like is not None:
        from motionmodel.retarget.twists import twists_like

        if not like.skeleton.same_topology(out.skeleton):
            raise RetargetError(f"{args.twists_like}: not a take on the rig's skeleton ({like.n_joints} j)")
        out = twists_like(out, like)
    write_motion(out, args.output)
    return 0
