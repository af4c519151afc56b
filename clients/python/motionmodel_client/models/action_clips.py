from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast
from uuid import UUID

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.trainable_action import TrainableAction
from ..types import UNSET, Unset

T = TypeVar("T", bound="ActionClips")


@_attrs_define
class ActionClips:
    """The clips one action's model is trained on: these motions, or every motion with ``label``.

    Attributes:
        action (TrainableAction):
        motion_ids (list[UUID] | Unset):
        label (None | str | Unset):
    """

    action: TrainableAction
    motion_ids: list[UUID] | Unset = UNSET
    label: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        action = self.action.value

        motion_ids: list[str] | Unset = UNSET
        if not isinstance(self.motion_ids, Unset):
            motion_ids = []
            for motion_ids_item_data in self.motion_ids:
                motion_ids_item = str(motion_ids_item_data)
                motion_ids.append(motion_ids_item)

        label: None | str | Unset
        if isinstance(self.label, Unset):
            label = UNSET
        else:
            label = self.label

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "action": action,
            }
        )
        if motion_ids is not UNSET:
            field_dict["motion_ids"] = motion_ids
        if label is not UNSET:
            field_dict["label"] = label

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        action = TrainableAction(d.pop("action"))

        _motion_ids = d.pop("motion_ids", UNSET)
        motion_ids: list[UUID] | Unset = UNSET
        if _motion_ids is not UNSET:
            motion_ids = []
            for motion_ids_item_data in _motion_ids:
                motion_ids_item = UUID(motion_ids_item_data)

                motion_ids.append(motion_ids_item)

        def _parse_label(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        label = _parse_label(d.pop("label", UNSET))

        action_clips = cls(
            action=action,
            motion_ids=motion_ids,
            label=label,
        )

        action_clips.additional_properties = d
        return action_clips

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
