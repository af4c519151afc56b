from __future__ import annotations

from collections.abc import Mapping
from io import BytesIO
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from .. import types
from ..types import UNSET, File, Unset

T = TypeVar("T", bound="ScoreGroundTruthBody")


@_attrs_define
class ScoreGroundTruthBody:
    """
    Attributes:
        file (File): MOTChallenge text: frame,id,left,top,width,height,conf[,...], 1-based frames
        iou_threshold (float | Unset): overlap at which a box counts for MOTA and IDF1 Default: 0.5.
    """

    file: File
    iou_threshold: float | Unset = 0.5
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        file = self.file.to_tuple()

        iou_threshold = self.iou_threshold

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "file": file,
            }
        )
        if iou_threshold is not UNSET:
            field_dict["iou_threshold"] = iou_threshold

        return field_dict

    def to_multipart(self) -> types.RequestFiles:
        files: types.RequestFiles = []

        files.append(("file", self.file.to_tuple()))

        if not isinstance(self.iou_threshold, Unset):
            files.append(("iou_threshold", (None, str(self.iou_threshold).encode(), "text/plain")))

        for prop_name, prop in self.additional_properties.items():
            files.append((prop_name, (None, str(prop).encode(), "text/plain")))

        return files

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        file = File(payload=BytesIO(d.pop("file")))

        iou_threshold = d.pop("iou_threshold", UNSET)

        score_ground_truth_body = cls(
            file=file,
            iou_threshold=iou_threshold,
        )

        score_ground_truth_body.additional_properties = d
        return score_ground_truth_body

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
