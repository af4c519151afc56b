"""Cutting real takes into gait cycles, grouping them, and playing a cycle as two steps."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from motionmodel.analysis.contacts import detect_contacts
from motionmodel.analysis.keyframes import Keyframe, foot_plants, step_count
from motionmodel.core.motion import Motion
from motionmodel.errors import ModelError
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.generate import generate, step_spans
from motionmodel.model.units import CYCLE_START, cut_units, gait_cycles, group_units, largest_group


def test_every_bandai_walk_take_splits_into_cycles_matching_its_step_count(walk_clips: list[Motion]) -> None:
    assert len(walk_clips) == 34
    for clip in walk_clips:
        cycles = gait_cycles(clip)
        steps = step_count(clip)
        # Landings alternate, so a take of s steps holds floor(s/2) or more left landings and
        # one cycle fewer than its left landings.
        assert abs(len(cycles) - steps // 2) <= 1, (clip.name, len(cycles), steps)
        for c in cycles:
            assert c.keyframes[0].label == CYCLE_START and c.keyframes[-1].label == CYCLE_START
            assert c.keyframes[-1].frame == c.n_frames - 1


def test_cycles_start_and_end_at_left_landings(walk_clips: list[Motion]) -> None:
    clip = walk_clips[22]
    left = [f for f, side in foot_plants(detect_contacts(clip)) if side == "left"]
    cycles = gait_cycles(clip)
    assert [c.start for c in cycles] == left[:-1]
    assert [c.start + c.n_frames - 1 for c in cycles] == left[1:]


def test_the_commonest_walk_sequence_is_double_support_walking(walk_clips: list[Motion]) -> None:
    units = [u for clip in walk_clips for u in gait_cycles(clip)]
    groups = group_units(units)
    best = next(iter(groups))
    assert best[1:] == (
        "left_foot_strike",
        "right_foot_off",
        "right_foot_strike",
        "left_foot_off",
        "left_foot_strike",
    )
    assert len(groups[best]) >= 150
    assert largest_group(units) == groups[best]


def test_cut_units_at_labelled_keyframes() -> None:
    from motionmodel.core.skeleton import skeleton_from_parents

    sk = skeleton_from_parents(["root", "a"], [-1, 0], np.array([[0, 0, 0], [0, 1, 0]]))
    n = 30
    m = Motion(sk, 30.0, np.zeros((n, 3)), np.tile([0.0, 0.0, 0.0, 1.0], (n, 2, 1)))
    keys = [
        Keyframe(2, "open"),
        Keyframe(5, "mid"),
        Keyframe(12, "open"),
        Keyframe(20, "mid"),
        Keyframe(25, "open"),
    ]
    units = cut_units(m, keys, boundary="open", action="wave")
    assert [(u.start, u.n_frames) for u in units] == [(2, 11), (12, 14)]
    assert units[0].labels == ("open", "mid", "open")
    assert [k.frame for k in units[1].keyframes] == [0, 8, 13]
    with pytest.raises(ModelError, match="no units"):
        largest_group([])


def test_step_spans_chain_whole_cycles_and_halves() -> None:
    assert step_spans(1) == ["first"]
    assert step_spans(2) == ["cycle"]
    assert step_spans(3) == ["cycle", "first"]
    assert step_spans(3, lead="left") == ["second", "cycle"]
    assert step_spans(4, lead="left") == ["second", "cycle", "first"]
    with pytest.raises(ModelError):
        step_spans(0)


@pytest.mark.parametrize(("steps", "lead"), [(1, "right"), (3, "right"), (2, "left"), (5, "left")])
def test_n_steps_land_n_feet_alternating_from_the_lead(
    walk_model: DeformableModel, steps: int, lead: str
) -> None:
    motion = generate(walk_model, steps=steps, lead=lead).motions[0]
    # Two still frames after the end let the last landing register as a contact.
    padded = motion.map_frames(lambda a: np.concatenate([a, a[-1:], a[-1:], a[-1:]]))
    plants = foot_plants(detect_contacts(padded))
    sides = [side for _, side in plants]
    assert len(sides) == steps, plants
    assert sides[0] == lead
    assert all(a != b for a, b in itertools.pairwise(sides))
    cycle = walk_model.warp()[-1]
    assert motion.n_frames - 1 == pytest.approx(steps * cycle / 2, abs=0.2 * cycle)
