from __future__ import annotations

from collections.abc import Mapping
from io import BytesIO
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from .. import types
from ..types import UNSET, File, Unset

T = TypeVar("T", bound="UploadRigBody")


@_attrs_define
class UploadRigBody:
    """
    Attributes:
        file (File): a BVH file (its hierarchy; frames optional) or a GLB with a skin
        joint_map (None | str | Unset): JSON: rig joint -> the body part it plays, as a role ("left_thigh") or a known
            family's joint name ("LeftUpLeg", "UpperLeg_L"), for joints the names do not match
        name (None | str | Unset): the rig's name; the file's stem by default
    """

    file: File
    joint_map: None | str | Unset = UNSET
    name: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        file = self.file.to_tuple()

        joint_map: None | str | Unset
        if isinstance(self.joint_map, Unset):
            joint_map = UNSET
        else:
            joint_map = self.joint_map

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
        if joint_map is not UNSET:
            field_dict["joint_map"] = joint_map
        if name is not UNSET:
            field_dict["name"] = name

        return field_dict

    def to_multipart(self) -> types.RequestFiles:
        files: types.RequestFiles = []

        files.append(("file", self.file.to_tuple()))

        if not isinstance(self.joint_map, Unset):
            if isinstance(self.joint_map, str):
                files.append(("joint_map", (None, str(self.joint_map).encode(), "text/plain")))
            else:
                files.append(("joint_map", (None, str(self.joint_map).encode(), "text/plain")))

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

        def _parse_joint_map(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        joint_map = _parse_joint_map(d.pop("joint_map", UNSET))

        def _parse_name(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        name = _parse_name(d.pop("name", UNSET))

        upload_rig_body = cls(
            file=file,
            joint_map=joint_map,
            name=name,
        )

        upload_rig_body.additional_properties = d
        return upload_rig_body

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
