"""Reading GLB files back: accessors, animation sampling, node world transforms, and motions.

Enough of glTF 2.0 to read skinned, animated characters such as ours (``motionmodel.io.gltf``)
and those of most exporters: embedded binary buffer, TRS or matrix nodes, LINEAR and STEP
samplers. Not supported (a precise error says so): external or data-URI buffers, sparse
accessors, CUBICSPLINE, morph targets.
"""

from __future__ import annotations

from dataclasses import dataclass
from os import PathLike, fspath
from typing import IO, Any

import numpy as np

from motionmodel.core.motion import Motion, Scene
from motionmodel.core.rotations import (
    matrices_from_quats,
    quat_multiply,
    quat_normalize,
    quat_slerp,
    quats_from_matrices,
)
from motionmodel.core.skeleton import POSITION_CHANNELS, EndSite, Skeleton
from motionmodel.errors import GLTFParseError
from motionmodel.io.glb_container import unpack_glb
from motionmodel.io.gltf import EXTRAS_KEY

_DTYPES = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}
_WIDTHS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
_PATH_WIDTH = {"translation": 3, "rotation": 4, "scale": 3}
_DEFAULT_ROTATION_ORDER = "ZXY"


@dataclass(frozen=True)
class GltfAsset:
    """A parsed GLB file: its JSON ``document`` and binary chunk."""

    document: dict[str, Any]
    binary: bytes
    source: str | None = None

    def _get(self, kind: str, index: int) -> dict[str, Any]:
        items = self.document.get(kind, [])
        if not 0 <= index < len(items):
            raise GLTFParseError(f"{kind}[{index}] does not exist ({len(items)} defined)", source=self.source)
        return items[index]

    @property
    def nodes(self) -> list[dict[str, Any]]:
        return self.document.get("nodes", [])

    def accessor(self, index: int) -> np.ndarray:
        """The values of accessor ``index``: shape (count,) for scalars, (count, width) else.

        Matrices come back as (count, 4, 4) row-major (glTF stores them column-major).
        Normalized integer accessors are returned as stored (not scaled).
        """
        acc = self._get("accessors", index)
        where = f"accessors[{index}]"
        if "sparse" in acc:
            raise GLTFParseError(f"{where}: sparse accessors are not supported", source=self.source)
        try:
            dtype = np.dtype(_DTYPES[acc["componentType"]]).newbyteorder("<")
            width = _WIDTHS[acc["type"]]
            count = int(acc["count"])
        except KeyError as exc:
            raise GLTFParseError(f"{where}: missing or unknown {exc}", source=self.source) from None
        if "bufferView" not in acc:
            values = np.zeros((count, width), dtype=dtype)
        else:
            view = self._get("bufferViews", int(acc["bufferView"]))
            if int(view.get("buffer", 0)) != 0 or "uri" in self._get("buffers", 0):
                raise GLTFParseError(
                    f"{where}: only the GLB's embedded buffer is supported", source=self.source
                )
            start = int(view.get("byteOffset", 0)) + int(acc.get("byteOffset", 0))
            element = dtype.itemsize * width
            stride = int(view.get("byteStride", element))
            end = start + stride * (count - 1) + element if count else start
            if end > int(view.get("byteOffset", 0)) + int(view["byteLength"]) or end > len(self.binary):
                raise GLTFParseError(f"{where}: reads past the end of its bufferView", source=self.source)
            raw = np.frombuffer(self.binary, dtype=np.uint8, count=end - start, offset=start)
            if stride == element:
                values = raw.view(dtype).reshape(count, width)
            else:
                rows = np.lib.stride_tricks.as_strided(raw, (count, element), (stride, 1))
                values = np.ascontiguousarray(rows).view(dtype).reshape(count, width)
        if acc["type"] == "MAT4":
            return values.reshape(count, 4, 4).transpose(0, 2, 1)
        return values[:, 0] if width == 1 else values


def read_glb(source: str | PathLike[str] | IO[bytes] | bytes) -> GltfAsset:
    """Parse a GLB file from a path, a binary file object or bytes."""
    name = None
    if isinstance(source, bytes | bytearray):
        data = bytes(source)
    elif isinstance(source, str | PathLike):
        name = fspath(source)
        with open(source, "rb") as f:
            data = f.read()
    else:
        name = getattr(source, "name", None)
        data = source.read()
    document, binary = unpack_glb(data, source=name)
    return GltfAsset(document, binary, name)


