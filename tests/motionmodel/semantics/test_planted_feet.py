"""Planted toes stay planted over a whole command output, joins included, as in the real walks.

The measure is the outside reader's (benchmarks/command_naturalness.py ``Body.plant_slides``)
on world joint positions: a toe is planted within 4 cm of its floor (its 5th percentile height)
and slower than 0.4 m/s; its slide is the farthest it moves over the ground from where that
plant began. At main a 45-degree start slid its standing toe 4.8 cm (the held heel let the
turned foot swing the toe round it) and the chained script's closings onto the idle 2.4-2.9 cm;
the real normal walks' farthest is 2.1 cm.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from motionmodel.core.kinematics import forward_kinematics
from motionmodel.core.motion import Motion
from motionmodel.io.bvh import read_bvh
from motionmodel.semantics.planner import ModelSet
from tests.motionmodel.semantics.test_steps_behind import assert_n_steps_to, play

TOES = ("Toes_L", "Toes_R")
FLOOR_TOLERANCE_M = 0.04
PLANT_SPEED_MPS = 0.4
REAL_WALKS = "walk/bandai2/dataset-2_walk_normal_00*.bvh"
CHAIN = "walk to A, then wave with the right hand, then run to B, then bow"


def toe_slides(motion: Motion) -> np.ndarray:
    """Every plant's slide of either toe, metres (the module docstring's measure)."""
    p = forward_kinematics(motion)
    out = []
    for name in TOES:
        toe = p[:, motion.skeleton.names.index(name)]
        floor = np.percentile(toe[:, 1], 5)
        speed = np.r_[np.inf, np.linalg.norm(np.diff(toe, axis=0), axis=1) * motion.fps]
        planted = (toe[:, 1] < floor + FLOOR_TOLERANCE_M) & (speed < PLANT_SPEED_MPS)
        edges = np.flatnonzero(np.diff(np.r_[0, planted.astype(int), 0]))
        for a, b in zip(edges[::2], edges[1::2], strict=True):
            out.append(np.linalg.norm(toe[a:b, [0, 2]] - toe[a, [0, 2]], axis=1).max())
    return np.array(out)


@pytest.fixture(scope="module")
def real_walk_slide(mocap_dir: Path) -> float:
    """The farthest any planted toe of the normal walk takes slides (2.1 cm)."""
    takes = sorted(mocap_dir.glob(REAL_WALKS))
    assert takes
    return max(float(toe_slides(read_bvh(t)).max()) for t in takes)


def test_four_steps_at_45_degrees_keep_every_planted_toe_within_the_real_walks(
    everything: ModelSet, real_walk_slide: float
) -> None:
    place = (2.0 * math.sin(math.radians(45.0)), 2.0 * math.cos(math.radians(45.0)))
    (character,) = play("walk four steps to A", everything, {"A": place}).characters
    assert_n_steps_to(character, 4, place)
    slides = toe_slides(character.motion)
    assert len(slides) >= 5  # the standing start, four landings
    assert slides.max() <= real_walk_slide, np.round(100 * slides, 1)


def test_the_chained_script_keeps_every_planted_toe_within_the_real_walks_across_its_joins(
    everything: ModelSet, real_walk_slide: float
) -> None:
    (character,) = play(CHAIN, everything, {"A": (3.0, 4.0), "B": (-2.0, 8.0)}).characters
    assert len(character.joins) == 7  # walk, closing, wave, run, its last steps, closing, bow
    slides = toe_slides(character.motion)
    assert slides.max() <= real_walk_slide, np.round(100 * slides, 1)
