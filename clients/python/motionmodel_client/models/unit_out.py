from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast
from uuid import UUID

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="UnitOut")


@_attrs_define
class UnitOut:
    """A motion unit as trained: its action, keyframe-label sequence and instances.

    Attributes:
        action (str):
        label_sequence (list[str]):
        instances (int):
        takes (int):
        model_id (UUID):
    """

    action: str
    label_sequence: list[str]
    instances: int
    takes: int
    model_id: UUID
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        action = self.action

        label_sequence = self.label_sequence

        instances = self.instances

        takes = self.takes

        model_id = str(self.model_id)

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "action": action,
                "label_sequence": label_sequence,
                "instances": instances,
                "takes": takes,
                "model_id": model_id,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        action = d.pop("action")

        label_sequence = cast(list[str], d.pop("label_sequence"))

        instances = d.pop("instances")

        takes = d.pop("takes")

        model_id = UUID(d.pop("model_id"))

        unit_out = cls(
            action=action,
            label_sequence=label_sequence,
            instances=instances,
            takes=takes,
            model_id=model_id,
        )

        unit_out.additional_properties = d
        return unit_out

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
