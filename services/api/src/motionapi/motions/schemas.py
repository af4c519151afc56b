"""Bodies of the motions resource."""

from __future__ import annotations

import datetime as dt
import uuid
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from motionapi.pagination import Page
from motionapi.viewer import viewer_url
from motionstore.motions.repository import MotionRecord
from motionstore.motions.tables import Motion

SUMMARY_EXAMPLE: dict[str, Any] = {
    "joints": 22,
    "frames": 207,
    "fps": 30.0,
    "duration_s": 6.9,
    "unit": "cm",
    "height_m": 1.66,
    "steps": 11,
    "speed_mps": 1.4,
    "skating_ratio": 0.02,
    "keyframes": [
        {"frame": 3, "label": "left_heel_strike"},
        {"frame": 11, "label": "right_toe_off"},
        {"frame": 19, "label": "right_heel_strike"},
    ],
}


MOTION_EXAMPLE: dict[str, Any] = {
    "id": "7d9f1f0e-3a55-4f5e-8a51-0d6c2f1b9a10",
    "name": "dataset-2_walk_active_001",
    "labels": ["walk", "active"],
    "skeleton": "sk_4be0c3d51f0a9e21",
    "source_format": "bvh",
    "joints": 22,
    "frames": 207,
    "fps": 30.0,
    "summary": SUMMARY_EXAMPLE,
    "created_at": "2026-12-13T06:30:00Z",
    "updated_at": "2026-12-13T06:30:00Z",
    "bvh_url": "/v1/motions/7d9f1f0e-3a55-4f5e-8a51-0d6c2f1b9a10/bvh",
    "links": {
        "self": "/v1/motions/7d9f1f0e-3a55-4f5e-8a51-0d6c2f1b9a10",
        "viewer": "/viewer?src=/v1/motions/7d9f1f0e-3a55-4f5e-8a51-0d6c2f1b9a10/glb",
        "bvh": "/v1/motions/7d9f1f0e-3a55-4f5e-8a51-0d6c2f1b9a10/bvh",
        "glb": "/v1/motions/7d9f1f0e-3a55-4f5e-8a51-0d6c2f1b9a10/glb",
        "fbx": "/v1/motions/7d9f1f0e-3a55-4f5e-8a51-0d6c2f1b9a10/fbx",
    },
}


class MotionOut(BaseModel):
    """A stored motion: its summary (the fields of ``motionmodel inspect``) and where to get it."""

    id: uuid.UUID
    name: str
    labels: list[str]
    skeleton: str = Field(
        description="fingerprint of the joint hierarchy; equal for clips that share a skeleton"
    )
    source_format: str = Field(description="bvh or asf+amc")
    joints: int
    frames: int
    fps: float
    summary: dict[str, Any]
    created_at: dt.datetime
    updated_at: dt.datetime
    bvh_url: str
    links: dict[str, str] = Field(
        description="self; viewer: the /viewer page playing it (add `#key=<API key>`); bvh, glb, "
        "fbx: its downloads (each takes `rig=`)"
    )

    model_config = ConfigDict(json_schema_extra={"examples": [MOTION_EXAMPLE]})

    @classmethod
    def of(cls, motion: Motion | MotionRecord) -> MotionOut:
        return cls(
            id=motion.id,
            name=motion.name,
            labels=motion.labels,
            skeleton=motion.skeleton,
            source_format=motion.source_format,
            joints=motion.n_joints,
            frames=motion.n_frames,
            fps=motion.fps,
            summary=motion.summary,
            created_at=motion.created_at,
            updated_at=motion.updated_at,
            bvh_url=f"/v1/motions/{motion.id}/bvh",
            links=motion_links(motion.id),
        )


def motion_links(motion_id: uuid.UUID) -> dict[str, str]:
    """Where a stored motion is shown and downloaded."""
    base = f"/v1/motions/{motion_id}"
    return {
        "self": base,
        "viewer": viewer_url(f"{base}/glb"),
        **{fmt: f"{base}/{fmt}" for fmt in ("bvh", "glb", "fbx")},
    }


class MotionPage(Page[MotionOut]):
    """One page of motions."""


class MotionPatch(BaseModel):
    """Fields a client may change: the name and the labels (e.g. the action name)."""

    name: str | None = Field(default=None, min_length=1, max_length=255)
    labels: list[str] | None = Field(default=None, max_length=50)

    model_config = ConfigDict(json_schema_extra={"examples": [{"labels": ["walk", "elderly"]}]})


class KeyframeIn(BaseModel):
    frame: int = Field(ge=0, le=100_000_000)
    label: str = Field(min_length=1, max_length=100)


class KeyframesBody(BaseModel):
    """Keyframes a user labelled on a motion (exemplars for semi-automatic labelling)."""

    keyframes: list[KeyframeIn] = Field(max_length=10_000)

    model_config = ConfigDict(
        json_schema_extra={
            "examples": [
                {
                    "keyframes": [
                        {"frame": 31, "label": "left_foot_strike"},
                        {"frame": 50, "label": "right_foot_strike"},
                    ]
                }
            ]
        }
    )
