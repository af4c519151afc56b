"""Videos: probe and store an upload, queue its tracking job; serve its tracks and a preview image.

The upload is probed with motionmodel before anything is stored (a file OpenCV cannot open, a
first frame that does not decode, a resolution or duration over the limits, a degenerate
homography: a 4xx and nothing kept). Decoding every frame is the worker's job, so a file that
is damaged further in fails its job with the decoder's message, and no tracks are stored.
"""

from __future__ import annotations

import tempfile
import uuid
from dataclasses import dataclass
from pathlib import Path, PurePosixPath
from typing import Any

import numpy as np
from sqlalchemy.orm import Session

from motionapi.jobs.service import checked_callback, enqueue
from motionapi.uploads import Upload, bad_file, size_of, spooled_to_disk
from motionmodel.errors import HomographyError, VideoError
from motionstore import jobs
from motionstore.base import Page, TaskQueue
from motionstore.blobs import BlobStore, copy_to_path
from motionstore.blobs.repository import BlobRepository
from motionstore.callbacks import AllowList
from motionstore.errors import (
    Conflict,
    FileProblem,
    InvalidInput,
    LimitExceeded,
    UnsupportedMediaType,
)
from motionstore.jobs.repository import JobRepository
from motionstore.jobs.tables import Job
from motionstore.tenants.tables import Tenant
from motionstore.videos.repository import VideoRepository
from motionstore.videos.tables import Video
from motionstore.videos.tasks import TRACK_VIDEO, TrackVideoParams

VIDEO_TYPES_PREFIX = "video/"
VIDEO_TYPES = frozenset({"application/octet-stream", "application/mp4", "application/x-matroska"})
DETECTORS = ("bgsub", "knn", "hog", "combined")
_SAFE_SUFFIX = frozenset({".mp4", ".avi", ".mov", ".mkv", ".webm", ".m4v", ".mpg", ".mpeg", ".wmv", ".flv"})


@dataclass(frozen=True)
class VideoLimits:
    """The upload limits the API enforces (from its settings)."""

    max_seconds: float
    max_pixels: int


@dataclass(frozen=True)
class TrackingOptions:
    """How the user asked for the video to be tracked."""

    detector: str = "combined"
    fps: float | None = None
    stride: int = 1
    homography_order: str = "xy"
    image_scale: float = 1.0


def _suffix(filename: str) -> str:
    suffix = PurePosixPath(filename).suffix.lower()
    return suffix if suffix in _SAFE_SUFFIX else ".bin"


def _bad(filename: str, reason: str) -> InvalidInput:
    return InvalidInput(f"{filename}: {reason}", [FileProblem(file=filename, reason=reason)])


def _check_options(options: TrackingOptions) -> None:
    problems = []
    if options.detector not in DETECTORS:
        problems.append(FileProblem(file="detector", reason=f"expected one of {', '.join(DETECTORS)}"))
    if options.fps is not None and not 0 < options.fps <= 1000:
        problems.append(FileProblem(file="fps", reason="must be in (0, 1000]"))
    if options.stride < 1:
        problems.append(FileProblem(file="stride", reason="must be at least 1"))
    if options.homography_order not in ("xy", "rowcol"):
        problems.append(FileProblem(file="homography_order", reason="expected 'xy' or 'rowcol'"))
    if not 0 < options.image_scale <= 100:
        problems.append(FileProblem(file="image_scale", reason="must be in (0, 100]"))
    if problems:
        raise InvalidInput("invalid tracking options: " + ", ".join(p.file for p in problems), problems)


def _ground_params(
    homography: Upload | None, options: TrackingOptions
) -> tuple[list[list[float]] | None, bool]:
    """The 3x3 matrix for a homography text file, or (None, True) for a Tsai XML to store as a blob."""
    if homography is None:
        return None, False
    from motionmodel.tracking.ground import Homography, load_ground_mapper

    suffix = ".xml" if PurePosixPath(homography.filename).suffix.lower() == ".xml" else ".txt"
    with spooled_to_disk(homography, suffix) as path:
        try:
            mapper = load_ground_mapper(
                path,
                image_scale=options.image_scale,
                order="rowcol" if options.homography_order == "rowcol" else "xy",
            )
        except (HomographyError, UnicodeDecodeError) as exc:
            raise bad_file(homography.filename, exc, path=path) from exc
        except OSError as exc:
            raise _bad(homography.filename, str(exc).replace(str(path), homography.filename)) from exc
    if isinstance(mapper, Homography):
        return np.asarray(mapper.matrix).tolist(), False
    return None, True


