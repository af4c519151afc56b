"""`motionmodel reconstruct MODEL CLIP -o OUT.bvh`: project each unit of a clip, re-synthesise it."""

from __future__ import annotations

import argparse
from typing import Any


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "reconstruct",
        help="project every cycle of a clip onto a model and write the model's rebuilt version",
        description="Cut CLIP into the model's units, project each (align to the reference, project "
        "shape and timing), re-synthesise it in place and write the units end to end as BVH.",
    )
    parser.add_argument("model", metavar="MODEL", help="model file from `motionmodel train`")
    parser.add_argument("clip", metavar="CLIP", help="motion file (.bvh, or .amc with one .asf beside it)")
    parser.add_argument("-o", "--output", required=True, metavar="OUT.bvh", help="BVH to write")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from motionmodel.io.bvh import write_bvh
    from motionmodel.io.formats import read_motion
    from motionmodel.model.reconstruct import reconstruct_clip
    from motionmodel.model.storage import load_model

    model = load_model(args.model)
    clip = read_motion(args.clip)
    result = reconstruct_clip(model, clip)
    write_bvh(result.motion, args.output)
    for row in result.units:
        print(
            f"unit at frame {row['start']}: {row['frames']} frames, error {row['error_cm']:.2f} cm, "
            f"Mahalanobis {row['mahalanobis']:.2f} (p={row['p_value']:.2f})"
        )
    print(f"{args.output}: {len(result.units)} units rebuilt, {result.motion.n_frames} frames")
    return 0
