"""GLB (binary glTF 2.0) export: skinned, animated box figures for one or many characters.

Layout of a file, per character ``name`` (one scene, one animation shared by everyone):

- a node ``name`` (identity transform) holding the joint hierarchy, one node per joint, posed
  as in the first frame (what a viewer shows before playing);
- a skin ``name`` over those joints with inverse bind matrices of the rest pose (every rotation
  zero, as the mesh is built), and a scene-root
  node ``name/body`` carrying the skinned box mesh (glTF ignores a skinned node's own transform,
  so it sits at the root with none, as the validator wants);
- animation channels: every joint's rotation, the file root's translation and the translation
  of any other moving joint (the Bandai ``Hips``), LINEAR, keyed at ``frame / fps`` seconds.

Units are metres, +Y up, characters face +Z: the library's conventions are glTF's, so nothing is
converted. The BVH channel layout and end sites ride along in ``extras`` so a file read back
(``motionmodel.io.glb_read``) can be written as the same BVH again.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from os import PathLike
from typing import IO, Any

import numpy as np

from motionmodel.core.motion import Motion, Scene
from motionmodel.errors import MotionShapeError
from motionmodel.io.bone_mesh import bone_mesh
from motionmodel.io.glb_container import (
    ARRAY_BUFFER,
    ELEMENT_ARRAY_BUFFER,
    FLOAT,
    UNSIGNED_BYTE,
    UNSIGNED_INT,
    UNSIGNED_SHORT,
    pack_glb,
)

EXTRAS_KEY = "motionmodel"
"""The key under ``extras`` where our round-trip metadata lives."""

GENERATOR = "motionmodel glTF exporter"

# One colour per character, cycling: distinguishable in a crowd, muted enough for lighting.
_PALETTE = (
    (0.80, 0.36, 0.20),
    (0.20, 0.45, 0.80),
    (0.30, 0.65, 0.30),
    (0.75, 0.65, 0.20),
    (0.55, 0.35, 0.70),
    (0.20, 0.65, 0.65),
    (0.70, 0.30, 0.45),
    (0.50, 0.50, 0.50),
)

_TYPE_BY_WIDTH = {1: "SCALAR", 2: "VEC2", 3: "VEC3", 4: "VEC4", 16: "MAT4"}
_COMPONENT_BY_DTYPE = {
    np.dtype(np.float32): FLOAT,
    np.dtype(np.uint8): UNSIGNED_BYTE,
    np.dtype(np.uint16): UNSIGNED_SHORT,
    np.dtype(np.uint32): UNSIGNED_INT,
}


@dataclass
class _Builder:
    """Accumulates glTF JSON objects and the one binary buffer they point into."""

    chunks: list[bytes] = field(default_factory=list)
    size: int = 0
    buffer_views: list[dict[str, Any]] = field(default_factory=list)
    accessors: list[dict[str, Any]] = field(default_factory=list)

    def view(self, data: np.ndarray, *, target: int | None = None) -> int:
        """Append ``data``'s bytes (4-byte aligned) as a new bufferView; return its index."""
        raw = np.ascontiguousarray(data).tobytes()
        view: dict[str, Any] = {"buffer": 0, "byteOffset": self.size, "byteLength": len(raw)}
        if target is not None:
            view["target"] = target
        pad = -len(raw) % 4
        self.chunks.append(raw + b"\0" * pad)
        self.size += len(raw) + pad
        self.buffer_views.append(view)
        return len(self.buffer_views) - 1

    def accessor(
        self,
        data: np.ndarray,
        *,
        view: int | None = None,
        byte_offset: int = 0,
        target: int | None = None,
        bounds: bool = False,
    ) -> int:
        """An accessor over ``data`` (shape (N,) or (N, width)), in a new or a given bufferView.

        ``bounds`` adds min/max, computed on the stored (cast) values so they match exactly.
        """
        flat = data.reshape(data.shape[0], -1)
        if view is None:
            view = self.view(flat, target=target)
        acc: dict[str, Any] = {
            "bufferView": view,
            "componentType": _COMPONENT_BY_DTYPE[flat.dtype],
            "count": int(flat.shape[0]),
            "type": _TYPE_BY_WIDTH[flat.shape[1]],
        }
        if byte_offset:
            acc["byteOffset"] = byte_offset
        if bounds:
            acc["min"] = flat.min(axis=0).tolist()
            acc["max"] = flat.max(axis=0).tolist()
        self.accessors.append(acc)
        return len(self.accessors) - 1

    def blocks(self, blocks: np.ndarray) -> list[int]:
        """One accessor per leading index of ``blocks`` (K, N, width), all in one bufferView.

        Animation outputs may share a view (no byteStride needed), which keeps the JSON short.
        """
        view = self.view(blocks)
        step = blocks[0].nbytes
        return [self.accessor(b, view=view, byte_offset=k * step) for k, b in enumerate(blocks)]


