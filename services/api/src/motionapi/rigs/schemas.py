"""Bodies of the rigs resource."""

from __future__ import annotations

import datetime as dt
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from motionapi.pagination import Page
from motionapi.rigs.reading import hierarchy
from motionapi.rigs.service import RigEntry

RIG_EXAMPLE: dict[str, Any] = {
    "id": "builtin:cmu",
    "name": "CMU mocap, cgspeed MotionBuilder-friendly names (31 joints)",
    "builtin": True,
    "source_format": "bvh",
    "joints": 31,
    "family": "motionbuilder",
    "leg_length_m": 0.84,
    "created_at": None,
    "links": {"self": "/v1/rigs/builtin:cmu"},
}
RIG_DETAIL_EXAMPLE: dict[str, Any] = {
    **RIG_EXAMPLE,
    "hierarchy": [{"name": "Hips", "parent": -1}, {"name": "LHipJoint", "parent": 0}],
    "roles": {"hips": "Hips", "chest": "Spine1", "head": "Head", "left_thigh": "LeftUpLeg"},
    "joint_map": {},
}


class JointOut(BaseModel):
    name: str
    parent: int = Field(description="index of the parent joint in `hierarchy`, -1 for the root")


class RigOut(BaseModel):
    """A rig to ask any output on (``rig=<id>``): a built-in one or the tenant's own."""

    id: str = Field(description="a stored rig's uuid, or builtin:<name>")
    name: str
    builtin: bool
    source_format: str = Field(description="bvh or glb: what the skeleton was read from")
    joints: int
    family: str | None = Field(description="the naming family its joint names were read as, if any")
    leg_length_m: float = Field(description="thigh plus shin, mean of both legs: what root travel scales by")
    created_at: dt.datetime | None = Field(description="upload time; null for a built-in rig")
    links: dict[str, str]

    model_config = ConfigDict(json_schema_extra={"examples": [RIG_EXAMPLE]})

    @classmethod
    def fields_of(cls, entry: RigEntry) -> dict[str, Any]:
        if entry.row is not None:
            row = entry.row
            return {
                "id": str(row.id),
                "name": row.name,
                "builtin": False,
                "source_format": row.source_format,
                "joints": row.n_joints,
                "family": row.family,
                "leg_length_m": row.leg_length_m,
                "created_at": row.created_at,
                "links": {"self": f"/v1/rigs/{row.id}"},
                "hierarchy": row.joints,
                "roles": row.roles,
                "joint_map": row.joint_map,
            }
        assert entry.builtin is not None and entry.target is not None
        target = entry.target
        return {
            "id": entry.builtin.id,
            "name": entry.builtin.title,
            "builtin": True,
            "source_format": target.source_format,
            "joints": target.skeleton.n_joints,
            "family": target.family,
            "leg_length_m": target.leg_length_m,
            "created_at": None,
            "links": {"self": f"/v1/rigs/{entry.builtin.id}"},
            "hierarchy": hierarchy(target),
            "roles": target.role_names(),
            "joint_map": {},
        }

    @classmethod
    def of(cls, entry: RigEntry) -> RigOut:
        return cls.model_validate({k: v for k, v in cls.fields_of(entry).items() if k in cls.model_fields})


class RigDetail(RigOut):
    """A rig with its joints and the map every retargeting onto it uses."""

    hierarchy: list[JointOut] = Field(description="the joints in file order")
    roles: dict[str, str] = Field(
        description="body part -> joint: what each source's joint of that part drives (from the "
        "names and the torso's structure, then the explicit map)"
    )
    joint_map: dict[str, str] = Field(
        description="the explicit map given at upload: joint -> role or source joint"
    )

    model_config = ConfigDict(json_schema_extra={"examples": [RIG_DETAIL_EXAMPLE]})

    @classmethod
    def of(cls, entry: RigEntry) -> RigDetail:
        return cls.model_validate(cls.fields_of(entry))


class RigPage(Page[RigOut]):
    """One page of rigs: the built-in ones (by id), then the tenant's (oldest first)."""
