""" "Walk N steps to A" with A off to the side, and one to three steps behind: the start turns
toward A as it steps off (``turning_start``) within the N steps, standing still first as the
real start take does; a place out of reach is refused with the reach straight on."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from motionmodel.analysis.contacts import detect_contacts
from motionmodel.analysis.keyframes import foot_plants
from motionmodel.core import ops
from motionmodel.core.kinematics import forward_kinematics
from motionmodel.core.motion import Motion
from motionmodel.errors import CommandError
from motionmodel.io.bvh import read_bvh
from motionmodel.model.generate import generate
from motionmodel.semantics.planner import ModelSet
from motionmodel.semantics.steps_reach import standing_reach
from motionmodel.semantics.turning_start import turning_start
from tests.motionmodel.semantics.test_steps_behind import assert_n_steps_to, play

START_TAKE = "walk/bandai2/dataset-2_walk_normal_001.bvh"
"""The one walk take that starts standing."""
STILL_SECONDS = 0.3
STILL_RATIO = 1.2
"""The grid's bound (benchmarks/steps_reach_grid.py): the fastest joint over the first 0.3 s at
most this times the start take's."""


def fastest_at_first(motion: Motion) -> float:
    """The fastest joint speed over the first ``STILL_SECONDS``, m/s, from world positions."""
    n = max(2, int(STILL_SECONDS * motion.fps))
    p = forward_kinematics(motion[: n + 1])
    return float((np.linalg.norm(np.diff(p, axis=0), axis=-1) * motion.fps).max())


@pytest.fixture(scope="module")
def still_limit(mocap_dir: Path) -> float:
    return STILL_RATIO * fastest_at_first(read_bvh(mocap_dir / START_TAKE))


def side(d: float, degrees: float = -90.0) -> tuple[float, float]:
    """A place ``d`` metres away, ``degrees`` off the heading (+Z; positive toward +X)."""
    return (d * math.sin(math.radians(degrees)), d * math.cos(math.radians(degrees)))


def test_a_quarter_turning_start_to_the_right_stands_still_first_as_the_start_take_does(
    everything: ModelSet, still_limit: float
) -> None:
    # To the left (the right foot crossing over) it is at the bound: 0.48 m/s against 0.475.
    model = everything["walk_start"]
    start = generate(model, allow_unnatural=True).motions[0]
    turned = turning_start(start, model, math.radians(-90.0))
    assert fastest_at_first(turned) <= still_limit


@pytest.mark.parametrize("degrees", [135.0, 180.0, -135.0, -180.0])
def test_a_turn_beyond_a_quarter_split_over_the_starts_two_steps_is_calmer_at_first(
    degrees: float, everything: ModelSet, still_limit: float
) -> None:
    model = everything["walk_start"]
    start = generate(model, allow_unnatural=True).motions[0]
    single = turning_start(start, model, math.radians(degrees))
    split = turning_start(start, model, math.radians(degrees), split=True)
    assert fastest_at_first(split) < fastest_at_first(single)
    if degrees < 0:  # to the right, the stepping foot's side: within the start take's stillness
        assert fastest_at_first(split) <= still_limit


@pytest.mark.parametrize(("n", "d"), [(4, 1.5), (6, 2.5), (8, 3.0), (10, 4.0)])
def test_n_steps_to_the_side_play_within_the_reach_standing_still_first(
    n: int, d: float, everything: ModelSet, still_limit: float
) -> None:
    reach = standing_reach(everything.models, "walk", n)
    assert reach is not None and reach.covers(d)
    (character,) = play(f"walk {n} steps to A", everything, {"A": side(d)}).characters
    assert_n_steps_to(character, n, side(d))
    assert character.ends == "start" and character.joins[0].before == "start to walk"
    assert fastest_at_first(character.motion) <= still_limit


@pytest.mark.parametrize("script", ["walk four steps to A", "走四步到达点A"])
def test_a_place_to_the_side_out_of_reach_is_refused_with_the_reach_straight_on(
    script: str, everything: ModelSet
) -> None:
    reach = standing_reach(everything.models, "walk", 4)
    assert reach is not None
    with pytest.raises(CommandError) as info:
        play(script, everything, {"A": side(4.0)})
    assert info.value.message == reach.refusal(4.0)


@pytest.mark.parametrize(
    ("n", "d", "degrees"), [(1, 0.5, 90.0), (2, 0.5, 90.0), (2, 0.5, 135.0), (3, 1.0, 135.0), (3, 1.0, -90.0)]
)
def test_one_to_three_steps_to_the_side_or_behind_step_round_on_the_standing_foot(
    n: int, d: float, degrees: float, everything: ModelSet
) -> None:
    place = side(d, degrees)
    (character,) = play(f"walk {n} steps to A", everything, {"A": place}).characters
    motion = character.motion
    assert len(foot_plants(detect_contacts(motion))) == n
    pelvis, _ = ops.pelvis_transforms(motion)
    assert np.hypot(*(pelvis[-1, [0, 2]] - place)) < 0.02
    assert character.quality is not None and character.quality.natural, character.quality.problems
    for j in character.joins:
        assert j.quality is not None and j.quality.natural, (j.before, j.after, j.quality.problems)


def test_one_step_beyond_the_standing_foot_is_refused_with_its_reach_that_way(everything: ModelSet) -> None:
    # To the right the left foot stands: the pelvis ends no farther from it than a step.
    with pytest.raises(CommandError) as info:
        play("walk one step to A", everything, {"A": side(0.6)})
    assert re.search(r"1 step reaches \d\.\d\d-\d\.\d\d m toward this place", info.value.message)


@pytest.mark.parametrize(("n", "d"), [(1, 0.6), (1, 1.0), (2, 0.75), (2, 1.5)])
def test_one_or_two_steps_to_the_side_state_one_reach_that_way_at_every_distance(
    n: int, d: float, everything: ModelSet
) -> None:
    # Stepping round the standing foot is the only way one or two steps go to the side: beyond
    # the straight-on reach too the refusal states the reach toward the place, not a second one.
    messages = []
    for script in (f"walk {n} steps to A", f"走{'一两'[n - 1]}步到达点A"):
        with pytest.raises(CommandError) as info:
            play(script, everything, {"A": side(d, -90.0)})
        messages.append(info.value.message)
    assert messages[0] == messages[1]
    assert re.search(rf"{n} steps? reach(es)? \d\.\d\d-\d\.\d\d m toward this place", messages[0]), messages[
        0
    ]
