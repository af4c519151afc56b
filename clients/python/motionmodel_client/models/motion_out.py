from __future__ import annotations

import datetime
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast
from uuid import UUID

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.motion_out_links import MotionOutLinks
    from ..models.motion_out_summary import MotionOutSummary


T = TypeVar("T", bound="MotionOut")


@_attrs_define
class MotionOut:
    """A stored motion: its summary (the fields of ``motionmodel inspect``) and where to get it.

    Attributes:
        id (UUID):
        name (str):
        labels (list[str]):
        skeleton (str): fingerprint of the joint hierarchy; equal for clips that share a skeleton
        source_format (str): bvh or asf+amc
        joints (int):
        frames (int):
        fps (float):
        summary (MotionOutSummary):
        created_at (datetime.datetime):
        updated_at (datetime.datetime):
        bvh_url (str):
        links (MotionOutLinks): self; viewer: the /viewer page playing it (add `#key=<API key>`); bvh, glb, fbx: its
            downloads (each takes `rig=`)
    """

    id: UUID
    name: str
    labels: list[str]
    skeleton: str
    source_format: str
    joints: int
    frames: int
    fps: float
    summary: MotionOutSummary
    created_at: datetime.datetime
    updated_at: datetime.datetime
    bvh_url: str
    links: MotionOutLinks
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        id = str(self.id)

        name = self.name

        labels = self.labels

        skeleton = self.skeleton

        source_format = self.source_format

        joints = self.joints

        frames = self.frames

        fps = self.fps

        summary = self.summary.to_dict()

        created_at = self.created_at.isoformat()

        updated_at = self.updated_at.isoformat()

        bvh_url = self.bvh_url

        links = self.links.to_dict()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "id": id,
                "name": name,
                "labels": labels,
                "skeleton": skeleton,
                "source_format": source_format,
                "joints": joints,
                "frames": frames,
                "fps": fps,
                "summary": summary,
                "created_at": created_at,
                "updated_at": updated_at,
                "bvh_url": bvh_url,
                "links": links,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.motion_out_links import MotionOutLinks  # noqa: PLC0415
        from ..models.motion_out_summary import MotionOutSummary  # noqa: PLC0415

        d = dict(src_dict)
        id = UUID(d.pop("id"))

        name = d.pop("name")

        labels = cast(list[str], d.pop("labels"))

        skeleton = d.pop("skeleton")

        source_format = d.pop("source_format")

        joints = d.pop("joints")

        frames = d.pop("frames")

        fps = d.pop("fps")

        summary = MotionOutSummary.from_dict(d.pop("summary"))

        created_at = datetime.datetime.fromisoformat(d.pop("created_at"))

        updated_at = datetime.datetime.fromisoformat(d.pop("updated_at"))

        bvh_url = d.pop("bvh_url")

        links = MotionOutLinks.from_dict(d.pop("links"))

        motion_out = cls(
            id=id,
            name=name,
            labels=labels,
            skeleton=skeleton,
            source_format=source_format,
            joints=joints,
            frames=frames,
            fps=fps,
            summary=summary,
            created_at=created_at,
            updated_at=updated_at,
            bvh_url=bvh_url,
            links=links,
        )

        motion_out.additional_properties = d
        return motion_out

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
