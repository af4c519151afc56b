"""BVH reading and writing on every shared clip, on hand-made edge cases and on random motions."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import motionmodel as mm
from motionmodel.core.kinematics import forward_kinematics
from motionmodel.core.skeleton import ROTATION_CHANNELS, Skeleton
from motionmodel.io.bvh import UNITS
from tests.conftest import data_dir

BVH_FILES = sorted((data_dir() / "mocap").rglob("*.bvh"))
IDS = [str(p.relative_to(data_dir() / "mocap")) for p in BVH_FILES]


def _raw_file(path: Path) -> tuple[dict[str, object], np.ndarray]:
    """An independent, regex-based reading of a BVH: header facts and the MOTION numbers."""
    text = path.read_text(errors="replace")
    head, _, body = text.partition("MOTION")
    frames = int(re.search(r"Frames:\s*(\d+)", body).group(1))  # type: ignore[union-attr]
    frame_time = float(re.search(r"Frame Time:\s*(\S+)", body).group(1))  # type: ignore[union-attr]
    rows = body.splitlines()
    start = next(i for i, r in enumerate(rows) if r.strip().startswith("Frame Time")) + 1
    values = np.array([[float(v) for v in r.split()] for r in rows[start:] if r.strip()])
    names = re.findall(r"(?:ROOT|JOINT)\s+(\S+)", head)
    offsets = [tuple(map(float, m)) for m in re.findall(r"OFFSET\s+(\S+)\s+(\S+)\s+(\S+)", head)]
    channels = re.findall(r"CHANNELS\s+\d+((?:\s+[XYZ](?:position|rotation))+)", head)
    return {
        "frames": frames,
        "frame_time": frame_time,
        "names": names,
        "offsets": offsets,
        "channels": [c.split() for c in channels],
    }, values


def test_the_shared_data_holds_the_expected_clips() -> None:
    assert len(BVH_FILES) >= 130


@pytest.mark.parametrize("path", BVH_FILES, ids=IDS)
def test_every_shared_bvh_parses_and_round_trips(path: Path) -> None:
    facts, values = _raw_file(path)
    motion = mm.read_bvh(path)
    assert motion.n_frames == facts["frames"] == len(values)
    assert motion.fps == pytest.approx(1.0 / facts["frame_time"])  # type: ignore[operator]
    assert list(motion.skeleton.names) == facts["names"]

    written = mm.format_bvh(motion)
    again, values_again = _raw_file_from_text(written)
    # Hierarchy: same joints, channels and OFFSETs (end sites included), in the file's units.
    assert again["names"] == facts["names"]
    assert again["channels"] == facts["channels"]
    np.testing.assert_allclose(np.array(again["offsets"]), np.array(facts["offsets"]), rtol=0, atol=1e-9)
    # Channel values: every one to 1e-6 in the file's own units and order.
    assert values_again.shape == values.shape
    np.testing.assert_allclose(values_again, values, rtol=0, atol=1e-6)


def _raw_file_from_text(text: str) -> tuple[dict[str, object], np.ndarray]:
    import tempfile

    with tempfile.NamedTemporaryFile("w", suffix=".bvh", delete=False) as f:
        f.write(text)
    try:
        return _raw_file(Path(f.name))
    finally:
        Path(f.name).unlink()


def test_rest_pose_forward_kinematics_is_the_cumulative_offsets(mocap_dir: Path) -> None:
    motion = mm.read_bvh(mocap_dir / "walk/bandai2/dataset-2_walk_normal_001.bvh")[:3]
    rest = motion.with_arrays(
        root_pos=np.broadcast_to(motion.skeleton.offsets[0], (3, 3)).copy(),
        rotations=np.tile([0.0, 0.0, 0.0, 1.0], (3, motion.n_joints, 1)),
        joint_translations={},
    )
    expected = np.zeros((motion.n_joints, 3))
    for j in range(motion.n_joints):
        p = motion.skeleton.parents[j]
        expected[j] = motion.skeleton.offsets[j] + (expected[p] if p >= 0 else 0.0)
    np.testing.assert_allclose(
        forward_kinematics(rest), np.broadcast_to(expected, (3, *expected.shape)), atol=1e-12
    )
    np.testing.assert_allclose(motion.skeleton.rest_positions(), expected, atol=1e-12)


def _hierarchy_tokens(path: Path) -> tuple[list[int], np.ndarray]:
    """Parents and joint OFFSETs (end sites skipped) by walking the braces token by token."""
    tokens = path.read_text().partition("MOTION")[0].split()
    parents: list[int] = []
    offsets: list[list[float]] = []
    stack: list[int] = []  # open joints; -2 marks an open End Site
    pending = -1
    for i, tok in enumerate(tokens):
        if tok in ("ROOT", "JOINT"):
            parents.append(next((p for p in reversed(stack) if p >= 0), -1))
            pending = len(parents) - 1
        elif tok == "End":
            pending = -2
        elif tok == "{":
            stack.append(pending)
        elif tok == "}":
            stack.pop()
        elif tok == "OFFSET" and stack[-1] >= 0:
            offsets.append([float(v) for v in tokens[i + 1 : i + 4]])
    return parents, np.array(offsets)


def _matrix_chain_fk(path: Path, mode: str, metres_per_unit: float) -> np.ndarray:
    """Forward kinematics from the raw channel numbers with scipy rotations, joint by joint."""
    facts, values = _raw_file(path)
    parents, offsets = _hierarchy_tokens(path)
    n = len(values)
    world_r: list[Rotation] = []
    world_p = np.zeros((n, len(parents), 3))
    col = 0
    channel_lists: list[list[str]] = facts["channels"]  # type: ignore[assignment]
    for j, chans in enumerate(channel_lists):
        block = values[:, col : col + len(chans)]
        col += len(chans)
        translation = np.broadcast_to(offsets[j], (n, 3)).copy()
        for i, c in enumerate(chans):
            if c.endswith("position"):
                axis = "XYZ".index(c[0])
                translation[:, axis] = block[:, i] if mode == "replace" else offsets[j, axis] + block[:, i]
        rot_cols = [i for i, c in enumerate(chans) if c in ROTATION_CHANNELS]
        local = Rotation.from_euler("".join(chans[i][0] for i in rot_cols), block[:, rot_cols], degrees=True)
        p = parents[j]
        if p < 0:
            world_r.append(local)
            world_p[:, j] = translation
        else:
            world_r.append(world_r[p] * local)
            world_p[:, j] = world_p[:, p] + world_r[p].apply(translation)
    return world_p * metres_per_unit


@pytest.mark.parametrize(
    ("relative", "mode"),
    [
        ("jump/cmu/01_01_cgspeed.bvh", "replace"),
        ("walk/bandai2/dataset-2_walk_normal_001.bvh", "replace"),
        ("walk/cmu07_iclone/007_03.bvh", "add"),
        ("misc/squat/down_1Char00_neuron.bvh", "replace"),
    ],
)
def test_forward_kinematics_agrees_with_a_matrix_chain(mocap_dir: Path, relative: str, mode: str) -> None:
    motion = mm.read_bvh(mocap_dir / relative)
    assert motion.skeleton.position_mode == mode
    expected = _matrix_chain_fk(mocap_dir / relative, mode, motion.skeleton.metres_per_unit)
    np.testing.assert_allclose(forward_kinematics(motion), expected, rtol=0, atol=1e-6)


@pytest.mark.parametrize(
    ("relative", "unit", "mode", "pelvis"),
    [
        ("walk/bandai2/dataset-2_walk_normal_001.bvh", "cm", "replace", "Hips"),
        ("walk/cmu_cgspeed/02_01.bvh", "inch/0.45", "replace", "Hips"),
        ("walk/cmu07_iclone/007_03.bvh", "cm", "add", "CC_Base_Hip"),
        ("jump/cmu/002_04_iclone.bvh", "cm", "add", "CC_Base_Hip"),
        ("walk/other/AV_8Walk_Meredith_HVHA_Rep1.bvh", "inch", "replace", "Hips"),
    ],
)
def test_units_position_convention_and_pelvis_are_detected(
    mocap_dir: Path, relative: str, unit: str, mode: str, pelvis: str
) -> None:
    motion = mm.read_bvh(mocap_dir / relative)
    sk = motion.skeleton
    assert (sk.unit, sk.position_mode, sk.names[sk.pelvis]) == (unit, mode, pelvis)
    positions = forward_kinematics(motion)
    # The right reading stands the character on the floor at a human height.
    lowest = np.median(positions[..., 1].min(axis=1))
    height = np.median(np.ptp(positions[..., 1], axis=1))
    assert abs(lowest) < 0.12
    assert 1.0 < height < 2.0


def test_bandai_hips_carry_the_translation_and_the_file_root_stays_put(mocap_dir: Path) -> None:
    motion = mm.read_bvh(mocap_dir / "walk/bandai2/dataset-2_walk_normal_001.bvh")
    hips = motion.skeleton.index("Hips")
    assert list(motion.joint_translations) == [hips]
    np.testing.assert_array_equal(motion.root_pos, 0.0)
    travelled = np.linalg.norm(np.diff(motion.joint_translations[hips][:, [0, 2]], axis=0), axis=1).sum()
    assert travelled > 3.0  # metres


def test_iclone_read_as_replace_puts_the_character_under_the_floor(mocap_dir: Path) -> None:
    """The trap: the iClone root's position channels add to its OFFSET."""
    path = mocap_dir / "walk/cmu07_iclone/007_03.bvh"
    wrong = forward_kinematics(mm.read_bvh(path, position_mode="replace"))
    right = forward_kinematics(mm.read_bvh(path))
    assert np.median(wrong[..., 1].min(axis=1)) < -0.5
    assert abs(np.median(right[..., 1].min(axis=1))) < 0.12


