"""How far "walk N steps to A" reaches from standing to standing, from the trained models' ranges.

The planner plays N steps from standing in one of three ways (``standing_ends``), and each
covers its own band of distances:

- one or two steps: the start model's first step, its ground drift scaled within
  ``two_steps.REACH_SCALE`` (``short_walks``);
- from the start model: its landings (two, covering the take's distance), then the gait's own
  steps, then the closing step onto the standing idle (``CLOSING_STEPS``);
- from the standing idle, where the start would overshoot: the gait's steps and the closing.

A gait step is as long as the walk model's takes make one: its stride knob's training range
(one cycle is two steps), never the widened range ``feasibility`` lets a solve stretch to, and
no longer than the closing onto the idle stops naturally (``_closing_stride``). The
distance a number of steps covers is measured on the model's own chain at that stride (its
settle after the last landing included), so the reach is what the model plays, not a sum of
assumed lengths. From the idle the steps start from rest, so that way goes no farther than
the start's (it is there for the places too near for the start).
"""

from __future__ import annotations

import math
import weakref
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

from motionmodel.core import ops
from motionmodel.core.motion import Motion
from motionmodel.model.actions import STAND, START_SUFFIX
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.feasibility import covered_range
from motionmodel.model.generate import generate
from motionmodel.model.synthesis import SETTLE_SECONDS
from motionmodel.semantics import short_walks
from motionmodel.semantics.joins import JOIN_WINDOW_SECONDS, join, standing_after
from motionmodel.semantics.standing_ends import CLOSING_STEPS, start_strikes
from motionmodel.semantics.two_steps import first_step_reach

STRIDE_KNOB = "stride"
STRIDE_SAMPLE_M = 0.05
"""Strides (m per cycle) the closing onto the idle is tried at, this far apart (``_closing_stride``)."""


@dataclass(frozen=True)
class StepsReach:
    """The distances (metres, pelvis start to end on the ground) ``steps`` steps from standing
    to standing can end at."""

    steps: int
    near: float
    far: float
    started_from: float | None = None
    """The nearest distance played from the start model; nearer ones are played from the
    standing idle (None: all of them one way)."""

    def ends_for(self, distance: float) -> str | None:
        """How the walk to a place ``distance`` away begins (``standing_ends.ENDS``): "start"
        from ``started_from`` on, "stand" nearer; None where one way plays every distance."""
        if self.started_from is None:
            return None
        return "start" if distance >= self.started_from else "stand"

    def covers(self, distance: float) -> bool:
        return self.near <= distance <= self.far

    def refusal(self, distance: float) -> str:
        """Why a place ``distance`` metres away is refused, with the reach."""
        steps = "1 step reaches" if self.steps == 1 else f"{self.steps} steps reach"
        return (
            f"{steps} {self.near:.2f}-{self.far:.2f} m from where the character stands "
            f"(this place is {distance:.2f} m away)"
        )


def _drift(motion: Motion) -> float:
    """Ground distance the pelvis moves from the first frame to the last."""
    pelvis, _ = ops.pelvis_transforms(motion)
    return float(np.hypot(*(pelvis[-1, [0, 2]] - pelvis[0, [0, 2]])))


# What the reach measures on a model's own output, kept as long as the model is: keyed weakly,
# so a model the API's model cache lets go is not held here (an lru_cache kept up to 256).
_MEASURED: weakref.WeakKeyDictionary[DeformableModel, dict[tuple[object, ...], float]] = (
    weakref.WeakKeyDictionary()
)


def _measured(model: DeformableModel, key: tuple[object, ...], measure: Callable[[], float]) -> float:
    table = _MEASURED.setdefault(model, {})
    if key not in table:
        table[key] = measure()
    return table[key]


def _gait_distance(model: DeformableModel, steps: int, stride: float) -> float:
    """Metres ``steps`` steps of ``model`` at ``stride`` metres a cycle cover, settle included
    (the right foot first, as after a start or from standing)."""

    def measure() -> float:
        played = generate(model, knobs={STRIDE_KNOB: stride}, steps=steps, lead="right", allow_unnatural=True)
        return _drift(played.motions[0])

    return _measured(model, ("gait", steps, stride), measure)