def probe_video(upload: Upload, *, fps: float | None, limits: VideoLimits) -> dict[str, object]:
    """Open the upload with OpenCV and decode its first frame; its properties, or a 4xx."""
    from motionmodel.tracking.video import VideoReader, read_frame

    with spooled_to_disk(upload, _suffix(upload.filename)) as path:
        try:
            reader = VideoReader(path, fps=fps, max_pixels=limits.max_pixels)
            read_frame(path, 0)
        except VideoError as exc:
            message = str(exc).replace(str(path), upload.filename)
            if "over the limit" in message:
                raise LimitExceeded(message, limit_pixels=limits.max_pixels) from exc
            raise bad_file(upload.filename, exc, path=path) from exc
    info = reader.info
    duration = info.n_frames_in_file / info.fps if info.fps > 0 else 0.0
    if duration > limits.max_seconds:
        raise LimitExceeded(
            f"{upload.filename}: {duration:.1f} s of video is over the limit of {limits.max_seconds:g} s",
            limit_seconds=limits.max_seconds,
        )
    return {
        "width": info.width,
        "height": info.height,
        "fps": info.fps,
        "fps_in_file": info.fps_in_file,
        "n_frames": info.n_frames_in_file,
        "codec": info.codec[:20],
    }


def start_tracking(
    *,
    session: Session,
    blobs: BlobStore,
    queue: TaskQueue,
    tenant: Tenant,
    video: Upload,
    homography: Upload | None,
    options: TrackingOptions,
    limits: VideoLimits,
    callback_url: str | None = None,
    callback_allow: AllowList | None = None,
    quota_bytes: int | None = None,
) -> tuple[Video, Job]:
    """Probe and store the video, commit its row and a queued tracking job, send the task.

    503 if the broker is down (the job is marked failed; the video stays, without tracks).
    """
    media = (video.content_type or "application/octet-stream").split(";")[0].strip().lower()
    if not (media.startswith(VIDEO_TYPES_PREFIX) or media in VIDEO_TYPES):
        raise UnsupportedMediaType(
            f"{video.filename}: content type {media!r} is not a video; "
            "send video/* or application/octet-stream",
            file=video.filename,
        )
    callback_url = checked_callback(callback_url, allow=callback_allow)
    _check_options(options)
    matrix, needs_calibration_blob = _ground_params(homography, options)
    props = probe_video(video, fps=options.fps, limits=limits)
    BlobRepository(session).check_quota(tenant.id, size_of(video), quota_bytes)
    session.commit()  # end the read: no connection is held while the video is stored
    video_id = uuid.uuid4()
    job_id = uuid.uuid4()
    key = f"videos/{tenant.id}/{video_id}/video{_suffix(video.filename)}"
    stored = [key]
    blobs.put(key, video.file)
    video.file.seek(0)
    try:
        blob_repo = BlobRepository(session)
        blob = blob_repo.record(key=key, tenant_id=tenant.id, stream=video.file, content_type=media)
        calibration_key = None
        if needs_calibration_blob and homography is not None:
            calibration_key = f"videos/{tenant.id}/{video_id}/calibration.xml"
            homography.file.seek(0)
            blobs.put(calibration_key, homography.file)
            stored.append(calibration_key)
            homography.file.seek(0)
            blob_repo.record(
                key=calibration_key,
                tenant_id=tenant.id,
                stream=homography.file,
                content_type="application/xml",
            )
        fps = float(props["fps"])  # type: ignore[arg-type]
        row = Video(
            id=video_id,
            tenant_id=tenant.id,
            name=video.filename[:255],
            blob_key=key,
            size=blob.size,
            width=int(props["width"]),  # type: ignore[call-overload]
            height=int(props["height"]),  # type: ignore[call-overload]
            fps=fps,
            fps_in_file=float(props["fps_in_file"]),  # type: ignore[arg-type]
            n_frames=int(props["n_frames"]),  # type: ignore[call-overload]
            codec=str(props["codec"]),
            summary={},
        )
        session.add(row)
        session.flush()
        params = TrackVideoParams(
            video_id=video_id,
            detector=options.detector,
            fps=options.fps,
            stride=options.stride,
            homography=matrix,
            calibration_blob_key=calibration_key,
            image_scale=options.image_scale,
            max_frames=max(1, int(limits.max_seconds * fps) + 1),
        )
        row.job_id = job_id
        job = jobs.create_job(
            session,
            job_id=job_id,
            tenant_id=tenant.id,
            kind=TRACK_VIDEO.kind,
            params=params.model_dump(mode="json"),
            callback_url=callback_url,
        )
    except BaseException:
        session.rollback()
        for k in stored:
            blobs.delete(k)
        raise
    enqueue(session=session, queue=queue, task=TRACK_VIDEO, job=job)
    return row, job


def video_job(*, session: Session, tenant: Tenant, video: Video) -> Job | None:
    """The video's tracking job (None if it was deleted)."""
    return JobRepository(session, tenant.id).get(video.job_id) if video.job_id is not None else None


def get_video(*, session: Session, tenant: Tenant, video_id: uuid.UUID) -> tuple[Video, Job | None]:
    video = VideoRepository(session, tenant.id).get(video_id)
    return video, video_job(session=session, tenant=tenant, video=video)


def list_videos(*, session: Session, tenant: Tenant, offset: int, limit: int) -> Page:
    return VideoRepository(session, tenant.id).list(offset=offset, limit=limit)