def test_bandai_read_as_add_doubles_the_bones(mocap_dir: Path) -> None:
    path = mocap_dir / "walk/bandai2/dataset-2_walk_normal_001.bvh"
    wrong = mm.read_bvh(path, position_mode="add")
    right = mm.read_bvh(path)
    ratio = np.linalg.norm(wrong.skeleton.offsets[3]) / np.linalg.norm(right.skeleton.offsets[3])
    assert ratio == pytest.approx(2.0, rel=1e-3)


def test_unit_override(mocap_dir: Path) -> None:
    path = mocap_dir / "walk/bandai2/dataset-2_walk_normal_001.bvh"
    in_metres = mm.read_bvh(path, unit="m")
    default = mm.read_bvh(path)
    np.testing.assert_allclose(in_metres.skeleton.offsets, default.skeleton.offsets * 100.0)
    with pytest.raises(mm.BVHParseError, match="unknown unit"):
        mm.read_bvh(path, unit="furlong")


def test_rotation_order_and_fps_on_write(mocap_dir: Path) -> None:
    motion = mm.read_bvh(mocap_dir / "walk/cmu_cgspeed/02_01.bvh")
    text = mm.format_bvh(motion, rotation_order="xyz")
    assert "Xrotation Yrotation Zrotation" in text and "Zrotation Yrotation" not in text
    again = mm.read_bvh(text.encode())
    np.testing.assert_allclose(forward_kinematics(again), forward_kinematics(motion), atol=1e-6)


