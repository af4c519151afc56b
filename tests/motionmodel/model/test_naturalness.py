"""Synthesis moves like the takes it learned from (issue 10's measures), on the Bandai walk and
run models: the mean, knob sweeps, prior draws and N-step walks to points.

Every output is judged by ``analysis.quality`` (acceleration p99 of the pelvis and of all
joints against the jerkiest training take of its speed, skating against the takes' own
maximum) and, where the issue states it, by the ratio to the median of all takes.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from motionmodel.analysis.measurements import measure
from motionmodel.core import ops
from motionmodel.errors import ModelError
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.generate import Generated, generate

SWEEPS = {"walk_model": (0.8, 1.0, 1.2, 1.4), "run_model": (2.5, 3.0, 3.5)}


def _natural(result: Generated) -> None:
    q = result.quality
    assert q is not None
    assert q.natural, q.problems
    assert q.skating <= q.skating_limit


@pytest.mark.parametrize("model_name", ["walk_model", "run_model"])
def test_the_mean_and_the_speed_sweep(model_name: str, request: pytest.FixtureRequest) -> None:
    model: DeformableModel = request.getfixturevalue(model_name)
    mean = generate(model, cycles=4)
    _natural(mean)
    assert mean.quality is not None
    assert mean.quality.pelvis_accel_ratio_to_median <= 1.2
    assert mean.quality.joint_accel_ratio_to_median <= 1.2
    for speed in SWEEPS[model_name]:
        result = generate(model, knobs={"speed": speed}, cycles=4)
        _natural(result)
        # Speed means ground distance over time across whole cycles.
        assert measure(result.motions[0]).speed_mps == pytest.approx(speed, rel=0.02)


@pytest.mark.parametrize("model_name", ["walk_model", "run_model"])
def test_twenty_prior_draws_move_like_people(model_name: str, request: pytest.FixtureRequest) -> None:
    model: DeformableModel = request.getfixturevalue(model_name)
    failures = []
    for seed in range(20):
        result = generate(model, rng=np.random.default_rng(seed), cycles=4, allow_unnatural=True)
        assert result.quality is not None
        if not result.quality.natural:
            failures.append((seed, result.quality.problems))
    assert not failures


def _reachable_targets() -> list[tuple[int, float, float]]:
    """(steps, metres a step, degrees off the start heading) the walk model can reach."""
    out = []
    for steps in range(2, 11):
        for per_step, angle in ((0.5, 0.0), (0.62, 45.0), (0.75, 0.0), (0.62, 90.0 if steps >= 5 else 30.0)):
            out.append((steps, per_step, angle))
    return out


@pytest.mark.parametrize(("steps", "per_step", "angle"), _reachable_targets())
def test_n_steps_to_a_point(walk_model: DeformableModel, steps: int, per_step: float, angle: float) -> None:
    d = steps * per_step
    target = (d * math.sin(math.radians(angle)), d * math.cos(math.radians(angle)))
    result = generate(walk_model, steps=steps, to=target)
    _natural(result)
    motion = result.motions[0]
    assert measure(motion).step_count == steps
    end = ops.pelvis_transforms(motion)[0][-1]
    assert math.hypot(end[0] - target[0], end[2] - target[1]) < 0.02


@pytest.mark.parametrize(
    ("steps", "target", "says"),
    [
        (
            4,
            (3.0, 4.0),
            r"4 steps of this walk reach at most \d\.\d+ m; \(3, 4\) is 5\.00 m away and needs at least \d",
        ),
        (
            2,
            (0.0, 6.0),
            r"2 steps of this walk reach at most \d\.\d+ m; \(0, 6\) is 6\.00 m away and needs at least \d",
        ),
        (
            8,
            (0.0, 2.0),
            r"8 steps of this walk cover at least \d\.\d+ m; \(0, 2\) is 2\.00 m away: at most \d steps",
        ),
        (2, (1.2, 0.0), r"turns \d+ degrees in one step .* at most 45"),
    ],
)
def test_unreachable_targets_say_what_is_reachable(
    walk_model: DeformableModel, steps: int, target: tuple[float, float], says: str
) -> None:
    with pytest.raises(ModelError, match=says):
        generate(walk_model, steps=steps, to=target)


def test_a_report_that_fails_is_refused_unless_asked(walk_model: DeformableModel) -> None:
    """Far beyond the prior the output lurches: refused, or returned with its report."""
    far = 6.0 * walk_model.sigma
    with pytest.raises(ModelError, match="would not move like the takes"):
        generate(walk_model, alpha=far[: walk_model.m], beta=far[walk_model.m :], cycles=2)
    result = generate(
        walk_model, alpha=far[: walk_model.m], beta=far[walk_model.m :], cycles=2, allow_unnatural=True
    )
    assert result.quality is not None and not result.quality.natural and result.quality.problems
    assert result.meta["quality"] == result.quality.to_dict()
