"""Retargeting on the real clips: Bandai walks onto CMU, iClone and Mixamo rigs and back, the
iClone pick-up onto Bandai and after a walk, joint maps, rigs from GLB, and the CLI."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import motionmodel as mm
from motionmodel.analysis.measurements import skating_ratio
from motionmodel.cli import main
from motionmodel.core.kinematics import forward_kinematics
from motionmodel.core.motion import Motion
from motionmodel.core.ops import headings
from motionmodel.core.rotations import quat_conjugate, quat_multiply, quat_normalize, quat_rotate
from motionmodel.core.skeleton import Skeleton
from motionmodel.errors import RetargetError
from motionmodel.io.bvh import read_bvh
from motionmodel.io.gltf import glb_bytes, write_glb
from motionmodel.retarget import Rig, correspond, find_roles, read_rig, retarget
from motionmodel.retarget.chain import chain_after
from motionmodel.retarget.check import effector_errors
from motionmodel.retarget.joint_map import REQUIRED, roles_named, roles_with_map
from motionmodel.retarget.rig import rig_from_bvh, rig_from_glb
from motionmodel.retarget.transfer import RestFrames
from tests.motionmodel.io.gltf_validator import validate

WALK = "walk/bandai2/dataset-2_walk_normal_001.bvh"
PICKUP = "misc/pickup/002_06_iclone.bvh"
RIGS = {
    "cmu": "walk/cmu_cgspeed/02_01.bvh",
    "iclone": "walk/cmu07_iclone/007_02.bvh",
    "mixamo": "misc/parser_tests/test_freebvh.bvh",
}
TOLERANCE = 0.02  # of a leg length, the bound for hands, feet and head


def target_leg(source: Motion, rig: Rig) -> float:
    match = correspond(source.skeleton, rig.skeleton)
    return RestFrames.of(rig, {r: t for r, (_, t) in match.roles.items()}).leg_length


def mixamo_named(skeleton: Skeleton) -> Skeleton:
    """The CMU cgspeed skeleton with Mixamo's names: its MotionBuilder names behind the
    ``mixamorig:`` prefix, the chest renamed as Mixamo calls it."""
    renamed = {"Spine1": "Spine2", "Neck1": "Neck"}
    names = [f"mixamorig:{renamed.get(n, n) if n != 'Neck' else 'NeckBase'}" for n in skeleton.names]
    return skeleton.with_changes(names=tuple(names))


@pytest.fixture(scope="module")
def walk(mocap_dir: Path) -> Motion:
    return read_bvh(mocap_dir / WALK)


@pytest.fixture(scope="module")
def pickup(mocap_dir: Path) -> Motion:
    return read_bvh(mocap_dir / PICKUP)


@pytest.fixture(scope="module")
def rigs(mocap_dir: Path) -> dict[str, Rig]:
    out = {name: read_rig(mocap_dir / path) for name, path in RIGS.items()}
    out["mixamo_renamed"] = Rig.of(mixamo_named(out["cmu"].skeleton), name="mixamo-named CMU")
    return out


@pytest.fixture(scope="module")
def walks_on(walk: Motion, rigs: dict[str, Rig]) -> dict[str, Motion]:
    return {name: retarget(walk, rig) for name, rig in rigs.items()}


def allowed_skating(source: Motion) -> float:
    # "No new sliding": at most one more skating frame step than the source. The measure is a
    # 2.5 cm threshold on lift-off steps of 2.4-2.6 cm; scaling a stride by 1.04 and back moves
    # such a step across it (measured: the source 1 step of 272, back from CMU 2).
    return skating_ratio(source) + 1.0 / (source.n_frames - 1) + 1e-12


# -- joint correspondence ---------------------------------------------------------------------


@pytest.mark.parametrize(
    ("path", "family"),
    [
        (WALK, "bandai"),
        ("walk/cmu_cgspeed/02_01.bvh", "motionbuilder"),
        ("walk/cmu_3dsmax/131_01.bvh", "3dsmax"),
        ("pairs/18_01_subjectA.bvh", "asf"),
        ("walk/other/Swagger_accad.bvh", "asf"),
        (PICKUP, "iclone"),
        ("misc/squat/down_1Char00_neuron.bvh", "motionbuilder"),
        ("misc/parser_tests/test_freebvh.bvh", "motionbuilder"),
    ],
)
def test_every_family_is_recognised_with_every_required_part(mocap_dir: Path, path: str, family: str) -> None:
    skeleton = read_bvh(mocap_dir / path).skeleton
    found, roles = find_roles(skeleton)
    assert found == family
    assert not [r for r in REQUIRED if r not in roles]


def test_the_torso_is_found_by_structure_not_by_name(mocap_dir: Path) -> None:
    # "Spine1" is CMU's chest and Mixamo's mid-back; "Spine3" is Neuron's chest.
    for path, chest in [
        ("walk/cmu_cgspeed/02_01.bvh", "Spine1"),
        ("misc/parser_tests/test_freebvh.bvh", "mixamorig:Spine2"),
        ("misc/squat/down_1Char00_neuron.bvh", "Spine3"),
        (PICKUP, "CC_Base_Spine02"),
    ]:
        skeleton = read_bvh(mocap_dir / path).skeleton
        assert skeleton.names[find_roles(skeleton)[1]["chest"]] == chest


def test_a_skeleton_without_legs_is_refused_naming_them(walk: Motion, rigs: dict[str, Rig]) -> None:
    sk = rigs["cmu"].skeleton
    names = [{"LeftUpLeg": "thigh.L.001", "RightLeg": "shin.R.002"}.get(n, n) for n in sk.names]
    renamed = sk.with_changes(names=tuple(names))
    with pytest.raises(RetargetError, match="left_thigh, right_shin") as info:
        retarget(walk, renamed)
    assert "target skeleton" in str(info.value)


def test_an_explicit_map_fills_what_the_names_miss(walk: Motion, rigs: dict[str, Rig]) -> None:
    sk = rigs["cmu"].skeleton
    names = [{"LeftUpLeg": "thigh.L.001", "RightLeg": "shin.R.002"}.get(n, n) for n in sk.names]
    renamed = sk.with_changes(names=tuple(names))
    mapped = retarget(walk, renamed, joint_map={"UpperLeg_L": "thigh.L.001", "LowerLeg_R": "shin.R.002"})
    plain = retarget(walk, sk)
    assert np.abs(forward_kinematics(mapped) - forward_kinematics(plain)).max() < 1e-9


def test_a_bad_joint_map_names_the_bad_joints(walk: Motion, rigs: dict[str, Rig]) -> None:
    sk = rigs["cmu"].skeleton
    with pytest.raises(RetargetError, match="'Nope' is not a joint of the source skeleton"):
        retarget(walk, sk, joint_map={"Nope": "Hips"})
    with pytest.raises(RetargetError, match="'nope' is not a joint of the target skeleton"):
        retarget(walk, sk, joint_map={"Hips": "nope"})
    with pytest.raises(RetargetError, match="LeftFoot are mapped from more than one"):
        retarget(walk, sk, joint_map={"Foot_L": "LeftFoot", "Toes_L": "LeftFoot"})


# -- the Bandai walk onto other rigs and back -------------------------------------------------


@pytest.mark.parametrize("rig_name", ["cmu", "iclone", "mixamo", "mixamo_renamed"])
def test_walk_onto_a_rig_keeps_hands_feet_and_head_within_two_percent(
    walk: Motion, rigs: dict[str, Rig], walks_on: dict[str, Motion], rig_name: str
) -> None:
    rig, out = rigs[rig_name], walks_on[rig_name]
    assert out.skeleton is rig.skeleton and out.n_frames == walk.n_frames and out.fps == walk.fps
    errors = effector_errors(walk, out, correspond(walk.skeleton, rig.skeleton), rig)
    worst = {name: float(e.max()) / target_leg(walk, rig) for name, e in errors.items()}
    assert max(worst.values()) < TOLERANCE, worst


@pytest.mark.parametrize("rig_name", ["cmu", "iclone", "mixamo", "mixamo_renamed"])
def test_walk_onto_a_rig_and_back_lands_on_the_source(
    walk: Motion, walks_on: dict[str, Motion], rig_name: str
) -> None:
    back = retarget(walks_on[rig_name], walk.skeleton)
    leg = target_leg(walk, Rig.of(walk.skeleton))
    ends = [walk.skeleton.index(n) for n in ("Hand_L", "Hand_R", "Foot_L", "Foot_R", "Head")]
    error = np.linalg.norm(forward_kinematics(back)[:, ends] - forward_kinematics(walk)[:, ends], axis=-1)
    assert error.max() < TOLERANCE * leg
    assert skating_ratio(back) <= allowed_skating(walk)


@pytest.mark.parametrize("rig_name", ["cmu", "iclone", "mixamo", "mixamo_renamed"])
def test_walk_onto_a_rig_adds_no_foot_sliding(
    walk: Motion, walks_on: dict[str, Motion], rig_name: str
) -> None:
    assert skating_ratio(walks_on[rig_name]) <= allowed_skating(walk)


def test_heading_is_kept_and_travel_scales_with_the_legs(
    walk: Motion, rigs: dict[str, Rig], walks_on: dict[str, Motion]
) -> None:
    for name in ("cmu", "iclone"):
        out = walks_on[name]
        turn = np.angle(np.exp(1j * (headings(out) - headings(walk))))
        assert np.degrees(np.abs(turn)).max() < 3.0
        scale = target_leg(walk, rigs[name]) / target_leg(walk, Rig.of(walk.skeleton))
        travel = np.linalg.norm(mm.planar_root_path(out)[-1] - mm.planar_root_path(out)[0])
        source_travel = np.linalg.norm(mm.planar_root_path(walk)[-1] - mm.planar_root_path(walk)[0])
        assert travel == pytest.approx(scale * source_travel, rel=0.02)


def test_retargeted_glbs_pass_the_khronos_validator(walks_on: dict[str, Motion], tmp_path: Path) -> None:
    files = []
    for name, motion in walks_on.items():
        write_glb(motion, tmp_path / f"walk_on_{name}.glb")
        files.append(tmp_path / f"walk_on_{name}.glb")
    reports = validate(files)
    assert len(reports) == len(files)
    for file, report in reports.items():
        assert (report["numErrors"], report["numWarnings"]) == (0, 0), (file, report["messages"])


@pytest.mark.parametrize(
    "rig_path",
    [*RIGS.values(), "walk/cmu07_iclone/007_01.bvh", WALK],
    ids=[*RIGS, "iclone_boneroot", "bandai"],
)
def test_a_retargeted_bvh_reads_back_as_written(
    walk: Motion, mocap_dir: Path, tmp_path: Path, rig_path: str
) -> None:
    # Where the translation goes matters: on Bandai's Hips below a still joint_Root, on the
    # root of the iClone files whose CC_Base_Hip has no position channels (RL_BoneRoot).
    out = retarget(mm.resample(walk, 10.0), read_rig(mocap_dir / rig_path))
    mm.write_bvh(out, tmp_path / "out.bvh")
    back = read_bvh(tmp_path / "out.bvh")
    assert np.abs(forward_kinematics(back) - forward_kinematics(out)).max() < 1e-4


def test_the_face_of_an_iclone_rig_looks_where_it_walks(walk: Motion, walks_on: dict[str, Motion]) -> None:
    # iClone's face turns through CC_Base_FacialBone, a joint no source drives: the rig file's
    # own pose holds it (a bare rest pose would turn the eyes 90 degrees, to the side).
    out = walks_on["iclone"]
    pos = forward_kinematics(out)
    across = pos[:, out.skeleton.index("CC_Base_L_Eye")] - pos[:, out.skeleton.index("CC_Base_R_Eye")]
    hips = pos[:, out.skeleton.index("CC_Base_L_Thigh")] - pos[:, out.skeleton.index("CC_Base_R_Thigh")]
    cos = np.sum(across[:, [0, 2]] * hips[:, [0, 2]], axis=1) / (
        np.linalg.norm(across[:, [0, 2]], axis=1) * np.linalg.norm(hips[:, [0, 2]], axis=1)
    )
    assert np.median(cos) > np.cos(np.radians(30.0))


def test_retargeting_onto_its_own_skeleton_gives_the_motion_back(walk: Motion) -> None:
    same = retarget(walk, walk.skeleton)
    leg = target_leg(walk, Rig.of(walk.skeleton))
    error = np.linalg.norm(forward_kinematics(same) - forward_kinematics(walk), axis=-1)
    legs = [
        walk.skeleton.index(n) for n in ("LowerLeg_L", "Foot_L", "Toes_L", "LowerLeg_R", "Foot_R", "Toes_R")
    ]
    body = np.setdiff1d(np.arange(walk.n_joints), legs)
    # The arm IK keeps an elbow a hair short of straight (footplant's 0.9999 of the reach):
    # 1 mm at the right elbow of this walk's straightest arm swing.
    assert error[:, body].max() < 2e-3
    # Only the legs move: the feet held still where the source's drifted while planted.
    feet = [walk.skeleton.index(n) for n in ("Foot_L", "Foot_R")]
    assert error[:, feet].max() < TOLERANCE * leg


# -- rigs -------------------------------------------------------------------------------------


def test_a_glb_rig_is_the_skeleton_it_was_written_from(walk: Motion, mocap_dir: Path, tmp_path: Path) -> None:
    cmu = read_bvh(mocap_dir / RIGS["cmu"])
    write_glb(cmu, tmp_path / "cmu.glb")
    rig = rig_from_glb(tmp_path / "cmu.glb")
    assert rig.skeleton.names == cmu.skeleton.names
    # The nodes hold the clip's first frame; the bind pose (its rest) is what counts.
    np.testing.assert_allclose(
        rig.rest_rotations, np.tile([0.0, 0.0, 0.0, 1.0], (cmu.n_joints, 1)), atol=1e-6
    )
    from_glb, from_bvh = retarget(walk, rig), retarget(walk, cmu.skeleton)
    assert np.abs(forward_kinematics(from_glb) - forward_kinematics(from_bvh)).max() < 1e-3


def test_a_rest_pose_with_rotations_retargets_like_the_same_pose_in_offsets(
    walk: Motion, rigs: dict[str, Rig]
) -> None:
    # The CMU rest pose rebuilt with a random rotation on every joint and the offsets turned
    # to match: the same pose, so the same retargeted joint positions.
    sk = rigs["cmu"].skeleton
    rng = np.random.default_rng(3)
    rest_local = quat_normalize(rng.normal(size=(sk.n_joints, 4)))
    world = np.empty_like(rest_local)
    offsets = sk.offsets.copy()
    for j in range(sk.n_joints):
        p = sk.parents[j]
        world[j] = rest_local[j] if p < 0 else quat_multiply(world[p], rest_local[j])
        if p >= 0:
            offsets[j] = quat_rotate(quat_conjugate(world[p]), sk.offsets[j])
    turned = Rig(sk.with_changes(offsets=offsets), rest_local, name="turned CMU")
    a, b = retarget(walk, turned), retarget(walk, sk)
    assert np.abs(forward_kinematics(a) - forward_kinematics(b)).max() < 1e-6


def test_rig_files_that_cannot_be_rigs_are_refused(tmp_path: Path, walk: Motion) -> None:
    (tmp_path / "rig.txt").write_text("hello")
    with pytest.raises(mm.MotionParseError, match=r"rig must be one of \.bvh, \.glb"):
        read_rig(tmp_path / "rig.txt")
    (tmp_path / "broken.glb").write_bytes(b"glTF-not-really")
    with pytest.raises(mm.GLTFParseError):
        read_rig(tmp_path / "broken.glb")
    with pytest.raises(RetargetError, match="rest_rotations must be"):
        Rig(walk.skeleton, np.zeros((3, 4)))


# -- the iClone pick-up on Bandai ----------------------------------------------------------------


def test_the_iclone_pickup_onto_bandai(pickup: Motion, walk: Motion) -> None:
    out = retarget(pickup, walk.skeleton)
    leg = target_leg(pickup, Rig.of(walk.skeleton))
    errors = effector_errors(pickup, out, correspond(pickup.skeleton, walk.skeleton))
    for name in ("left_hand", "right_hand", "head"):
        assert errors[name].max() < TOLERANCE * leg, name
    # The feet are held still through the pick-up's 18 s of stance, where the iClone heels
    # drift (SOURCES.md): 4.2% of a leg at worst, measured, so bounded at 5%.
    assert max(errors["left_foot"].max(), errors["right_foot"].max()) < 0.05 * leg
    assert skating_ratio(out) <= skating_ratio(pickup)
    # It bends down to pick up: the head drops below 70% of its standing height.
    head = forward_kinematics(out)[:, walk.skeleton.index("Head")]
    assert head[:, 1].min() < 0.7 * np.median(head[:, 1])


def test_the_pickup_chains_after_a_bandai_walk(pickup: Motion, walk: Motion) -> None:
    chained = chain_after(walk, pickup)
    moved = mm.resample(retarget(pickup, walk.skeleton), walk.fps)
    blend = round(0.5 * walk.fps)
    assert chained.skeleton is walk.skeleton and chained.fps == walk.fps
    assert chained.n_frames == walk.n_frames + moved.n_frames - blend
    positions = forward_kinematics(chained)
    # The walk is kept as it was up to the blend (dead-straight knees bent a milliradian so the
    # foot hold has a bend plane: a fraction of a millimetre at the ankle).
    start = walk.n_frames - blend
    np.testing.assert_allclose(positions[:start], forward_kinematics(walk)[:start], atol=1e-3)

    # No jump at the join: no joint moves further in a frame across it than the joints of
    # the two clips do anywhere in them (the walk's swinging feet, the pick-up's lifted arm).
    def fastest(p: np.ndarray) -> float:
        return float(np.linalg.norm(np.diff(p, axis=0), axis=-1).max())

    join = slice(walk.n_frames - blend - 2, walk.n_frames + 2)
    assert fastest(positions[join]) <= max(
        fastest(forward_kinematics(walk)), fastest(forward_kinematics(moved))
    )
    # The pick-up starts where the walk's pelvis stands.
    path = mm.planar_root_path(chained)
    assert (
        np.linalg.norm(path[walk.n_frames - blend] - mm.planar_root_path(walk)[walk.n_frames - blend]) < 0.05
    )

    # No more sliding frame steps than the two clips hold (the blend's were held still).
    def sliding_steps(m: Motion) -> float:
        return skating_ratio(m) * (m.n_frames - 1)

    assert sliding_steps(chained) <= sliding_steps(walk) + sliding_steps(moved) + 1e-9

    # After the hold is let go (1 s), the pick-up stands as it does on its own: the feet as
    # far apart as there (held for good, the walk's stride stayed as a 40 cm wide stance).
    def feet_apart(p: np.ndarray) -> np.ndarray:
        return np.linalg.norm(
            p[:, walk.skeleton.index("Foot_L")] - p[:, walk.skeleton.index("Foot_R")], axis=-1
        )

    after = start + blend + round(1.0 * walk.fps)
    own = forward_kinematics(moved)[after - start :]
    assert np.abs(feet_apart(positions[after:]) - feet_apart(own)).max() < 0.03
    assert glb_bytes(chained)[:4] == b"glTF"


# -- the command line ---------------------------------------------------------------------------


def test_cli_retargets_onto_a_bvh_and_a_glb_rig(mocap_dir: Path, tmp_path: Path, walk: Motion) -> None:
    assert (
        main(
            [
                "retarget",
                str(mocap_dir / WALK),
                str(tmp_path / "on_cmu.bvh"),
                "--rig",
                str(mocap_dir / RIGS["cmu"]),
            ]
        )
        == 0
    )
    on_cmu = read_bvh(tmp_path / "on_cmu.bvh")
    expected = retarget(walk, read_rig(mocap_dir / RIGS["cmu"]))
    assert on_cmu.skeleton.names == expected.skeleton.names
    assert np.abs(forward_kinematics(on_cmu) - forward_kinematics(expected)).max() < 1e-3
    write_glb(read_bvh(mocap_dir / RIGS["mixamo"]), tmp_path / "mixamo.glb")
    assert (
        main(
            [
                "retarget",
                str(mocap_dir / WALK),
                str(tmp_path / "on_mixamo.glb"),
                "--rig",
                str(tmp_path / "mixamo.glb"),
            ]
        )
        == 0
    )
    assert mm.read_glb_motion(tmp_path / "on_mixamo.glb").n_frames == walk.n_frames


def test_cli_takes_a_joint_map_and_reports_bad_ones(
    mocap_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    args = [
        "retarget",
        str(mocap_dir / WALK),
        str(tmp_path / "out.bvh"),
        "--rig",
        str(mocap_dir / RIGS["cmu"]),
    ]
    (tmp_path / "map.json").write_text(json.dumps({"Foot_L": "LeftFoot"}))
    assert main([*args, "--map", str(tmp_path / "map.json")]) == 0
    (tmp_path / "bad.json").write_text('{"Foot_L": ')
    assert main([*args, "--map", str(tmp_path / "bad.json")]) == 2
    assert "bad.json: line 1, column 12: not valid JSON" in capsys.readouterr().err
    (tmp_path / "list.json").write_text('["Foot_L"]')
    assert main([*args, "--map", str(tmp_path / "list.json")]) == 2
    assert "expected a JSON object" in capsys.readouterr().err
    (tmp_path / "unknown.json").write_text('{"Foot_L": "Paw"}')
    assert main([*args, "--map", str(tmp_path / "unknown.json")]) == 2
    assert "'Paw' is not a joint of the target skeleton" in capsys.readouterr().err


# -- rigs from a hierarchy alone, names to roles ------------------------------------------------


def test_a_bvh_rig_needs_only_its_hierarchy(mocap_dir: Path, walk: Motion) -> None:
    text = (mocap_dir / RIGS["cmu"]).read_bytes()
    hierarchy = text[: text.index(b"MOTION")]
    for data in (hierarchy, hierarchy + b"MOTION\nFrames: 0\nFrame Time: 0.033333\n"):
        rig = rig_from_bvh(data, name="cmu.bvh")
        assert rig.skeleton.names == read_rig(mocap_dir / RIGS["cmu"]).skeleton.names
        assert rig.hold_rotations is None
        out = retarget(walk, rig)
        errors = effector_errors(walk, out, correspond(walk.skeleton, rig.skeleton), rig)
        assert max(float(e.max()) for e in errors.values()) < TOLERANCE * target_leg(walk, rig)
    with pytest.raises(mm.BVHParseError, match=r"hierarchy\.bvh, line 4, column 3: expected 'OFFSET'"):
        rig_from_bvh(b"HIERARCHY\nROOT Hips\n{\n  OFSET 0 0 0\n", name="hierarchy.bvh")


def test_joint_names_play_their_family_roles() -> None:
    assert roles_named("mixamorig:LeftUpLeg") == {"motionbuilder": "left_thigh"}
    assert roles_named("UpperLeg_L") == {"bandai": "left_thigh"}
    assert roles_named("LeftShoulder") == {"motionbuilder": "left_shoulder", "3dsmax": "left_upper_arm"}
    assert set(roles_named("right_foot").values()) == {"right_foot"}
    assert roles_named("Spine1") == {}  # the torso is found by structure, not by name


def test_a_role_map_overrides_what_the_names_found(rigs: dict[str, Rig]) -> None:
    sk = rigs["cmu"].skeleton
    renamed = sk.with_changes(names=tuple("thigh.L.001" if n == "LeftUpLeg" else n for n in sk.names))
    family, roles = roles_with_map(renamed, {"thigh.L.001": "left_thigh"})
    assert family == "motionbuilder" and roles["left_thigh"] == renamed.index("thigh.L.001")
    assert not [r for r in REQUIRED if r not in roles]
    # A joint given a new role gives up the one its name had.
    _, moved = roles_with_map(sk, {"LeftLeg": "left_foot"})
    assert moved["left_foot"] == sk.index("LeftLeg") and "left_shin" not in moved
    with pytest.raises(RetargetError, match=r"'nope' is not a joint.*'elbow' is not a role"):
        roles_with_map(sk, {"nope": "left_thigh", "Hips": "elbow"})