def test_the_writing_plan_kept_per_skeleton_gives_what_a_fresh_one_writes(mocap_dir: Path) -> None:
    """format_bvh keeps a skeleton's header and channel plan per rotation order and per whether
    the motion has source angles; each combination, written from a kept plan after the others,
    equals the text written from a plan built for it alone."""
    from motionmodel.io import bvh

    read = mm.read_bvh(mocap_dir / "walk/cmu_cgspeed/02_01.bvh")
    turned = read.with_arrays(rotations=read.rotations[::-1].copy())
    moved = mm.Motion(read.skeleton, read.fps, read.root_pos, turned.rotations, read.joint_translations)
    cases = [(m, order) for m in (read, turned, moved) for order in (None, "XYZ", "zxy")]
    fresh = []
    for motion, order in cases:
        bvh._PLANS.clear()
        fresh.append(mm.format_bvh(motion, rotation_order=order))
    kept = [mm.format_bvh(motion, rotation_order=order) for motion, order in reversed(cases)][::-1]
    assert kept == fresh
    # The orders differ (a plan kept for the wrong order would show); a plan taking source angles
    # used for a motion without them would raise.
    assert len(set(fresh[:3])) == 3 and len(set(fresh)) > 3


# --------------------------------------------------------------------------- edge cases
SMALL = """HIERARCHY
ROOT Hips
{
\tOFFSET 0 0 0
\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
\tJOINT Leg
\t{
\t\tOFFSET 0 -40 0
\t\tCHANNELS 3 Zrotation Xrotation Yrotation
\t\tEnd Site
\t\t{
\t\t\tOFFSET 0 -45 0
\t\t}
\t}
}
MOTION
Frames: 2
Frame Time: 0.0333333
0 90 0 0 0 0 10 0 0
1 90 0 0 5 0 1.5e1 0 0
"""


