"""Keyframes at contact changes, jump apexes, and step counts pinned against hand counts."""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np
import pytest

from motionmodel.analysis.contacts import contact_intervals, detect_contacts
from motionmodel.analysis.keyframes import (
    Keyframe,
    contact_keyframes,
    detect_keyframes,
    foot_plants,
    jump_apexes,
    squat_bottoms,
    step_count,
)
from tests.motionmodel.analysis.clips import FAMILY_CLIPS, clip

LABELS = {
    f"{side}_{point}_{event}"
    for side in ("left", "right")
    for point in ("heel", "toe")
    for event in ("strike", "off")
} | {"jump_apex", "squat_bottom"}


def test_step_count_of_a_bandai_walk_matches_a_hand_count() -> None:
    """walk/bandai2/dataset-2_walk_normal_001.bvh: 15 steps, counted by hand.

    How: printed the heights of Foot_L / Foot_R (and Toes_L / Toes_R) every second frame
    (30 fps) and counted the landings: places where a heel that had been up (swing, 13-27 cm)
    comes back to its standing height (11.7-12.2 cm), the toe follows to about 4.3 cm, and
    both stay there for several frames. Both feet stand at frame 0 (not a step). Left lands
    at frames ~50, 84, 116, 150, 182, 216, 248 (7); right at ~32, 66, 100, 132, 166, 198, 232,
    264 (8).
    """
    assert step_count(clip("walk/bandai2/dataset-2_walk_normal_001.bvh")) == 15


def test_step_count_of_a_cmu_walk_matches_a_hand_count() -> None:
    """walk/cmu_cgspeed/16_11.bvh (120 fps): 7 steps, counted by hand.

    How: printed LeftFoot / RightFoot heights every 4th frame (30 samples a second), plus the
    toes, and counted landings as above (heel back at its ~10 cm standing height, toe back at
    ~4 cm, both staying). Left stands at frame 0, lands at ~104, ~244, ~380; right starts in
    the air and lands at ~36, ~172, ~308, ~448. At the very end (frames 520-533) the left heel
    comes down but is still moving at 0.6 m/s and the toe is 8 cm up: not a plant yet.
    """
    assert step_count(clip("walk/cmu_cgspeed/16_11.bvh")) == 7


def test_step_count_of_a_run_matches_a_hand_count() -> None:
    """run/bandai2/dataset-2_run_normal_001.bvh: 6 steps, counted by hand.

    How: printed Foot_L / Toes_L / Foot_R / Toes_R heights at every frame (30 fps). The run
    starts with the left toe pushing off (not a landing). Landings (heel down to ~12 cm and
    toe to ~4.5 cm for at least two frames): right at frames ~9, ~31, ~53; left at ~20, ~43,
    ~64. Between them both feet are in the air (flight phases of 6-7 frames).
    """
    assert step_count(clip("run/bandai2/dataset-2_run_normal_001.bvh")) == 6


@pytest.mark.parametrize(
    "relative",
    [
        "walk/bandai2/dataset-2_walk_normal_001.bvh",
        "walk/bandai1/dataset-1_walk_sad_001.bvh",
        "walk/cmu_cgspeed/16_11.bvh",
        "walk/xia/neutral_01_000.bvh",
        "walk/cmu35/35_01.amc",
        "walk/cmu07_iclone/007_02.bvh",
        "run/bandai2/dataset-2_run_normal_001.bvh",
    ],
)
def test_walks_and_runs_alternate_feet(relative: str) -> None:
    keys = detect_keyframes(clip(relative))
    strikes = [k.label.split("_")[0] for k in keys if k.label.endswith("_heel_strike")]
    plants = [side for _, side in foot_plants(detect_contacts(clip(relative)))]
    assert len(plants) >= 3
    assert all(a != b for a, b in itertools.pairwise(plants)), plants
    assert all(a != b for a, b in itertools.pairwise(strikes)), strikes


@pytest.mark.parametrize("family", sorted(FAMILY_CLIPS))
def test_every_contact_change_is_a_keyframe(family: str) -> None:
    m = clip(FAMILY_CLIPS[family][0])
    contacts = detect_contacts(m)
    keys = detect_keyframes(m, contacts)
    assert keys == sorted(keys)
    assert {k.label for k in keys} <= LABELS
    for side in ("left", "right"):
        for point in ("heel", "toe"):
            intervals = contact_intervals(getattr(contacts[side], point))
            strikes = {k.frame for k in keys if k.label == f"{side}_{point}_strike"}
            offs = {k.frame for k in keys if k.label == f"{side}_{point}_off"}
            assert strikes == {a for a, _ in intervals if a > 0}
            assert offs == {b for _, b in intervals if b < m.n_frames}


