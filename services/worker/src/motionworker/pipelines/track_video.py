"""Tracking job: a stored video -> one path per pedestrian, as a tracks JSON blob on the video row.

Progress is reported by frame. Bad input (a file that stops decoding, a calibration that does
not load) fails the job with the library's message; the tracks blob is written only after the
whole video tracked, under a key fixed by the video id, so a re-delivered job overwrites rather
than duplicates, and a failed one leaves no tracks behind.
"""

from __future__ import annotations

import io
import json
import tempfile
from pathlib import Path, PurePosixPath
from typing import Any

import numpy as np

from motionmodel.errors import HomographyError, MotionModelError, TrackingError, VideoError
from motionmodel.io.trajectories import tracks_to_dict
from motionmodel.tracking.ground import GroundMapper, Homography, read_tsai_calibration
from motionmodel.tracking.paths import per_frame_kinematics
from motionmodel.tracking.pipeline import track_video
from motionstore.blobs.repository import BlobRepository
from motionstore.videos.tables import Video
from motionstore.videos.tasks import TrackVideoParams
from motionworker.runner import JobContext, JobFailed


def _ground(context: JobContext, params: TrackVideoParams, tmp: Path) -> GroundMapper | None:
    if params.homography is not None:
        return Homography(np.asarray(params.homography, dtype=np.float64))
    if params.calibration_blob_key is not None:
        path = tmp / "calibration.xml"
        path.write_bytes(context.blobs.get(params.calibration_blob_key))
        return read_tsai_calibration(path, image_scale=params.image_scale)
    return None


def run(context: JobContext) -> dict[str, Any]:
    job = context.job
    params = TrackVideoParams.model_validate(job.params)
    video = context.session.get(Video, params.video_id)
    if video is None or video.tenant_id != job.tenant_id:
        raise JobFailed("not-found", f"video {params.video_id} no longer exists")
    with tempfile.TemporaryDirectory(prefix="motionworker-") as tmp_dir:
        tmp = Path(tmp_dir)
        path = tmp / f"video{PurePosixPath(video.blob_key).suffix}"
        path.write_bytes(context.blobs.get(video.blob_key))
        expected = min(video.n_frames or params.max_frames, params.max_frames)
        total = max(1, -(-expected // params.stride))
        context.progress(0.0, f"tracking frame 0/{total}")

        def progress(done: int, _expected: int) -> None:
            context.progress(min(done / total, 0.99), f"tracking frame {done}/{total}")

        try:
            ground = _ground(context, params, tmp)
            result = track_video(
                path,
                detector=params.detector,
                fps=params.fps,
                stride=params.stride,
                stop=params.max_frames,
                ground=ground,
                progress=progress,
            )
        except VideoError as exc:
            raise JobFailed("bad-video", str(exc).replace(str(path), video.name)) from exc
        except HomographyError as exc:
            raise JobFailed("bad-homography", str(exc).replace(str(tmp), "")) from exc
        except (TrackingError, MotionModelError) as exc:
            raise JobFailed("tracking-failed", str(exc)) from exc
    fps = result.info.fps
    extras = per_frame_kinematics(result.tracks, fps)
    meta = {
        "video_id": str(video.id),
        "width": result.info.width,
        "height": result.info.height,
        "fps": fps,
        "fps_in_file": result.info.fps_in_file,
        "frames_processed": result.frames_processed,
        "stride": result.stride,
        "detector": result.detector,
        "ground": "metres" if any(t.ground is not None for t in result.tracks) else None,
    }
    data = json.dumps(tracks_to_dict(result.tracks, meta=meta, extras=extras), separators=(",", ":")).encode()
    key = f"videos/{video.tenant_id}/{video.id}/tracks.json"
    context.blobs.put(key, io.BytesIO(data))
    BlobRepository(context.session).record(
        key=key, tenant_id=video.tenant_id, stream=io.BytesIO(data), content_type="application/json"
    )
    video.tracks_blob_key = key
    video.n_tracks = len(result.tracks)
    video.summary = {
        "frames_processed": result.frames_processed,
        "frames_per_second": round(result.frames_per_second(), 2),
        "timings_s": {k: round(v, 3) for k, v in result.timings.items()},
    }
    context.session.flush()
    return {
        "video_id": str(video.id),
        "tracks": len(result.tracks),
        "frames": result.frames_processed,
        "tracks_url": f"/v1/videos/{video.id}/tracks",
    }
