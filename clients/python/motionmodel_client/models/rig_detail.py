from __future__ import annotations

import datetime
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.joint_out import JointOut
    from ..models.rig_detail_joint_map import RigDetailJointMap
    from ..models.rig_detail_links import RigDetailLinks
    from ..models.rig_detail_roles import RigDetailRoles


T = TypeVar("T", bound="RigDetail")


@_attrs_define
class RigDetail:
    """A rig with its joints and the map every retargeting onto it uses.

    Attributes:
        id (str): a stored rig's uuid, or builtin:<name>
        name (str):
        builtin (bool):
        source_format (str): bvh or glb: what the skeleton was read from
        joints (int):
        family (None | str): the naming family its joint names were read as, if any
        leg_length_m (float): thigh plus shin, mean of both legs: what root travel scales by
        created_at (datetime.datetime | None): upload time; null for a built-in rig
        links (RigDetailLinks):
        hierarchy (list[JointOut]): the joints in file order
        roles (RigDetailRoles): body part -> joint: what each source's joint of that part drives (from the names and the
            torso's structure, then the explicit map)
        joint_map (RigDetailJointMap): the explicit map given at upload: joint -> role or source joint
    """

    id: str
    name: str
    builtin: bool
    source_format: str
    joints: int
    family: None | str
    leg_length_m: float
    created_at: datetime.datetime | None
    links: RigDetailLinks
    hierarchy: list[JointOut]
    roles: RigDetailRoles
    joint_map: RigDetailJointMap
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        id = self.id

        name = self.name

        builtin = self.builtin

        source_format = self.source_format

        joints = self.joints

        family: None | str
        family = self.family

        leg_length_m = self.leg_length_m

        created_at: None | str
        if isinstance(self.created_at, datetime.datetime):
            created_at = self.created_at.isoformat()
        else:
            created_at = self.created_at

        links = self.links.to_dict()

        hierarchy = []
        for hierarchy_item_data in self.hierarchy:
            hierarchy_item = hierarchy_item_data.to_dict()
            hierarchy.append(hierarchy_item)

        roles = self.roles.to_dict()

        joint_map = self.joint_map.to_dict()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "id": id,
                "name": name,
                "builtin": builtin,
                "source_format": source_format,
                "joints": joints,
                "family": family,
                "leg_length_m": leg_length_m,
                "created_at": created_at,
                "links": links,
                "hierarchy": hierarchy,
                "roles": roles,
                "joint_map": joint_map,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.joint_out import JointOut  # noqa: PLC0415
        from ..models.rig_detail_joint_map import RigDetailJointMap  # noqa: PLC0415
        from ..models.rig_detail_links import RigDetailLinks  # noqa: PLC0415
        from ..models.rig_detail_roles import RigDetailRoles  # noqa: PLC0415

        d = dict(src_dict)
        id = d.pop("id")

        name = d.pop("name")

        builtin = d.pop("builtin")

        source_format = d.pop("source_format")

        joints = d.pop("joints")

        def _parse_family(data: object) -> None | str:
            if data is None:
                return data
            return cast(None | str, data)

        family = _parse_family(d.pop("family"))

        leg_length_m = d.pop("leg_length_m")

        def _parse_created_at(data: object) -> datetime.datetime | None:
            if data is None:
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                created_at_type_0 = datetime.datetime.fromisoformat(data)

                return created_at_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(datetime.datetime | None, data)

        created_at = _parse_created_at(d.pop("created_at"))

        links = RigDetailLinks.from_dict(d.pop("links"))

        hierarchy = []
        _hierarchy = d.pop("hierarchy")
        for hierarchy_item_data in _hierarchy:
            hierarchy_item = JointOut.from_dict(hierarchy_item_data)

            hierarchy.append(hierarchy_item)

        roles = RigDetailRoles.from_dict(d.pop("roles"))

        joint_map = RigDetailJointMap.from_dict(d.pop("joint_map"))

        rig_detail = cls(
            id=id,
            name=name,
            builtin=builtin,
            source_format=source_format,
            joints=joints,
            family=family,
            leg_length_m=leg_length_m,
            created_at=created_at,
            links=links,
            hierarchy=hierarchy,
            roles=roles,
            joint_map=joint_map,
        )

        rig_detail.additional_properties = d
        return rig_detail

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
