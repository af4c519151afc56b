"""Named knobs on the walk and run models: asked-for speed and stride come out as measured."""

from __future__ import annotations

import numpy as np
import pytest

from motionmodel.analysis.measurements import measure
from motionmodel.errors import ModelError
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.generate import generate
from motionmodel.model.knobs import parameters_for

CYCLES = 4
"""A steady chain: stride is the distance between landings of one foot, so it needs several."""


def _measured(model: DeformableModel, knob: str, value: float) -> tuple[float, float]:
    # Accuracy across the whole training range, ends included: naturalness at the ends is
    # the quality report's business (test_naturalness), not this test's.
    motion = generate(model, knobs={knob: value}, cycles=CYCLES, allow_unnatural=True).motions[0]
    ms = measure(motion)
    got = ms.speed_mps if knob == "speed" else ms.stride_length_m
    return got, ms.skating_ratio


@pytest.mark.parametrize("model_name", ["walk_model", "run_model"])
@pytest.mark.parametrize("knob", ["speed", "stride"])
def test_asked_values_across_the_training_range_come_out_within_5_percent(
    model_name: str, knob: str, request: pytest.FixtureRequest
) -> None:
    model: DeformableModel = request.getfixturevalue(model_name)
    lo, hi = model.knob_set.training_range(knob)
    for value in np.linspace(lo, hi, 5):
        got, skating = _measured(model, knob, float(value))
        assert got == pytest.approx(value, rel=0.05), (knob, value, got)
        assert skating <= 0.1


def test_knobs_report_r2_and_training_ranges(walk_model: DeformableModel) -> None:
    rows = {row["name"]: row for row in walk_model.knob_set.describe()}
    assert {"speed", "stride", "duration", "cadence", "arm_swing", "turn"} <= set(rows)
    for row in rows.values():
        lo, hi = row["training_range"]
        assert lo <= row["mean"] <= hi
        assert row["allowed_range"][0] <= lo and row["allowed_range"][1] >= hi
        assert row["r2"] <= 1.0
    # Speed and stride are what the leading components of a walk database carry.
    assert rows["speed"]["r2"] > 0.8 and rows["stride"]["r2"] > 0.8


def test_two_knobs_at_once(walk_model: DeformableModel) -> None:
    motion = generate(walk_model, knobs={"speed": 1.2, "stride": 1.3}, cycles=CYCLES).motions[0]
    ms = measure(motion)
    assert ms.speed_mps == pytest.approx(1.2, rel=0.05)
    assert ms.stride_length_m == pytest.approx(1.3, rel=0.05)


def test_unrequested_knobs_sit_at_the_mean(walk_model: DeformableModel) -> None:
    p, turn = parameters_for(walk_model, {})
    assert np.all(p == 0.0) and turn == 0.0


def test_a_turn_knob_bends_the_walk(walk_model: DeformableModel) -> None:
    motion = generate(walk_model, knobs={"turn": 30.0}, cycles=3).motions[0]
    from motionmodel.core import ops

    h = np.unwrap(ops.headings(motion, forward_axis=walk_model.layout.characters[0].forward_axis))
    assert np.degrees(h[-1] - h[0]) == pytest.approx(90.0, abs=6.0)


def test_unknown_knob_names_the_knobs_there_are(walk_model: DeformableModel) -> None:
    with pytest.raises(ModelError, match=r"unknown knob 'sped'.*speed, stride"):
        parameters_for(walk_model, {"sped": 1.0})


def test_a_value_far_outside_the_range_says_what_is_allowed(walk_model: DeformableModel) -> None:
    with pytest.raises(ModelError, match=r"speed=9.*allowed .* m/s \(training range"):
        parameters_for(walk_model, {"speed": 9.0})
    with pytest.raises(ModelError, match="allowed"):
        parameters_for(walk_model, {"stride": float("nan")})
