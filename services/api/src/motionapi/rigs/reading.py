"""Rig files -> rigs to retarget onto: reading one (BVH hierarchy or GLB skin), checking its
explicit joint map, finding every required body part; and moving motions onto it.

Framework-free: the upload, the stored rigs and the built-in ones all go through `read_rig_file`.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from motionapi.uploads import bad_file
from motionmodel.core.motion import Motion
from motionmodel.core.skeleton import Skeleton
from motionmodel.errors import MotionModelError, RetargetError
from motionmodel.retarget import Rig, find_roles, retarget
from motionmodel.retarget.joint_map import REQUIRED, ROLES, roles_named, roles_with_map
from motionmodel.retarget.rig import rig_from_bvh, rig_from_glb
from motionmodel.retarget.transfer import RestFrames
from motionstore.errors import FileProblem, InvalidInput

GLB_MAGIC = b"glTF"
MAX_RIG_JOINTS = 1024
"""iClone's CC_Base skeleton, the largest of the shared families, has 100 joints."""
MAX_MAP_ENTRIES = 1024


@dataclass(frozen=True)
class TargetRig:
    """A rig ready to receive motion.

    Attributes
    ----------
    id : ``builtin:<name>`` or a stored rig's uuid
    rig : the library's rig (skeleton, rest pose, held pose)
    family : the naming family its joint names were read as, or None
    roles : role -> joint index, the names' and the explicit map's together
    role_map : the explicit map, target joint name -> role
    leg_length_m : thigh plus shin, mean of both legs, metres (what root travel scales by)
    source_format : "bvh" or "glb"
    """

    id: str
    rig: Rig
    family: str | None
    roles: dict[str, int]
    role_map: dict[str, str]
    leg_length_m: float
    source_format: str

    @property
    def skeleton(self) -> Skeleton:
        return self.rig.skeleton

    def role_names(self) -> dict[str, str]:
        """role -> joint name, in `ROLES` order."""
        return {r: self.skeleton.names[self.roles[r]] for r in ROLES if r in self.roles}

    def joint_map_for(self, source: Skeleton) -> dict[str, str]:
        """The explicit map as the library takes it for motions of ``source``: source joint
        name -> target joint name, for each mapped role the source has."""
        _, source_roles = find_roles(source)
        return {
            source.names[source_roles[role]]: target
            for target, role in self.role_map.items()
            if role in source_roles
        }

    def perform(self, motion: Motion) -> Motion:
        """``motion`` on this rig (`motionmodel.retarget.retarget`: planted feet stay planted).

        Raises
        ------
        InvalidInput (422) naming the body parts one of the skeletons has no joint for
        """
        try:
            return retarget(motion, self.rig, joint_map=self.joint_map_for(motion.skeleton))
        except RetargetError as exc:
            raise InvalidInput(
                f"rig {self.id}: {exc}",
                [
                    FileProblem(
                        file="rig", field="rig", reason=str(exc), expected="skeletons whose joints map"
                    )
                ],
            ) from None


def on_rig(motions: Sequence[Motion], rig: TargetRig | None) -> list[Motion]:
    """Each motion performed by ``rig`` (unchanged when None): the one line every output adds."""
    return list(motions) if rig is None else [rig.perform(m) for m in motions]


def parse_joint_map(text: str | None) -> dict[str, str]:
    """The ``joint_map`` form field: a JSON object of target joint -> source joint or role."""
    if text is None or not text.strip():
        return {}
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise InvalidInput(
            f"joint_map: not valid JSON ({exc.msg}, line {exc.lineno})",
            [
                FileProblem(
                    file="joint_map", line=exc.lineno, column=exc.colno, reason=f"not valid JSON: {exc.msg}"
                )
            ],
        ) from None
    if not isinstance(data, dict) or not all(
        isinstance(k, str) and isinstance(v, str) for k, v in data.items()
    ):
        raise _map_problem(["expected a JSON object of target joint name -> source joint name or role"])
    if len(data) > MAX_MAP_ENTRIES:
        raise _map_problem([f"at most {MAX_MAP_ENTRIES} entries, got {len(data)}"])
    return data


def _map_problem(reasons: list[str]) -> InvalidInput:
    return InvalidInput(
        "joint_map: " + "; ".join(reasons),
        [
            FileProblem(
                file="joint_map",
                field="joint_map",
                reason=r,
                expected="target joint -> a role (left_thigh, ...) or a joint name of a known family",
            )
            for r in reasons
        ],
    )


def resolve_joint_map(joint_map: Mapping[str, str], skeleton: Skeleton) -> dict[str, str]:
    """``joint_map`` (target joint -> a role, or a source family's joint name such as
    ``LeftUpLeg`` or ``UpperLeg_L``) as target joint -> role; 422 naming every joint that is not
    the rig's, every value that names no role or more than one, and roles mapped twice."""
    problems: list[str] = []
    out: dict[str, str] = {}
    for target, value in joint_map.items():
        if skeleton.find(target) is None:
            problems.append(f"{target!r} is not a joint of the rig")
            continue
        meanings = roles_named(value)
        roles = sorted(set(meanings.values()))
        if not roles:
            problems.append(
                f"{target!r}: {value!r} is neither a role ({', '.join(ROLES)}) nor a limb, hips or head "
                "joint name of a known family"
            )
        elif len(roles) > 1:
            which = ", ".join(f"{role} in the {family} names" for family, role in meanings.items())
            problems.append(f"{target!r}: {value!r} is ambiguous ({which}); write the role instead")
        else:
            out[target] = roles[0]
    twice = sorted({r for r in out.values() if list(out.values()).count(r) > 1})
    problems += [f"role {r} is mapped from more than one joint" for r in twice]
    if problems:
        raise _map_problem(problems)
    return out


def read_rig_file(
    data: bytes, *, filename: str, rig_id: str, joint_map: Mapping[str, str] | None = None
) -> TargetRig:
    """A checked rig from a file's bytes: a GLB (by its magic) or else a BVH, whose hierarchy is
    all that is needed (the MOTION section may be empty or absent).

    Raises
    ------
    InvalidInput (422) naming the file and line of a malformed file, the joint map's bad
    entries, or the required body parts no joint plays (with the rig's joint names)
    """
    source_format = "glb" if data[:4] == GLB_MAGIC else "bvh"
    try:
        if source_format == "glb":
            rig = rig_from_glb(data)
        else:
            rig = rig_from_bvh(data, name=filename, max_joints=MAX_RIG_JOINTS)
    except MotionModelError as exc:
        raise bad_file(filename, exc) from None
    skeleton = rig.skeleton
    if skeleton.n_joints > MAX_RIG_JOINTS:
        raise InvalidInput(
            f"{filename}: {skeleton.n_joints} joints; a rig has at most {MAX_RIG_JOINTS}",
            [
                FileProblem(
                    file=filename, reason=f"{skeleton.n_joints} joints", expected=f"at most {MAX_RIG_JOINTS}"
                )
            ],
        )
    role_map = resolve_joint_map(joint_map or {}, skeleton)
    family, roles = roles_with_map(skeleton, role_map)
    missing = [r for r in REQUIRED if r not in roles]
    if missing:
        shown = ", ".join(skeleton.names[:24]) + (" ..." if skeleton.n_joints > 24 else "")
        known = f"read as the {family} names" if family else "no known naming family matched"
        reason = (
            f"no joint found for the required {'part' if len(missing) == 1 else 'parts'} "
            f"{', '.join(missing)} ({skeleton.n_joints} joints, {known}: {shown}); map them in joint_map"
        )
        raise InvalidInput(
            f"{filename}: {reason}",
            [
                FileProblem(
                    file=filename,
                    field="joint_map",
                    reason=reason,
                    expected="a joint for each of " + ", ".join(REQUIRED),
                )
            ],
        )
    try:
        leg = RestFrames.of(rig, roles).leg_length
    except RetargetError as exc:
        raise bad_file(filename, exc) from None
    return TargetRig(rig_id, rig, family, roles, role_map, leg, source_format)


def hierarchy(rig: TargetRig) -> list[dict[str, Any]]:
    """The joints in file order as ``{"name", "parent"}`` (parent -1 for the root)."""
    sk = rig.skeleton
    return [{"name": n, "parent": int(p)} for n, p in zip(sk.names, sk.parents, strict=True)]
