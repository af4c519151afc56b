"""Task contract of video tracking (see ``motionstore.base``): name, kind, params."""

from __future__ import annotations

import uuid

from pydantic import BaseModel, Field

from motionstore.base import TaskSpec, register


class TrackVideoParams(BaseModel):
    """Params of a tracking job: which video, and how to track it."""

    video_id: uuid.UUID
    detector: str = Field(default="combined", description="bgsub, knn, hog or combined")
    fps: float | None = Field(default=None, description="frame rate to use instead of the file's")
    stride: int = Field(default=1, ge=1)
    homography: list[list[float]] | None = Field(
        default=None, description="3x3 image-to-ground matrix taking [x, y, 1] pixels of the video"
    )
    calibration_blob_key: str | None = Field(default=None, description="a Tsai calibration XML blob")
    image_scale: float = Field(default=1.0, gt=0, description="video size relative to the calibrated image")
    max_frames: int = Field(gt=0, description="stop after this many frames (the duration limit)")


TRACK_VIDEO = register(
    TaskSpec(name="motionmodel.videos.track", kind="videos.track", params=TrackVideoParams)
)
