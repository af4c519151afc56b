from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast
from uuid import UUID

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.trainable_action import TrainableAction
from ..types import UNSET, Unset

T = TypeVar("T", bound="TrainRequest")


@_attrs_define
class TrainRequest:
    """Train on these motions, or on every motion with ``label`` (one of the two).

    Attributes:
        motion_ids (list[UUID] | Unset):
        label (None | str | Unset):
        action (TrainableAction | Unset):
        variance (float | Unset): kept-variance fraction of both PCAs Default: 0.95.
        name (str | Unset):  Default: ''.
        leave_one_take_out (bool | Unset): also compute the leave-one-take-out error (retrains once per take: slow;
            gaits only) Default: False.
        callback_url (None | str | Unset): public http(s) URL POSTed a signed body when the job ends
    """

    motion_ids: list[UUID] | Unset = UNSET
    label: None | str | Unset = UNSET
    action: TrainableAction | Unset = UNSET
    variance: float | Unset = 0.95
    name: str | Unset = ""
    leave_one_take_out: bool | Unset = False
    callback_url: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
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

        action: str | Unset = UNSET
        if not isinstance(self.action, Unset):
            action = self.action.value

        variance = self.variance

        name = self.name

        leave_one_take_out = self.leave_one_take_out

        callback_url: None | str | Unset
        if isinstance(self.callback_url, Unset):
            callback_url = UNSET
        else:
            callback_url = self.callback_url

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({})
        if motion_ids is not UNSET:
            field_dict["motion_ids"] = motion_ids
        if label is not UNSET:
            field_dict["label"] = label
        if action is not UNSET:
            field_dict["action"] = action
        if variance is not UNSET:
            field_dict["variance"] = variance
        if name is not UNSET:
            field_dict["name"] = name
        if leave_one_take_out is not UNSET:
            field_dict["leave_one_take_out"] = leave_one_take_out
        if callback_url is not UNSET:
            field_dict["callback_url"] = callback_url

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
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

        _action = d.pop("action", UNSET)
        action: TrainableAction | Unset
        if isinstance(_action, Unset):
            action = UNSET
        else:
            action = TrainableAction(_action)

        variance = d.pop("variance", UNSET)

        name = d.pop("name", UNSET)

        leave_one_take_out = d.pop("leave_one_take_out", UNSET)

        def _parse_callback_url(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        callback_url = _parse_callback_url(d.pop("callback_url", UNSET))

        train_request = cls(
            motion_ids=motion_ids,
            label=label,
            action=action,
            variance=variance,
            name=name,
            leave_one_take_out=leave_one_take_out,
            callback_url=callback_url,
        )

        train_request.additional_properties = d
        return train_request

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