def _joint_major_unit_quats32(q: np.ndarray) -> np.ndarray:
    """Rotations (T, J, 4) as unit float32 quaternions laid out (J, T, 4), in one pass.

    Normalised in float64 before the cast, which leaves lengths within 1e-7 of one, far inside
    the validator's tolerance; joint-major so each joint's keys are one contiguous block.
    """
    norms = np.sqrt(np.einsum("tji,tji->jt", q, q))
    out = np.empty((q.shape[1], q.shape[0], 4), dtype=np.float32)
    np.divide(q.transpose(1, 0, 2), norms[..., None], out=out, casting="unsafe")
    return out


def _skin_extras(motion: Motion) -> dict[str, Any]:
    sk = motion.skeleton
    meta: dict[str, Any] = {
        "channels": [list(c) for c in sk.channels],
        "end_sites": [[s.parent, *np.asarray(s.offset, float).tolist()] for s in sk.end_sites],
        "pelvis": sk.pelvis,
        "unit": sk.unit,
        "metres_per_unit": sk.metres_per_unit,
        "position_mode": sk.position_mode,
        # Animated joints' nodes hold their first-frame translation: keep their rest offsets.
        "rest_translations": [[j, *sk.offsets[j].tolist()] for j in (0, *sorted(motion.joint_translations))],
    }
    if sk.file_offsets is not None:
        meta["file_offsets"] = np.asarray(sk.file_offsets, float).tolist()
    return {EXTRAS_KEY: meta}


def _add_character(
    b: _Builder,
    doc: dict[str, Any],
    motion: Motion,
    name: str,
    colour: tuple[float, float, float],
    time_accessor: int,
) -> None:
    """Append one character's nodes, skin, mesh, material and animation channels to ``doc``."""
    sk = motion.skeleton
    nodes, animation = doc["nodes"], doc["animations"][0]
    rest = sk.rest_positions()

    first = len(nodes) + 1  # joint j is node first + j; the character's group node comes first
    children: list[list[int]] = [[] for _ in range(sk.n_joints)]
    for j, parent in enumerate(sk.parents.tolist()[1:], start=1):
        children[parent].append(first + j)
    nodes.append({"name": name, "children": [first]})
    # The nodes' own transforms hold the first frame, so a viewer that does not play the
    # animation still shows the character standing where it starts (a BVH rest pose can be
    # anything: the Bandai one lies along x). The bind pose stays the rest pose (see the IBMs).
    start = sk.offsets.copy()
    start[0] = motion.root_pos[0]
    for j, values in motion.joint_translations.items():
        start[j] = values[0]
    first_rotations = motion.rotations[0] / np.linalg.norm(motion.rotations[0], axis=-1, keepdims=True)
    # Plain lists once, not numpy scalars per joint: this loop runs for every joint of a crowd.
    moved, turned = (
        np.any(start != 0.0, axis=1).tolist(),
        np.any(first_rotations[:, :3] != 0.0, axis=1).tolist(),
    )
    for j, (translation, rotation) in enumerate(zip(start.tolist(), first_rotations.tolist(), strict=True)):
        node: dict[str, Any] = {"name": sk.names[j]}
        if moved[j]:
            node["translation"] = translation
        if turned[j]:
            node["rotation"] = rotation
        if children[j]:
            node["children"] = children[j]
        nodes.append(node)

    # Bind pose = rest pose (pure translations), so each inverse bind matrix is a translation.
    ibm = np.tile(np.eye(4, dtype=np.float32), (sk.n_joints, 1, 1))
    ibm[:, :3, 3] = -rest
    # glTF matrices are column-major: transposing the row-major array lays them out that way.
    ibm_acc = b.accessor(np.ascontiguousarray(ibm.transpose(0, 2, 1)).reshape(-1, 16))
    skin_index = len(doc["skins"])
    doc["skins"].append(
        {
            "name": name,
            "joints": list(range(first, first + sk.n_joints)),
            "skeleton": first - 1,
            "inverseBindMatrices": ibm_acc,
            "extras": _skin_extras(motion),
        }
    )

    mesh = bone_mesh(sk, rest)
    n_vertices = mesh.positions.shape[0]
    joints = np.zeros((n_vertices, 4), dtype=np.uint8 if sk.n_joints <= 256 else np.uint16)
    joints[:, 0] = mesh.joints
    weights = np.zeros((n_vertices, 4), dtype=np.float32)
    weights[:, 0] = 1.0
    normals = mesh.normals.astype(np.float32)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    index_dtype = np.uint16 if n_vertices < 65535 else np.uint32
    attributes = {
        "POSITION": b.accessor(mesh.positions.astype(np.float32), target=ARRAY_BUFFER, bounds=True),
        "NORMAL": b.accessor(normals, target=ARRAY_BUFFER),
        "JOINTS_0": b.accessor(joints, target=ARRAY_BUFFER),
        "WEIGHTS_0": b.accessor(weights, target=ARRAY_BUFFER),
    }
    indices = b.accessor(mesh.triangles.reshape(-1).astype(index_dtype), target=ELEMENT_ARRAY_BUFFER)
    doc["materials"].append(
        {
            "name": f"{name}/skin",
            "pbrMetallicRoughness": {
                "baseColorFactor": [*colour, 1.0],
                "metallicFactor": 0.0,
                "roughnessFactor": 0.8,
            },
        }
    )
    doc["meshes"].append(
        {
            "name": f"{name}/body",
            "primitives": [
                {"attributes": attributes, "indices": indices, "material": len(doc["materials"]) - 1}
            ],
        }
    )
    nodes.append({"name": f"{name}/body", "mesh": len(doc["meshes"]) - 1, "skin": skin_index})
    doc["scenes"][0]["nodes"] += [first - 1, len(nodes) - 1]

    rotations = _joint_major_unit_quats32(motion.rotations)
    moving = {0: motion.root_pos, **motion.joint_translations}
    moving_joints = sorted(moving)
    translations = np.stack([moving[j] for j in moving_joints]).astype(np.float32)
    tracks = [(j, "rotation", acc) for j, acc in enumerate(b.blocks(rotations))]
    tracks += [(j, "translation", acc) for j, acc in zip(moving_joints, b.blocks(translations), strict=True)]
    for joint, path, output in tracks:
        animation["channels"].append(
            {"sampler": len(animation["samplers"]), "target": {"node": first + joint, "path": path}}
        )
        animation["samplers"].append({"input": time_accessor, "output": output, "interpolation": "LINEAR"})


