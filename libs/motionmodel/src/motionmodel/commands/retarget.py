"""`motionmodel retarget IN OUT --rig RIG.bvh|.glb [--map FILE.json]`: a motion onto another skeleton."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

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
    write_motion(retarget(motion, rig, joint_map=joint_map), args.output)
    return 0
