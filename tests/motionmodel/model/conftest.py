"""Fixtures of the model tests (the clips and models themselves: tests/motionmodel/conftest.py)."""

from __future__ import annotations

import pytest

from motionmodel.model.units import MotionUnit


@pytest.fixture(scope="session")
def normal_walk_units(walk_units: list[MotionUnit]) -> list[MotionUnit]:
    """Two cycles per normal-walk take (16 in all), the set the DFKI peer was measured on."""
    out: list[MotionUnit] = []
    for take in sorted({u.source for u in walk_units if "_walk_normal_" in u.source}):
        out += [u for u in walk_units if u.source == take][1:3]
    return out