def test_crlf_tabs_and_exponents_read_the_same() -> None:
    plain = mm.read_bvh(SMALL.encode())
    crlf = mm.read_bvh(SMALL.replace("\n", "\r\n").encode())
    spaced = mm.read_bvh(SMALL.replace("\t", "    ").replace("1.5e1", "15.0").encode())
    for other in (crlf, spaced):
        np.testing.assert_allclose(other.rotations, plain.rotations)
        np.testing.assert_allclose(other.root_pos, plain.root_pos)
    assert plain.n_frames == 2 and plain.fps == pytest.approx(30.0, rel=1e-5)


def _replaced(text: str, *edits: tuple[str, str]) -> str:
    for old, new in edits:
        assert old in text, old
        text = text.replace(old, new)
    return text


# SMALL with position channels on some axes only: the root's Y, the leg's Z and X.
PARTIAL_POSITIONS = _replaced(
    SMALL,
    ("OFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition", "OFFSET 1 100 2\n\tCHANNELS 4 Yposition"),
    ("CHANNELS 3 Zrotation", "CHANNELS 5 Zposition Xposition Zrotation"),
    ("0 90 0 0 0 0 10 0 0\n1 90 0 0 5 0 1.5e1 0 0\n", "-3 0 0 0 0 0 0 0 0\n-2 0 0 0 1 0.5 0 0 0\n"),
)


@pytest.mark.parametrize("mode", ["replace", "add"])
def test_position_channels_on_some_axes_keep_the_offset_on_the_others(mode: str) -> None:
    """A joint without a channel for an axis keeps its OFFSET there, in either reading."""
    motion = mm.read_bvh(PARTIAL_POSITIONS.encode(), unit="cm", position_mode=mode)
    if mode == "replace":
        root = [[0.01, -0.03, 0.02], [0.01, -0.02, 0.02]]
        leg = [[0.0, -0.40, 0.0], [0.005, -0.40, 0.01]]
    else:
        root = [[0.01, 0.97, 0.02], [0.01, 0.98, 0.02]]
        leg = [[0.0, -0.40, 0.0], [0.005, -0.40, 0.01]]
    np.testing.assert_allclose(motion.root_pos, root, atol=1e-12)
    np.testing.assert_allclose(motion.joint_translations[1], leg, atol=1e-12)
    again = mm.read_bvh(mm.format_bvh(motion).encode(), unit="cm", position_mode=mode)
    np.testing.assert_allclose(forward_kinematics(again), forward_kinematics(motion), atol=1e-9)


def test_partial_position_channels_are_detected_as_add_when_the_feet_say_so() -> None:
    """The root's Yposition of -3 under OFFSET y 100 only makes sense added (legs are 85)."""
    assert mm.read_bvh(PARTIAL_POSITIONS.encode(), unit="cm").skeleton.position_mode == "add"


def _error_for(text: str | bytes) -> mm.BVHParseError:
    data = text.encode() if isinstance(text, str) else text
    with pytest.raises(mm.BVHParseError) as info:
        mm.read_bvh(data)
    return info.value


