"""Real clips and models trained once per session, shared by every motionmodel test package.

Walk and run from Bandai dataset 2, and the action models (gestures, standing, starting to
walk) from the Bandai ``misc`` folders. Defined here, once: a conftest that imports another's
fixtures defines them again, and a session fixture defined twice trains twice.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from motionmodel.core.motion import Motion
from motionmodel.io.bvh import read_bvh
from motionmodel.model.actions import train_action
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.training import collect_units, train_units
from motionmodel.model.units import MotionUnit

ACTION_TAKES = {
    "wave_right": "misc/wave/dataset-2_wave-right-hand_*.bvh",
    "wave_left": "misc/wave/dataset-2_wave-left-hand_*.bvh",
    "wave_both": "misc/wave/dataset-2_wave-both-hands_*.bvh",
    "raise_hand_right": "misc/raise-hand/*right-hand*.bvh",
    "bow": "misc/bow/*.bvh",
    "respond": "misc/respond/*.bvh",
    "punch_left": "misc/punch/dataset-1_*.bvh",
    "stand": "misc/[bgcs]*/dataset-1_*.bvh",
    "walk_start": "walk/bandai2/dataset-2_walk_normal_*.bvh",
    "turn_left": "misc/guide/dataset-1_guide_*.bvh",
    "turn_right": "misc/guide/dataset-1_guide_*.bvh",
}
"""The takes each action model of the tests is trained from (``motionmodel train --action``'s
names; the others of the vocabulary train the same way, see benchmarks/actions)."""


def read_all(paths: list[Path]) -> list[Motion]:
    if not paths:
        pytest.fail("no BVH files found")
    return [read_bvh(f) for f in sorted(paths)]


@pytest.fixture(scope="session")
def walk_clips(mocap_dir: Path) -> list[Motion]:
    return read_all(list((mocap_dir / "walk" / "bandai2").glob("*.bvh")))


@pytest.fixture(scope="session")
def run_clips(mocap_dir: Path) -> list[Motion]:
    return read_all(list((mocap_dir / "run" / "bandai2").glob("*.bvh")))


@pytest.fixture(scope="session")
def walk_units(walk_clips: list[Motion]) -> list[MotionUnit]:
    return collect_units(walk_clips, "walk")


@pytest.fixture(scope="session")
def walk_model(walk_units: list[MotionUnit], walk_clips: list[Motion]) -> DeformableModel:
    return train_units(walk_units, action="walk", takes=walk_clips)


@pytest.fixture(scope="session")
def run_model(run_clips: list[Motion]) -> DeformableModel:
    return train_units(collect_units(run_clips, "run"), action="run", takes=run_clips)


@pytest.fixture(scope="session")
def action_takes(mocap_dir: Path) -> dict[str, list[Motion]]:
    return {name: read_all(list(mocap_dir.glob(pattern))) for name, pattern in ACTION_TAKES.items()}


@pytest.fixture(scope="session")
def action_models(action_takes: dict[str, list[Motion]]) -> dict[str, DeformableModel]:
    return {name: train_action(clips, name) for name, clips in action_takes.items()}
