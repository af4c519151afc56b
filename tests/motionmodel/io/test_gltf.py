"""GLB export: structure, bind pose, skinning and animation read back against forward kinematics."""

from __future__ import annotations

import copy
import io
import struct
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from motionmodel.core.kinematics import forward_kinematics, forward_kinematics_full
from motionmodel.core.motion import Motion, Scene
from motionmodel.core.ops import resample
from motionmodel.core.rotations import quat_rotate
from motionmodel.core.skeleton import skeleton_from_parents
from motionmodel.errors import GLTFParseError, MotionShapeError
from motionmodel.io.bone_mesh import bone_mesh
from motionmodel.io.bvh import format_bvh, read_bvh
from motionmodel.io.formats import read_motion, write_motion
from motionmodel.io.glb_container import pack_glb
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


def test_inverse_bind_matrices_are_the_rest_pose(rng: np.random.Generator) -> None:
    motion = moving_pelvis_motion(rng)
    asset = read_glb(glb_bytes(motion))
    bind = np.linalg.inv(asset.accessor(asset.document["skins"][0]["inverseBindMatrices"]))
    np.testing.assert_allclose(
        bind[:, :3, :3], np.broadcast_to(np.eye(3), (motion.n_joints, 3, 3)), atol=1e-6
    )
    np.testing.assert_allclose(bind[:, :3, 3], motion.skeleton.rest_positions(), atol=1e-6)


def test_without_playing_the_nodes_show_the_first_frame(rng: np.random.Generator) -> None:
    """A viewer that does not play the animation shows where the character starts, standing."""
    motion = moving_pelvis_motion(rng)
    asset = read_glb(glb_bytes(motion))
    joints = asset.document["skins"][0]["joints"]
    static = node_world_matrices(asset, np.zeros(1), animation=None)[0, joints, :3, 3]
    np.testing.assert_allclose(static, forward_kinematics(motion)[0], atol=1e-6)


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


# -- every shared clip -------------------------------------------------------------------------

ROUND_TRIP_CLIPS = (
    "walk/bandai2/dataset-2_walk_normal_001.bvh",
    "run/bandai1/dataset-1_run_normal_001.bvh",  # its joint_Root moves too
    "walk/cmu_cgspeed/02_01.bvh",
    "jump/cmu/131_03_3dsmax.bvh",
    "walk/cmu07_iclone/007_01.bvh",  # the extra RL_BoneRoot above the hips
    "run/cmu/002_03_iclone.bvh",
    "walk/xia/neutral_01_000.bvh",
)


@pytest.fixture(scope="module")
def exported(mocap_dir: Path, tmp_path_factory: pytest.TempPathFactory) -> list[tuple[str, Motion, Path]]:
    """Every shared BVH clip (Bandai, CMU, Xia, iClone and the rest), read and written as GLB."""
    out = tmp_path_factory.mktemp("glb")
    clips = sorted(mocap_dir.rglob("*.bvh"))
    assert len(clips) >= 130, f"expected the shared mocap clips under {mocap_dir}"
    result = []
    for k, clip in enumerate(clips):
        motion = read_bvh(clip)
        path = out / f"{k:03d}_{clip.stem}.glb"
        write_glb(motion, path)
        result.append((clip.relative_to(mocap_dir).as_posix(), motion, path))
    return result


def test_every_shared_clip_passes_the_khronos_validator(exported: list[tuple[str, Motion, Path]]) -> None:
    reports = validate([path for _, _, path in exported])
    assert len(reports) == len(exported)
    bad = {
        clip: reports[str(path)]["messages"]
        for clip, _, path in exported
        if reports[str(path)]["numErrors"] or reports[str(path)]["numWarnings"]
    }
    assert not bad


def test_every_shared_clip_reads_back_to_its_forward_kinematics(
    exported: list[tuple[str, Motion, Path]],
) -> None:
    errors = {}
    for clip, motion, path in exported:
        asset = read_glb(path)
        positions = skin_world_positions(asset, animation_times(asset))
        errors[clip] = float(np.abs(positions - forward_kinematics(motion)).max())
    worst = max(errors, key=errors.__getitem__)
    assert errors[worst] < MM, (worst, errors[worst])


@pytest.mark.parametrize("clip", ROUND_TRIP_CLIPS)
def test_glb_to_bvh_to_glb_keeps_positions(mocap_dir: Path, clip: str) -> None:
    motion = read_bvh(mocap_dir / clip)
    from_glb = scene_from_glb(glb_bytes(motion)).motions[0]
    bvh_text = format_bvh(from_glb)
    again = read_bvh(bvh_text.encode(), name=motion.name)
    asset = read_glb(glb_bytes(again))
    positions = skin_world_positions(asset, animation_times(asset))
    assert positions.shape == (motion.n_frames, motion.n_joints, 3)
    assert np.abs(positions - forward_kinematics(motion)).max() < MM


