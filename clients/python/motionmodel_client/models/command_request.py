from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.character_command import CharacterCommand
    from ..models.command_request_models_type_0 import CommandRequestModelsType0
    from ..models.command_request_scene import CommandRequestScene


T = TypeVar("T", bound="CommandRequest")


@_attrs_define
class CommandRequest:
    """What to play: the scene's named points, the characters (see `CharacterCommand`: one
    script may play several), and the models (a set, or one model per action).

        Attributes:
            characters (list[CharacterCommand]):
            scene (CommandRequestScene | Unset): named points, metres: on the ground [x, z], e.g. {"A": [3.0, 4.0]}, or an
                object above it [x, y, z] (y its height, for "pick up the object at B"), e.g. {"B": [1.0, 0.8, 2.0]}
            model_set (None | str | Unset): a model set's id or name (the newest of that name)
            models (CommandRequestModelsType0 | None | Unset): action -> model id, instead of a set
            allow_unnatural (bool | Unset): return the motion even when a quality report fails (by default a 422) Default:
                False.
    """

    characters: list[CharacterCommand]
    scene: CommandRequestScene | Unset = UNSET
    model_set: None | str | Unset = UNSET
    models: CommandRequestModelsType0 | None | Unset = UNSET
    allow_unnatural: bool | Unset = False
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.command_request_models_type_0 import CommandRequestModelsType0  # noqa: PLC0415

        characters = []
        for characters_item_data in self.characters:
            characters_item = characters_item_data.to_dict()
            characters.append(characters_item)

        scene: dict[str, Any] | Unset = UNSET
        if not isinstance(self.scene, Unset):
            scene = self.scene.to_dict()

        model_set: None | str | Unset
        if isinstance(self.model_set, Unset):
            model_set = UNSET
        else:
            model_set = self.model_set

        models: dict[str, Any] | None | Unset
        if isinstance(self.models, Unset):
            models = UNSET
        elif isinstance(self.models, CommandRequestModelsType0):
            models = self.models.to_dict()
        else:
            models = self.models

        allow_unnatural = self.allow_unnatural

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "characters": characters,
            }
        )
        if scene is not UNSET:
            field_dict["scene"] = scene
        if model_set is not UNSET:
            field_dict["model_set"] = model_set
        if models is not UNSET:
            field_dict["models"] = models
        if allow_unnatural is not UNSET:
            field_dict["allow_unnatural"] = allow_unnatural

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.character_command import CharacterCommand  # noqa: PLC0415
        from ..models.command_request_models_type_0 import CommandRequestModelsType0  # noqa: PLC0415
        from ..models.command_request_scene import CommandRequestScene  # noqa: PLC0415

        d = dict(src_dict)
        characters = []
        _characters = d.pop("characters")
        for characters_item_data in _characters:
            characters_item = CharacterCommand.from_dict(characters_item_data)

            characters.append(characters_item)

        _scene = d.pop("scene", UNSET)
        scene: CommandRequestScene | Unset
        if isinstance(_scene, Unset):
            scene = UNSET
        else:
            scene = CommandRequestScene.from_dict(_scene)

        def _parse_model_set(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        model_set = _parse_model_set(d.pop("model_set", UNSET))

        def _parse_models(data: object) -> CommandRequestModelsType0 | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                models_type_0 = CommandRequestModelsType0.from_dict(data)

                return models_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(CommandRequestModelsType0 | None | Unset, data)

        models = _parse_models(d.pop("models", UNSET))

        allow_unnatural = d.pop("allow_unnatural", UNSET)

        command_request = cls(
            characters=characters,
            scene=scene,
            model_set=model_set,
            models=models,
            allow_unnatural=allow_unnatural,
        )

        command_request.additional_properties = d
        return command_request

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
