from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="CommandRequestScene")


@_attrs_define
class CommandRequestScene:
    """named points, metres: on the ground [x, z], e.g. {"A": [3.0, 4.0]}, or an object above it [x, y, z] (y its height,
    for "pick up the object at B"), e.g. {"B": [1.0, 0.8, 2.0]}

    """

    additional_properties: dict[str, list[float]] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:

        field_dict: dict[str, Any] = {}
        for prop_name, prop in self.additional_properties.items():
            if isinstance(prop, list):
                field_dict[prop_name] = []
                for additional_property_type_0_item_data in prop:
                    additional_property_type_0_item: float
                    additional_property_type_0_item = additional_property_type_0_item_data
                    field_dict[prop_name].append(additional_property_type_0_item)

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        command_request_scene = cls()

        additional_properties = {}
        for prop_name, prop_dict in d.items():

            def _parse_additional_property(data: object) -> list[float]:
                if not isinstance(data, list):
                    raise TypeError()
                additional_property_type_0 = []
                _additional_property_type_0 = data
                for additional_property_type_0_item_data in _additional_property_type_0:

                    def _parse_additional_property_type_0_item(data: object) -> float:
                        return cast(float, data)

                    additional_property_type_0_item = _parse_additional_property_type_0_item(
                        additional_property_type_0_item_data
                    )

                    additional_property_type_0.append(additional_property_type_0_item)

                return additional_property_type_0

            additional_property = _parse_additional_property(prop_dict)

            additional_properties[prop_name] = additional_property

        command_request_scene.additional_properties = additional_properties
        return command_request_scene

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> list[float]:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: list[float]) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties
