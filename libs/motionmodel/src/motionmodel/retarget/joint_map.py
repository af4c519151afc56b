"""Joint correspondence: which joint plays which body part, in each naming family, and the pairs.

A role is a body part both skeletons can agree on ("hips", "left_thigh", "chest", ...). The
limbs, hips and head are recognised by name from the families in ``FAMILIES`` (a skeleton's
names are matched against every family, and the family that names the most of its joints
wins, because one name can mean two things: ``LeftShoulder`` is the collar bone in the
MotionBuilder names and the upper arm in the 3dsMax ones). The torso is found by structure
instead, because ``Spine1`` / ``Spine2`` are the chest in one family and the mid-back in
another: the chest is the joint the collar bones (or upper arms) hang from, the spine the first
joint above the hips on the way to it, the neck the first joint above the chest on the way to
the head (joints that sit on top of their parent, CMU's ``LowerBack`` and ``Neck``, are
skipped).
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from motionmodel.core.skeleton import Skeleton
from motionmodel.errors import RetargetError

SIDES = ("left", "right")
LIMB_PARTS = ("shoulder", "upper_arm", "forearm", "hand", "thigh", "shin", "foot", "toe")
TORSO_ROLES = ("hips", "spine", "chest", "neck", "head")
ROLES = (*TORSO_ROLES, *(f"{side}_{part}" for side in SIDES for part in LIMB_PARTS))

_REQUIRED_PARTS = ("upper_arm", "forearm", "hand", "thigh", "shin", "foot")
REQUIRED = ("hips", "chest", "head", *(f"{side}_{part}" for side in SIDES for part in _REQUIRED_PARTS))
"""Roles both skeletons must have: the body without collar bones, spine, neck and toes."""

# Per family: the hips and head names, then each limb part's name with "{S}" for the side token,
# and the family's (left, right) tokens. Names are compared after `normalise_name`.
_Family = tuple[tuple[str, ...], tuple[str, ...], Mapping[str, tuple[str, ...]], tuple[str, str]]
FAMILIES: dict[str, _Family] = {
    "bandai": (
        ("hips",),
        ("head",),
        {
            "shoulder": ("shoulder_{S}",),
            "upper_arm": ("upperarm_{S}",),
            "forearm": ("lowerarm_{S}",),
            "hand": ("hand_{S}",),
            "thigh": ("upperleg_{S}",),
            "shin": ("lowerleg_{S}",),
            "foot": ("foot_{S}",),
            "toe": ("toes_{S}",),
        },
        ("l", "r"),
    ),
    # CMU cgspeed "MotionBuilder-friendly", Mixamo (``mixamorig:`` removed), Perception Neuron
    "motionbuilder": (
        ("hips",),
        ("head",),
        {
            "shoulder": ("{S}shoulder",),
            "upper_arm": ("{S}arm",),
            "forearm": ("{S}forearm",),
            "hand": ("{S}hand",),
            "thigh": ("{S}upleg",),
            "shin": ("{S}leg",),
            "foot": ("{S}foot",),
            "toe": ("{S}toebase", "{S}toe_base"),
        },
        ("left", "right"),
    ),
    # CMU cgspeed "3dsMax-friendly", mocapbank
    "3dsmax": (
        ("hips",),
        ("head",),
        {
            "shoulder": ("{S}collar",),
            "upper_arm": ("{S}shoulder",),
            "forearm": ("{S}elbow",),
            "hand": ("{S}wrist",),
            "thigh": ("{S}hip",),
            "shin": ("{S}knee",),
            "foot": ("{S}ankle",),
            "toe": ("{S}toe",),
        },
        ("left", "right"),
    ),
    # CMU ASF names, ACCAD
    "asf": (
        ("hip", "root"),
        ("head",),
        {
            "shoulder": ("{S}clavicle", "{S}shoulderjoint"),
            "upper_arm": ("{S}humerus",),
            "forearm": ("{S}radius",),
            "hand": ("{S}wrist", "{S}hand"),
            "thigh": ("{S}femur",),
            "shin": ("{S}tibia",),
            "foot": ("{S}foot",),
            "toe": ("{S}toes",),
        },
        ("l", "r"),
    ),
    # Reallusion iClone / Character Creator
    "iclone": (
        ("cc_base_hip",),
        ("cc_base_head",),
        {
            "shoulder": ("cc_base_{S}_clavicle",),
            "upper_arm": ("cc_base_{S}_upperarm",),
            "forearm": ("cc_base_{S}_forearm",),
            "hand": ("cc_base_{S}_hand",),
            "thigh": ("cc_base_{S}_thigh",),
            "shin": ("cc_base_{S}_calf",),
            "foot": ("cc_base_{S}_foot",),
            "toe": ("cc_base_{S}_toebase",),
        },
        ("l", "r"),
    ),
    # Unreal Engine mannequin, Blender Rigify-style exports
    "unreal": (
        ("pelvis",),
        ("head",),
        {
            "shoulder": ("clavicle_{S}",),
            "upper_arm": ("upperarm_{S}",),
            "forearm": ("lowerarm_{S}",),
            "hand": ("hand_{S}",),
            "thigh": ("thigh_{S}",),
            "shin": ("calf_{S}",),
            "foot": ("foot_{S}",),
            "toe": ("ball_{S}",),
        },
        ("l", "r"),
    ),
}

_SEPARATORS = re.compile(r"[\s.\-]+")


def normalise_name(name: str) -> str:
    """A joint name as the family tables spell it: the rig prefix before the last ``:``
    removed (``mixamorig:Hips``), lower case, separators as ``_`` ("Hand_L" -> "hand_l")."""
    return _SEPARATORS.sub("_", name.rsplit(":", 1)[-1].strip()).lower()


def _family_roles(names: Sequence[str], family: _Family) -> dict[str, int]:
    hips_names, head_names, parts, tokens = family
    # Separators are optional in the tables' eyes: "toe_base" and "ToeBase" are one name.
    lookup: dict[str, int] = {}
    for j, name in enumerate(names):
        lookup.setdefault(normalise_name(name), j)
        lookup.setdefault(normalise_name(name).replace("_", ""), j)
    roles: dict[str, int] = {}
    for role, names in (("hips", hips_names), ("head", head_names)):
        for n in names:
            if n in lookup:
                roles[role] = lookup[n]
                break
    for side, token in zip(SIDES, tokens, strict=True):
        for part, patterns in parts.items():
            for pattern in patterns:
                n = pattern.replace("{S}", token)
                found = lookup.get(n, lookup.get(n.replace("_", "")))
                if found is not None:
                    roles[f"{side}_{part}"] = found
                    break
    return roles


def _path_up(skeleton: Skeleton, joint: int, stop: int) -> list[int]:
    """Joints from ``joint``'s parent up to (not including) ``stop``, nearest first; empty
    when ``stop`` is not an ancestor."""
    path, j = [], int(skeleton.parents[joint])
    while j >= 0 and j != stop:
        path.append(j)
        j = int(skeleton.parents[j])
    return path if j == stop else []


def _torso(skeleton: Skeleton, roles: dict[str, int]) -> None:
    """Adds chest, spine and neck, found by structure (see the module docstring)."""
    rest = skeleton.rest_positions()
    size = float(np.ptp(rest, axis=0).max()) or 1.0
    hips, head = roles.get("hips"), roles.get("head")
    arm = roles.get("left_shoulder", roles.get("left_upper_arm"))
    if hips is None or head is None or arm is None or "chest" in roles:
        return
    chest = int(skeleton.parents[arm])
    above_hips = _path_up(skeleton, chest, hips)
    if chest != hips and not above_hips and int(skeleton.parents[chest]) != hips:
        return
    roles["chest"] = chest

    def first_apart(chain: list[int], base: int) -> int | None:
        # The first joint of the chain (lowest first) that does not sit on top of ``base``.
        for j in chain:
            if np.linalg.norm(rest[j] - rest[base]) > 0.01 * size:
                return j
        return None

    spine = first_apart(list(reversed(above_hips)), hips)
    if spine is not None and "spine" not in roles:
        roles["spine"] = spine
    neck = first_apart(list(reversed(_path_up(skeleton, head, chest))), chest)
    if neck is not None and "neck" not in roles:
        roles["neck"] = neck


def find_roles(skeleton: Skeleton) -> tuple[str | None, dict[str, int]]:
    """The naming family that fits ``skeleton`` best and the roles it finds, role -> joint.

    Returns (None, {}) when no family names any joint. The chest, spine and neck come from
    the structure (module docstring).
    """
    best: tuple[int, str | None, dict[str, int]] = (0, None, {})
    for name, family in FAMILIES.items():
        roles = _family_roles(skeleton.names, family)
        if len(roles) > best[0]:
            best = (len(roles), name, roles)
    _, family_name, roles = best
    roles = dict(roles)
    if "hips" not in roles and roles:
        roles["hips"] = skeleton.pelvis
    _torso(skeleton, roles)
    return family_name, roles


def roles_named(name: str) -> dict[str, str]:
    """The role a joint called ``name`` plays in each naming family that has it, family -> role
    (``LeftShoulder`` is the collar bone in one family and the upper arm in another). A role's
    own name (``left_thigh``) plays itself in every family. The spine, chest and neck are
    found by structure, so no name gives them."""
    if name in ROLES:
        return dict.fromkeys(FAMILIES, name)
    found = {}
    for family_name, family in FAMILIES.items():
        roles = _family_roles((name,), family)
        if roles:
            found[family_name] = next(iter(roles))
    return found


def roles_with_map(skeleton: Skeleton, role_map: Mapping[str, str]) -> tuple[str | None, dict[str, int]]:
    """`find_roles`, then ``role_map`` (joint name -> role) on top, as `correspond` applies an
    explicit map: each mapped joint plays its role, and whatever the names had given that role
    or that joint is dropped.

    Raises
    ------
    RetargetError naming every joint that is not in ``skeleton`` and every value not in `ROLES`
    """
    family, roles = find_roles(skeleton)
    joints = {name: skeleton.find(name) for name in role_map}
    problems = [f"{name!r} is not a joint of the skeleton" for name, j in joints.items() if j is None]
    problems += [
        f"{r!r} is not a role (one of {', '.join(ROLES)})" for r in role_map.values() if r not in ROLES
    ]
    if problems:
        raise RetargetError("joint map: " + "; ".join(problems))
    for name, role in role_map.items():
        joint = int(joints[name] or 0)  # every name was found above
        roles = {r: j for r, j in roles.items() if j != joint and r != role}
        roles[role] = joint
    return family, roles


@dataclass(frozen=True)
class Correspondence:
    """Matched joints of a source and a target skeleton.

    Attributes
    ----------
    roles : role -> (source joint, target joint), for every role both skeletons have
    extra : (source joint, target joint) pairs that play no role (fingers, twist bones ...),
        from the explicit map or sharing one name: their rotations are carried over too
    """

    roles: dict[str, tuple[int, int]]
    extra: tuple[tuple[int, int], ...] = ()

    def source(self, role: str) -> int:
        return self.roles[role][0]

    def target(self, role: str) -> int:
        return self.roles[role][1]

    def has(self, role: str) -> bool:
        return role in self.roles


def _missing_error(which: str, skeleton: Skeleton, family: str | None, missing: list[str]) -> RetargetError:
    known = f"read as the {family} naming" if family else "no known naming family matched"
    shown = ", ".join(skeleton.names[:12]) + (" ..." if skeleton.n_joints > 12 else "")
    return RetargetError(
        f"{which} skeleton ({skeleton.n_joints} joints, {known}): no joint found for the required "
        f"{'part' if len(missing) == 1 else 'parts'} {', '.join(missing)}; its joints are {shown}. "
        "Pass an explicit joint map (source joint name -> target joint name) for them"
    )


def _explicit(joint_map: Mapping[str, str], source: Skeleton, target: Skeleton) -> list[tuple[int, int]]:
    if not isinstance(joint_map, Mapping):
        raise RetargetError(
            f"joint_map must map source joint names to target joint names, got {type(joint_map).__name__}"
        )
    pairs, problems = [], []
    for s_name, t_name in joint_map.items():
        if not isinstance(s_name, str) or not isinstance(t_name, str):
            problems.append(f"{s_name!r}: {t_name!r} (both must be joint names)")
            continue
        s, t = source.find(s_name), target.find(t_name)
        if s is None:
            problems.append(f"{s_name!r} is not a joint of the source skeleton")
        if t is None:
            problems.append(f"{t_name!r} is not a joint of the target skeleton")
        if s is not None and t is not None:
            pairs.append((s, t))
    if problems:
        raise RetargetError("joint map: " + "; ".join(problems))
    targets = [t for _, t in pairs]
    if len(set(targets)) != len(targets):
        twice = sorted({target.names[t] for t in targets if targets.count(t) > 1})
        raise RetargetError(
            f"joint map: target joints {', '.join(twice)} are mapped from more than one source joint"
        )
    return pairs


def correspond(
    source: Skeleton, target: Skeleton, joint_map: Mapping[str, str] | None = None
) -> Correspondence:
    """The matched joints of two skeletons: roles from the naming families, overridden and
    extended by ``joint_map`` (source joint name -> target joint name).

    Raises
    ------
    RetargetError
        naming every required part (`REQUIRED`) that one of the skeletons lacks, or every
        joint name of ``joint_map`` that is not in its skeleton
    """
    s_family, s_roles = find_roles(source)
    t_family, t_roles = find_roles(target)
    extra: list[tuple[int, int]] = []
    if joint_map:
        s_role_of = {j: r for r, j in s_roles.items()}
        for s, t in _explicit(joint_map, source, target):
            role = s_role_of.get(s)
            if role is None:
                extra.append((s, t))
                continue
            # The explicit pair wins: drop whatever the naming had given that role or joint.
            t_roles = {r: j for r, j in t_roles.items() if j != t and r != role}
            t_roles[role] = t
    for which, skeleton, family, roles in (
        ("source", source, s_family, s_roles),
        ("target", target, t_family, t_roles),
    ):
        missing = [r for r in REQUIRED if r not in roles]
        if missing:
            raise _missing_error(which, skeleton, family, missing)
    shared = {r: (s_roles[r], t_roles[r]) for r in ROLES if r in s_roles and r in t_roles}
    # Joints of one name in both (fingers, twist and face bones of one family) go along too.
    used_s = {s for s, _ in shared.values()} | {s for s, _ in extra}
    used_t = {t for _, t in shared.values()} | {t for _, t in extra}
    for s, name in enumerate(source.names):
        same = target.find(name)
        if same is not None and s not in used_s and same not in used_t and same > 0:
            extra.append((s, same))
    return Correspondence(shared, tuple(extra))
