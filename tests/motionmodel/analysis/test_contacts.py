"""Foot joints by name on every skeleton family, contact intervals, hysteresis, real contacts."""

from __future__ import annotations

import numpy as np
import pytest

from motionmodel.analysis import contacts as ct
from motionmodel.core.skeleton import skeleton_from_parents
from motionmodel.errors import ContactError
from tests.motionmodel.analysis.clips import FAMILY_CLIPS, clip


def _right(name: str | None) -> str | None:
    """The right-side twin of a left joint name, as each family spells it."""
    if name is None:
        return None
    for left, right in (("Left", "Right"), ("_L_", "_R_"), ("_L", "_R")):
        if left in name:
            return name.replace(left, right, 1)
    return "r" + name[1:]  # ASF: lfoot -> rfoot


@pytest.mark.parametrize("family", sorted(FAMILY_CLIPS))
def test_find_feet_on_every_family(family: str) -> None:
    relative, heel, toe = FAMILY_CLIPS[family]
    sk = clip(relative).skeleton
    feet = ct.find_feet(sk)
    assert set(feet) == {"left", "right"}
    for side, (h, t) in (("left", (heel, toe)), ("right", (_right(heel), _right(toe)))):
        found_toe = feet[side].toe
        assert sk.names[feet[side].heel] == h
        assert (None if found_toe is None else sk.names[found_toe]) == t


@pytest.mark.parametrize(
    ("left_leg", "right_leg"),
    [
        (("Bip01 L Thigh", "Bip01 L Calf", "Bip01 L Foot", "Bip01 L Toe0"), None),  # 3ds Max Biped
        (("thigh.L", "shin.L", "foot.L", "toe.L"), None),  # Blender Rigify
        (("L_Hip", "L_Knee", "L_Ankle", "L_Toe"), None),
        (
            ("LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToe_End"),
            ("RightUpLeg", "RightLeg", "RightFoot", "RightToe_End"),
        ),
    ],
)
def test_find_feet_on_other_rig_names(left_leg: tuple[str, ...], right_leg: tuple[str, ...] | None) -> None:
    def twin(name: str) -> str:
        return name.replace(" L ", " R ").replace(".L", ".R").replace("L_", "R_")

    right = right_leg or tuple(twin(n) for n in left_leg)
    names = ["pelvis", *left_leg, *right]
    sk = skeleton_from_parents(names, [-1, 0, 1, 2, 3, 0, 5, 6, 7], np.ones((9, 3)))
    feet = ct.find_feet(sk)
    assert sk.names[feet["left"].heel] == left_leg[2] and sk.names[feet["right"].heel] == right[2]
    expected_toe = None if left_leg[3].endswith("_End") else left_leg[3]
    found = feet["left"].toe
    assert (None if found is None else sk.names[found]) == expected_toe


def test_find_feet_overrides() -> None:
    sk = clip(FAMILY_CLIPS["bandai"][0]).skeleton
    feet = ct.find_feet(sk, {"left": ("LowerLeg_L", None), "right": ct.FootJoints(sk.index("Foot_R"))})
    assert feet["left"] == ct.FootJoints(sk.index("LowerLeg_L"), None)
    assert feet["right"] == ct.FootJoints(sk.index("Foot_R"), None)
    assert ct.find_feet(sk, {"left": "Foot_L"})["left"].toe is None
    with pytest.raises(ContactError, match="left foot override: no joint 'Nope'"):
        ct.find_feet(sk, {"left": ("Nope", None)})
    with pytest.raises(ContactError, match="keyed 'left'/'right'"):
        ct.find_feet(sk, {"front": "Foot_L"})


def test_find_feet_names_what_it_looked_for() -> None:
    sk = skeleton_from_parents(["root", "body", "tail"], [-1, 0, 1], np.eye(3))
    with pytest.raises(ContactError, match=r"no left foot joint found.*heel, foot, ankle.*root, body, tail"):
        ct.find_feet(sk)


def test_name_stem() -> None:
    assert ct.name_stem("CC_Base_L_ToeBase") == "toebase"
    assert ct.name_stem("mixamorig:LeftFoot") == "foot"
    assert ct.name_stem("Toes_L") == "toes"
    assert ct.name_stem("LeftToeBase") == "toebase"
    assert ct.name_stem("lfoot", ("foot",)) == "foot"
    assert ct.name_stem("lowerback", ("foot",)) == "lowerback"


def test_contact_intervals() -> None:
    mask = np.array([1, 1, 0, 0, 1, 0, 1, 1, 1], dtype=bool)
    assert ct.contact_intervals(mask) == [(0, 2), (4, 5), (6, 9)]
    assert ct.contact_intervals(np.zeros(4, bool)) == []
    assert ct.contact_intervals(np.ones(3, bool)) == [(0, 3)]
    assert ct.contact_intervals(np.zeros(0, bool)) == []


