from __future__ import annotations

import datetime
from collections.abc import Mapping
from typing import Any, TypeVar
from uuid import UUID

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="TrajectorySetOut")


@_attrs_define
class TrajectorySetOut:
    """Uploaded pedestrian paths: how many, over which frames, in which units.

    Attributes:
        id (UUID):
        name (str):
        source_format (str): eth, ucy, frame-id-x-y, mot or tracks-json
        tracks (int):
        points (int):
        first_frame (int):
        last_frame (int):
        units (str): metres (ground positions) or pixels (image points only)
        tracks_url (str):
        created_at (datetime.datetime):
    """

    id: UUID
    name: str
    source_format: str
    tracks: int
    points: int
    first_frame: int
    last_frame: int
    units: str
    tracks_url: str
    created_at: datetime.datetime
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        id = str(self.id)

        name = self.name

        source_format = self.source_format

        tracks = self.tracks

        points = self.points

        first_frame = self.first_frame

        last_frame = self.last_frame

        units = self.units

        tracks_url = self.tracks_url

        created_at = self.created_at.isoformat()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "id": id,
                "name": name,
                "source_format": source_format,
                "tracks": tracks,
                "points": points,
                "first_frame": first_frame,
                "last_frame": last_frame,
                "units": units,
                "tracks_url": tracks_url,
                "created_at": created_at,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        id = UUID(d.pop("id"))

        name = d.pop("name")

        source_format = d.pop("source_format")

        tracks = d.pop("tracks")

        points = d.pop("points")

        first_frame = d.pop("first_frame")

        last_frame = d.pop("last_frame")

        units = d.pop("units")

        tracks_url = d.pop("tracks_url")

        created_at = datetime.datetime.fromisoformat(d.pop("created_at"))

        trajectory_set_out = cls(
            id=id,
            name=name,
            source_format=source_format,
            tracks=tracks,
            points=points,
            first_frame=first_frame,
            last_frame=last_frame,
            units=units,
            tracks_url=tracks_url,
            created_at=created_at,
        )

        trajectory_set_out.additional_properties = d
        return trajectory_set_out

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