def video_tracks(*, session: Session, blobs: BlobStore, tenant: Tenant, video_id: uuid.UUID) -> bytes:
    """The tracks JSON of a tracked video; 409 while its job has not succeeded."""
    video, job = get_video(session=session, tenant=tenant, video_id=video_id)
    if video.tracks_blob_key is None:
        state = job.state if job is not None else "unknown"
        detail = f"video {video_id} has no tracks yet: its tracking job is {state}"
        if job is not None and job.error_message:
            detail += f" ({job.error_code}: {job.error_message})"
        raise Conflict(detail, job_id=str(job.id) if job else None, state=state)
    return blobs.get(video.tracks_blob_key)


def tracks_as_mot(data: bytes) -> str:
    """MOTChallenge text (1-based frames) of a tracks JSON document."""
    import json

    from motionmodel.io.trajectories import format_mot, mot_from_trajectories, tracks_from_dict

    return format_mot(mot_from_trajectories(tracks_from_dict(json.loads(data))))


def score_ground_truth(
    *,
    session: Session,
    blobs: BlobStore,
    tenant: Tenant,
    video_id: uuid.UUID,
    upload: Upload,
    iou_threshold: float = 0.5,
) -> dict[str, Any]:
    """Score a tracked video's tracks against the user's ground truth (MOTChallenge text); keep the scores.

    Rows with ``conf`` 0 (MOTChallenge's "do not consider") are not scored; on a video tracked
    with a stride, only the frames the tracker saw are. The scores (HOTA, MOTA, IDF1, ID switches
    and their parts, ``motionmodel.tracking.metrics``) replace any earlier ones in the video's
    summary; the file itself is not stored. 409 while the video has no tracks, 422 naming the
    file's data row for a row that does not parse, a frame outside the video, or an id twice in
    one frame.
    """
    import json

    from motionmodel.errors import MotionModelError
    from motionmodel.io.trajectories import mot_from_trajectories, read_mot, tracks_from_dict
    from motionmodel.tracking.metrics import check_table, score_tracks

    if not 0 < iou_threshold <= 1:
        raise _bad("iou_threshold", f"must be in (0, 1], got {iou_threshold}")
    doc = json.loads(video_tracks(session=session, blobs=blobs, tenant=tenant, video_id=video_id))
    video, _ = get_video(session=session, tenant=tenant, video_id=video_id)
    with spooled_to_disk(upload, ".txt") as path:
        try:
            gt = read_mot(path)
            check_table(gt, "ground truth")
        except (MotionModelError, UnicodeDecodeError) as exc:
            raise bad_file(upload.filename, exc, path=path) from exc
    if len(gt) == 0:
        raise _bad(upload.filename, "no ground-truth rows")
    outside = (gt.frames < 1) | (gt.frames > video.n_frames) if video.n_frames else gt.frames < 1
    if outside.any():
        row = int(np.flatnonzero(outside)[0]) + 1
        expected = f"1 to {video.n_frames}" if video.n_frames else "at least 1"
        reason = f"data row {row}: frame {int(gt.frames[row - 1])} is not in the video (1-based, {expected})"
        raise InvalidInput(
            f"{upload.filename}: {reason}",
            [FileProblem(file=upload.filename, reason=reason, field="frame", expected=expected)],
        )
    meta = doc.get("meta") or {}
    stride = max(1, int(meta.get("stride") or 1))
    processed = int(meta.get("frames_processed") or video.n_frames)
    step = (gt.frames - 1) // stride
    seen = ((gt.frames - 1) % stride == 0) & (step < processed)
    scored = gt.select(seen & (gt.scores != 0))
    scores = score_tracks(scored, mot_from_trajectories(tracks_from_dict(doc)), iou_threshold=iou_threshold)
    result: dict[str, Any] = {
        "file": upload.filename,
        "rows": len(gt),
        "rows_scored": len(scored),
        "frames_scored": int(np.unique(scored.frames).size),
        "ids": int(np.unique(scored.ids).size),
        **scores.as_dict(),
    }
    video.summary = {**(video.summary or {}), "ground_truth": result}
    session.commit()
    return result


def preview_png(
    *, session: Session, blobs: BlobStore, tenant: Tenant, video_id: uuid.UUID, frame: int | None
) -> bytes:
    """PNG of one frame (the middle one by default) with every tracked path drawn on it."""
    import json

    from motionmodel.io.trajectories import tracks_from_dict
    from motionmodel.tracking.preview import draw_tracks, encode_png
    from motionmodel.tracking.video import read_frame

    video, _ = get_video(session=session, tenant=tenant, video_id=video_id)
    tracks = (
        tracks_from_dict(json.loads(blobs.get(video.tracks_blob_key)))
        if video.tracks_blob_key is not None
        else []
    )
    index = frame if frame is not None else max(0, video.n_frames // 2)
    if video.n_frames and not 0 <= index < video.n_frames:
        raise _bad("frame", f"must be in [0, {video.n_frames}), got {index}")
    with tempfile.TemporaryDirectory(prefix="motionapi-") as tmp:
        path = Path(tmp) / f"video{PurePosixPath(video.blob_key).suffix}"
        copy_to_path(blobs, video.blob_key, path)
        try:
            image = read_frame(path, index)
        except VideoError as exc:
            raise Conflict(f"frame {index} of video {video_id} cannot be decoded: {exc}") from exc
    return encode_png(draw_tracks(image, tracks, index))
