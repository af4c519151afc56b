"""/v1/videos: upload a crowd video (tracked in the background), its tracks, a preview image."""

from __future__ import annotations

import uuid
from typing import Annotated, Any, Literal

from fastapi import APIRouter, File, Form, Query, Request, Response, UploadFile, status

from motionapi import idempotency
from motionapi.deps import (
    BlobsDep,
    QueueDep,
    SessionDep,
    SettingsDep,
    TenantDep,
    optional_upload,
    require_multipart,
    upload_of,
)
from motionapi.openapi import binary, example, problems
from motionapi.pagination import Limit, Offset
from motionapi.problem_examples import SAMPLE_ID, problem_example
from motionapi.videos import service
from motionapi.videos.schemas import (
    GROUND_TRUTH_EXAMPLE,
    VIDEO_EXAMPLE,
    GroundTruthScores,
    VideoOut,
    VideoPage,
)
from motionstore.callbacks import MAX_URL_LENGTH
from motionstore.errors import Conflict

router = APIRouter(prefix="/v1/videos", tags=["videos"])

TRACKS_NOT_READY = problem_example(
    Conflict(f"video {SAMPLE_ID} has no tracks yet: its tracking job is running", state="running"),
    f"/v1/videos/{SAMPLE_ID}/tracks",
)


@router.post(
    "",
    operation_id="uploadVideo",
    status_code=status.HTTP_202_ACCEPTED,
    response_model=VideoOut,
    summary="Upload a crowd video and track its pedestrians",
    responses={
        **example(202, "the stored video and its queued tracking job", {**VIDEO_EXAMPLE, "state": "queued"}),
        **problems(401, 413, 415, 422, 503),
    },
)
def upload_video(
    request: Request,
    response: Response,
    session: SessionDep,
    blobs: BlobsDep,
    queue: QueueDep,
    tenant: TenantDep,
    fingerprint: idempotency.FingerprintDep,
    settings: SettingsDep,
    file: Annotated[UploadFile, File(description="a fixed-camera video (any container OpenCV decodes)")],
    homography: Annotated[
        UploadFile | None,
        File(description="image-to-ground mapping: a 3x3 matrix text file, or a Tsai calibration .xml"),
    ] = None,
    detector: Annotated[str, Form(description="bgsub, knn, hog or combined")] = "combined",
    fps: Annotated[
        float | None, Form(gt=0, le=1000, description="frame rate to use instead of the file's")
    ] = None,
    stride: Annotated[int, Form(ge=1, le=1000, description="track every N-th frame")] = 1,
    homography_order: Annotated[
        Literal["xy", "rowcol"], Form(description="the matrix takes [x, y, 1] or [row, col, 1] (ETH H.txt)")
    ] = "xy",
    image_scale: Annotated[
        float, Form(gt=0, le=100, description="video size relative to the image the calibration was made for")
    ] = 1.0,
    callback_url: Annotated[
        str | None,
        Form(
            max_length=MAX_URL_LENGTH,
            description="POSTed a signed JSON body when the job ends (public http(s))",
        ),
    ] = None,
    idempotency_key: idempotency.KeyHeader = None,
) -> VideoOut:
    """Upload a video (part `file`); it is probed at once (a file that is not a video, or over
    the size, resolution or duration limits, is refused and nothing is stored) and a tracking
    job follows every pedestrian in the worker, with progress by frame. With a `homography`
    the tracks get ground positions in metres. Poll `GET /v1/videos/{id}` (the `Location`)."""
    require_multipart(request, what="the video", example="file=@crowd.mp4")

    def run() -> Any:
        video, job = service.start_tracking(
            session=session,
            quota_bytes=settings.tenant_quota_bytes or None,
            blobs=blobs,
            queue=queue,
            tenant=tenant,
            video=upload_of(file),
            homography=optional_upload(homography),
            options=service.TrackingOptions(
                detector=detector,
                fps=fps,
                stride=stride,
                homography_order=homography_order,
                image_scale=image_scale,
            ),
            limits=service.VideoLimits(
                max_seconds=settings.max_video_seconds, max_pixels=settings.max_video_pixels
            ),
            callback_url=callback_url,
            callback_allow=settings.callback_allow_list(),
        )
        response.headers["Location"] = f"/v1/videos/{video.id}"
        return VideoOut.of(video, job)

    return idempotency.once(
        session=session,
        tenant=tenant,
        key=idempotency_key,
        fingerprint=fingerprint,
        operation="POST /v1/videos",
        response=response,
        status=202,
        run=run,
    )