def _check_float32_range(scene: Scene) -> None:
    """GLB stores float32: a key time, offset or translation beyond its range would be stored
    as infinity, which the JSON bounds cannot hold and no viewer can show."""
    limit = float(np.finfo(np.float32).max)
    duration = (scene.n_frames - 1) / scene.fps
    if not duration < limit:
        raise MotionShapeError(
            f"a GLB animation of {duration:.3g} s is beyond float32 key times ({scene.fps:g} fps)"
        )
    for motion in scene.motions:
        arrays = [motion.root_pos, motion.skeleton.offsets, *motion.joint_translations.values()]
        arrays += [s.offset for s in motion.skeleton.end_sites]
        biggest = max(float(np.abs(a).max()) if np.size(a) else 0.0 for a in arrays)
        if not biggest < limit:
            raise MotionShapeError(
                f"{motion.name or 'a motion'}: a position of {biggest:.3g} m is beyond float32 "
                "(GLB stores float32)"
            )


def glb_bytes(source: Motion | Scene, *, animation_name: str | None = None) -> bytes:
    """A GLB file of one motion or a multi-character scene.

    Parameters
    ----------
    source : a Motion (one character) or a Scene (K characters on one time axis, each named)
    animation_name : the animation's name (default the motion's or first character's name)

    Returns
    -------
    bytes of a glTF 2.0 binary file: metres, +Y up, facing +Z, keys at frame / fps seconds
    """
    scene = source if isinstance(source, Scene) else Scene.of([source], [source.name or "character"])
    if scene.n_frames < 1:
        raise MotionShapeError("a GLB animation needs at least one frame, the motion has none")
    _check_float32_range(scene)
    b = _Builder()
    times = (np.arange(scene.n_frames) / scene.fps).astype(np.float32)
    time_accessor = b.accessor(times, bounds=True)
    doc: dict[str, Any] = {
        "asset": {"version": "2.0", "generator": GENERATOR},
        "scene": 0,
        "scenes": [{"name": animation_name or scene.names[0], "nodes": []}],
        "nodes": [],
        "skins": [],
        "meshes": [],
        "materials": [],
        "animations": [
            {
                "name": animation_name or scene.names[0],
                "channels": [],
                "samplers": [],
                "extras": {EXTRAS_KEY: {"fps": scene.fps}},
            }
        ],
    }
    for k, (motion, name) in enumerate(zip(scene.motions, scene.names, strict=True)):
        _add_character(b, doc, motion, name, _PALETTE[k % len(_PALETTE)], time_accessor)
    doc["accessors"] = b.accessors
    doc["bufferViews"] = b.buffer_views
    doc["buffers"] = [{"byteLength": b.size}]
    return pack_glb(doc, b"".join(b.chunks))


def write_glb(
    source: Motion | Scene,
    path_or_file: str | PathLike[str] | IO[bytes],
    *,
    animation_name: str | None = None,
) -> None:
    """Write ``source`` (a Motion or a Scene) as a GLB file; see :func:`glb_bytes`."""
    data = glb_bytes(source, animation_name=animation_name)
    if isinstance(path_or_file, str | PathLike):
        with open(path_or_file, "wb") as f:
            f.write(data)
    else:
        path_or_file.write(data)
