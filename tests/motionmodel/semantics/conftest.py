"""Walk and run models trained once per session (the model tests' fixtures: walk/ and run/bandai2)."""

from __future__ import annotations

import pytest

from motionmodel.model.deformable import DeformableModel
from motionmodel.semantics.planner import ModelSet
from tests.motionmodel.model.conftest import run_clips, run_model, walk_clips, walk_model, walk_units

__all__ = ["run_clips", "run_model", "walk_clips", "walk_model", "walk_units"]


@pytest.fixture(scope="session")
def gaits(walk_model: DeformableModel, run_model: DeformableModel) -> ModelSet:
    return ModelSet.of([walk_model, run_model])
