"""Semantic keyframes on the real Bandai Namco takes, against checks made independently.

The raised hand's highest frame is checked against forward kinematics by another library
(bvhio); the counts of wave strokes, punches and kicks were made by looking at plots of the
fingertip's sideways position and of each hand's and foot's distance from the pelvis.
"""

from __future__ import annotations

from pathlib import Path

import bvhio
import numpy as np
import pytest

import motionmodel as mm
from motionmodel.analysis.semantic_keyframes import (
    SIDES,
    action_span,
    as_keyframes,
    body_tracks,
    bows,
    find_body,
    hand_raises,
    semantic_keyframes,
    standing_pose,
    standing_spans,
    strikes,
    wave_strokes,
)
from motionmodel.errors import ContactError

BANDAI_HEIGHT_UNIT = 0.01  # Bandai files are in centimetres


@pytest.fixture(scope="module")
def misc(mocap_dir: Path) -> Path:
    return mocap_dir / "misc"


def tracks_of(path: Path):
    return body_tracks(mm.read_bvh(path))


def bvhio_heights(path: Path, joints: tuple[str, ...]) -> dict[str, np.ndarray]:
    """Joint heights per frame (m) by bvhio's own forward kinematics."""
    root = bvhio.readAsHierarchy(str(path))
    nodes = {name: root.filter(name)[0] for name in joints}
    n = len(root.Keyframes)
    out = {name: np.empty(n) for name in joints}
    for f in range(n):
        root.loadPose(f)
        for name, node in nodes.items():
            out[name][f] = node.PositionWorld.y * BANDAI_HEIGHT_UNIT
    return out


def side_of(name: str) -> str:
    return next(s for s in ("both", "left", "right") if f"-{s}-hand" in name or f"-{s}-hands" in name)


RAISES = sorted(
    f"raise-hand/dataset-2_raise-up-{s}_normal_00{i}"
    for s in ("right-hand", "left-hand", "both-hands")
    for i in (1, 3, 4)
)


@pytest.mark.parametrize("name", RAISES)
def test_a_raise_is_one_raise_of_the_right_hand_at_its_highest(misc, name):
    path = misc / f"{name}.bvh"
    tracks = tracks_of(path)
    (raised,) = hand_raises(tracks)
    assert raised.side == side_of(name)
    heights = bvhio_heights(path, ("Hand_L", "Hand_R"))
    hands = ["left", "right"] if raised.side == "both" else [raised.side]
    for side in hands:
        h = heights[f"Hand_{side[0].upper()}"]
        # within a few frames of the maximum bvhio finds, and as high to the centimetre
        assert abs(raised.frame - int(np.argmax(h))) <= 3
        assert h[raised.frame] == pytest.approx(h.max(), abs=0.01)
    # the other hand stays down
    for side in set(SIDES) - set(hands):
        assert heights[f"Hand_{side[0].upper()}"].max() < tracks.pelvis[:, 1].min() + 0.05
    # a raise takes about a second: up, hold, down
    assert 0.6 < (raised.end - raised.start) / 30.0 < 1.5


# Strokes counted on plots of the fingertip's sideways position while the hand is up
# (for both hands, the right hand's).
STROKES = {
    "wave/dataset-1_bye_normal_001": [("right", 9)],
    "wave/dataset-1_byebye_normal_001": [("both", 5), ("right", 5)],  # both hands, then the right alone
    "wave/dataset-2_wave-both-hands_normal_002": [("both", 10)],
    "wave/dataset-2_wave-left-hand_normal_001": [("left", 8)],
    "wave/dataset-2_wave-left-hand_normal_002": [("left", 8)],
    "wave/dataset-2_wave-right-hand_active_001": [("right", 11)],
    "wave/dataset-2_wave-right-hand_elderly_001": [("right", 4)],
    "wave/dataset-2_wave-right-hand_exhausted_001": [("right", 4)],
    "wave/dataset-2_wave-right-hand_feminine_001": [("right", 14)],
    "wave/dataset-2_wave-right-hand_masculine_001": [("right", 8)],
    "wave/dataset-2_wave-right-hand_normal_001": [("right", 7)],
    "wave/dataset-2_wave-right-hand_normal_002": [("right", 8)],
    "wave/dataset-2_wave-right-hand_youthful_001": [("right", 9)],
}


@pytest.mark.parametrize("name", sorted(STROKES))
def test_wave_strokes_match_the_counts_made_by_eye(misc, name):
    tracks = tracks_of(misc / f"{name}.bvh")
    raises = hand_raises(tracks)
    assert [(r.side, len(wave_strokes(tracks, r))) for r in raises] == STROKES[name]


def test_a_last_half_swing_is_the_only_doubt(misc):
    # wave-both-hands 001: 11 full swings of the right hand by eye. Read at the swing's inner
    # end the detector finds those 11; read at the outer end it also counts the sweep at frame
    # 12 as the hands arrive at the top (0.17 m against 0.25-0.30 m for the swings) and keeps
    # that end for having more.
    tracks = tracks_of(misc / "wave/dataset-2_wave-both-hands_normal_001.bvh")
    (raised,) = hand_raises(tracks)
    assert raised.side == "both"
    assert len(wave_strokes(tracks, raised)) in (11, 12)


