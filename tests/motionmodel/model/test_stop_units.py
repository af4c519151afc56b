"""Stops from walking takes: the one walk-to-stand in the data (CMU 131_01, retargeted onto the
Bandai skeleton) is found, cut at its contact keyframes, and refused as no stop a person makes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from motionmodel.core.motion import Motion
from motionmodel.core.ops import resample
from motionmodel.errors import ModelError
from motionmodel.io.bvh import read_bvh
from motionmodel.model.action_units import UNIT_END
from motionmodel.model.actions import train_action
from motionmodel.model.stop_units import MAX_CLOSING_LIFT_M, stop_problem, stop_unit, stop_units, upper_body
from motionmodel.model.units import CYCLE_START
from motionmodel.retarget import retarget
from motionmodel.retarget.twists import twists_like

WALK = "walk/bandai2/dataset-2_walk_normal_001.bvh"
STOPS = "walk/cmu_3dsmax/131_01.bvh"


@pytest.fixture(scope="module")
def bandai_walk(mocap_dir: Path) -> Motion:
    return read_bvh(mocap_dir / WALK)


@pytest.fixture(scope="module")
def stopping_take(mocap_dir: Path, bandai_walk: Motion) -> Motion:
    """CMU 131_01 ("start, walk, stop") on the Bandai skeleton at its rate, as the CLI retargets it."""
    moved = resample(retarget(read_bvh(mocap_dir / STOPS), bandai_walk.skeleton), bandai_walk.fps)
    return twists_like(moved, bandai_walk).with_arrays(name="131_01_bandai")


def test_the_stop_opens_at_a_left_landing_and_closes_at_rest_after_one_right_strike(
    stopping_take: Motion,
) -> None:
    unit = stop_unit(stopping_take, "walk_stop")
    assert unit is not None
    labels = [k.label for k in unit.keyframes]
    assert labels[0] == CYCLE_START and labels[-1] == UNIT_END
    assert [k for k in labels if k.endswith("_foot_strike")][1:] == ["right_foot_strike"]
    assert 0.5 < unit.motions[0].duration < 1.5


def test_its_upper_body_ends_in_the_takes_opening_standing_pose(stopping_take: Motion) -> None:
    unit = stop_unit(stopping_take, "walk_stop")
    assert unit is not None
    joints = upper_body(stopping_take)
    names = {stopping_take.skeleton.names[j] for j in joints}
    assert {"Spine", "Head", "Hand_L", "Hand_R"} <= names and not names & {"Hips", "Foot_L", "Toes_R"}
    last = unit.motions[0].rotations[-1, joints]
    assert np.all(np.abs(np.sum(last * unit.motions[0].rotations[-2, joints], axis=-1)) > 1 - 1e-9)


def test_the_stylised_stop_is_refused_for_its_kick_and_a_walk_take_has_none(
    stopping_take: Motion, bandai_walk: Motion
) -> None:
    unit = stop_unit(stopping_take, "walk_stop")
    assert unit is not None
    problem = stop_problem(unit)
    assert problem is not None and "closing foot rises" in problem
    assert float(problem.split("rises ")[1].split(" m")[0]) > 1.8 * MAX_CLOSING_LIFT_M  # 0.50 m
    assert stop_units([bandai_walk], "walk") == ([], [])
    with pytest.raises(ModelError, match="131_01_bandai: its closing foot rises"):
        train_action([stopping_take], "walk_stop")
