"""A scene as a zip of BVH files: one member per character, each re-reading to its motion."""

from __future__ import annotations

import io
import zipfile
from pathlib import Path

import numpy as np

from motionmodel.core.kinematics import forward_kinematics
from motionmodel.core.motion import Scene
from motionmodel.io.bvh import read_bvh
from motionmodel.io.bvh_zip import bvh_file_names, write_scene_bvh_zip


def test_member_names_are_safe_and_unique() -> None:
    names = bvh_file_names(["alice", "bob", "bob", "../etc/passwd", "", "Bob"])
    # Unique without regard to case (case-insensitive file systems), no folders, never empty.
    assert names == ["alice.bvh", "bob.bvh", "bob_2.bvh", "etc_passwd.bvh", "character_5.bvh", "Bob_3.bvh"]


def test_scene_zip_holds_one_bvh_per_character(mocap_dir: Path, tmp_path: Path) -> None:
    a = read_bvh(mocap_dir / "walk/bandai1/dataset-1_walk_normal_001.bvh")
    b = read_bvh(mocap_dir / "walk/bandai1/dataset-1_walk_happy_001.bvh")
    n = min(a.n_frames, b.n_frames)
    scene = Scene.of([a[:n], b[:n]], ["normal", "happy"])
    members = write_scene_bvh_zip(scene, tmp_path / "scene.zip")
    assert members == ["normal.bvh", "happy.bvh"]
    with zipfile.ZipFile(tmp_path / "scene.zip") as archive:
        assert archive.namelist() == members
        for member, original in zip(members, scene.motions, strict=True):
            back = read_bvh(archive.read(member))
            assert back.n_frames == n
            assert np.abs(forward_kinematics(back) - forward_kinematics(original)).max() < 1e-4


def test_scene_zip_to_a_file_object_in_another_rotation_order(mocap_dir: Path) -> None:
    motion = read_bvh(mocap_dir / "walk/cmu_cgspeed/02_01.bvh")[:50]
    buffer = io.BytesIO()
    write_scene_bvh_zip(Scene.of([motion], ["one"]), buffer, rotation_order="XYZ")
    with zipfile.ZipFile(io.BytesIO(buffer.getvalue())) as archive:
        text = archive.read("one.bvh").decode()
    assert "Xrotation Yrotation Zrotation" in text and "Zrotation Yrotation Xrotation" not in text
    back = read_bvh(text.encode())
    assert np.abs(forward_kinematics(back) - forward_kinematics(motion)).max() < 1e-4
