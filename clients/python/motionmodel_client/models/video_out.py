from __future__ import annotations

import datetime
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast
from uuid import UUID

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.ground_truth_scores import GroundTruthScores
    from ..models.job_out import JobOut


T = TypeVar("T", bound="VideoOut")


@_attrs_define
class VideoOut:
    """An uploaded video, its tracking job, and (when done) how many people were tracked.

    Attributes:
        id (UUID):
        name (str):
        size (int): bytes
        width (int):
        height (int):
        fps (float): frame rate used for speeds (the override if one was given)
        fps_in_file (float): the rate the container states
        frames (int): frames the container states
        duration_s (float):
        codec (str):
        state (str): the tracking job's state: queued, running, succeeded, failed, cancelled
        tracks (int | None): pedestrians tracked, once the job succeeded
        job (JobOut | None):
        tracks_url (str):
        preview_url (str):
        created_at (datetime.datetime):
        ground_truth (GroundTruthScores | None | Unset): the tracks scored against uploaded ground truth (POST
            .../ground-truth)
    """

    id: UUID
    name: str
    size: int
    width: int
    height: int
    fps: float
    fps_in_file: float
    frames: int
    duration_s: float
    codec: str
    state: str
    tracks: int | None
    job: JobOut | None
    tracks_url: str
    preview_url: str
    created_at: datetime.datetime
    ground_truth: GroundTruthScores | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.ground_truth_scores import GroundTruthScores  # noqa: PLC0415
        from ..models.job_out import JobOut  # noqa: PLC0415

        id = str(self.id)

        name = self.name

        size = self.size

        width = self.width

        height = self.height

        fps = self.fps

        fps_in_file = self.fps_in_file

        frames = self.frames

        duration_s = self.duration_s

        codec = self.codec

        state = self.state

        tracks: int | None
        tracks = self.tracks

        job: dict[str, Any] | None
        if isinstance(self.job, JobOut):
            job = self.job.to_dict()
        else:
            job = self.job

        tracks_url = self.tracks_url

        preview_url = self.preview_url

        created_at = self.created_at.isoformat()

        ground_truth: dict[str, Any] | None | Unset
        if isinstance(self.ground_truth, Unset):
            ground_truth = UNSET
        elif isinstance(self.ground_truth, GroundTruthScores):
            ground_truth = self.ground_truth.to_dict()
        else:
            ground_truth = self.ground_truth

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "id": id,
                "name": name,
                "size": size,
                "width": width,
                "height": height,
                "fps": fps,
                "fps_in_file": fps_in_file,
                "frames": frames,
                "duration_s": duration_s,
                "codec": codec,
                "state": state,
                "tracks": tracks,
                "job": job,
                "tracks_url": tracks_url,
                "preview_url": preview_url,
                "created_at": created_at,
            }
        )
        if ground_truth is not UNSET:
            field_dict["ground_truth"] = ground_truth

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.ground_truth_scores import GroundTruthScores  # noqa: PLC0415
        from ..models.job_out import JobOut  # noqa: PLC0415

        d = dict(src_dict)
        id = UUID(d.pop("id"))

        name = d.pop("name")

        size = d.pop("size")

        width = d.pop("width")

        height = d.pop("height")

        fps = d.pop("fps")

        fps_in_file = d.pop("fps_in_file")

        frames = d.pop("frames")

        duration_s = d.pop("duration_s")

        codec = d.pop("codec")

        state = d.pop("state")

        def _parse_tracks(data: object) -> int | None:
            if data is None:
                return data
            return cast(int | None, data)

        tracks = _parse_tracks(d.pop("tracks"))

        def _parse_job(data: object) -> JobOut | None:
            if data is None:
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                job_type_0 = JobOut.from_dict(data)

                return job_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(JobOut | None, data)

        job = _parse_job(d.pop("job"))

        tracks_url = d.pop("tracks_url")

        preview_url = d.pop("preview_url")

        created_at = datetime.datetime.fromisoformat(d.pop("created_at"))

        def _parse_ground_truth(data: object) -> GroundTruthScores | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                ground_truth_type_0 = GroundTruthScores.from_dict(data)

                return ground_truth_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(GroundTruthScores | None | Unset, data)

        ground_truth = _parse_ground_truth(d.pop("ground_truth", UNSET))

        video_out = cls(
            id=id,
            name=name,
            size=size,
            width=width,
            height=height,
            fps=fps,
            fps_in_file=fps_in_file,
            frames=frames,
            duration_s=duration_s,
            codec=codec,
            state=state,
            tracks=tracks,
            job=job,
            tracks_url=tracks_url,
            preview_url=preview_url,
            created_at=created_at,
            ground_truth=ground_truth,
        )

        video_out.additional_properties = d
        return video_out

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> Any:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: Any) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties
