"""GLB export: structure, bind pose, skinning and animation read back against forward kinematics."""

from __future__ import annotations

import io
import struct
from pathlib import Path

import numpy as np
import pytest

from motionmodel.core.kinematics import forward_kinematics, forward_kinematics_full
from motionmodel.core.motion import Motion, Scene
from motionmodel.core.rotations import quat_rotate
from motionmodel.errors import GLTFParseError
from motionmodel.io.bone_mesh import bone_mesh
from motionmodel.io.glb_read import (
    animation_times,
    node_world_matrices,
    read_glb,
    scene_from_glb,
    skin_world_positions,
)
from motionmodel.io.gltf import glb_bytes, write_glb
from tests.motionmodel.io.gltf_validator import validate
from tests.motionmodel.io.synthetic_motion import moving_pelvis_motion, synthetic_motion

MM = 1e-3


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(7)


def test_joint_world_positions_match_forward_kinematics(rng: np.random.Generator) -> None:
    motion = synthetic_motion(rng)
    asset = read_glb(glb_bytes(motion))
    times = animation_times(asset)
    np.testing.assert_allclose(times, np.arange(motion.n_frames) / motion.fps, atol=1e-6)
    positions = skin_world_positions(asset, times)
    assert np.abs(positions - forward_kinematics(motion)).max() < MM


def test_moving_pelvis_below_a_fixed_root_is_animated(rng: np.random.Generator) -> None:
    motion = moving_pelvis_motion(rng)
    asset = read_glb(glb_bytes(motion))
    channels = asset.document["animations"][0]["channels"]
    hips_node = asset.document["skins"][0]["joints"][1]
    assert {"node": hips_node, "path": "translation"} in [c["target"] for c in channels]
    positions = skin_world_positions(asset, animation_times(asset))
    assert np.abs(positions - forward_kinematics(motion)).max() < MM


def test_bind_pose_times_inverse_bind_matrices_is_identity(rng: np.random.Generator) -> None:
    asset = read_glb(glb_bytes(synthetic_motion(rng)))
    skin = asset.document["skins"][0]
    world = node_world_matrices(asset, np.zeros(1), animation=None)[0, skin["joints"]]
    ibm = asset.accessor(skin["inverseBindMatrices"])
    np.testing.assert_allclose(world @ ibm, np.broadcast_to(np.eye(4), world.shape), atol=1e-6)


def test_skinned_vertices_follow_their_bones(rng: np.random.Generator) -> None:
    """Linear blend skinning of the file's mesh equals the rest mesh moved rigidly with each joint."""
    motion = synthetic_motion(rng)
    asset = read_glb(glb_bytes(motion))
    skin = asset.document["skins"][0]
    prim = asset.document["meshes"][0]["primitives"][0]
    verts = asset.accessor(prim["attributes"]["POSITION"]).astype(np.float64)
    joints = asset.accessor(prim["attributes"]["JOINTS_0"])[:, 0].astype(int)
    weights = asset.accessor(prim["attributes"]["WEIGHTS_0"])
    np.testing.assert_array_equal(weights[:, 0], 1.0)
    ibm = asset.accessor(skin["inverseBindMatrices"])
    frame = motion.n_frames // 2
    world = node_world_matrices(asset, np.array([frame / motion.fps]))[0, skin["joints"]]
    skinned = np.einsum("vij,vj->vi", (world @ ibm)[joints], np.c_[verts, np.ones(len(verts))])[:, :3]

    pos, quats = forward_kinematics_full(motion)
    rest = motion.skeleton.rest_positions()
    expected = quat_rotate(quats[frame, joints], verts - rest[joints]) + pos[frame, joints]
    assert np.abs(skinned - expected).max() < MM


def test_mesh_has_a_box_per_bone_and_a_cube_on_bare_joints(rng: np.random.Generator) -> None:
    sk = synthetic_motion(rng).skeleton
    mesh = bone_mesh(sk)
    # 7 bones + 2 end sites, one of them (Head -> HeadTop) zero-length: 8 boxes, plus a cube on
    # each joint left without a box (Head, whose only bone is that one, and the leaf HeadTop).
    assert mesh.positions.shape == (10 * 24, 3)
    assert set(np.unique(mesh.joints)) == set(range(sk.n_joints))
    a, b, c = (mesh.positions[mesh.triangles[:, k]] for k in range(3))
    face_normals = np.cross(b - a, c - a)
    # Counter-clockwise from outside: every triangle's winding agrees with its vertex normals.
    assert np.all(np.sum(face_normals * mesh.normals[mesh.triangles[:, 0]], axis=1) > 0)
    np.testing.assert_allclose(np.linalg.norm(mesh.normals, axis=1), 1.0)


