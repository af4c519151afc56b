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


GROUND_TRUTH_EXAMPLE: dict[str, Any] = {
    "file": "gt.txt",
    "rows": 4650,
    "rows_scored": 4650,
    "frames_scored": 795,
    "ids": 19,
    "iou_threshold": 0.5,
    "hota": 0.582,
    "deta": 0.601,
    "assa": 0.566,
    "mota": 0.796,
    "idf1": 0.771,
    "num_switches": 19,
    "num_false_positives": 442,
    "num_misses": 489,
}


class GroundTruthScores(BaseModel):
    """Tracks against a user's ground truth: HOTA (mean over IoU 0.05-0.95), and CLEAR MOT and IDF1
    at ``iou_threshold`` (``motionmodel.tracking.metrics``: HOTA as trackeval, the rest as py-motmetrics)."""

    file: str
    rows: int = Field(description="rows in the file")
    rows_scored: int = Field(description="rows scored: conf != 0, on frames the tracker saw")
    frames_scored: int
    ids: int = Field(description="ground-truth people scored")
    iou_threshold: float
    hota: float
    deta: float
    assa: float
    detre: float
    detpr: float
    assre: float
    asspr: float
    loca: float
    mota: float
    motp: float = Field(description="mean 1 - IoU of the matches (lower is better)")
    idf1: float
    idp: float
    idr: float
    precision: float
    recall: float
    num_switches: int
    num_false_positives: int
    num_misses: int
    num_matches: int
    num_objects: int
    num_predictions: int

    model_config = ConfigDict(json_schema_extra={"examples": [GROUND_TRUTH_EXAMPLE]})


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
    ground_truth: GroundTruthScores | None = Field(
        default=None, description="the tracks scored against uploaded ground truth (POST .../ground-truth)"
    )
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
            ground_truth=(video.summary or {}).get("ground_truth"),
            created_at=video.created_at,
        )


class VideoPage(Page[VideoOut]):
    """One page of videos."""
