"""``motionmodel track VIDEO -o TRACKS.json``: pedestrian paths from a fixed-camera video."""

from __future__ import annotations

import argparse
import logging
from pathlib import Path

from motionmodel.commands.progress import ProgressBar
from motionmodel.core.framerate import format_fps

log = logging.getLogger(__name__)


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "track",
        help="track pedestrians in a fixed-camera video",
        description="Detect and track every pedestrian in a fixed-camera video; write one path per person.",
    )
    p.add_argument("video", type=Path, help="the video file (any container and codec OpenCV decodes)")
    p.add_argument("-o", "--output", type=Path, required=True, help="tracks JSON to write")
    p.add_argument("--mot", type=Path, help="also write MOTChallenge text (1-based frames) here")
    p.add_argument(
        "--homography",
        type=Path,
        help="image-to-ground mapping: a 3x3 matrix text file, or a Tsai calibration .xml (PETS)",
    )
    p.add_argument(
        "--homography-order",
        choices=("xy", "rowcol"),
        default="xy",
        help="whether the matrix takes [x, y, 1] pixels or [row, col, 1] (ETH H.txt); default xy",
    )
    p.add_argument(
        "--image-scale",
        type=float,
        default=1.0,
        help="frame size relative to the image the calibration was made for (PETS09 mp4: 0.625)",
    )
    p.add_argument(
        "--detector",
        default="combined",
        help="bgsub | knn | hog | combined | onnx:MODEL.onnx (default combined)",
    )
    p.add_argument("--fps", type=float, help="frame rate to use instead of the file's (PETS09 is 7)")
    p.add_argument("--stride", type=int, default=1, help="process every N-th frame")
    p.add_argument("--start", type=int, default=0, help="first frame (0-based)")
    p.add_argument("--stop", type=int, help="stop before this frame")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from motionmodel.io.trajectories import write_mot, write_tracks_json
    from motionmodel.tracking.ground import load_ground_mapper
    from motionmodel.tracking.paths import per_frame_kinematics
    from motionmodel.tracking.pipeline import track_video

    ground = (
        load_ground_mapper(args.homography, image_scale=args.image_scale, order=args.homography_order)
        if args.homography
        else None
    )

    with ProgressBar("track", unit="frames") as bar:

        def progress(done: int, total: int) -> None:
            bar(done, total)
            if not bar.enabled:
                log.info("frame %d/%s", done, total or "?")

        result = track_video(
            args.video,
            detector=args.detector,
            fps=args.fps,
            stride=args.stride,
            start=args.start,
            stop=args.stop,
            ground=ground,
            progress=progress,
        )
    info = result.info
    meta = {
        "video": str(args.video),
        "width": info.width,
        "height": info.height,
        "fps": info.fps,
        "fps_in_file": info.fps_in_file,
        "frames_processed": result.frames_processed,
        "stride": result.stride,
        "detector": result.detector,
        "ground": "metres" if ground is not None else None,
    }
    extras = per_frame_kinematics(result.tracks, info.fps)
    write_tracks_json(result.tracks, args.output, meta=meta, extras=extras)
    if args.mot:
        write_mot(result.tracks, args.mot)
    print(
        f"{len(result.tracks)} tracks over {result.frames_processed} frames at {format_fps(info.fps)} fps "
        f"(tracked at {result.frames_per_second():.1f} frames/s) -> {args.output}"
    )
    return 0
