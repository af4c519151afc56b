"""Bodies of the trajectories resource."""

from __future__ import annotations

import datetime as dt
import uuid
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from motionstore.trajectories.tables import TrajectorySet

TRAJECTORY_SET_EXAMPLE: dict[str, Any] = {
    "id": "0c5b2a0e-8a9d-4b8f-9d7f-52d1c7e3a001",
    "name": "obsmat.txt",
    "source_format": "eth",
    "tracks": 360,
    "points": 8908,
    "first_frame": 780,
    "last_frame": 12381,
    "units": "metres",
    "tracks_url": "/v1/trajectories/0c5b2a0e-8a9d-4b8f-9d7f-52d1c7e3a001/tracks",
    "created_at": "2026-12-13T06:30:00Z",
}


class TrajectorySetOut(BaseModel):
    """Uploaded pedestrian paths: how many, over which frames, in which units."""

    id: uuid.UUID
    name: str
    source_format: str = Field(description="eth, ucy, frame-id-x-y, mot or tracks-json")
    tracks: int
    points: int
    first_frame: int
    last_frame: int
    units: str = Field(description="metres (ground positions) or pixels (image points only)")
    tracks_url: str
    created_at: dt.datetime

    model_config = ConfigDict(json_schema_extra={"examples": [TRAJECTORY_SET_EXAMPLE]})

    @classmethod
    def of(cls, row: TrajectorySet) -> TrajectorySetOut:
        return cls(
            id=row.id,
            name=row.name,
            source_format=row.source_format,
            tracks=row.n_tracks,
            points=row.n_points,
            first_frame=row.first_frame,
            last_frame=row.last_frame,
            units=row.units,
            tracks_url=f"/v1/trajectories/{row.id}/tracks",
            created_at=row.created_at,
        )