def test_hysteresis_enters_strictly_and_stays_loosely() -> None:
    # Height above the floor: lands, wobbles between the two thresholds, lifts off.
    height = np.array([0.10, 0.06, 0.03, 0.05, 0.06, 0.02, 0.05, 0.08, 0.03, 0.1])
    th = ct.ContactThresholds(height_on=0.04, height_off=0.07, min_duration=0.0, min_gap=0.0)
    mask = ct._point_contact(height, np.zeros_like(height), th, fps=30.0)
    # Enters at 0.03, stays through 0.05-0.06, leaves at 0.08, enters again at 0.03.
    np.testing.assert_array_equal(mask, [0, 0, 1, 1, 1, 1, 1, 0, 1, 0])
    # Without hysteresis (one threshold) the wobble would split the contact.
    strict = ct.ContactThresholds(height_on=0.04, height_off=0.04, min_duration=0.0, min_gap=0.0)
    assert len(ct.contact_intervals(mask)) == 2
    assert len(ct.contact_intervals(ct._point_contact(height, np.zeros_like(height), strict, 30.0))) == 3


def test_speed_ends_a_contact_and_minimum_duration_drops_blips() -> None:
    height = np.zeros(20)
    speed = np.zeros(20)
    speed[10:] = 2.0  # the foot slides away fast while still low
    th = ct.ContactThresholds()
    mask = ct._point_contact(height, speed, th, fps=30.0)
    np.testing.assert_array_equal(np.flatnonzero(mask), np.arange(10))
    blip = np.ones(20)
    blip[5] = 0.0  # one low, still frame in a swing: shorter than min_duration (2 frames at 30 fps)
    assert not ct._point_contact(blip, np.zeros(20), th, fps=30.0).any()


def test_clean_mask_closes_short_gaps_inside_only() -> None:
    mask = np.array([0, 1, 1, 0, 1, 1, 0, 0, 0, 1], dtype=bool)
    cleaned = ct.clean_mask(mask, min_on=2, min_off=2)
    np.testing.assert_array_equal(cleaned, [0, 1, 1, 1, 1, 1, 0, 0, 0, 0])


def test_floor_envelope_follows_a_slow_slope_and_ignores_swings() -> None:
    fps = 60.0
    t = np.arange(600) / fps
    floor = 0.02 * t  # the plants climb 2 cm per second, as in the iClone walks
    swing = np.clip(np.sin(2 * np.pi * t), 0.0, None) * 0.2  # off the floor half of each second
    env = ct.floor_envelope(floor + swing, fps)
    inner = slice(60, -60)
    np.testing.assert_allclose(env[inner], floor[inner], atol=0.011)


def test_ground_height_per_clip() -> None:
    """The floor under the lowest foot joint: Bandai's toe joints stand 4.2 cm above y = 0,
    the Xia retargets put the feet about a centimetre below it."""
    assert ct.ground_height(clip(FAMILY_CLIPS["bandai"][0])) == pytest.approx(0.042, abs=0.003)
    assert ct.ground_height(clip(FAMILY_CLIPS["xia"][0])) == pytest.approx(-0.005, abs=0.01)


@pytest.mark.parametrize("family", sorted(FAMILY_CLIPS))
def test_detect_contacts_on_one_clip_per_family(family: str) -> None:
    m = clip(FAMILY_CLIPS[family][0])
    c = ct.detect_contacts(m)
    either = c["left"].planted | c["right"].planted
    for side in ("left", "right"):
        fc = c[side]
        assert fc.heel.shape == fc.toe.shape == fc.planted.shape == (m.n_frames,)
        np.testing.assert_array_equal(fc.planted, fc.heel | fc.toe)
        assert ct.contact_intervals(fc.planted), f"{family}: the {side} foot never touches the floor"
    # Every clip here is on the ground most of the time (no clip is mostly flight).
    assert either.mean() > 0.6, f"{family}: only {either.mean():.2f} of frames have a foot down"


@pytest.mark.parametrize("family", ["bandai", "cmu_cgspeed", "xia", "cmu_asf_amc", "iclone", "accad", "pymo"])
def test_walkers_alternate_stance_and_swing(family: str) -> None:
    """Plain walks (the 3dsMax clip 131_01 is a stylised walk with long double stances)."""
    m = clip(FAMILY_CLIPS[family][0])
    c = ct.detect_contacts(m)
    for side in ("left", "right"):
        share = c[side].planted.mean()
        assert 0.3 < share < 0.85, f"{family} {side}: planted {share:.2f} of the time"
    # A walk is never airborne for more than a couple of frames.
    airborne = ~(c["left"].planted | c["right"].planted)
    assert max((b - a for a, b in ct.contact_intervals(airborne)), default=0) <= max(2, round(m.fps / 15))


def test_feet_without_toe_joints_give_heel_contacts_only() -> None:
    c = ct.detect_contacts(clip(FAMILY_CLIPS["perception_neuron"][0]))
    assert not c["left"].toe.any() and not c["right"].toe.any()
    np.testing.assert_array_equal(c["left"].planted, c["left"].heel)


def test_raised_foot_is_not_planted() -> None:
    """The mocapbank clip stands on the left foot and holds the right one up, its ankle 10 cm
    higher than when standing and nearly still, from about frame 115 to 360 (read off the
    ankle heights), then puts it down again."""
    m = clip(FAMILY_CLIPS["mocapbank"][0])
    c = ct.detect_contacts(m)
    assert c["left"].planted.mean() > 0.95
    assert not c["right"].planted[130:340].any()
    assert c["right"].planted[:100].all()
    assert c["right"].planted[380:].all()