def test_truncated_file_names_the_missing_frames() -> None:
    err = _error_for(SMALL.rsplit("\n", 2)[0] + "\n")
    assert err.line == 20 and "holds 1 frame rows" in str(err)  # the first missing row
    cut = _error_for(SMALL[: SMALL.index("End Site")])
    assert "file ends early" in str(err) or "ends early" in str(cut)


def test_wrong_value_count_on_a_row() -> None:
    err = _error_for(SMALL.replace("1 90 0 0 5 0 1.5e1 0 0", "1 90 0 0 5 0 1.5e1 0"))
    assert err.line == 20 and "8 values, expected 9" in str(err)


@pytest.mark.parametrize("bad", ["nan", "inf", "-inf", "abc"])
def test_non_finite_or_non_numeric_values(bad: str) -> None:
    err = _error_for(SMALL.replace("1 90 0 0 5 0 1.5e1 0 0", f"1 90 0 0 {bad} 0 1.5e1 0 0"))
    assert err.line == 20 and err.column == 10


def test_unknown_channel_name() -> None:
    err = _error_for(
        SMALL.replace("Zrotation Xrotation Yrotation\n\t\tEnd", "Zrotation Xrotation Wrotation\n\t\tEnd")
    )
    assert err.line == 9 and "unknown channel 'Wrotation'" in str(err)


def test_missing_motion_block() -> None:
    err = _error_for(SMALL.split("MOTION")[0])
    assert "MOTION" in str(err)


def test_frame_count_mismatch_both_ways() -> None:
    more = _error_for(SMALL.replace("Frames: 2", "Frames: 3"))
    fewer = _error_for(SMALL.replace("Frames: 2", "Frames: 1"))
    assert "Frames: 3" in str(more) and "Frames: 1" in str(fewer)


def test_binary_junk() -> None:
    err = _error_for(bytes(range(256)) * 64)
    assert "binary" in str(err) or "not a BVH" in str(err)
    err2 = _error_for(b"\x89PNG\r\n\x1a\n" + b"\xff" * 1000)
    assert "not a BVH file" in str(err2)


def test_a_header_claiming_a_billion_frames_fails_fast_without_allocating() -> None:
    err = _error_for(SMALL.replace("Frames: 2", "Frames: 999999999"))
    assert "999999999" in str(err) and err.line == 21


def test_error_names_the_source_file(tmp_path: Path) -> None:
    path = tmp_path / "broken.bvh"
    path.write_text(SMALL.replace("OFFSET 0 -40 0", "OFFSET 0 -40"))
    with pytest.raises(mm.BVHParseError) as info:
        mm.read_bvh(path)
    assert str(path) in str(info.value) and info.value.line == 9
    assert isinstance(info.value, ValueError)


# --------------------------------------------------------------------------- properties
@st.composite
def random_motions(draw: st.DrawFn) -> mm.Motion:
    n_joints = draw(st.integers(1, 7))
    # Depth-first order, as BVH stores joints: each parent lies on the path to the last joint.
    parents, path = [-1], [0]
    for j in range(1, n_joints):
        depth = draw(st.integers(1, len(path)))
        path = path[:depth]
        parents.append(path[-1])
        path.append(j)
    offsets = np.array(
        draw(st.lists(st.tuples(*[st.floats(-50, 50)] * 3), min_size=n_joints, max_size=n_joints))
    )
    orders = [draw(st.sampled_from(["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"])) for _ in range(n_joints)]
    channels = tuple(
        (("Xposition", "Yposition", "Zposition") if j == 0 else ()) + tuple(f"{a}rotation" for a in orders[j])
        for j in range(n_joints)
    )
    skeleton = Skeleton(
        tuple(f"j{j}" for j in range(n_joints)),
        np.array(parents),
        offsets * UNITS["cm"],
        channels,
        unit="cm",
        metres_per_unit=UNITS["cm"],
    )
    n_frames = draw(st.integers(1, 6))
    seed = draw(st.integers(0, 2**31 - 1))
    rng = np.random.default_rng(seed)
    rotations = (
        Rotation.random(n_frames * n_joints, random_state=seed).as_quat().reshape(n_frames, n_joints, 4)
    )
    root = rng.uniform(-3, 3, (n_frames, 3))
    fps = draw(st.sampled_from([24.0, 30.0, 60.0, 120.0]))
    return mm.Motion(skeleton, fps, root, rotations)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(random_motions())
