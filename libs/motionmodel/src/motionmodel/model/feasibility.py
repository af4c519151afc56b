"""What a gait model can reach: per-step stride, speed and cadence within its takes' range.

A constraint solve can meet any end point by stretching the stride or the turn beyond
anything in the data (the Mahalanobis limit alone let "4 steps to (3, 4)" through: a 2.56 m
stride at 2.2 m/s, where the training maximum is 1.71 m). A request is therefore checked
twice: before solving, whether its steps can cover the distance at all; after, whether the
solution's stride, speed, cadence and turn stay within the training takes' range widened by
``MARGIN``. Both refusals say what is reachable.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from motionmodel.errors import ModelError
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.synthesis import Piece, Span, cycle_share

MARGIN = 0.1
"""How far beyond the training takes' range (a share of the range's end) a solution may go."""
MAX_TURN_PER_STEP_DEG = 45.0
"""The sharpest turn a step may carry. The nine Bandai turning walks (walk/bandai2 and
bandai2_turns) turn 80-104 degrees in 5-11 steps; their sharpest pair of steps turns 68 degrees
(34 a step), single steps up to 65 with the pelvis's sway in it. More would bend the path
where no take turns, so it is refused."""


@dataclass(frozen=True)
class GaitRange:
    """The per-cycle ranges of a gait model's takes, widened by ``MARGIN``.

    Attributes
    ----------
    stride_m : (low, high) ground distance the pelvis covers in one cycle (two steps)
    speed_mps : (low, high) that distance over the cycle's duration
    cadence_spm : (low, high) steps per minute
    """

    stride_m: tuple[float, float]
    speed_mps: tuple[float, float]
    cadence_spm: tuple[float, float]

    @property
    def step_m(self) -> tuple[float, float]:
        """(low, high) distance of one step: half a cycle."""
        return 0.5 * self.stride_m[0], 0.5 * self.stride_m[1]


def gait_range(model: DeformableModel) -> GaitRange | None:
    """The model's ranges from its knobs' training values, or None without knobs."""
    knobs = model.knobs
    if knobs is None or not {"stride", "speed", "cadence"} <= set(knobs.names):
        return None

    def widened(name: str) -> tuple[float, float]:
        lo, hi = knobs.training_range(name)
        return lo * (1.0 - MARGIN), hi * (1.0 + MARGIN)

    return GaitRange(widened("stride"), widened("speed"), widened("cadence"))


SETTLE_SHARE = 0.2
"""The settle after the last landing moves the pelvis on by at most this share of a step."""


def covered_range(model: DeformableModel, steps: float) -> tuple[float, float] | None:
    """(nearest, farthest) metres ``steps`` steps can cover by ``check_reach`` (None: a model
    without gait knobs, which it does not check)."""
    ranges = gait_range(model)
    if ranges is None:
        return None
    lo, hi = ranges.step_m
    slack = SETTLE_SHARE * hi
    return (steps * lo - slack if steps > 1 else 0.0), steps * hi + slack


def check_reach(
    model: DeformableModel,
    spans: Sequence[Span],
    start: tuple[float, float],
    target: tuple[float, float],
    *,
    unit: str,
) -> None:
    """ModelError when the spans' steps cannot cover the straight distance to ``target``.

    Parameters
    ----------
    unit : "steps" or "cycles", how the request counted (for the message)
    """
    ranges = gait_range(model)
    if ranges is None:
        return
    steps = 2.0 * sum(cycle_share(model, s) for s in spans)
    lo, hi = ranges.step_m
    slack = SETTLE_SHARE * hi
    distance = float(np.hypot(target[0] - start[0], target[1] - start[1]))
    count = steps if unit == "steps" else steps / 2.0
    per = 1.0 if unit == "steps" else 2.0
    where = f"({target[0]:g}, {target[1]:g})"
    asked = f"{count:g} {unit if count != 1 else unit[:-1]}"
    reach, cover = ("reaches", "covers") if count == 1 else ("reach", "cover")
    if distance > steps * hi + slack:
        need = math.ceil(max(distance - slack, 0.0) / (hi * per))
        raise ModelError(
            f"{asked} of this {model.action} {reach} at most {steps * hi + slack:.2f} m; "
            f"{where} is {distance:.2f} m away and needs at least {need} {unit}"
        )
    if distance < steps * lo - slack and steps > 1:
        most = max(1, math.floor((distance + slack) / (lo * per)))
        raise ModelError(
            f"{asked} of this {model.action} {cover} at least {steps * lo - slack:.2f} m; "
            f"{where} is {distance:.2f} m away: at most {most} {unit} end there"
        )


def check_solution(model: DeformableModel, pieces: Sequence[Piece]) -> None:
    """ModelError when a solved chain's gait leaves the training range (see module docstring)."""
    from motionmodel.model.knobs import exact_attributes

    ranges = gait_range(model)
    if ranges is None:
        return
    checks = (
        ("stride", ranges.stride_m, "m per cycle"),
        ("speed", ranges.speed_mps, "m/s"),
        ("cadence", ranges.cadence_spm, "steps/min"),
    )
    for k, piece in enumerate(pieces):
        values = exact_attributes(model, np.concatenate([piece.alpha, piece.beta]), [c[0] for c in checks])
        for (name, (lo, hi), unit), value in zip(checks, values, strict=True):
            if not lo <= value <= hi:
                raise ModelError(
                    f"this request needs a {name} of {value:.2f} {unit} (piece {k + 1}); this "
                    f"{model.action} model's takes reach {lo:.2f} to {hi:.2f} {unit}: ask for more or "
                    "fewer steps, or a nearer target"
                )
        steps = 2.0 * cycle_share(model, piece.span)
        if steps <= 0:
            continue
        per_step = abs(math.degrees(piece.turn)) / steps
        if per_step > MAX_TURN_PER_STEP_DEG:
            raise ModelError(
                f"this request turns {per_step:.0f} degrees in one step (piece {k + 1}); a step turns at "
                f"most {MAX_TURN_PER_STEP_DEG:.0f}: give more steps, or a target nearer the way it faces"
            )
