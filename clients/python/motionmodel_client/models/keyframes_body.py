from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.keyframe_in import KeyframeIn


T = TypeVar("T", bound="KeyframesBody")


@_attrs_define
class KeyframesBody:
    """Keyframes a user labelled on a motion (exemplars for semi-automatic labelling).

    Attributes:
        keyframes (list[KeyframeIn]):
    """

    keyframes: list[KeyframeIn]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        keyframes = []
        for keyframes_item_data in self.keyframes:
            keyframes_item = keyframes_item_data.to_dict()
            keyframes.append(keyframes_item)

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "keyframes": keyframes,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.keyframe_in import KeyframeIn  # noqa: PLC0415

        d = dict(src_dict)
        keyframes = []
        _keyframes = d.pop("keyframes")
        for keyframes_item_data in _keyframes:
            keyframes_item = KeyframeIn.from_dict(keyframes_item_data)

            keyframes.append(keyframes_item)

        keyframes_body = cls(
            keyframes=keyframes,
        )

        keyframes_body.additional_properties = d
        return keyframes_body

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
