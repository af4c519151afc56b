"""ASF skeletons and AMC motions (the CMU/Acclaim format) into a :class:`Motion`.

An ASF bone has a direction and length in the rest pose (world frame) and an ``axis``: the
orientation C of the frame its AMC degrees of freedom are expressed in. A bone's rotation
relative to its parent is therefore ``C M C^-1``, M composed from the AMC values. Each bone
becomes a joint at the bone's start, so the skeleton reads like the BVH conversions of the
same data: the root, then one joint per bone, leaf bones ending in an End Site.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from motionmodel.core.motion import Motion
from motionmodel.core.rotations import make_continuous
from motionmodel.core.skeleton import EndSite, Skeleton
from motionmodel.errors import ASFAMCParseError

_INCH = 0.0254
_DOF_NAMES = ("rx", "ry", "rz", "tx", "ty", "tz", "l")


@dataclass
class _Bone:
    name: str
    direction: np.ndarray = field(default_factory=lambda: np.zeros(3))
    length: float = 0.0
    axis: np.ndarray = field(default_factory=lambda: np.zeros(3))
    axis_order: str = "XYZ"
    dof: tuple[str, ...] = ()
    line: int = 0


@dataclass
class _ASF:
    bones: dict[str, _Bone]
    children: dict[str, list[str]]
    root_order: tuple[str, ...]
    root_axis_order: str
    root_position: np.ndarray
    root_orientation: np.ndarray
    length_scale: float  # metres per ASF length unit
    degrees: bool


def _floats(words: list[str], count: int, what: str, line: int, source: str) -> np.ndarray:
    if len(words) < count:
        raise ASFAMCParseError(f"{what} needs {count} numbers, found {len(words)}", line=line, source=source)
    try:
        values = np.array([float(w) for w in words[:count]])
    except ValueError:
        raise ASFAMCParseError(
            f"{what} must be numbers, found {' '.join(words[:count])[:60]!r}", line=line, source=source
        ) from None
    if not np.isfinite(values).all():
        raise ASFAMCParseError(f"{what} must be finite", line=line, source=source)
    return values


def _axis_order(word: str, line: int, source: str) -> str:
    order = word.upper()
    if sorted(order) != ["X", "Y", "Z"]:
        raise ASFAMCParseError(
            f"axis order {word[:40]!r}; expected a permutation of XYZ", line=line, source=source, field="axis"
        )
    return order


def _dofs(words: list[str], what: str, line: int, source: str) -> tuple[str, ...]:
    dofs = tuple(w.lower() for w in words)
    unknown = [w for w in dofs if w not in _DOF_NAMES]
    if unknown:
        raise ASFAMCParseError(
            f"unknown {what} {unknown[0][:40]!r}; expected some of {' '.join(_DOF_NAMES)}",
            line=line,
            source=source,
        )
    if len(set(dofs)) != len(dofs):
        raise ASFAMCParseError(f"repeated {what} in {' '.join(dofs)}", line=line, source=source)
    return dofs


def _parse_asf(text: str, source: str) -> _ASF:
    section = ""
    bones: dict[str, _Bone] = {}
    children: dict[str, list[str]] = {}
    current: _Bone | None = None
    root_order: tuple[str, ...] = ("tx", "ty", "tz", "rx", "ry", "rz")
    root_axis_order = "XYZ"
    root_position = np.zeros(3)
    root_orientation = np.zeros(3)
    length_unit = 1.0
    degrees = True
    in_limits = False
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        words = line.split()
        if words[0].startswith(":"):
            section = words[0][1:].lower()
            in_limits = False
            continue
        key = words[0].lower()
        if section == "units":
            if key == "length":
                length_unit = float(_floats(words[1:], 1, "length", number, source)[0])
                if length_unit <= 0:
                    raise ASFAMCParseError("units length must be positive", line=number, source=source)
            elif key == "angle":
                degrees = words[1].lower().startswith("deg") if len(words) > 1 else True
        elif section == "root":
            if key == "order":
                root_order = _dofs(words[1:], "root channel", number, source)
            elif key == "axis":
                root_axis_order = _axis_order(words[1], number, source) if len(words) > 1 else "XYZ"
            elif key == "position":
                root_position = _floats(words[1:], 3, "root position", number, source)
            elif key == "orientation":
                root_orientation = _floats(words[1:], 3, "root orientation", number, source)
        elif section == "bonedata":
            if key == "begin":
                current = _Bone(name="", line=number)
                in_limits = False
            elif key == "end":
                if current is None or not current.name:
                    raise ASFAMCParseError("bone without a name", line=number, source=source)
                if current.name in bones:
                    raise ASFAMCParseError(
                        f"bone {current.name[:40]!r} defined twice", line=number, source=source
                    )
                bones[current.name] = current
                current = None
            elif current is None:
                raise ASFAMCParseError(
                    f"expected 'begin', found {words[0][:40]!r}", line=number, source=source
                )
            elif key == "name":
                if len(words) < 2:
                    raise ASFAMCParseError("name needs a bone name", line=number, source=source, field="name")
                current.name = words[1]
            elif key == "direction":
                d = _floats(words[1:], 3, "direction", number, source)
                # Scaled first, so that a direction of 1e200 normalises instead of overflowing.
                big = np.abs(d).max()
                d = d / big if big > 0 else d
                norm = np.linalg.norm(d)
                current.direction = d / norm if norm > 0 else d
            elif key == "length":
                current.length = float(_floats(words[1:], 1, "length", number, source)[0])
            elif key == "axis":
                current.axis = _floats(words[1:], 3, "axis", number, source)
                current.axis_order = _axis_order(words[4], number, source) if len(words) > 4 else "XYZ"
            elif key == "dof":
                current.dof = _dofs(words[1:], "degree of freedom", number, source)
                in_limits = False
            elif key == "limits" or in_limits:
                in_limits = True  # limits are informative only
        elif section == "hierarchy":
            if key in ("begin", "end"):
                continue
            parent = words[0]
            if parent != "root" and parent not in bones:
                raise ASFAMCParseError(
                    f"hierarchy names unknown bone {parent[:40]!r}", line=number, source=source
                )
            for child in words[1:]:
                if child not in bones:
                    raise ASFAMCParseError(
                        f"hierarchy names unknown bone {child[:40]!r}", line=number, source=source
                    )
                children.setdefault(parent, []).append(child)
    if not bones:
        raise ASFAMCParseError("no :bonedata section with bones", source=source)
    if "root" not in children:
        raise ASFAMCParseError("no :hierarchy entry for root", source=source)
    return _ASF(
        bones,
        children,
        root_order,
        root_axis_order,
        root_position,
        root_orientation,
        _INCH / length_unit,
        degrees,
    )


def _skeleton_from_asf(asf: _ASF, source: str) -> tuple[Skeleton, list[str]]:
    """Joints in depth-first order: the root, then one per bone (at the bone's start).

    An explicit stack, so any depth works; a bone reached twice (two parents, or a cycle in
    the :hierarchy) is an error rather than a loop.
    """
    names = ["root"]
    parents = [-1]
    offsets = [asf.root_position * asf.length_scale]
    end_sites: list[EndSite] = []
    order: list[str] = []
    seen: set[str] = set()
    stack: list[tuple[str, int, _Bone | None]] = [(c, 0, None) for c in reversed(asf.children["root"])]
    while stack:
        bone_name, parent_index, parent_bone = stack.pop()
        if bone_name in seen:
            raise ASFAMCParseError(
                f"bone {bone_name[:40]!r} appears twice in the :hierarchy (two parents, or a cycle)",
                line=asf.bones[bone_name].line,
                source=source,
            )
        seen.add(bone_name)
        bone = asf.bones[bone_name]
        index = len(names)
        names.append(bone_name)
        parents.append(parent_index)
        order.append(bone_name)
        start = parent_bone.direction * parent_bone.length * asf.length_scale if parent_bone else np.zeros(3)
        offsets.append(start)
        kids = asf.children.get(bone_name, [])
        stack.extend((child, index, bone) for child in reversed(kids))
        if not kids:
            end_sites.append(EndSite(index, bone.direction * bone.length * asf.length_scale))
    rot = ("Zrotation", "Yrotation", "Xrotation")
    channels = tuple(
        (("Xposition", "Yposition", "Zposition", *rot) if i == 0 else rot) for i in range(len(names))
    )
    skeleton = Skeleton(
        names=tuple(names),
        parents=np.array(parents),
        offsets=np.array(offsets),
        channels=channels,
        end_sites=tuple(end_sites),
        pelvis=0,
        unit="inch/0.45" if abs(asf.length_scale - _INCH / 0.45) < 1e-12 else "m",
        metres_per_unit=asf.length_scale if abs(asf.length_scale - _INCH / 0.45) < 1e-12 else 1.0,
        position_mode="replace",
    )
    return skeleton, order


_Frame = dict[str, tuple[list[float], int]]  # bone -> (values, line number)


def _parse_amc(text: str, source: str, known: set[str]) -> list[_Frame]:
    frames: list[_Frame] = []
    current: _Frame | None = None
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith(("#", ":")):
            continue
        words = line.split()
        # ASCII digits (isdigit also accepts superscripts, which int() refuses), at most 9.
        if len(words) == 1 and words[0].isascii() and words[0].isdigit() and len(words[0]) <= 9:
            expected = len(frames) + 1
            if int(words[0]) != expected and not (not frames and int(words[0]) >= 0):
                raise ASFAMCParseError(
                    f"frame number {words[0]} out of sequence, expected {expected}",
                    line=number,
                    source=source,
                )
            current = {}
            frames.append(current)
            continue
        if current is None:
            raise ASFAMCParseError(
                f"expected a frame number, found {words[0][:40]!r}", line=number, source=source
            )
        if words[0] not in known:
            raise ASFAMCParseError(
                f"unknown bone {words[0][:40]!r} (not in the ASF skeleton)", line=number, source=source
            )
        values = _floats(words[1:], len(words) - 1, f"values of {words[0]}", number, source)
        current[words[0]] = ([float(v) for v in values], number)
    if not frames:
        raise ASFAMCParseError("no frames in the AMC file", source=source)
    return frames


def read_asf_amc(
    asf_path: str | os.PathLike[str],
    amc_path: str | os.PathLike[str],
    *,
    fps: float = 120.0,
    name: str | None = None,
) -> Motion:
    """Read an ASF skeleton and an AMC motion into a :class:`Motion` (metres, quaternions).

    Parameters
    ----------
    fps : AMC files do not store their rate; CMU captured at 120 frames per second

    Raises
    ------
    ASFAMCParseError
        naming the file, line and what was expected.
    """
    return motion_from_asf_amc_text(
        Path(asf_path).read_text(errors="replace"),
        Path(amc_path).read_text(errors="replace"),
        asf_source=str(asf_path),
        amc_source=str(amc_path),
        fps=fps,
        name=Path(amc_path).stem if name is None else name,
    )


def motion_from_asf_amc_text(
    asf_text: str,
    amc_text: str,
    *,
    asf_source: str,
    amc_source: str,
    fps: float = 120.0,
    name: str = "",
    max_bones: int | None = None,
) -> Motion:
    """An ASF skeleton's and an AMC motion's text into a :class:`Motion`; see :func:`read_asf_amc`.

    ``asf_source`` and ``amc_source`` are the names errors cite; ``max_bones`` refuses a larger
    skeleton before the AMC text is read.
    """
    asf = _parse_asf(asf_text, asf_source)
    if max_bones is not None and len(asf.bones) + 1 > max_bones:
        raise ASFAMCParseError(
            f"{len(asf.bones) + 1:,} joints (bones and the root); expected at most {max_bones:,}",
            source=asf_source,
            field="bonedata",
            expected=f"at most {max_bones:,} joints",
        )
    skeleton, bone_order = _skeleton_from_asf(asf, asf_source)
    frames = _parse_amc(amc_text, amc_source, {"root", *asf.bones})
    n = len(frames)
    to_rad = np.pi / 180.0 if asf.degrees else 1.0

    root_pos = np.zeros((n, 3))
    rotations = np.zeros((n, skeleton.n_joints, 4))
    # Root: translation and rotation channels in its declared order.
    root_values = np.zeros((n, len(asf.root_order)))
    for t, frame in enumerate(frames):
        entry = frame.get("root")
        if entry is None:
            raise ASFAMCParseError(f"frame {t + 1} has no root line", source=amc_source)
        values, line = entry
        if len(values) != len(asf.root_order):
            raise ASFAMCParseError(
                f"root has {len(values)} values, expected {len(asf.root_order)} ({' '.join(asf.root_order)})",
                line=line,
                source=amc_source,
            )
        root_values[t] = values
    for axis, dof in enumerate(("tx", "ty", "tz")):
        if dof in asf.root_order:
            root_pos[:, axis] = root_values[:, asf.root_order.index(dof)] * asf.length_scale
    root_pos += skeleton.offsets[0]
    root_rot_dofs = [d for d in asf.root_order if d.startswith("r")]
    c_root = Rotation.from_euler(asf.root_axis_order.lower(), asf.root_orientation * to_rad)
    if root_rot_dofs:
        angles = np.stack([root_values[:, asf.root_order.index(d)] for d in root_rot_dofs], axis=1) * to_rad
        m_root = Rotation.from_euler("".join(d[1] for d in root_rot_dofs), angles)
        rotations[:, 0] = (c_root * m_root * c_root.inv()).as_quat()
    else:  # a root that only translates
        rotations[:, 0] = (0.0, 0.0, 0.0, 1.0)

    for j, bone_name in enumerate(bone_order, start=1):
        bone = asf.bones[bone_name]
        c = Rotation.from_euler(bone.axis_order.lower(), bone.axis * to_rad)
        rot_dofs = [d for d in bone.dof if d.startswith("r")]
        if not rot_dofs:
            rotations[:, j] = (0.0, 0.0, 0.0, 1.0)
            continue
        bone_values = np.zeros((n, len(bone.dof)))
        for t, frame in enumerate(frames):
            found = frame.get(bone_name)
            if found is None:
                continue  # a bone absent from a frame keeps zero angles
            v, line = found
            if len(v) != len(bone.dof):
                raise ASFAMCParseError(
                    f"{bone_name} has {len(v)} values, expected {len(bone.dof)} ({' '.join(bone.dof)})",
                    line=line,
                    source=amc_source,
                )
            bone_values[t] = v
        angles = np.stack([bone_values[:, bone.dof.index(d)] for d in rot_dofs], axis=1) * to_rad
        m = Rotation.from_euler("".join(d[1] for d in rot_dofs), angles)
        rotations[:, j] = (c * m * c.inv()).as_quat()

    return Motion(skeleton, fps, root_pos, make_continuous(rotations, inplace=True), {}, name)
