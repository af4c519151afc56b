"""FBX export through Blender: the file imports back with every bone at every frame where FK puts it."""

from __future__ import annotations

import json
import subprocess
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from motionmodel.core.kinematics import forward_kinematics
from motionmodel.core.motion import Motion, Scene
from motionmodel.core.ops import slice_frames
from motionmodel.errors import FBXExportError, FBXToolMissing, GLTFParseError
from motionmodel.io.bvh import read_bvh
from motionmodel.io.fbx import fbx_bytes, fbx_from_glb
from motionmodel.io.glb_container import pack_glb
from tests.system_tools import system_tool

INSPECT = Path(__file__).with_name("blender_inspect_fbx.py")
WALK = "walk/bandai2/dataset-2_walk_normal_001.bvh"
TOLERANCE_M = 1e-4


def blender() -> str:
    return system_tool("blender", install="apt-get install blender python3-numpy")


def inspect_fbx(data: bytes, fps: float, frames: list[int], tmp_path: Path) -> list[dict[str, Any]]:
    path = tmp_path / "check.fbx"
    path.write_bytes(data)
    result = subprocess.run(
        [blender(), "-b", "--factory-startup", "-noaudio", "--python-exit-code", "3",
         "--python", str(INSPECT), "--", str(path), repr(fps), ",".join(map(str, frames))],
        capture_output=True, text=True, timeout=300, check=False,
    )  # fmt: skip
    line = next((ln for ln in result.stdout.splitlines() if ln.startswith("motionmodel-inspect ")), None)
    assert result.returncode == 0 and line is not None, result.stderr[-3000:] + result.stdout[-3000:]
    armatures: list[dict[str, Any]] = json.loads(line.split(" ", 1)[1])["armatures"]
    return armatures


def blender_world(positions: np.ndarray) -> np.ndarray:
    """Our Y-up world (x, y, z) as Blender's Z-up world (x, -z, y), where the FBX importer puts it."""
    return np.stack([positions[..., 0], -positions[..., 2], positions[..., 1]], axis=-1)


def check_character(armature: dict[str, Any], motion: Motion, frames: list[int]) -> None:
    names = list(motion.skeleton.names)
    assert armature["bones"] == names
    # Whole frames although the BVH says 30.00003 fps: the last key is at n - 1, not n - 1.0003.
    assert armature["frame_range"] == [0.0, float(motion.n_frames - 1)]
    assert armature["keys"] == [motion.n_frames]  # every frame keyed on every curve
    (mesh,) = armature["meshes"]
    assert mesh["vertices"] > 0
    assert set(mesh["groups"]) <= set(names) and len(mesh["groups"]) >= len(names) - 1
    expected = blender_world(forward_kinematics(motion))
    for f in frames:
        heads = np.array([armature["heads"][str(f)][n] for n in names])
        np.testing.assert_allclose(heads, expected[f], atol=TOLERANCE_M, err_msg=f"frame {f}")


@pytest.fixture(scope="module")
def walk(mocap_dir: Path) -> Motion:
    return read_bvh(mocap_dir / WALK)


def test_a_walk_imports_with_one_armature_every_bone_every_frame(walk: Motion, tmp_path: Path) -> None:
    blender()
    frames = [0, 1, walk.n_frames // 2, walk.n_frames - 1]
    (armature,) = inspect_fbx(fbx_bytes(walk), 30.0, frames, tmp_path)
    check_character(armature, walk, frames)


def test_a_two_character_scene_gives_two_armatures(walk: Motion, mocap_dir: Path, tmp_path: Path) -> None:
    blender()
    other = read_bvh(mocap_dir / "walk/bandai2/dataset-2_walk_active_001.bvh")
    n = min(walk.n_frames, other.n_frames, 120)
    shift = np.array([1.5, 0.0, 0.0])
    first = slice_frames(walk, 0, n)
    second = slice_frames(other, 0, n)
    second = second.with_arrays(root_pos=second.root_pos + shift)
    fbx = fbx_bytes(Scene.of([first, second], ["anna", "ben"]))
    frames = [0, n // 3, n - 1]
    armatures = {a["name"]: a for a in inspect_fbx(fbx, 30.0, frames, tmp_path)}
    assert sorted(armatures) == ["anna", "ben"]
    check_character(armatures["anna"], first, frames)
    check_character(armatures["ben"], second, frames)


def test_missing_blender_names_what_to_install(walk: Motion, tmp_path: Path) -> None:
    with pytest.raises(FBXToolMissing, match="apt-get install blender"):
        fbx_bytes(walk, blender=tmp_path / "no-blender-here")


@pytest.mark.parametrize(
    ("data", "message"),
    [
        (b"PK\x03\x04 not a glb at all, a zip header", "not a GLB"),
        (pack_glb({"asset": {"version": "2.0"}, "nodes": [{"name": "lonely"}]}, b""), "no skin"),
    ],
)
def test_bad_input_is_a_parse_error_before_any_tool_runs(data: bytes, message: str, tmp_path: Path) -> None:
    # blender= points nowhere: the input is rejected before the tool is looked for.
    with pytest.raises(GLTFParseError, match=message):
        fbx_from_glb(data, blender=tmp_path / "no-blender-here")


def test_timeout_is_an_export_error_and_leaves_no_temporary_files(
    walk: Motion, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    blender()
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    with pytest.raises(FBXExportError, match=r"within 0\.01 s"):
        fbx_bytes(walk, timeout_s=0.01)
    assert list(tmp_path.iterdir()) == []
    fbx_bytes(slice_frames(walk, 0, 10))
    assert list(tmp_path.iterdir()) == []