def test_two_real_characters_with_different_skeletons(mocap_dir: Path, tmp_path: Path) -> None:
    bandai = read_bvh(mocap_dir / "walk/bandai1/dataset-1_walk_normal_001.bvh")
    cmu = resample(read_bvh(mocap_dir / "walk/cmu_cgspeed/02_01.bvh"), bandai.fps)
    n = min(bandai.n_frames, cmu.n_frames)
    cmu = cmu[:n].with_arrays(root_pos=cmu.root_pos[:n] + np.array([1.0, 0.0, 0.0]))
    scene = Scene.of([bandai[:n], cmu], ["bandai walker", "cmu walker"])
    write_glb(scene, tmp_path / "two.glb")
    asset = read_glb(tmp_path / "two.glb")
    times = animation_times(asset)
    for k, motion in enumerate(scene.motions):
        positions = skin_world_positions(asset, times, skin=k)
        assert np.abs(positions - forward_kinematics(motion)).max() < MM
    report = validate([tmp_path / "two.glb"])[str(tmp_path / "two.glb")]
    assert (report["numErrors"], report["numWarnings"]) == (0, 0), report["messages"]


def test_no_geometry_on_joints_above_the_moving_pelvis(rng: np.random.Generator) -> None:
    """The root-to-pelvis offset is where the character stands, not a bone: no box for it."""
    motion = moving_pelvis_motion(rng)
    mesh = bone_mesh(motion.skeleton)
    assert 0 not in set(mesh.joints.tolist())
    assert set(mesh.joints.tolist()) == set(range(1, motion.n_joints))


def test_write_and_read_motion_dispatch_glb_by_suffix(rng: np.random.Generator, tmp_path: Path) -> None:
    motion = moving_pelvis_motion(rng)
    write_motion(motion, tmp_path / "m.glb")
    assert (tmp_path / "m.glb").read_bytes() == glb_bytes(motion)
    back = read_motion(tmp_path / "m.glb")
    assert np.abs(forward_kinematics(back) - forward_kinematics(motion)).max() < MM
    write_motion(motion, tmp_path / "half.glb", fps=15.0)
    assert read_motion(tmp_path / "half.glb").n_frames == (motion.n_frames - 1) // 2 + 1


def test_a_motion_without_frames_is_refused(rng: np.random.Generator) -> None:
    with pytest.raises(MotionShapeError, match="at least one frame"):
        glb_bytes(synthetic_motion(rng, n_frames=3)[0:0])


@pytest.mark.parametrize("as_matrix", [False, True])
def test_transform_above_the_root_joint_is_folded_into_the_root(
    rng: np.random.Generator, as_matrix: bool
) -> None:
    """Other exporters put the skeleton under a moved (or matrix) node: the motion read back
    must still stand where the file's node hierarchy puts it."""
    asset = read_glb(glb_bytes(synthetic_motion(rng)))
    document = copy.deepcopy(asset.document)
    group = document["skins"][0]["skeleton"]
    angle = 0.7
    rotation = [0.0, np.sin(angle / 2), 0.0, np.cos(angle / 2)]
    if as_matrix:
        c, s = np.cos(angle), np.sin(angle)
        m = np.array([[c, 0, s, 1.0], [0, 1, 0, 0.0], [-s, 0, c, 2.0], [0, 0, 0, 1]])
        document["nodes"][group]["matrix"] = m.T.reshape(-1).tolist()  # column-major
    else:
        document["nodes"][group].update(translation=[1.0, 0.0, 2.0], rotation=rotation)
    moved = read_glb(pack_glb(document, asset.binary))
    expected = skin_world_positions(moved, animation_times(moved))
    back = scene_from_glb(moved).motions[0]
    assert np.abs(forward_kinematics(back) - expected).max() < MM
    assert np.abs(expected - skin_world_positions(asset, animation_times(asset))).max() > 0.5


@settings(max_examples=25, deadline=None)
@given(
    parents_seed=st.lists(st.integers(min_value=0, max_value=1000), min_size=1, max_size=12),
    seed=st.integers(min_value=0, max_value=2**32 - 1),
    n_frames=st.integers(min_value=1, max_value=12),
    fps=st.sampled_from([24.0, 30.0, 60.0, 120.0]),
)
def test_random_skeletons_round_trip_through_glb(
    parents_seed: list[int], seed: int, n_frames: int, fps: float
) -> None:
    """Any tree, any rotations, any root path: joints read back where forward kinematics puts them."""
    n = len(parents_seed) + 1
    parents = [-1] + [v % (j + 1) for j, v in enumerate(parents_seed)]
    g = np.random.default_rng(seed)
    offsets = g.normal(scale=0.2, size=(n, 3))
    offsets[g.random(n) < 0.2] = 0.0  # some zero-length bones
    skeleton = skeleton_from_parents([f"j{k}" for k in range(n)], parents, offsets)
    rotations = g.normal(size=(n_frames, n, 4))
    rotations /= np.linalg.norm(rotations, axis=-1, keepdims=True)
    motion = Motion(skeleton, fps, g.normal(size=(n_frames, 3)), rotations).made_continuous()
    asset = read_glb(glb_bytes(motion))
    positions = skin_world_positions(asset, animation_times(asset))
    assert np.abs(positions - forward_kinematics(motion)).max() < MM
    back = scene_from_glb(asset).motions[0]
    assert back.n_frames == n_frames and back.skeleton.names == skeleton.names
    assert np.abs(forward_kinematics(back) - forward_kinematics(motion)).max() < MM
