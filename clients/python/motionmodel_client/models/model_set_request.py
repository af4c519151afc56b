from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.trainable_action import TrainableAction
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.action_clips import ActionClips


T = TypeVar("T", bound="ModelSetRequest")


@_attrs_define
class ModelSetRequest:
    """Train one model per action in one job: ``labels`` (each both the action and the label of
    its clips) or ``actions`` (each action with its clips).

        Attributes:
            name (str | Unset): how commands may name the set (newest wins) Default: ''.
            labels (list[TrainableAction] | Unset): each an action's name and its clips' label
            actions (list[ActionClips] | Unset):
            variance (float | Unset): kept-variance fraction of every model Default: 0.95.
            callback_url (None | str | Unset): public http(s) URL POSTed a signed body when the job ends
    """

    name: str | Unset = ""
    labels: list[TrainableAction] | Unset = UNSET
    actions: list[ActionClips] | Unset = UNSET
    variance: float | Unset = 0.95
    callback_url: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        name = self.name

        labels: list[str] | Unset = UNSET
        if not isinstance(self.labels, Unset):
            labels = []
            for labels_item_data in self.labels:
                labels_item = labels_item_data.value
                labels.append(labels_item)

        actions: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.actions, Unset):
            actions = []
            for actions_item_data in self.actions:
                actions_item = actions_item_data.to_dict()
                actions.append(actions_item)

        variance = self.variance

        callback_url: None | str | Unset
        if isinstance(self.callback_url, Unset):
            callback_url = UNSET
        else:
            callback_url = self.callback_url

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({})
        if name is not UNSET:
            field_dict["name"] = name
        if labels is not UNSET:
            field_dict["labels"] = labels
        if actions is not UNSET:
            field_dict["actions"] = actions
        if variance is not UNSET:
            field_dict["variance"] = variance
        if callback_url is not UNSET:
            field_dict["callback_url"] = callback_url

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.action_clips import ActionClips  # noqa: PLC0415

        d = dict(src_dict)
        name = d.pop("name", UNSET)

        _labels = d.pop("labels", UNSET)
        labels: list[TrainableAction] | Unset = UNSET
        if _labels is not UNSET:
            labels = []
            for labels_item_data in _labels:
                labels_item = TrainableAction(labels_item_data)

                labels.append(labels_item)

        _actions = d.pop("actions", UNSET)
        actions: list[ActionClips] | Unset = UNSET
        if _actions is not UNSET:
            actions = []
            for actions_item_data in _actions:
                actions_item = ActionClips.from_dict(actions_item_data)

                actions.append(actions_item)

        variance = d.pop("variance", UNSET)

        def _parse_callback_url(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        callback_url = _parse_callback_url(d.pop("callback_url", UNSET))

        model_set_request = cls(
            name=name,
            labels=labels,
            actions=actions,
            variance=variance,
            callback_url=callback_url,
        )

        model_set_request.additional_properties = d
        return model_set_request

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
