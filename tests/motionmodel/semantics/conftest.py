"""The model sets the planner tests play (their models: tests/motionmodel/conftest.py, trained once)."""

from __future__ import annotations

import pytest

from motionmodel.model.deformable import DeformableModel
from motionmodel.semantics.planner import ModelSet


@pytest.fixture(scope="session")
def gaits(walk_model: DeformableModel, run_model: DeformableModel) -> ModelSet:
    return ModelSet.of([walk_model, run_model])


@pytest.fixture(scope="session")
def everything(
    walk_model: DeformableModel, run_model: DeformableModel, action_models: dict[str, DeformableModel]
) -> ModelSet:
    """Walk, run and every action model of the tests."""
    return ModelSet.of([walk_model, run_model, *action_models.values()])