@router.get(
    "",
    operation_id="listVideos",
    response_model=VideoPage,
    summary="List videos",
    responses={
        **example(200, "a page of videos", {"items": [VIDEO_EXAMPLE], "total": 1, "offset": 0, "limit": 50}),
        **problems(401),
    },
)
def list_videos(
    session: SessionDep,
    tenant: TenantDep,
    offset: Offset = 0,
    limit: Limit = 50,
) -> VideoPage:
    """The tenant's videos, oldest first, each with its tracking state."""
    page = service.list_videos(session=session, tenant=tenant, offset=offset, limit=limit)
    items = [VideoOut.of(v, service.video_job(session=session, tenant=tenant, video=v)) for v in page.items]
    return VideoPage(items=items, total=page.total, offset=offset, limit=limit)


@router.get(
    "/{video_id}",
    operation_id="getVideo",
    response_model=VideoOut,
    summary="Get a video and its tracking state",
    responses={**example(200, "the video", VIDEO_EXAMPLE), **problems(401, 404)},
)
def get_video(video_id: uuid.UUID, session: SessionDep, tenant: TenantDep) -> VideoOut:
    """The video's properties, its tracking job (state, progress by frame, error) and track count."""
    video, job = service.get_video(session=session, tenant=tenant, video_id=video_id)
    return VideoOut.of(video, job)


@router.get(
    "/{video_id}/tracks",
    operation_id="getVideoTracks",
    response_class=Response,
    summary="Download the tracks (JSON or MOTChallenge text)",
    responses={
        200: {
            "description": "one entry per pedestrian: frames, boxes, feet, ground (metres, with a "
            "homography), speed; or with `?format=mot` MOTChallenge rows",
            "content": {
                "application/json": {
                    "example": {
                        "format": "motionmodel.tracks/1",
                        "meta": {},
                        "tracks": [{"id": 1, "frames": [0, 1]}],
                    }
                },
                "text/plain": {
                    "schema": {"type": "string"},
                    "example": "1,1,912.0,484.0,97.0,109.0,1,-1,-1,-1\n",
                },
            },
        },
        **problems(401, 404, 409, more={409: {"conflict": TRACKS_NOT_READY}}),
    },
)
def get_tracks(
    video_id: uuid.UUID,
    session: SessionDep,
    blobs: BlobsDep,
    tenant: TenantDep,
    format: Annotated[
        Literal["json", "mot"], Query(description="json, or mot for MOTChallenge text")
    ] = "json",
) -> Response:
    """The tracks once the job succeeded (409 before): JSON, or `?format=mot` for
    `frame,id,left,top,width,height,conf,x,y,z` rows with 1-based frames."""
    data = service.video_tracks(session=session, blobs=blobs, tenant=tenant, video_id=video_id)
    if format == "mot":
        return Response(service.tracks_as_mot(data), media_type="text/plain")
    return Response(data, media_type="application/json")


@router.post(
    "/{video_id}/ground-truth",
    operation_id="scoreGroundTruth",
    response_model=GroundTruthScores,
    summary="Score the tracks against your ground truth (MOTChallenge text)",
    responses={
        **example(200, "HOTA, MOTA, IDF1 and their parts", GROUND_TRUTH_EXAMPLE),
        **problems(401, 404, 409, 413, 422),
    },
)
def post_ground_truth(
    video_id: uuid.UUID,
    request: Request,
    session: SessionDep,
    blobs: BlobsDep,
    tenant: TenantDep,
    file: Annotated[
        UploadFile,
        File(description="MOTChallenge text: frame,id,left,top,width,height,conf[,...], 1-based frames"),
    ],
    iou_threshold: Annotated[
        float, Form(gt=0, le=1, description="overlap at which a box counts for MOTA and IDF1")
    ] = 0.5,
) -> GroundTruthScores:
    """Upload ground truth for a tracked video (409 before its tracks exist) and get its tracks
    scored: HOTA beside MOTA, IDF1 and ID switches. Rows with conf 0 are not scored; with a
    stride, only the frames tracked are. The scores also appear in `GET /v1/videos/{id}` as
    `ground_truth`; a new upload replaces them."""
    require_multipart(request, what="the ground truth", example="file=@gt.txt")
    result = service.score_ground_truth(
        session=session,
        blobs=blobs,
        tenant=tenant,
        video_id=video_id,
        upload=upload_of(file),
        iou_threshold=iou_threshold,
    )
    return GroundTruthScores(**result)


@router.get(
    "/{video_id}/preview.png",
    operation_id="getVideoPreviewPng",
    response_class=Response,
    summary="A frame with the tracked paths drawn on it",
    responses={**binary(200, "a PNG image", "image/png"), **problems(401, 404, 409, 422)},
)
def get_preview(
    video_id: uuid.UUID,
    session: SessionDep,
    blobs: BlobsDep,
    tenant: TenantDep,
    frame: Annotated[int | None, Query(ge=0, description="which frame; the middle one by default")] = None,
) -> Response:
    """Every track's feet path over one frame, with the boxes and ids of the people in that frame
    (the bare frame while tracking is not finished)."""
    png = service.preview_png(session=session, blobs=blobs, tenant=tenant, video_id=video_id, frame=frame)
    return Response(png, media_type="image/png")
