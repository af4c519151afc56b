"""Bodies of the videos and trajectories resources."""

from __future__ import annotations

import datetime as dt
import uuid
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from motionapi.jobs.schemas import JOB_EXAMPLE, JobOut
from motionapi.pagination import Page
from motionstore.jobs.tables import Job
from motionstore.videos.tables import Video

VIDEO_EXAMPLE: dict[str, Any] = {
    "id": "5a1c7e7e-2f0b-4c1e-9b7e-2d4c8a9f0e11",
    "name": "PETS09-S2L1_480x360.mp4",
    "size": 3_473_342,
    "width": 480,
    "height": 360,
    "fps": 7.0,
    "fps_in_file": 10.0,
    "frames": 795,
    "duration_s": 113.6,
    "codec": "avc1",
    "state": "running",
    "tracks": None,
    "job": {**JOB_EXAMPLE, "kind": "videos.track", "stage": "tracking frame 300/795"},
    "tracks_url": "/v1/videos/5a1c7e7e-2f0b-4c1e-9b7e-2d4c8a9f0e11/tracks",
    "preview_url": "/v1/videos/5a1c7e7e-2f0b-4c1e-9b7e-2d4c8a9f0e11/preview.png",
    "created_at": "2026-12-13T06:30:00Z",
}


class VideoOut(BaseModel):
    """An uploaded video, its tracking job, and (when done) how many people were tracked."""

    id: uuid.UUID
    name: str
    size: int = Field(description="bytes")
    width: int
    height: int
    fps: float = Field(description="frame rate used for speeds (the override if one was given)")
    fps_in_file: float = Field(description="the rate the container states")
    frames: int = Field(description="frames the container states")
    duration_s: float
    codec: str
    state: str = Field(description="the tracking job's state: queued, running, succeeded, failed, cancelled")
    tracks: int | None = Field(description="pedestrians tracked, once the job succeeded")
    job: JobOut | None
    tracks_url: str
    preview_url: str
    created_at: dt.datetime

    model_config = ConfigDict(json_schema_extra={"examples": [VIDEO_EXAMPLE]})

    @classmethod
    def of(cls, video: Video, job: Job | None) -> VideoOut:
        return cls(
            id=video.id,
            name=video.name,
            size=video.size,
            width=video.width,
            height=video.height,
            fps=video.fps,
            fps_in_file=video.fps_in_file,
            frames=video.n_frames,
            duration_s=round(video.n_frames / video.fps, 3) if video.fps > 0 else 0.0,
            codec=video.codec,
            state=job.state if job is not None else "unknown",
            tracks=video.n_tracks,
            job=JobOut.of(job) if job is not None else None,
            tracks_url=f"/v1/videos/{video.id}/tracks",
            preview_url=f"/v1/videos/{video.id}/preview.png",
            created_at=video.created_at,
        )


class VideoPage(Page[VideoOut]):
    """One page of videos."""
