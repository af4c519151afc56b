from __future__ import annotations

from collections.abc import Mapping
from io import BytesIO
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from .. import types
from ..types import UNSET, File, FileTypes, Unset

T = TypeVar("T", bound="UploadMotionBody")


@_attrs_define
class UploadMotionBody:
    """
    Attributes:
        file (File | None | Unset): a BVH file
        asf (File | None | Unset): an ASF skeleton (with `amc`)
        amc (File | None | Unset): an AMC motion (with `asf`)
        labels (list[str] | Unset): labels, e.g. the action name; repeat the field
        name (None | str | Unset): the motion's name; the file's stem by default
    """

    file: File | None | Unset = UNSET
    asf: File | None | Unset = UNSET
    amc: File | None | Unset = UNSET
    labels: list[str] | Unset = UNSET
    name: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        file: FileTypes | None | Unset
        if isinstance(self.file, Unset):
            file = UNSET
        elif isinstance(self.file, File):
            file = self.file.to_tuple()

        else:
            file = self.file

        asf: FileTypes | None | Unset
        if isinstance(self.asf, Unset):
            asf = UNSET
        elif isinstance(self.asf, File):
            asf = self.asf.to_tuple()

        else:
            asf = self.asf

        amc: FileTypes | None | Unset
        if isinstance(self.amc, Unset):
            amc = UNSET
        elif isinstance(self.amc, File):
            amc = self.amc.to_tuple()

        else:
            amc = self.amc

        labels: list[str] | Unset = UNSET
        if not isinstance(self.labels, Unset):
            labels = self.labels

        name: None | str | Unset
        if isinstance(self.name, Unset):
            name = UNSET
        else:
            name = self.name

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({})
        if file is not UNSET:
            field_dict["file"] = file
        if asf is not UNSET:
            field_dict["asf"] = asf
        if amc is not UNSET:
            field_dict["amc"] = amc
        if labels is not UNSET:
            field_dict["labels"] = labels
        if name is not UNSET:
            field_dict["name"] = name

        return field_dict

    def to_multipart(self) -> types.RequestFiles:
        files: types.RequestFiles = []

        if not isinstance(self.file, Unset):
            if isinstance(self.file, File):
                files.append(("file", self.file.to_tuple()))
            else:
                files.append(("file", (None, str(self.file).encode(), "text/plain")))

        if not isinstance(self.asf, Unset):
            if isinstance(self.asf, File):
                files.append(("asf", self.asf.to_tuple()))
            else:
                files.append(("asf", (None, str(self.asf).encode(), "text/plain")))

        if not isinstance(self.amc, Unset):
            if isinstance(self.amc, File):
                files.append(("amc", self.amc.to_tuple()))
            else:
                files.append(("amc", (None, str(self.amc).encode(), "text/plain")))

        if not isinstance(self.labels, Unset):
            for labels_item_element in self.labels:
                files.append(("labels", (None, str(labels_item_element).encode(), "text/plain")))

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

        def _parse_file(data: object) -> File | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, bytes):
                    raise TypeError()
                file_type_0 = File(payload=BytesIO(data))

                return file_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(File | None | Unset, data)

        file = _parse_file(d.pop("file", UNSET))

        def _parse_asf(data: object) -> File | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, bytes):
                    raise TypeError()
                asf_type_0 = File(payload=BytesIO(data))

                return asf_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(File | None | Unset, data)

        asf = _parse_asf(d.pop("asf", UNSET))

        def _parse_amc(data: object) -> File | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, bytes):
                    raise TypeError()
                amc_type_0 = File(payload=BytesIO(data))

                return amc_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(File | None | Unset, data)

        amc = _parse_amc(d.pop("amc", UNSET))

        labels = cast(list[str], d.pop("labels", UNSET))

        def _parse_name(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        name = _parse_name(d.pop("name", UNSET))

        upload_motion_body = cls(
            file=file,
            asf=asf,
            amc=amc,
            labels=labels,
            name=name,
        )

        upload_motion_body.additional_properties = d
        return upload_motion_body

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
