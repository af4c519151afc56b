from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.character_command_plan_type_0 import CharacterCommandPlanType0


T = TypeVar("T", bound="CharacterCommand")


@_attrs_define
class CharacterCommand:
    """One entry of the cast: a character with its script or plan, a script for several
    characters, or a character that another entry's script names.

    - With ``name`` and a script or plan: that character, and the script is its alone (a
      clause naming another character is a 422 at the name).
    - Without ``name``: every character its script (or plan) names plays, in its order, one
      motion each, exactly as if each had its own entry here ("A walks to P; B waves",
      "A走到P；B挥手"); an unnamed script is one character, named character_N.
    - With ``name`` and neither script nor plan: a character declared for an unnamed entry's
      script to name, giving its start and heading. Once the request declares one, scripts
      may name declared characters only (another name is a 422 at its offset, listing them),
      and Chinese or multi-word names ("小明") are recognised.

        Attributes:
            name (None | str | Unset): the character's name in the output (default character_N)
            script (None | str | Unset): English or Chinese
            plan (CharacterCommandPlanType0 | None | Unset): What a command script means: one plan per character, each a
                sequence of segments.
            start (list[float] | None | Unset): ground (x, z) metres where the pelvis starts (default: 1.5 m apart along +X
                in the order of the output; the first of a script's several characters starts here, the others 1.5 m apart along
                +X from it)
            heading (float | Unset): degrees the character first faces (0 faces +Z, 90 faces +X) Default: 0.0.
    """

    name: None | str | Unset = UNSET
    script: None | str | Unset = UNSET
    plan: CharacterCommandPlanType0 | None | Unset = UNSET
    start: list[float] | None | Unset = UNSET
    heading: float | Unset = 0.0
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.character_command_plan_type_0 import CharacterCommandPlanType0  # noqa: PLC0415

        name: None | str | Unset
        if isinstance(self.name, Unset):
            name = UNSET
        else:
            name = self.name

        script: None | str | Unset
        if isinstance(self.script, Unset):
            script = UNSET
        else:
            script = self.script

        plan: dict[str, Any] | None | Unset
        if isinstance(self.plan, Unset):
            plan = UNSET
        elif isinstance(self.plan, CharacterCommandPlanType0):
            plan = self.plan.to_dict()
        else:
            plan = self.plan

        start: list[float] | None | Unset
        if isinstance(self.start, Unset):
            start = UNSET
        elif isinstance(self.start, list):
            start = []
            for start_type_0_item_data in self.start:
                start_type_0_item: float
                start_type_0_item = start_type_0_item_data
                start.append(start_type_0_item)

        else:
            start = self.start

        heading = self.heading

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({})
        if name is not UNSET:
            field_dict["name"] = name
        if script is not UNSET:
            field_dict["script"] = script
        if plan is not UNSET:
            field_dict["plan"] = plan
        if start is not UNSET:
            field_dict["start"] = start
        if heading is not UNSET:
            field_dict["heading"] = heading

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.character_command_plan_type_0 import CharacterCommandPlanType0  # noqa: PLC0415

        d = dict(src_dict)

        def _parse_name(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        name = _parse_name(d.pop("name", UNSET))

        def _parse_script(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        script = _parse_script(d.pop("script", UNSET))

        def _parse_plan(data: object) -> CharacterCommandPlanType0 | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                plan_type_0 = CharacterCommandPlanType0.from_dict(data)

                return plan_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(CharacterCommandPlanType0 | None | Unset, data)

        plan = _parse_plan(d.pop("plan", UNSET))

        def _parse_start(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                start_type_0 = []
                _start_type_0 = data
                for start_type_0_item_data in _start_type_0:

                    def _parse_start_type_0_item(data: object) -> float:
                        return cast(float, data)

                    start_type_0_item = _parse_start_type_0_item(start_type_0_item_data)

                    start_type_0.append(start_type_0_item)

                return start_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        start = _parse_start(d.pop("start", UNSET))

        heading = d.pop("heading", UNSET)

        character_command = cls(
            name=name,
            script=script,
            plan=plan,
            start=start,
            heading=heading,
        )

        character_command.additional_properties = d
        return character_command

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
