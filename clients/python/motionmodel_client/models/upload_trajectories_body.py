from __future__ import annotations

from collections.abc import Mapping
from io import BytesIO
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from .. import types
from ..types import UNSET, File, FileTypes, Unset

T = TypeVar("T", bound="UploadTrajectoriesBody")


@_attrs_define
class UploadTrajectoriesBody:
    """
    Attributes:
        file (File): an ETH obsmat.txt, a UCY .vsp, frame-id-x-y text or MOT text
        format_ (str | Unset): auto, eth, ucy, frame-id-x-y, mot or tracks-json (auto: by name and columns) Default:
            'auto'.
        vsp_to_world (File | None | Unset): for a .vsp: the 3x3 spline-to-world matrix, for metres
        name (None | str | Unset): a name; the file name by default
    """

    file: File
    format_: str | Unset = "auto"
    vsp_to_world: File | None | Unset = UNSET
    name: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        file = self.file.to_tuple()

        format_ = self.format_

        vsp_to_world: FileTypes | None | Unset
        if isinstance(self.vsp_to_world, Unset):
            vsp_to_world = UNSET
        elif isinstance(self.vsp_to_world, File):
            vsp_to_world = self.vsp_to_world.to_tuple()

        else:
            vsp_to_world = self.vsp_to_world

        name: None | str | Unset
        if isinstance(self.name, Unset):
            name = UNSET
        else:
            name = self.name

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "file": file,
            }
        )
        if format_ is not UNSET:
            field_dict["format"] = format_
        if vsp_to_world is not UNSET:
            field_dict["vsp_to_world"] = vsp_to_world
        if name is not UNSET:
            field_dict["name"] = name

        return field_dict

    def to_multipart(self) -> types.RequestFiles:
        files: types.RequestFiles = []

        files.append(("file", self.file.to_tuple()))

        if not isinstance(self.format_, Unset):
            files.append(("format", (None, str(self.format_).encode(), "text/plain")))

        if not isinstance(self.vsp_to_world, Unset):
            if isinstance(self.vsp_to_world, File):
                files.append(("vsp_to_world", self.vsp_to_world.to_tuple()))
            else:
                files.append(("vsp_to_world", (None, str(self.vsp_to_world).encode(), "text/plain")))

        if not isinstance(self.name, Unset):
            if isinstance(self.name, str):
                files.append(("name", (None, str(self.name).encode(), "text/plain")))
            else:
                files.append(("name", (None, str(self.name).encode(), "text/plain")))

        for prop_name, prop in self.additional_properties.items():
            files.append((prop_name, (None, str(prop).encode(), "text/plain")))

        return files

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        file = File(payload=BytesIO(d.pop("file")))

        format_ = d.pop("format", UNSET)

        def _parse_vsp_to_world(data: object) -> File | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, bytes):
                    raise TypeError()
                vsp_to_world_type_0 = File(payload=BytesIO(data))

                return vsp_to_world_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(File | None | Unset, data)

        vsp_to_world = _parse_vsp_to_world(d.pop("vsp_to_world", UNSET))

        def _parse_name(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        name = _parse_name(d.pop("name", UNSET))

        upload_trajectories_body = cls(
            file=file,
            format_=format_,
            vsp_to_world=vsp_to_world,
            name=name,
        )

        upload_trajectories_body.additional_properties = d
        return upload_trajectories_body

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
