from __future__ import annotations

import datetime
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar
from uuid import UUID

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.model_out_links import ModelOutLinks


T = TypeVar("T", bound="ModelOut")


@_attrs_define
class ModelOut:
    """A trained model's summary.

    Attributes:
        id (UUID):
        name (str):
        action (str):
        variance (float):
        units (int):
        m (int): geometry components
        n (int): timing components
        format_version (int):
        created_at (datetime.datetime):
        links (ModelOutLinks): self; synthesize; viewer: the /viewer page playing its mean motion (add `#key=<API key>`;
            change `body` for other knobs)
        few_takes (bool | Unset): trained on fewer takes than a PCA needs: it replays them at other tempos (the report's
            `note` says how little it knows) Default: False.
    """

    id: UUID
    name: str
    action: str
    variance: float
    units: int
    m: int
    n: int
    format_version: int
    created_at: datetime.datetime
    links: ModelOutLinks
    few_takes: bool | Unset = False
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        id = str(self.id)

        name = self.name

        action = self.action

        variance = self.variance

        units = self.units

        m = self.m

        n = self.n

        format_version = self.format_version

        created_at = self.created_at.isoformat()

        links = self.links.to_dict()

        few_takes = self.few_takes

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "id": id,
                "name": name,
                "action": action,
                "variance": variance,
                "units": units,
                "m": m,
                "n": n,
                "format_version": format_version,
                "created_at": created_at,
                "links": links,
            }
        )
        if few_takes is not UNSET:
            field_dict["few_takes"] = few_takes

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.model_out_links import ModelOutLinks  # noqa: PLC0415

        d = dict(src_dict)
        id = UUID(d.pop("id"))

        name = d.pop("name")

        action = d.pop("action")

        variance = d.pop("variance")

        units = d.pop("units")

        m = d.pop("m")

        n = d.pop("n")

        format_version = d.pop("format_version")

        created_at = datetime.datetime.fromisoformat(d.pop("created_at"))

        links = ModelOutLinks.from_dict(d.pop("links"))

        few_takes = d.pop("few_takes", UNSET)

        model_out = cls(
            id=id,
            name=name,
            action=action,
            variance=variance,
            units=units,
            m=m,
            n=n,
            format_version=format_version,
            created_at=created_at,
            links=links,
            few_takes=few_takes,
        )

        model_out.additional_properties = d
        return model_out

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
