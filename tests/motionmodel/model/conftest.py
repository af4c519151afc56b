"""Real clips and models trained once per session (walk and run from Bandai dataset 2)."""

from __future__ import annotations

from pathlib import Path

import pytest

from motionmodel.core.motion import Motion
from motionmodel.io.bvh import read_bvh
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.training import collect_units, train_units
from motionmodel.model.units import MotionUnit


def _read_all(folder: Path) -> list[Motion]:
    files = sorted(folder.glob("*.bvh"))
    if not files:
        pytest.fail(f"no BVH files in {folder}")
    return [read_bvh(f) for f in files]


@pytest.fixture(scope="session")
def walk_clips(mocap_dir: Path) -> list[Motion]:
    return _read_all(mocap_dir / "walk" / "bandai2")


@pytest.fixture(scope="session")
def run_clips(mocap_dir: Path) -> list[Motion]:
    return _read_all(mocap_dir / "run" / "bandai2")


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
def normal_walk_units(walk_units: list[MotionUnit]) -> list[MotionUnit]:
    """Two cycles per normal-walk take (16 in all), the set the DFKI peer was measured on."""
    out: list[MotionUnit] = []
    for take in sorted({u.source for u in walk_units if "_walk_normal_" in u.source}):
        out += [u for u in walk_units if u.source == take][1:3]
    return out
