"""The takes a chain of actions (or a join between two) is judged against.

A quality report compares an output's jerk with the jerkiest of the training takes nearest it
in ground speed (``analysis.quality``). Across gaits that picks the right takes: a walk and a
run differ in speed. Across gestures it does not: every gesture's takes stand at 0.005-0.12 m/s,
so which action's takes are "nearest" is decided by how much each sways. Measured on
misc/wave (10 right-hand takes) and misc/bow (6): at the 0.04 m/s of "wave for 3 seconds,
then bow", the 4 nearest takes of the pooled 16 are all bows (joints p99 at most 4.1 m/s2),
so the wave in the output (7.2 m/s2, under its own takes' 10-52) read as 1.75x "unnatural".

So gaits are pooled as before, and each gesture's takes form a group of their own: the bar at a
speed is the largest of each group's speed-matched figure, so a stretch is compared with the
takes of every action it plays, and none is compared with another action's takes only.

A join's window holds the end of one action and the start of the next, and its mean speed is
neither's: the 0.0485 m/s of the window around "wave for 3 seconds, then bow" (a still wave,
then a bow at 0.064 m/s) matched the three calmest of the six bows (pelvis p99 at most 0.65
m/s2, where the bows range 0.43-4.71), so the bow's own 0.91, passed at 0.30x in its segment,
read 1.44x at the join. So `join_reference` also holds each side that is done standing (a
gesture, the standing idle, a turn on the spot) to its own action's takes at its own speed, as
its segment is. Across locomotion (a walk, its start, a run) the window's speed stays the only
one: a gait's speed is its pace, and a start that lunges into a fast walk must not borrow the
fast walk's bar.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from motionmodel.analysis.quality import QualityReference, TakeFigures, output_speed
from motionmodel.core.motion import Motion
from motionmodel.model.actions import START_SUFFIX
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.stop_units import STOP_SUFFIX
from motionmodel.model.units import GAIT_ACTIONS


@dataclass(frozen=True)
class GroupedReference(QualityReference):
    """All the takes (``takes``, for the medians and the skating limit), and the groups whose
    speed-matched figures are each a bar (``matched_accel`` is the largest of them)."""

    groups: tuple[QualityReference, ...] = ()

    def matched_accel(self, speed: float) -> tuple[float, float]:
        if not self.groups:
            return super().matched_accel(speed)
        figures = [g.matched_accel(speed) for g in self.groups]
        return max(p for p, _ in figures), max(j for _, j in figures)


def chain_reference(models: Iterable[DeformableModel]) -> QualityReference | None:
    """The reference for a stretch that plays ``models`` (one per action), or None when one has
    no reference: the gaits' takes pooled, each gesture's takes a group of its own."""
    gaits: list[TakeFigures] = []
    groups: list[QualityReference] = []
    for model in models:
        ref = model.quality_reference
        if ref is None:
            return None
        if model.split_frame is not None:
            gaits.extend(ref.takes)
        else:
            groups.append(ref)
    if gaits:
        groups.insert(0, QualityReference(tuple(gaits)))
    if not groups:
        return None
    takes = tuple(t for g in groups for t in g.takes)
    return GroupedReference(takes, tuple(groups)) if len(groups) > 1 else groups[0]


@dataclass(frozen=True)
class JoinReference(QualityReference):
    """``base`` at the speed asked, and the ``standing_bars`` of the join's sides done standing:
    the bar is the largest."""

    base: QualityReference | None = None
    standing_bars: tuple[tuple[float, float], ...] = ()

    def matched_accel(self, speed: float) -> tuple[float, float]:
        assert self.base is not None
        figures = [self.base.matched_accel(speed), *self.standing_bars]
        return max(p for p, _ in figures), max(j for _, j in figures)


def _locomotion(model: DeformableModel) -> bool:
    gait = model.action.removesuffix(START_SUFFIX).removesuffix(STOP_SUFFIX)
    return gait in GAIT_ACTIONS


def join_reference(
    before: DeformableModel, after: DeformableModel, window: Motion, at: int
) -> QualityReference | None:
    """The reference for ``window``, which joins ``before``'s stretch to ``after``'s at its frame
    ``at``; None when a model has no reference."""
    base = chain_reference({m.action: m for m in (before, after)}.values())
    if base is None:
        return None
    bars = []
    for model, side in ((before, window[: at + 1]), (after, window[at:])):
        ref = model.quality_reference
        if not _locomotion(model) and ref is not None and side.n_frames > 1:
            bars.append(ref.matched_accel(output_speed(side)))
    return JoinReference(base.takes, base=base, standing_bars=tuple(bars))