def node_parents(asset: GltfAsset) -> np.ndarray:
    """Each node's parent index, -1 for roots, shape (N,)."""
    parents = np.full(len(asset.nodes), -1, dtype=np.int64)
    for i, node in enumerate(asset.nodes):
        for child in node.get("children", []):
            if parents[child] != -1:
                raise GLTFParseError(f"node {child} has two parents", source=asset.source)
            parents[child] = i
    return parents


def _sample(times_in: np.ndarray, values: np.ndarray, times: np.ndarray, path: str, mode: str) -> np.ndarray:
    """A sampler's value at ``times``, clamped to its first and last keys."""
    if times_in.size == 1:
        return np.broadcast_to(values[0], (times.size, values.shape[1])).copy()
    k = np.clip(np.searchsorted(times_in, times, side="right") - 1, 0, times_in.size - 2)
    t0, t1 = times_in[k], times_in[k + 1]
    u = np.clip((times - t0) / (t1 - t0), 0.0, 1.0)
    if mode == "STEP":
        return np.where((u >= 1.0)[:, None], values[k + 1], values[k])
    if path == "rotation":
        return quat_slerp(values[k], values[k + 1], u)
    return values[k] + u[:, None] * (values[k + 1] - values[k])


def sample_node_trs(
    asset: GltfAsset, times: np.ndarray, animation: int | None = 0
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every node's local translation, rotation and scale at ``times`` under one animation.

    Parameters
    ----------
    times : array, shape (T,), seconds
    animation : index of the animation to apply, or None for the static (bind) pose

    Returns
    -------
    translations (T, N, 3), rotations (T, N, 4) unit quaternions (x, y, z, w), scales (T, N, 3)
    """
    times = np.asarray(times, dtype=np.float64).reshape(-1)
    n = len(asset.nodes)
    trs = {
        "translation": np.zeros((n, 3)),
        "rotation": np.tile([0.0, 0.0, 0.0, 1.0], (n, 1)),
        "scale": np.ones((n, 3)),
    }
    for i, node in enumerate(asset.nodes):
        if "matrix" in node:
            m = np.asarray(node["matrix"], dtype=np.float64).reshape(4, 4).T
            scale = np.linalg.norm(m[:3, :3], axis=0)
            trs["translation"][i], trs["scale"][i] = m[:3, 3], scale
            trs["rotation"][i] = quats_from_matrices(m[:3, :3] / scale)
        for path in trs:
            if path in node:
                trs[path][i] = node[path]
    out = {path: np.broadcast_to(v, (times.size, *v.shape)).copy() for path, v in trs.items()}
    if animation is None:
        return out["translation"], out["rotation"], out["scale"]
    anim = asset._get("animations", animation)
    for c, channel in enumerate(anim.get("channels", [])):
        target = channel.get("target", {})
        path = target.get("path")
        if path not in _PATH_WIDTH or "node" not in target:
            continue  # morph weights and extension targets do not move joints
        sampler = anim["samplers"][channel["sampler"]]
        mode = sampler.get("interpolation", "LINEAR")
        if mode not in ("LINEAR", "STEP"):
            raise GLTFParseError(
                f"animations[{animation}].channels[{c}]: {mode} interpolation is not supported",
                source=asset.source,
            )
        keys = asset.accessor(sampler["input"]).astype(np.float64)
        values = asset.accessor(sampler["output"]).astype(np.float64).reshape(keys.size, _PATH_WIDTH[path])
        out[path][:, target["node"]] = _sample(keys, values, times, path, mode)
    out["rotation"] = quat_normalize(out["rotation"])
    return out["translation"], out["rotation"], out["scale"]


def _local_matrices(translation: np.ndarray, rotation: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """TRS (..., 3), (..., 4), (..., 3) to 4x4 matrices (..., 4, 4), row-major."""
    local = np.zeros((*translation.shape[:-1], 4, 4))
    local[..., :3, :3] = matrices_from_quats(rotation) * scale[..., None, :]
    local[..., :3, 3] = translation
    local[..., 3, 3] = 1.0
    return local


def node_world_matrices(asset: GltfAsset, times: np.ndarray, animation: int | None = 0) -> np.ndarray:
    """Every node's world transform at ``times``, shape (T, N, 4, 4), row-major, metres."""
    local = _local_matrices(*sample_node_trs(asset, times, animation))
    parents = node_parents(asset)
    world = np.empty_like(local)
    done = np.zeros(parents.size, dtype=bool)
    pending = list(np.flatnonzero(parents == -1))
    while pending:  # from the roots down: a parent is always finished before its children
        i = pending.pop()
        p = parents[i]
        world[:, i] = local[:, i] if p < 0 else world[:, p] @ local[:, i]
        done[i] = True
        pending += asset.nodes[i].get("children", [])
    if not done.all():
        raise GLTFParseError("the node hierarchy has a cycle", source=asset.source)
    return world


def skin_world_positions(
    asset: GltfAsset, times: np.ndarray, skin: int = 0, animation: int = 0
) -> np.ndarray:
    """World positions of a skin's joints at ``times``, shape (T, J, 3), metres, in skin order."""
    joints = asset._get("skins", skin)["joints"]
    return node_world_matrices(asset, times, animation)[:, joints][..., :3, 3]


def animation_times(asset: GltfAsset, animation: int = 0) -> np.ndarray:
    """The sorted union of an animation's key times, shape (T,), seconds."""
    anim = asset._get("animations", animation)
    inputs = {s["input"] for s in anim.get("samplers", [])}
    if not inputs:
        return np.zeros(1)
    return np.unique(np.concatenate([asset.accessor(i).astype(np.float64) for i in inputs]))


def _skin_topology(asset: GltfAsset, skin: int) -> tuple[list[int], np.ndarray]:
    """The skin's joint nodes ordered parents first, and their parent indices in that order."""
    joints = [int(j) for j in asset._get("skins", skin)["joints"]]
    node_parent = node_parents(asset)
    in_skin = set(joints)
    roots = [j for j in joints if node_parent[j] not in in_skin]
    if len(roots) != 1:
        raise GLTFParseError(
            f"skins[{skin}] has {len(roots)} root joints; a motion needs exactly one", source=asset.source
        )
    order = joints
    if not _parents_first(joints, node_parent):
        order, stack = [], [roots[0]]
        while stack:  # depth first, children in file order: BVH's own joint order
            node = stack.pop()
            order.append(node)
            stack += [c for c in reversed(asset.nodes[node].get("children", [])) if c in in_skin]
    position = {node: k for k, node in enumerate(order)}
    parents = np.array([position.get(int(node_parent[n]), -1) for n in order], dtype=np.int64)
    return order, parents


def _parents_first(joints: list[int], node_parent: np.ndarray) -> bool:
    seen: set[int] = set()
    for k, j in enumerate(joints):
        if k > 0 and node_parent[j] not in seen:
            return False
        seen.add(j)
    return True


def _skeleton_from_skin(
    asset: GltfAsset, skin: int, order: list[int], parents: np.ndarray, moving: list[int]
) -> Skeleton:
    nodes = asset.nodes
    names = tuple(nodes[n].get("name", f"joint_{k}") for k, n in enumerate(order))
    offsets = np.array([nodes[n].get("translation", [0.0, 0.0, 0.0]) for n in order], dtype=np.float64)
    meta = asset._get("skins", skin).get("extras", {}).get(EXTRAS_KEY, {})
    for j, *rest in meta.get("rest_translations", []):
        if 0 <= j < len(order) and len(rest) == 3:
            offsets[j] = rest  # our writer poses animated nodes at their first frame
    if "channels" in meta and len(meta["channels"]) == len(order):
        channels = tuple(tuple(c) for c in meta["channels"])
    else:
        rot = tuple(f"{a}rotation" for a in _DEFAULT_ROTATION_ORDER)
        channels = tuple(
            (POSITION_CHANNELS + rot) if k in moving or k == 0 else rot for k in range(len(order))
        )
    end_sites = tuple(
        EndSite(int(e[0]), np.asarray(e[1:4], dtype=np.float64)) for e in meta.get("end_sites", [])
    )
    default_pelvis = moving[0] if len(moving) == 1 and moving[0] != 0 else 0
    file_offsets = meta.get("file_offsets")
    if file_offsets is not None and np.shape(file_offsets) != offsets.shape:
        file_offsets = None
    return Skeleton(
        names,
        parents,
        offsets,
        channels,
        end_sites,
        pelvis=int(meta.get("pelvis", default_pelvis)),
        unit=str(meta.get("unit", "m")),
        metres_per_unit=float(meta.get("metres_per_unit", 1.0)),
        position_mode=meta.get("position_mode", "replace"),
        file_offsets=None if file_offsets is None else np.asarray(file_offsets, dtype=np.float64),
    )


def _uniform_times(asset: GltfAsset, animation: int) -> tuple[np.ndarray, float]:
    """Key times on a uniform grid and their rate: the file's own keys when they are uniform."""
    anim = asset._get("animations", animation)
    keys = animation_times(asset, animation)
    fps = anim.get("extras", {}).get(EXTRAS_KEY, {}).get("fps")
    if fps is None:
        fps = 1.0 / float(np.median(np.diff(keys))) if keys.size > 1 else 30.0
    n = round(float(keys[-1] - keys[0]) * fps) + 1
    return keys[0] + np.arange(n) / fps, float(fps)


@dataclass(frozen=True)
class _Frames:
    """Every node's local TRS sampled on the animation's uniform frame grid."""

    times: np.ndarray
    fps: float
    translation: np.ndarray
    rotation: np.ndarray
    scale: np.ndarray
    translated: frozenset[int]

    @classmethod
    def of(cls, asset: GltfAsset, animation: int) -> _Frames:
        times, fps = _uniform_times(asset, animation)
        channels = asset._get("animations", animation).get("channels", [])
        translated = frozenset(
            c["target"]["node"] for c in channels if c.get("target", {}).get("path") == "translation"
        )
        return cls(times, fps, *sample_node_trs(asset, times, animation), translated)

    def ancestors_frame(self, asset: GltfAsset, node: int) -> np.ndarray | None:
        """The world transform (T, 4, 4) of ``node``'s parent, None when it has no parent."""
        parents = node_parents(asset)
        chain = []
        p = int(parents[node])
        while p >= 0:
            chain.append(p)
            p = int(parents[p])
        if not chain:
            return None
        world = np.broadcast_to(np.eye(4), (self.times.size, 4, 4))
        for a in reversed(chain):
            world = world @ _local_matrices(self.translation[:, a], self.rotation[:, a], self.scale[:, a])
        return world


def _motion_from_skin(asset: GltfAsset, skin: int, frames: _Frames) -> Motion:
    order, parents = _skin_topology(asset, skin)
    moving = [k for k, n in enumerate(order) if n in frames.translated and k > 0]
    skeleton = _skeleton_from_skin(asset, skin, order, parents, moving)
    root_pos = frames.translation[:, order[0]].copy()
    rotations = frames.rotation[:, order].copy()
    above = frames.ancestors_frame(asset, order[0])
    if above is not None and not np.allclose(above, np.eye(4), atol=1e-12):
        scale = np.linalg.norm(above[:, :3, :3], axis=1)
        rotations[:, 0] = quat_multiply(
            quats_from_matrices(above[:, :3, :3] / scale[:, None, :]), rotations[:, 0]
        )
        root_pos = np.einsum("tij,tj->ti", above[:, :3, :3], root_pos) + above[:, :3, 3]
    skin_obj = asset._get("skins", skin)
    name = skin_obj.get("name") or asset.nodes[order[0]].get("name", f"character_{skin + 1}")
    translations = {k: frames.translation[:, order[k]].copy() for k in moving}
    return Motion(skeleton, frames.fps, root_pos, rotations, translations, name=name).made_continuous()


def motion_from_glb(asset: GltfAsset, skin: int = 0, animation: int = 0) -> Motion:
    """The motion of one skinned character: its skeleton from the skin, its frames from the keys.

    Translations come from the joint nodes (metres), rotations are local to each parent; any
    transform on nodes above the root joint is folded into the root. Frames are sampled at the
    animation's rate (``extras`` fps, else the median key spacing).
    """
    return _motion_from_skin(asset, skin, _Frames.of(asset, animation))


def scene_from_glb(source: str | PathLike[str] | IO[bytes] | bytes | GltfAsset, animation: int = 0) -> Scene:
    """Every skinned character of a GLB file on the animation's shared timeline."""
    asset = source if isinstance(source, GltfAsset) else read_glb(source)
    n_skins = len(asset.document.get("skins", []))
    if n_skins == 0:
        raise GLTFParseError("the file has no skins, so no characters to read", source=asset.source)
    if not asset.document.get("animations"):
        raise GLTFParseError("the file has no animation", source=asset.source)
    frames = _Frames.of(asset, animation)  # sampled once for every character
    motions = [_motion_from_skin(asset, k, frames) for k in range(n_skins)]
    names: list[str] = []
    for m in motions:
        name, k = m.name, 2
        while name in names:  # Scene wants unique names; other exporters may repeat them
            name, k = f"{m.name}_{k}", k + 1
        names.append(name)
    return Scene.of(motions, names)


def read_glb_motion(source: str | PathLike[str] | IO[bytes] | bytes) -> Motion:
    """The first character of a GLB file as a Motion (see :func:`scene_from_glb`)."""
    return scene_from_glb(source).motions[0]