def test_write_then_read_gives_the_same_motion(motion: mm.Motion) -> None:
    again = mm.read_bvh(mm.format_bvh(motion).encode(), unit="cm", position_mode="replace")
    assert again.skeleton.names == motion.skeleton.names
    np.testing.assert_array_equal(again.skeleton.parents, motion.skeleton.parents)
    assert again.skeleton.channels == motion.skeleton.channels
    assert again.fps == pytest.approx(motion.fps, rel=1e-7)
    np.testing.assert_allclose(again.skeleton.offsets, motion.skeleton.offsets, atol=1e-10)
    np.testing.assert_allclose(forward_kinematics(again), forward_kinematics(motion), atol=1e-6)
    dots = np.abs(np.sum(again.rotations * motion.rotations, axis=-1))
    np.testing.assert_allclose(dots, 1.0, atol=1e-9)


def test_a_climber_off_the_ground_is_still_read_as_add(mocap_dir: Path) -> None:
    """The climb spends much of its time on a structure; sinking counts more than floating."""
    motion = mm.read_bvh(mocap_dir / "misc/climb/001_14_iclone.bvh")
    assert motion.skeleton.position_mode == "add"
    lowest = forward_kinematics(motion)[..., 1].min(axis=1)
    assert lowest.min() > -0.1


@pytest.mark.parametrize(
    "relative",
    [
        "jump/cmu/01_01_cgspeed.bvh",
        "walk/bandai2/dataset-2_walk_normal_001.bvh",
        "walk/cmu07_iclone/007_03.bvh",
    ],
)
def test_the_few_frame_matrix_fk_agrees_with_the_quaternion_fk(mocap_dir: Path, relative: str) -> None:
    """The position-convention probe uses a matrix FK of heights; it must match the main FK."""
    from motionmodel.core.kinematics import end_site_positions, forward_kinematics_full, point_heights

    motion = mm.read_bvh(mocap_dir / relative)[:8]
    pos, quats = forward_kinematics_full(motion)
    expected = np.concatenate([pos, end_site_positions(motion, pos, quats)], axis=1)[..., 1]
    skeleton = motion.skeleton
    sites = skeleton.end_sites
    got = point_heights(
        skeleton.parents,
        [s.parent for s in sites],
        np.reshape([s.offset for s in sites], (-1, 3)),
        motion.local_translations(),
        motion.rotations,
    )
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-9)


def test_the_probe_samples_the_frames_numpy_would() -> None:
    """The position-convention probe picks its frames in plain Python; they are numpy's."""
    from motionmodel.io.bvh_positions import _PROBE_FRAMES, _probe_frames, _quantile

    for n in range(1, 3000):
        expected = np.unique(np.linspace(0, n - 1, num=min(n, _PROBE_FRAMES)).astype(int)).tolist()
        assert _probe_frames(n) == expected, n
    values = np.random.default_rng(7).normal(size=8).tolist()
    for q in (0.1, 0.5, 0.9):
        assert _quantile(values, q) == np.quantile(values, q)


def test_chain_transforms_refuses_a_parent_after_its_child() -> None:
    """The compiled walk reads each parent's world rotation; a parent after its child would
    be read before it is computed, so the order is checked."""
    from motionmodel.core.kinematics import chain_transforms

    rest, rotations = np.zeros((3, 3)), np.tile([0.0, 0.0, 0.0, 1.0], (2, 3, 1))
    pos, quats = chain_transforms(np.array([-1, 0, 1]), rest, {0: np.zeros((2, 3))}, rotations)
    assert pos.shape == (2, 3, 3) and quats.shape == (2, 3, 4)
    for parents in ([-1, 2, 0], [0, -1, 1], [-1, -1, 0]):
        with pytest.raises(mm.MotionShapeError):
            chain_transforms(np.array(parents), rest, {0: np.zeros((2, 3))}, rotations)