def test_two_character_scene_shares_one_timeline(rng: np.random.Generator) -> None:
    motions = [synthetic_motion(rng, name="x"), synthetic_motion(rng, name="x", start_x=2.0)]
    scene = Scene.of(motions, ["alice", "bob"])
    asset = read_glb(glb_bytes(scene))
    doc = asset.document
    assert [s["name"] for s in doc["skins"]] == ["alice", "bob"]
    assert len(doc["animations"]) == 1
    assert len({s["input"] for s in doc["animations"][0]["samplers"]}) == 1
    times = animation_times(asset)
    for k, motion in enumerate(motions):
        positions = skin_world_positions(asset, times, skin=k)
        assert np.abs(positions - forward_kinematics(motion)).max() < MM
    back = scene_from_glb(asset)
    assert back.names == ["alice", "bob"]
    for m, original in zip(back.motions, motions, strict=True):
        assert np.abs(forward_kinematics(m) - forward_kinematics(original)).max() < MM


def test_read_back_motion_keeps_skeleton_and_channels(rng: np.random.Generator) -> None:
    motion = moving_pelvis_motion(rng)
    back = scene_from_glb(glb_bytes(motion)).motions[0]
    assert back.skeleton.names == motion.skeleton.names
    np.testing.assert_array_equal(back.skeleton.parents, motion.skeleton.parents)
    np.testing.assert_allclose(back.skeleton.offsets, motion.skeleton.offsets, atol=1e-7)
    assert back.skeleton.channels == motion.skeleton.channels
    assert back.skeleton.pelvis == 1
    assert sorted(back.joint_translations) == [1]
    assert back.fps == motion.fps and back.n_frames == motion.n_frames
    assert np.abs(forward_kinematics(back) - forward_kinematics(motion)).max() < MM


def test_write_glb_to_path_and_file_object(rng: np.random.Generator, tmp_path: Path) -> None:
    motion = synthetic_motion(rng, n_frames=5)
    write_glb(motion, tmp_path / "a.glb")
    buffer = io.BytesIO()
    write_glb(motion, buffer)
    assert (tmp_path / "a.glb").read_bytes() == buffer.getvalue() == glb_bytes(motion)
    magic, version, length = struct.unpack_from("<III", buffer.getvalue())
    assert (magic, version, length) == (0x46546C67, 2, len(buffer.getvalue()))
    assert length % 4 == 0


@pytest.mark.parametrize(
    ("data", "message"),
    [
        (b"GLTF" + bytes(20), "not a GLB file"),
        (struct.pack("<III", 0x46546C67, 1, 20) + bytes(8), "version 1"),
        (struct.pack("<III", 0x46546C67, 2, 400) + bytes(8), "declares 400 bytes"),
        (struct.pack("<IIIII", 0x46546C67, 2, 24, 4, 0x4E4F534A) + b"[1] ", "not an object"),
    ],
)
def test_malformed_glb_raises_precise_error(data: bytes, message: str) -> None:
    with pytest.raises(GLTFParseError, match=message):
        read_glb(data)


def test_synthetic_exports_pass_the_khronos_validator(rng: np.random.Generator, tmp_path: Path) -> None:
    files: dict[str, Motion | Scene] = {
        "single.glb": synthetic_motion(rng),
        "pelvis.glb": moving_pelvis_motion(rng),
        "one_frame.glb": synthetic_motion(rng, n_frames=1),
        "scene.glb": Scene.of([synthetic_motion(rng), synthetic_motion(rng, start_x=1.0)], ["a", "b"]),
    }
    for name, source in files.items():
        write_glb(source, tmp_path / name)
    reports = validate([tmp_path / n for n in files])
    assert len(reports) == len(files)
    for file, report in reports.items():
        assert (report["numErrors"], report["numWarnings"]) == (0, 0), (file, report["messages"])