def test_every_bow_take_has_one_bow_at_its_deepest(misc):
    for file in sorted((misc / "bow").glob("*.bvh")):
        tracks = tracks_of(file)
        (bow,) = bows(tracks)
        lean = tracks.trunk_degrees
        assert bow.value == pytest.approx(lean.max(), abs=0.5)
        # the head is lowest (by bvhio) inside the bow, and the bow leans 20 degrees or more
        head = bvhio_heights(file, ("Head",))["Head"]
        assert bow.start <= int(np.argmin(head)) < bow.end
        assert bow.value - np.percentile(lean, 10) > 20.0
        assert not hand_raises(tracks)  # hands clasped before a bow are not raised


# Strike frames read off plots of each hand's and foot's horizontal distance from the pelvis.
STRIKES = {
    "punch/dataset-1_punch_normal_001": ("hand", "left", [28, 70, 110, 155, 200]),
    "punch/dataset-1_punch_normal_002": ("hand", "right", [55, 108, 158, 205, 253]),
    "kick/dataset-1_kick_normal_001": ("foot", "right", [60, 193, 327]),
}


@pytest.mark.parametrize("name", sorted(STRIKES))
def test_strikes_match_the_frames_read_by_eye(misc, name):
    limb, side, frames = STRIKES[name]
    found = strikes(tracks_of(misc / f"{name}.bvh"), limb)
    assert [k.side for k in found] == [side] * len(frames)
    assert np.abs(np.array([k.frame for k in found]) - frames).max() <= 4


def test_no_kicks_in_walks_and_runs(mocap_dir):
    for path in [
        mocap_dir / "walk/bandai2/dataset-2_walk_normal_001.bvh",
        mocap_dir / "run/bandai2/dataset-2_run_active_001.bvh",
        mocap_dir / "walk/bandai2_turns/dataset-2_walk-turn-left_normal_003.bvh",
    ]:
        assert strikes(tracks_of(path), "foot") == []


def test_raise_and_wave_takes_start_and_end_in_the_standing_pose_but_not_still(misc):
    # They are cut where the motion starts and stops: the first and last frames are the
    # standing pose (hands down, feet planted, upright), but already moving.
    for path in sorted((misc / "raise-hand").glob("*.bvh")) + sorted((misc / "wave").glob("dataset-2_*.bvh")):
        tracks = tracks_of(path)
        pose = standing_pose(tracks)
        assert pose[0] and pose[-1], path.name
        spans = standing_spans(tracks)
        start, end = action_span(tracks)
        if "elderly" not in path.name:  # the elderly wave waits 0.27 s before and 0.53 s after
            assert not spans or (spans[0][0] > 0 and spans[-1][1] < tracks.max_speed.size), path.name
            assert (start, end) == (0, tracks.max_speed.size)


def test_standing_still_before_and_after_a_slow_bow(misc):
    # bow_old and bow_proud stand still for 0.7-2 s at each end (every joint under 0.25 m/s)
    for name in ("dataset-1_bow_old_001", "dataset-1_bow_proud_001"):
        tracks = tracks_of(misc / f"bow/{name}.bvh")
        spans = standing_spans(tracks)
        n = tracks.max_speed.size
        assert spans[0][0] == 0 and spans[-1][1] == n
        assert spans[0][1] >= 20 and n - spans[-1][0] >= 40
        start, end = action_span(tracks)
        (bow,) = bows(tracks)
        # the bow is the action; the lean starts counting a few frames before standing ends
        assert start <= bow.frame < end
        assert start - 5 <= bow.start and bow.end <= end + 5
        assert start == spans[0][1] and end == spans[-1][0]


def test_semantic_keyframes_by_action(misc):
    motion = mm.read_bvh(misc / "raise-hand/dataset-2_raise-up-left-hand_normal_001.bvh")
    events = semantic_keyframes(motion, "raise_hand")
    assert [e.label for e in events] == ["action_start", "hand_highest", "action_end"]
    assert [k.label for k in as_keyframes(events)] == ["action_start", "left_hand_highest", "action_end"]
    motion = mm.read_bvh(misc / "kick/dataset-1_kick_normal_001.bvh")
    labels = [k.label for k in as_keyframes(semantic_keyframes(motion, "kick"))]
    assert labels.count("right_kick_strike") == 3
    assert [e.label for e in semantic_keyframes(motion, "guide")] == ["action_start", "action_end"]


def test_a_cmu_wave_reads_the_same_way(mocap_dir):
    # another skeleton family (CMU, 31 joints, 120 fps): the right hand, raised once
    tracks = tracks_of(mocap_dir / "misc/wave/141_16_cgspeed.bvh")
    (raised,) = hand_raises(tracks)
    assert raised.side == "right"
    assert wave_strokes(tracks, raised)


def test_a_skeleton_without_hands_is_refused(misc):
    motion = mm.read_bvh(misc / "bow/dataset-1_bow_old_001.bvh")
    names = tuple(n.replace("Hand", "Paw") for n in motion.skeleton.names)
    with pytest.raises(ContactError, match="left hand"):
        find_body(motion.skeleton.with_changes(names=names))
