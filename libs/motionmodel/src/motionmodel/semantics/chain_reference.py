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
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from motionmodel.analysis.quality import QualityReference, TakeFigures
from motionmodel.model.deformable import DeformableModel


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