def test_keyframes_without_toe_joints_are_heel_events() -> None:
    keys = detect_keyframes(clip(FAMILY_CLIPS["perception_neuron"][0]))
    assert keys and all("_toe_" not in k.label for k in keys)


def test_one_jump_apex_between_take_off_and_landing() -> None:
    """jump/xia/neutral_16_000.bvh is one standing jump: both feet leave around frame 60 and
    land around frame 115; the pelvis peaks in between."""
    m = clip("jump/xia/neutral_16_000.bvh")
    keys = detect_keyframes(m)
    apexes = [k.frame for k in keys if k.label == "jump_apex"]
    assert len(apexes) == 1
    last_off = max(k.frame for k in keys if k.label.endswith("_toe_off") and k.frame < apexes[0])
    first_strike = min(k.frame for k in keys if k.label.endswith("_strike") and k.frame > apexes[0])
    assert last_off < apexes[0] < first_strike
    assert (first_strike - last_off) / m.fps > 0.3


def test_jump_apexes_of_the_playground_jumps_match_a_hand_count() -> None:
    """jump/cmu/01_01_cgspeed.bvh: 10 forward jumps, counted by hand.

    How: printed the lower toe height and the pelvis height every 12th frame (0.1 s). Standing
    and crouching the toes stay at 4-9 cm; in each jump they rise to 20-32 cm and the pelvis
    from about 1.01 m to 1.20-1.29 m, around frames 250, 444, 612, 804, 1308, 1568, 1800,
    2232, 2448 and 2652. Each apex must fall within 0.1 s of those.
    """
    m = clip("jump/cmu/01_01_cgspeed.bvh")
    apexes = np.array([k.frame for k in detect_keyframes(m) if k.label == "jump_apex"])
    by_hand = np.array([250, 444, 612, 804, 1308, 1568, 1800, 2232, 2448, 2652])
    assert len(apexes) == len(by_hand)
    assert np.abs(apexes - by_hand).max() <= 0.1 * m.fps


@pytest.mark.parametrize(
    "relative",
    [
        "run/bandai2/dataset-2_run_normal_001.bvh",
        "run/bandai2/dataset-2_run_active_001.bvh",
        "run/bandai2/dataset-2_run_active_003.bvh",
        "run/bandai1/dataset-1_run_active_001.bvh",
        "run/bandai1/dataset-1_dash_happy_001.bvh",
        "run/xia/angry_13_000.bvh",
        "walk/bandai2/dataset-2_walk_normal_001.bvh",
    ],
)
def test_running_flights_are_not_jumps(relative: str) -> None:
    m = clip(relative)
    assert jump_apexes(m, detect_contacts(m)) == []


@pytest.mark.parametrize(
    ("relative", "by_hand"),
    [
        # Pelvis heights printed every 0.2 s: 79 cm falling to 46 at frame ~75, then from 95
        # to 47 at ~330 and to 50 at ~570 (125 fps); the clip starts mid-descent.
        ("misc/squat/down_1Char00_neuron.bvh", [75, 330, 570]),
        # Six times bend over and scoop up: the pelvis from 111 cm to 60-66 cm at frames ~72,
        # ~240, ~396, ~564, ~732, ~888 (60 fps).
        ("misc/pickup/002_06_iclone.bvh", [72, 240, 396, 564, 732, 888]),
    ],
)
def test_squat_bottoms_match_a_hand_count(relative: str, by_hand: list[int]) -> None:
    m = clip(relative)
    bottoms = [k.frame for k in detect_keyframes(m) if k.label == "squat_bottom"]
    assert len(bottoms) == len(by_hand)
    assert np.abs(np.array(bottoms) - by_hand).max() <= 0.2 * m.fps


@pytest.mark.parametrize(
    "relative",
    [
        "jump/cmu/01_01_cgspeed.bvh",
        "jump/xia/neutral_16_000.bvh",
        "walk/bandai2/dataset-2_walk_elderly_001.bvh",
        "run/bandai2/dataset-2_run_normal_001.bvh",
        "misc/bow/dataset-1_bow_normal_001.bvh",
    ],
)
def test_no_squats_in_jumps_walks_runs_and_bows(relative: str) -> None:
    m = clip(relative)
    assert squat_bottoms(m, detect_contacts(m)) == []


def test_keyframe_is_a_frozen_ordered_value() -> None:
    k = Keyframe(3, "left_heel_strike")
    with pytest.raises(dataclasses.FrozenInstanceError):
        k.frame = 4  # type: ignore[misc]
    assert sorted([Keyframe(5, "a"), k]) == [k, Keyframe(5, "a")]
    assert contact_keyframes(detect_contacts(clip(FAMILY_CLIPS["bandai"][0])))[0].frame > 0