def _start_distance(model: DeformableModel) -> float:
    return _measured(model, ("start",), lambda: _drift(generate(model, allow_unnatural=True).motions[0]))


def standing_reach(models: Mapping[str, DeformableModel], gait: str, steps: int) -> StepsReach | None:
    """The reach of ``steps`` steps of ``gait`` from standing to standing with these models;
    None when the set cannot start and stop the gait (no ``{gait}_start`` or standing idle, or
    a gait model without a stride knob), where the planner plays it some other way."""
    start, gait_model = models.get(gait + START_SUFFIX), models.get(gait)
    if start is None or models.get(STAND) is None or steps < 1:
        return None
    if steps in short_walks.STEPS:
        lo, hi = first_step_reach(start, short_walks.settle_for(steps, SETTLE_SECONDS))
        return StepsReach(steps, lo, hi)
    knobs = gait_model.knobs if gait_model is not None else None
    if gait_model is None or knobs is None or STRIDE_KNOB not in knobs.names:
        return None
    shortest, longest = knobs.training_range(STRIDE_KNOB)
    longest = _closing_stride(gait_model, models[STAND], shortest, longest)
    started = _start_distance(start)
    own = steps - start_strikes(start) - CLOSING_STEPS  # the gait's steps after a start
    near = _covered(gait_model, steps - CLOSING_STEPS, shortest)[0]
    if own < 1:
        # Too few steps for a gait after the start: from the idle, no farther than the start goes.
        return StepsReach(steps, min(near, started), started)
    lo, hi = _covered(gait_model, own, shortest)[0], _covered(gait_model, own, longest)[1]
    return StepsReach(steps, min(near, started + lo), started + hi, started + lo)


def _closing_stride(gait: DeformableModel, idle: DeformableModel, shortest: float, longest: float) -> float:
    """``_closing_stride_of``, measured once per gait model (1.6 s of CPU on the Bandai walk)."""
    return _measured(
        gait, ("closing", idle, shortest, longest), lambda: _closing_stride_of(gait, idle, shortest, longest)
    )


def _closing_stride_of(
    gait: DeformableModel, idle: DeformableModel, shortest: float, longest: float
) -> float:
    """The longest stride (m per cycle, within the takes' ``shortest``-``longest``) below which
    a cycle closed onto the standing idle passes the planner's own join report at every stride
    tried (``STRIDE_SAMPLE_M`` apart, from the takes' mean up): no take here stops, so how fast
    a walk may stop in one closing step is only what the quality report accepts."""
    from motionmodel.analysis.quality import quality_report
    from motionmodel.semantics.chain_reference import chain_reference

    reference = chain_reference([gait, idle])
    if reference is None:
        return longest
    mean = float(np.nanmean(gait.knob_set.values[:, gait.knob_set.index(STRIDE_KNOB)]))
    passed = mean
    for stride in [*np.arange(mean, longest, STRIDE_SAMPLE_M)[1:], longest]:
        walked = generate(gait, knobs={STRIDE_KNOB: float(stride)}, steps=2, allow_unnatural=True).motions[0]
        closed = join(walked, standing_after(walked, idle), idle)
        frame, half = walked.n_frames - 1, round(JOIN_WINDOW_SECONDS * closed.fps)
        window = closed[max(0, frame - half) : frame + half + 1]
        if not quality_report([window], reference).natural:
            return max(shortest, min(passed, longest))
        passed = float(stride)
    return longest


def _covered(model: DeformableModel, steps: int, stride: float) -> tuple[float, float]:
    """(nearest, farthest) metres ``steps`` steps at ``stride`` cover: measured on the model's
    chain, and no more than the solve's own reach check lets them (``feasibility``)."""
    measured = _gait_distance(model, steps, stride)
    allowed = covered_range(model, steps)
    if allowed is None:
        return measured, measured
    return max(measured, allowed[0]), min(measured, allowed[1])


def distance(start: tuple[float, float], place: tuple[float, float]) -> float:
    return math.hypot(place[0] - start[0], place[1] - start[1])
