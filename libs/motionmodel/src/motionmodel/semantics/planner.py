"""Plans into motion: each segment a constrained ``generate`` call, chained and joined.

A character's segments play in order, each starting where the previous one ended (pelvis
ground position and heading of its last frame) and, for a gait, leading with the foot that did
not just land. Joins (``joins.join``) are inertialised exactly as ``synthesis.play`` joins pieces (the same
``synthesis.inertialisation``): the pose and velocity difference at the join decays over
``BLEND_SECONDS`` (longer where the pelvis changes speed), so root and joints continue in
position and velocity; every join gets its own quality report (``JoinQuality``).

Gaits play steps to a place; gestures and standing play whole units from standing pose to
standing pose where the character is (``action_segments``: the side picks the model,
repetitions chain units, a duration sets their count and tempo; a wave given a duration plays
its stroke cycles instead, ``wave_cycles``). A first or last gait begins or ends standing when
the set has the models for it (``standing_ends``; a start toward a place up to 45 degrees off
bends toward it, ``start_bend``; a whole script of one or two steps to a place, ``short_walks``),
and a run followed by standing walks its last two steps. A gait that stops (into the idle, or
without one into a gesture's standing start) slows over its last stride (``slowing_stop``).

"pick up the object at B" (B on the ground, or (x, y, z) for an object y metres above it)
walks to where the take's hand lands on B (``semantics.pickup``:
the stance from the hand's offset at the grasp), plays the pick-up there, joined as any gesture
after a walk, and puts the hand on B at the grasp by IK on the arm (``approach_job``, ``place_approach``,
``reach_for_object`` at the end of this module).

Turns ("turn left", "face B"): a turn between two gaits becomes the first one's end heading
("walk to A, then face B, then run to C"). With ``turn_left`` and ``turn_right`` models in the
set every other turn turns on the spot (``turn_in_place``; a gait before it stops first), and
a first gait to a place behind starts to walk turning toward it (``turning_start``), or where
that does not play, turns toward it on the spot, then starts; given exactly N steps, the turn's
landings count among them (``steps_behind``); one or two steps there step round on the
standing foot (``turning_start.first_step_turned``), and three there the turning start and the
close. A place up to the side is refused outside the reach straight on (``steps_reach``).
Without them a turn before any gait sets the character's start heading, a turn after a gait
its end heading, and a turn after a gesture is refused. Only actions with a model in the
`ModelSet` play; the rest are refused with the vocabulary of what the set can play.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Iterable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from motionmodel.analysis.contacts import detect_contacts
from motionmodel.analysis.keyframes import foot_plants
from motionmodel.analysis.quality import QualityReport, quality_report
from motionmodel.core import ops
from motionmodel.core.framerate import same_rate
from motionmodel.core.motion import Motion
from motionmodel.errors import CommandError, ModelError, UnnaturalMotionError
from motionmodel.model.actions import START_SUFFIX
from motionmodel.model.deformable import DeformableModel
from motionmodel.model.generate import Generated, generate
from motionmodel.model.synthesis import SETTLE_SECONDS
from motionmodel.semantics import short_walks, start_bend, steps_reach
from motionmodel.semantics.action_segments import model_for, playable_actions, repetitions_and_duration
from motionmodel.semantics.chain_reference import chain_reference, join_reference
from motionmodel.semantics.joins import (
    JOIN_WINDOW_SECONDS,
    Point,
    end_state,
    first_frame_sway,
    join,
    standing_after,
)
from motionmodel.semantics.plan import Facing, Plan, Segment, SegmentProblem, Target, check_segment
from motionmodel.semantics.slowing_stop import slowed_stop
from motionmodel.semantics.standing_ends import (
    CLOSING_STEPS,
    ENDS,
    closing_model,
    is_start,
    opening_model,
    standing_ends_apply,
    start_strikes,
)
from motionmodel.semantics.steps_behind import split_steps, turn_landings
from motionmodel.semantics.turn_in_place import TurnPiece, turn_models, turn_on_the_spot
from motionmodel.semantics.turning_start import first_step_turned, standing_foot, start_toward, steps_walkable
from motionmodel.semantics.two_steps import first_step, first_step_to, two_step_models
from motionmodel.semantics.vocabulary import Vocabulary, default_vocabulary
from motionmodel.semantics.wave_cycles import STROKE_ACTIONS, wave_for

CHARACTER_SPACING_M = 1.5
"""Where characters without a given start stand: along +X, this far apart."""
BEGINS_STANDING = ("turn", "gesture", "stand")
"""Kinds of action whose units begin from a standing pose: a gait before one closes standing."""


@dataclass(frozen=True)
class ModelSet:
    """Action name -> model, all on one skeleton at one frame rate (so their motions chain)."""

    models: Mapping[str, DeformableModel]

    def __post_init__(self) -> None:
        if not self.models:
            raise ModelError("a model set needs at least one model")
        first_name, first = next(iter(self.models.items()))
        for name, model in self.models.items():
            if model.n_characters != 1:
                raise ModelError(
                    f"the {name!r} model plays {model.n_characters} characters; "
                    "commands need one-character models"
                )
            if not same_rate(model.fps, first.fps):
                raise ModelError(
                    f"the {name!r} model runs at {model.fps:g} fps and {first_name!r} at {first.fps:g}: "
                    "a model set shares one frame rate"
                )
            a, b = model.layout.characters[0].skeleton, first.layout.characters[0].skeleton
            # The pelvis's rest offset is whatever its file's first frame held (it moves).
            bones = np.arange(a.n_joints) != a.pelvis
            same = (
                a.names == b.names
                and np.array_equal(a.parents, b.parents)
                and np.allclose(a.offsets[bones], b.offsets[bones], atol=1e-3)
            )
            if not same:
                raise ModelError(
                    f"the {name!r} model's skeleton differs from the {first_name!r} model's "
                    f"({len(a.names)} and {len(b.names)} joints): a model set shares one skeleton"
                )

    @classmethod
    def of(cls, models: Iterable[DeformableModel]) -> ModelSet:
        """One model per action, keyed by ``model.action``; two of one action is an error."""
        out: dict[str, DeformableModel] = {}
        for model in models:
            if model.action in out:
                raise ModelError(f"two models for the action {model.action!r}; give one per action")
            out[model.action] = model
        return cls(out)

    @classmethod
    def load(cls, paths: Iterable[str | Path]) -> ModelSet:
        """From model files (`motionmodel train`); errors name the file."""
        from motionmodel.model.storage import load_model

        models = []
        for path in paths:
            try:
                models.append(load_model(path))
            except ModelError as exc:
                raise ModelError(f"{path}: {exc}") from exc
        return cls.of(models)

    @property
    def actions(self) -> tuple[str, ...]:
        return tuple(sorted(self.models))

    @property
    def playable(self) -> tuple[str, ...]:
        """What a script may ask of this set: its actions (a sided model "wave_right" under
        "wave" too), and turning (folded into a gait's start or end heading, see the module
        docstring)."""
        known = default_vocabulary().actions
        return tuple(sorted({*(a for a in playable_actions(self.models) if a in known), "turn"}))

    @property
    def fps(self) -> float:
        return next(iter(self.models.values())).fps

    def __getitem__(self, action: str) -> DeformableModel:
        return self.models[action]


@dataclass(frozen=True)
class TimelineEntry:
    """One segment of a character's output.

    Attributes
    ----------
    label : the segment in words, e.g. "walk 4 steps to A"
    action : the vocabulary's action name
    start_frame, end_frame : frames of the character's motion the segment plays (end inclusive);
        a turn shows the frames of the segment it shaped
    steps : steps the segment plays (None for a turn)
    quality : the segment's own quality report (None for a turn, or a model without a reference)
    span : (start, end) offsets in the script, when it came from one
    """

    label: str
    action: str
    start_frame: int
    end_frame: int
    steps: int | None
    quality: QualityReport | None
    span: tuple[int, int] | None = None

    def to_dict(self) -> dict[str, object]:
        return {
            "label": self.label,
            "action": self.action,
            "start_frame": self.start_frame,
            "end_frame": self.end_frame,
            "steps": self.steps,
            "span": list(self.span) if self.span is not None else None,
            "quality": self.quality.to_dict() if self.quality is not None else None,
        }


@dataclass(frozen=True)
class JoinQuality:
    """The quality report of the ``JOIN_WINDOW_SECONDS`` either side of one join (frame
    ``frame``, from the segment ``before`` to ``after``, labels as in the timeline)."""

    frame: int
    before: str
    after: str
    quality: QualityReport | None

    def to_dict(self) -> dict[str, object]:
        return {
            "frame": self.frame,
            "before": self.before,
            "after": self.after,
            "quality": self.quality.to_dict() if self.quality is not None else None,
        }


@dataclass(frozen=True, eq=False)
class CharacterMotion:
    """One character's motion, its timeline, the quality report over the whole of it and
    one over the frames around each join."""

    name: str | None
    motion: Motion
    timeline: tuple[TimelineEntry, ...]
    quality: QualityReport | None
    joins: tuple[JoinQuality, ...] = ()
    judged_as_whole: bool = True
    """Whether ``quality`` is a verdict on the whole (``judged_as_whole``), not just figures."""
    ends: str = "start"
    """How its gaits begin and end (``standing_ends.ENDS``): "start" (the start model and the
    standing idle), "stand" (the idle alone) or "none" (from and to mid-stride: the planner's
    last resort when standing ends cannot reach the place)."""

    def to_dict(self) -> dict[str, object]:
        return {
            "name": self.name,
            "frames": self.motion.n_frames,
            "fps": self.motion.fps,
            "ends": self.ends,
            "timeline": [e.to_dict() for e in self.timeline],
            "quality": self.quality.to_dict() if self.quality is not None else None,
            "joins": [j.to_dict() for j in self.joins],
        }


@dataclass(frozen=True, eq=False)
class PlannedMotion:
    """The motion of every character of a plan, in the plan's order."""

    plan: Plan
    characters: tuple[CharacterMotion, ...]

    def to_dict(self) -> dict[str, object]:
        return {"plan": self.plan.to_dict(), "characters": [c.to_dict() for c in self.characters]}


@dataclass
class _Job:
    """A locomotion segment to generate, with the turns after it folded in as its end heading:
    ``face`` (toward a place from where it ends) then ``turn`` radians more (positive left)."""

    index: int
    segment: Segment
    face: Target | None = None
    turn: float = 0.0
    turns: list[int] = field(default_factory=list)
    approach: Target | None = None  # a walk to where the object at this place is picked up
    implicit: bool = False  # a turn the planner added (toward a first gait's place behind)

    @property
    def has_end_heading(self) -> bool:
        return self.face is not None or self.turn != 0.0


def _segment_error(plan: Plan, c: int, s: int, message: str, expected: tuple[str, ...] = ()) -> CommandError:
    """A CommandError at segment ``s`` of character ``c``: its script span, else its JSON path."""
    segment = plan.characters[c].segments[s]
    if segment.span is not None:
        lo, hi = segment.span
        word = plan.script[lo:hi] if plan.script is not None else None
        return CommandError(message, offset=lo, end=hi, word=word, expected=expected)
    return CommandError(message, path=f"/characters/{c}/segments/{s}", expected=expected)


def _place(target: Target, points: Mapping[str, Point]) -> Point:
    if target.position is not None:
        return (float(target.position[0]), float(target.position[1]))
    return points[str(target.point)]


def _heading_toward(frm: Point, to: Point) -> float:
    """Radians, 0 facing +Z and pi/2 facing +X (the models' heading convention)."""
    return math.atan2(to[0] - frm[0], to[1] - frm[1])


def _knobs(segment: Segment, model: DeformableModel) -> dict[str, float] | None:
    """The segment's knobs in the model's units: a scale multiplies the takes' mean."""
    if not segment.knobs:
        return None
    knob_set = model.knob_set
    out = {}
    for knob in segment.knobs:
        if knob.value is not None:
            out[knob.name] = float(knob.value)
        else:
            mean = float(np.nanmean(knob_set.values[:, knob_set.index(knob.name)]))
            out[knob.name] = float(knob.scale if knob.scale is not None else 1.0) * mean
    return out


def _lead_after(generated: Generated | None) -> str:
    """The foot that swings first after a chain: the one that did not land last ("first"
    ends on the right foot's landing, "cycle" and "second" on the left's)."""
    if generated is None:
        return "right"
    spans = [p.span for p in generated.pieces if not p.span.startswith("settle")]
    return "left" if spans and spans[-1] == "first" else "right"


def _steps_for(
    segment: Segment, model: DeformableModel, start: Point, heading: float, target: Point | None
) -> int:
    """The segment's steps, or for "walk to A" the cycles of the mean stride that get there."""
    if segment.steps is not None:
        return int(segment.steps)
    if target is not None:
        from motionmodel.model.constraints import suggested_cycles

        return 2 * suggested_cycles(model, target, start=start, heading=heading)
    if segment.duration is not None:
        return max(1, round(2.0 * segment.duration / model.duration()))
    return 2


def _check(
    plan: Plan, c: int, s: int, vocabulary: Vocabulary, models: ModelSet, points: Collection[str]
) -> None:
    segment = plan.characters[c].segments[s]
    try:
        check_segment(segment, vocabulary, actions=models.playable, points=points)
    except SegmentProblem as exc:
        raise _segment_error(plan, c, s, exc.message, exc.expected) from None


def _jobs(
    plan: Plan, c: int, models: ModelSet, points: Mapping[str, Point], start: Point, heading: float
) -> tuple[list[_Job], float]:
    """The character's segments to play, with the turns after a gait folded in as its end
    heading, and its start heading. With turn models in the set (``turn_in_place``) only a
    turn between two gaits is folded; every other turns on the spot, and a first gait to a
    place behind turns toward it first. Without them, turns before
    the first gait set the start heading and a turn after a gesture is refused."""
    vocabulary = default_vocabulary()
    on_the_spot = bool(turn_models(models.models))
    jobs: list[_Job] = []
    leading: list[int] = []
    segments = plan.characters[c].segments
    kinds = [vocabulary.actions[x.action].kind if x.action in vocabulary.actions else None for x in segments]
    for s, segment in enumerate(segments):
        _check(plan, c, s, vocabulary, models, points)
        if vocabulary.actions[segment.action].kind != "turn":
            if vocabulary.actions[segment.action].takes_object and segment.target is not None:
                jobs.append(approach_job(plan, c, s, models))
            jobs.append(_Job(s, segment, turns=leading))
            leading = []
            continue
        facing = segment.facing
        if facing is None:  # check_segment: a turn has a facing
            raise _segment_error(plan, c, s, "turn which way?")
        after_gait = bool(jobs) and vocabulary.actions[jobs[-1].segment.action].kind == "locomotion"
        walks_on = next((k for k in kinds[s + 1 :] if k != "turn"), None) == "locomotion"
        if on_the_spot and not (after_gait and walks_on):
            # A turn between two gaits shapes the first one's end; elsewhere the character
            # stands and turns (a walk's end heading cannot turn it around: "walk to A, then
            # turn around" asks 180 degrees of its last step).
            jobs.append(_Job(s, segment))
            continue
        if not jobs:
            leading.append(s)
            if facing.toward is not None:
                heading = _heading_toward(start, _place(facing.toward, points))
            else:
                heading += math.radians(float(facing.turn or 0.0))
            continue
        job = jobs[-1]
        if not after_gait:
            raise _segment_error(
                plan,
                c,
                s,
                "turning on the spot needs turn_left and turn_right models in the set: a turn "
                "shapes the walk or run before it, or the start heading when it comes first",
                models.actions,
            )
        job.turns.append(s)
        if facing.toward is not None:
            job.face, job.turn = facing.toward, 0.0
        else:
            job.turn += math.radians(float(facing.turn or 0.0))
    if not jobs:
        raise _segment_error(
            plan, c, 0, "nothing to play: turning in place needs a walk or run to turn in", models.actions
        )
    first = jobs[0].segment
    behind = first.target is not None and not _ahead(start, heading, _place(first.target, points))
    # Exactly N steps to a place behind turn within them (``steps_behind``).
    if on_the_spot and behind and vocabulary.actions[first.action].kind == "locomotion":
        toward = Segment("turn", facing=Facing(toward=first.target), span=first.span)
        jobs.insert(0, _Job(jobs[0].index, toward, implicit=True))
    return jobs, heading


def _turn_angle(job: _Job, points: Mapping[str, Point], at: Point, yaw: float) -> float:
    """Radians a turn job turns by from facing ``yaw`` at ``at`` (positive left)."""
    facing = job.segment.facing
    if facing is not None and facing.toward is not None:
        return math.remainder(_heading_toward(at, _place(facing.toward, points)) - yaw, 2.0 * math.pi)
    return math.radians(float(facing.turn if facing is not None and facing.turn is not None else 0.0))


@dataclass(frozen=True)
class _Request:
    """One ``generate`` call's constraints (radians; see ``generate`` for the rest)."""

    steps: int
    lead: str
    target: Point | None
    start: Point
    heading: float
    end_heading: float | None
    allow_unnatural: bool
    duration: float | None = None


def _generate(plan: Plan, c: int, job: _Job, model: DeformableModel, r: _Request) -> Generated:
    """The segment's motion; the model's refusals become CommandErrors at the segment."""
    try:
        return generate(
            model,
            knobs=_knobs(job.segment, model),
            steps=r.steps,
            lead=r.lead,
            to=r.target,
            end_heading_deg=math.degrees(r.end_heading) if r.end_heading is not None else None,
            start=r.start,
            start_heading_deg=math.degrees(r.heading),
            duration=r.duration,
            allow_unnatural=r.allow_unnatural,
        )
    except UnnaturalMotionError as exc:
        raise _segment_error(plan, c, job.index, f"{exc}") from exc
    except ModelError as exc:
        raise _segment_error(plan, c, job.index, f"{exc}") from exc


def _model_of(plan: Plan, c: int, job: _Job, models: ModelSet, vocabulary: Vocabulary) -> DeformableModel:
    """The model that plays the job's segment (a gesture's side picks among its models)."""
    segment = job.segment
    if vocabulary.actions[segment.action].kind == "locomotion":
        return models[segment.action]
    model, sides = model_for(models.models, segment.action, segment.side)
    if model is None:
        hand = f" with the {segment.side} hand" if segment.side else ""
        raise _segment_error(
            plan, c, job.index, f"the model set has no {segment.action!r}{hand}; it has sides {sides}", sides
        )
    if segment.target is not None and not vocabulary.actions[segment.action].takes_object:
        raise _segment_error(
            plan, c, job.index, f"{segment.action} happens where the character stands: walk there first"
        )
    return model


def _play_locomotion(
    plan: Plan,
    c: int,
    job: _Job,
    model: DeformableModel,
    points: Mapping[str, Point],
    lead: str,
    start: Point,
    heading: float,
    allow_unnatural: bool,
    others: int = 0,
) -> tuple[Generated, int]:
    """A walk or run segment: its steps (``others`` of them played by its opening and closing,
    ``standing_ends``), end point and end heading (turns folded in). Returns the motion and
    the segment's steps in all."""
    target = _place(job.segment.target, points) if job.segment.target is not None else None
    steps = _steps_for(job.segment, model, start, heading, target) - (others if job.segment.steps else 0)
    end_heading: float | None = None
    if job.face is not None and target is not None:
        end_heading = _heading_toward(target, _place(job.face, points)) + job.turn
    request = _Request(steps, lead, target, start, heading, None, allow_unnatural, job.segment.duration)
    if job.has_end_heading and end_heading is None:
        # The end heading depends on where or how this segment ends: play it once to see.
        trial = _generate(plan, c, job, model, replace(request, allow_unnatural=True))
        end_at, end_yaw = end_state(trial.motions[0], model)
        base = _heading_toward(end_at, _place(job.face, points)) if job.face is not None else end_yaw
        end_heading = base + job.turn
    request = replace(request, end_heading=end_heading)
    return _generate(plan, c, job, model, request), steps + others


def _play_action(
    plan: Plan,
    c: int,
    job: _Job,
    model: DeformableModel,
    start: Point,
    heading: float,
    allow_unnatural: bool,
) -> Generated:
    """A gesture or standing segment: whole units from standing to standing, repeated and
    time-scaled to the segment's repetitions and duration, where the character stands."""
    scale = next((k.scale for k in job.segment.knobs if k.name == "duration"), None)
    count, duration = repetitions_and_duration(job.segment, model, scale)
    try:
        return generate(
            model,
            cycles=count,
            duration=duration,
            start=start,
            start_heading_deg=math.degrees(heading),
            allow_unnatural=allow_unnatural,
        )
    except ModelError as exc:  # UnnaturalMotionError too
        one = model.duration()
        raise _segment_error(
            plan,
            c,
            job.index,
            f"{exc} (one {model.action} lasts {one:.1f} s here; {count} of them {count * one:.1f} s)",
        ) from exc


def _waves_for_a_duration(job: _Job, model: DeformableModel) -> bool:
    """Whether a gesture segment is a wave (or bye) given a duration alone: its strokes cycle."""
    segment = job.segment
    gesture = model.info.get("gesture", segment.action)
    return segment.duration is not None and segment.repetitions is None and gesture in STROKE_ACTIONS


def _wave_pieces(
    plan: Plan, c: int, job: _Job, model: DeformableModel, start: Point, heading: float
) -> list[Motion]:
    """A wave of the segment's duration (``wave_cycles``); its refusal at the segment."""
    assert job.segment.duration is not None
    try:
        return wave_for(model, float(job.segment.duration), start, math.degrees(heading))
    except ModelError as exc:
        raise _segment_error(plan, c, job.index, str(exc)) from exc


TURNED_START_STEPS = 3
"""Steps to a place off the heading played by the start turning toward it (its two landings)
and the close onto the idle, without a gait cycle between (``_play_short_walk``)."""
START_CONE_DEG = 45.0
"""A start-to-walk opens a walk to a place within this of straight ahead; its two steps go
straight on, so a place behind is walked to from the standing idle (measured: to (-2, -3)
from the origin facing +Z, 15 steps with the start and its U-turn)."""


def _off_heading(start: Point, heading: float, target: Point) -> float:
    """Radians (positive left) from ``heading`` to the bearing of ``target`` from ``start``."""
    return math.remainder(_heading_toward(start, target) - heading, 2.0 * math.pi)


def _ahead(start: Point, heading: float, target: Point) -> bool:
    """Whether ``target`` lies within ``START_CONE_DEG`` of the heading from ``start``."""
    return abs(math.degrees(_off_heading(start, heading, target))) <= START_CONE_DEG


def _one_kind_unnatural(quality: QualityReport | None, used: Sequence[DeformableModel]) -> bool:
    """Whether the whole output's report fails for a chain of one kind of action.

    A chain of gaits is judged as a whole against their takes. A chain that mixes gaits and
    gestures is not: the whole output's speed is an average no stretch moves at (a run at
    2.5 m/s and a bow at 0 read as 0.5 m/s), so its jerk is compared with slow takes the run
    is nothing like; there the segments' and the joins' own reports decide.
    """
    return quality is not None and not quality.natural and judged_as_whole(used)


def judged_as_whole(used: Sequence[DeformableModel]) -> bool:
    """Whether a chain of these pieces is one kind of action (all gaits, or none), so its whole
    output's report is a verdict (``_one_kind_unnatural``); otherwise its segments and joins decide."""
    return len({m.split_frame is not None for m in used}) == 1


SLOWING_STEPS = 2
"""Walking steps a run ends with before standing (the Bandai runs here all end in mid-stride:
stopping from 2-3 m/s in a blend slides the feet and jerks the pelvis, 1.5-1.7x its takes)."""


def _slowing_model(job: _Job, models: ModelSet, stops: bool, stands_after: bool) -> DeformableModel | None:
    """The walk a run to a place slows down with when the character stands after it."""
    segment = job.segment
    if segment.action != "run" or not stops or not stands_after or segment.target is None:
        return None
    if segment.steps is not None or job.has_end_heading:
        return None  # exactly N running steps, or a facing at the end: the run's own
    return models.models.get("walk")


def _play_run_then_walk(
    plan: Plan,
    c: int,
    job: _Job,
    run: DeformableModel,
    walk: DeformableModel,
    points: Mapping[str, Point],
    lead: str,
    start: Point,
    heading: float,
    allow_unnatural: bool,
) -> tuple[Generated, int, Generated] | None:
    """A run to a place that walks its last ``SLOWING_STEPS`` steps: the run ends that walk's
    mean distance short of the place, on the line from where it starts. None for a place too
    near to run to and then walk those steps (the run then stops in the join's blend)."""
    target = _place(job.segment.target, points) if job.segment.target is not None else start
    dx, dz = target[0] - start[0], target[1] - start[1]
    distance = math.hypot(dx, dz)
    stride = float(np.hypot(*(walk.shape()[-1, :2] - walk.shape()[0, :2])))  # one cycle: two steps
    short = stride * SLOWING_STEPS / 2.0
    if distance <= 2.0 * short:
        return None
    waypoint = (target[0] - dx / distance * short, target[1] - dz / distance * short)
    shortened = replace(job, segment=replace(job.segment, target=Target(position=waypoint)))
    ran, steps = _play_locomotion(plan, c, shortened, run, points, lead, start, heading, allow_unnatural)
    at, yaw = end_state(ran.motions[0], walk)
    last = replace(job, segment=replace(job.segment, action="walk", steps=SLOWING_STEPS, knobs=()))
    walk_lead = _lead_after(ran)
    walked, _ = _play_locomotion(
        plan, c, last, walk, points, walk_lead, at, yaw - first_frame_sway(walk, walk_lead), allow_unnatural
    )
    return ran, steps + SLOWING_STEPS, walked


TURN_AIM_ROUNDS = 3
"""Times a turn toward a place is re-aimed from where its pivots end (they drift up to half a
metre: aimed from the start, "face B" 2 m away missed by 9 degrees)."""


def _turn_toward(
    job: _Job, models: ModelSet, points: Mapping[str, Point], at: Point, yaw: float, allow_unnatural: bool
) -> tuple[float, list[TurnPiece]]:
    """The turn's angle and pivots; a turn toward a place is aimed from where it ends."""
    angle = _turn_angle(job, points, at, yaw)
    pieces = turn_on_the_spot(models.models, angle, at, yaw, allow_unnatural=True)
    facing = job.segment.facing
    place = facing.toward if facing is not None else None
    for _ in range(TURN_AIM_ROUNDS if place is not None else 0):
        if not pieces or place is None:
            break
        end, _ = end_state(pieces[-1].motion, pieces[-1].model)
        aimed = math.remainder(_heading_toward(end, _place(place, points)) - yaw, 2.0 * math.pi)
        if abs(aimed - angle) < math.radians(0.2):
            break
        angle, pieces = aimed, turn_on_the_spot(models.models, aimed, at, yaw, allow_unnatural=True)
    if not allow_unnatural:
        pieces = turn_on_the_spot(models.models, angle, at, yaw, allow_unnatural=False)
    return angle, pieces


def _lead_after_pivots(pieces: Sequence[TurnPiece]) -> str | None:
    """The foot that did not land last in a turn's pivots (None: no pivot stepped)."""
    for piece in reversed(pieces):
        plants = foot_plants(detect_contacts(piece.motion))
        if plants:
            return "left" if plants[-1][1] == "right" else "right"
    return None


def _turn_quality(motion: Motion | None, begin: int, pieces: Sequence[TurnPiece]) -> QualityReport | None:
    """A turn's report: its one pivot's, or for several the frames they play together."""
    if not pieces or motion is None:
        return None
    if len(pieces) == 1:
        return pieces[0].quality
    reference = pieces[0].model.quality_reference
    return quality_report([motion[begin:]], reference) if reference is not None else None


CLOSE_AIM_ROUNDS = 4
"""Times a turning start closed onto the idle is re-aimed from where the idle ends."""


def _turned_start_and_close(
    placed: Motion, start_model: DeformableModel, closing: DeformableModel, place: Point
) -> tuple[Motion, Motion]:
    """The whole start ``placed`` (standing in the world) turned toward ``place`` as it steps off
    (``first_step_turned``), and the idle that closes it with its pelvis on ``place``. The start
    ends on its last landing with the weight still behind the front foot: the idle stands on
    that foot (``_idle_on_front_foot``; placed at the pelvis, the front foot stepped back 20 cm,
    a fourth landing), so the start is aimed short of ``place`` and the join's blend carries
    the pelvis over the foot. (Eased to rest first, as one or two steps are, the blend then
    pushed the pelvis on from rest: 2.1x the takes' pelvis acceleration.)"""
    front = standing_foot(placed)  # it stands first, then steps last
    # How far the close carries the pelvis on (as the unturned start closes): aim that short.
    pelvis, _ = ops.pelvis_transforms(placed)
    closed, _ = ops.pelvis_transforms(_idle_on_front_foot(placed, closing, front)[-1:])
    carried = float(np.hypot(*(closed[0, [0, 2]] - pelvis[-1, [0, 2]])))
    away = np.asarray(place) - pelvis[0, [0, 2]]
    aim = np.asarray(place) - carried * away / max(float(np.hypot(*away)), 1e-9)
    for _ in range(CLOSE_AIM_ROUNDS):
        step = first_step_turned(placed, start_model, (aim[0], aim[1]), TURNED_START_STEPS, carried)
        stop = _idle_on_front_foot(step, closing, front)
        end, _ = ops.pelvis_transforms(stop[stop.n_frames - 1 :])
        miss = np.asarray(place) - end[0, [0, 2]]
        if float(np.hypot(*miss)) < 0.005:
            break
        aim = aim + miss
    return step, stop


def _idle_on_front_foot(step: Motion, closing: DeformableModel, side: str) -> Motion:
    """The idle placed where ``step`` ends (``standing_after``), moved over the ground so its
    ``side`` toe stands where the step's is at its last frame."""
    from motionmodel.core.kinematics import forward_kinematics

    stop = standing_after(step, closing)
    toe = closing.feet.toes[side] if closing.feet is not None else None
    if toe is None:
        return stop
    shift = forward_kinematics(step[step.n_frames - 1 :])[0, toe] - forward_kinematics(stop[:1])[0, toe]
    shift[1] = 0.0
    return ops.transform_motion(stop, 0.0, np.zeros(3), shift)


def _play_short_walk(
    plan: Plan,
    c: int,
    job: _Job,
    models: ModelSet,
    points: Mapping[str, Point],
    start: Point,
    heading: float,
    ends: str,
    allow_unnatural: bool,
) -> CharacterMotion:
    """A whole script of one or two steps to a place, or three to a place beyond
    ``START_CONE_DEG`` of the heading, standing to standing (``short_walks``, ``two_steps``).
    CommandError where it cannot be (no start model, a facing at the end, out of reach): the
    caller then plays it another way (``standing_ends.ENDS``). Within ``START_CONE_DEG`` the
    step starts facing ``heading`` and turns toward the place through the step
    (``first_step_to``); beyond it the steps step round on the standing toe
    (``first_step_turned``; three: the whole start and the close, ``_turned_start_and_close``)."""
    from motionmodel.semantics.describe import describe_segment

    segment = job.segment
    start_model = two_step_models(models.models, segment.action)
    closing = closing_model(models.models)
    turned = segment.target is not None and not _ahead(start, heading, _place(segment.target, points))
    if (
        ends != "start"
        or segment.steps is None
        or segment.steps not in (*short_walks.STEPS, *((TURNED_START_STEPS,) if turned else ()))
        or segment.target is None
        or job.has_end_heading
        or start_model is None
        or closing is None
    ):
        raise _segment_error(
            plan, c, job.index, f"{segment.steps} step(s) without a start model cannot start and stop"
        )
    try:
        settle = short_walks.settle_for(segment.steps, SETTLE_SECONDS)
        what = "one step" if segment.steps == 1 else "two steps"
        place = _place(segment.target, points)
        if _ahead(start, heading, place):
            step = first_step_to(start_model, start, place, heading, settle=settle, what=what)
        else:
            # Off to the side or behind: a step-turn on the standing toe (``turning_start``).
            placed = generate(
                start_model, start=start, start_heading_deg=math.degrees(heading), allow_unnatural=True
            ).motions[0]
            if segment.steps != TURNED_START_STEPS:
                placed = placed[: first_step(start_model, settle).n_frames]
                step = first_step_turned(placed, start_model, place, int(segment.steps))
            else:
                step, stop = _turned_start_and_close(placed, start_model, closing, place)
    except ModelError as exc:
        raise _segment_error(plan, c, job.index, str(exc)) from exc
    if segment.steps == TURNED_START_STEPS:
        # The whole start's two landings, and the close onto the idle the third.
        motion = join(step, stop, closing)
    else:
        stop = standing_after(step, closing)
        # The steps come to rest before the idle takes over (``short_walks.eased_out``); one
        # step stands in its split stance: a close would land the other foot too.
        step = short_walks.eased_out(step)
        motion = join(step, stop if short_walks.closes(segment.steps) else short_walks.held(step), closing)
    # Judged against the walk takes the start comes from: two steps average 0.35 m/s, and
    # the nearest in speed of the idle's takes are gestures standing still (9x calmer).
    reference = start_model.quality_reference
    step_report = (
        quality_report([step], start_model.quality_reference) if start_model.quality_reference else None
    )
    whole = quality_report([motion], reference) if reference is not None else None
    half = round(JOIN_WINDOW_SECONDS * motion.fps)
    frame = step.n_frames - 1
    window = motion[max(0, frame - half) : min(motion.n_frames, frame + half + 1)]
    label = describe_segment(segment, default_vocabulary(), "en")
    joins = (JoinQuality(frame, label, "stand", quality_report([window], reference) if reference else None),)
    failed = [p for j in joins if j.quality is not None for p in j.quality.problems]
    failed += step_report.problems if step_report is not None else []
    if failed and not allow_unnatural:
        raise _segment_error(
            plan, c, job.index, f"{segment.steps} step(s) would not move like the takes: " + "; ".join(failed)
        )
    entry = TimelineEntry(
        label, segment.action, 0, motion.n_frames - 1, segment.steps, step_report, segment.span
    )
    name = plan.characters[c].name
    return CharacterMotion(name, motion.with_arrays(name=name or "character"), (entry,), whole, joins)


def _play_character(
    plan: Plan,
    c: int,
    models: ModelSet,
    points: Mapping[str, Point],
    start: Point,
    heading: float,
    allow_unnatural: bool,
    ends: str = "start",
    heights: Mapping[str, float] | None = None,
    *,
    turning_start: bool = True,
    split_turn: bool = False,
) -> CharacterMotion:
    from motionmodel.semantics.describe import describe_segment

    vocabulary = default_vocabulary()
    segments = plan.characters[c].segments
    jobs, heading = _jobs(plan, c, models, points, start, heading)
    target = jobs[-1].segment.target
    facing_off = (  # how far off the first heading the last place lies (``_reach_after_turn``)
        math.remainder(_heading_toward(start, _place(target, points)) - heading, 2.0 * math.pi)
        if target is not None
        else 0.0
    )
    # One or two steps, also to a place behind (the turn toward it is the step's own), and
    # three there (the turning start and the close).
    walk = jobs[1] if len(jobs) == 2 and jobs[0].implicit and turning_start else jobs[0]
    first = walk.segment
    turned_three = walk is not jobs[0] and first.steps == TURNED_START_STEPS
    short = first.steps in short_walks.STEPS or turned_three  # played from the start model alone
    alone = len(jobs) == 1 or walk is not jobs[0]
    if alone and short and ends != "none" and vocabulary.actions[first.action].kind == "locomotion":
        return _play_short_walk(plan, c, walk, models, points, start, heading, ends, allow_unnatural)
    first = jobs[0].segment
    motion: Motion | None = None
    previous: Generated | None = None
    timeline: list[TimelineEntry] = []
    used: list[DeformableModel] = []  # the model of every piece played, in order
    labels: list[str] = []  # and its label, for the joins
    join_frames: list[tuple[int, int]] = []  # (frame, index of the piece after it)
    kinds = [vocabulary.actions[j.segment.action].kind for j in jobs]
    # ends: "start" opens a first gait with its start model, "stand" with the standing idle,
    # "none" plays gaits from and to mid-stride (``standing_ends``)
    can_close = ends != "none" and closing_model(models.models) is not None
    # A gait closes standing where the character then stands: at the end, or before an action
    # done standing (turning on the spot, a gesture), whose unit begins from a standing pose.
    closing_at = {
        i
        for i, k in enumerate(kinds)
        if can_close and k == "locomotion" and (i == len(kinds) - 1 or kinds[i + 1] in BEGINS_STANDING)
    }
    already = 0  # steps the opening played of the first segment's
    single: QualityReport | None = None  # the last segment's own report
    opener = None
    if kinds[0] == "locomotion" and ends != "none":
        first = jobs[0].segment
        left = first.steps - (CLOSING_STEPS if 0 in closing_at else 0) if first.steps else None
        straight = first.target is None or start_bend.bends_toward(
            start, heading, _place(first.target, points)
        )
        opener = opening_model(models.models, first.action, left, ends == "start" and straight)
    if opener is not None:
        played = generate(opener, start=start, start_heading_deg=math.degrees(heading), allow_unnatural=True)
        motion, previous = played.motions[0], played
        if is_start(opener) and jobs[0].segment.target is not None:
            # Heading for the place from the first step (``start_bend``), not turning after it.
            angle = start_bend.bend_angle(start, heading, _place(jobs[0].segment.target, points))
            motion = start_bend.bent_start(motion, opener, angle)
        used.append(opener)
        labels.append("start to " + jobs[0].segment.action if is_start(opener) else "stand")
        already = start_strikes(opener) if is_start(opener) else 0

    def add(piece: Motion, model: DeformableModel, label: str) -> int:
        """Join ``piece`` on; the frame it begins at."""
        nonlocal motion
        begin = 0 if motion is None else motion.n_frames - 1
        if motion is not None:
            join_frames.append((begin, len(used)))
        motion = piece if motion is None else join(motion, piece, model)
        used.append(model)
        labels.append(label)
        return begin

    def slow_the_stop(begin: int, joined_at: int | None = None) -> int:
        """Slow the stop into standing that joins at ``joined_at`` (default ``begin``) over the
        last stride (``slowing_stop``), moving the joins and the timeline with it; ``begin``
        in the output's frames."""
        nonlocal motion
        assert motion is not None
        motion, to_output = slowed_stop(motion, begin if joined_at is None else joined_at, model)
        join_frames[:] = [(to_output(f), k) for f, k in join_frames]
        timeline[:] = [
            replace(e, start_frame=to_output(e.start_frame), end_frame=to_output(e.end_frame))
            for e in timeline
        ]
        return to_output(begin)

    turned_from: int | None = None  # where an implicit turn began: its gait's entry starts there
    turned_steps = 0  # the implicit turn's landings, among its gait's steps (``steps_behind``)
    turn_lead: str | None = None  # the foot a gait after a turn swings first
    # The start turns toward a place behind as it steps off, not on the spot (``steps_behind``).
    start_turns = bool(
        turning_start
        and jobs[0].implicit
        and ends == "start"
        and models.models.get(jobs[1].segment.action + START_SUFFIX)
    )
    for i, job in enumerate(jobs):
        if kinds[i] == "turn" and job.implicit and start_turns:
            turned_from = 0  # the turning start opens its gait's entry
            continue
        if kinds[i] == "turn":
            some_turn = next(iter(turn_models(models.models).values()))
            at, yaw = (start, heading) if motion is None else end_state(motion, some_turn)
            try:
                angle, pieces = _turn_toward(job, models, points, at, yaw, allow_unnatural)
            except ModelError as exc:  # UnnaturalMotionError too
                raise _segment_error(plan, c, job.index, str(exc)) from exc
            begin = 0 if motion is None else motion.n_frames - 1
            label = describe_segment(job.segment, vocabulary, "en")
            for piece in pieces:
                add(
                    piece.motion, piece.model, f"{label}: turning toward the place" if job.implicit else label
                )
            heading, previous = yaw + angle, None
            turn_lead = _lead_after_pivots(pieces)
            end = begin if motion is None else motion.n_frames - 1
            turn_quality = _turn_quality(motion, begin, pieces)
            single = turn_quality
            if job.implicit:
                turned_from, turned_steps = begin, turn_landings(motion, begin) if motion is not None else 0
                continue
            timeline.append(
                TimelineEntry(label, job.segment.action, begin, end, None, turn_quality, job.segment.span)
            )
            continue
        model = _model_of(plan, c, job, models, vocabulary)
        after_turn = i == 1 and jobs[0].implicit and (motion is not None or start_turns)
        start_model = models.models.get(job.segment.action + START_SUFFIX)
        split = None
        if after_turn and job.segment.steps is not None:
            strikes = start_strikes(start_model) if start_model is not None and ends == "start" else None
            closes = CLOSING_STEPS if i in closing_at else 0
            try:
                split = split_steps(job.segment.steps, turned_steps, strikes, closes, start_turns=start_turns)
            except ModelError as exc:
                raise _segment_error(plan, c, job.index, str(exc)) from exc
            if motion is not None:  # turned on the spot (a turning start reaches as it walks off)
                turned_at, _ = end_state(motion, model)
                _reach_after_turn(plan, c, job, models, points, turned_at, turned_steps, ends, facing_off)
        if after_turn and ends == "start" and start_model is not None and (split is None or split.started):
            # Facing the place now (or turning the rest of the way toward it as it starts, when
            # ``start_turns``): start to walk from standing, as a walk straight on does.
            if motion is None:
                at, yaw, sway = start, heading, 0.0
            else:
                at, yaw = end_state(motion, start_model)
                sway = first_frame_sway(start_model, "right")
            played = generate(
                start_model, start=at, start_heading_deg=math.degrees(yaw - sway), allow_unnatural=True
            )
            first_steps = played.motions[0]
            if start_turns and job.segment.target is not None and split is not None:
                # The start reaches as far as leaves the gait's own steps what they can walk.
                place = _place(job.segment.target, points)
                rest = steps_walkable(model, split.counted - (CLOSING_STEPS if i in closing_at else 0))
                first_steps = start_toward(first_steps, start_model, yaw, place, rest, split=split_turn)
            add(first_steps, start_model, "start to " + job.segment.action)
            previous, turn_lead = played, None
        lead = turn_lead if previous is None and turn_lead is not None else _lead_after(previous)
        turn_lead = None
        if motion is not None:
            start, last_yaw = end_state(motion, model)
            heading = last_yaw - first_frame_sway(model, lead)
        if job.approach is not None:
            placed = place_approach(plan, c, job, jobs[i + 1], models, points, start, heading)
            if placed is None:
                continue  # already standing where the hand reaches the object
            job = placed
        steps: int | None = None
        label = describe_segment(job.segment, vocabulary, "en")
        object_taken = vocabulary.actions[job.segment.action].takes_object and job.segment.target is not None
        stops = i == len(jobs) - 1 or kinds[i + 1] != "locomotion"
        slowing = _slowing_model(
            job, models, stops, closing_model(models.models) is not None or i < len(jobs) - 1
        )
        slowed = None
        if kinds[i] == "locomotion" and slowing is not None:
            slowed = _play_run_then_walk(
                plan, c, job, model, slowing, points, lead, start, heading, allow_unnatural
            )
        if slowed is not None and slowing is not None:
            result, steps, slow = slowed
            steps += CLOSING_STEPS if i in closing_at else 0
            begin = add(result.motions[0], model, label)
            add(slow.motions[0], slowing, f"{label}: walking the last steps")
        elif kinds[i] == "locomotion":
            others = (already if i == 0 else 0) + (CLOSING_STEPS if i in closing_at else 0)
            others += split.turned + split.started if split is not None else 0
            try:
                result, steps = _play_locomotion(
                    plan, c, job, model, points, lead, start, heading, allow_unnatural, others
                )
            except CommandError as exc:
                if split is None:
                    raise
                closes = CLOSING_STEPS if i in closing_at else 0
                raise _segment_error(plan, c, job.index, split.explained(closes, exc.message)) from exc
            begin = add(result.motions[0], model, label)
        elif _waves_for_a_duration(job, model):
            wave_parts = _wave_pieces(plan, c, job, model, start, heading)
            # Joined at its strokes first and judged alone, as a gesture's own unit is: the
            # join onto a walk before it is the join's report's.
            waved = wave_parts[0]
            for part in wave_parts[1:]:
                waved = join(waved, part, model)
            report = quality_report([waved], model.quality_reference) if model.quality_reference else None
            begin = add(waved, model, label)
            if report is not None and not report.natural and not allow_unnatural:
                raise _segment_error(
                    plan,
                    c,
                    job.index,
                    "the wave would not move like the takes: " + "; ".join(report.problems),
                )
            result = Generated([waved], [], quality=report)
        else:
            result = _play_action(plan, c, job, model, start, heading, allow_unnatural)
            begin = add(result.motions[0], model, label)
            if object_taken:
                assert motion is not None
                motion = reach_for_object(plan, c, job, model, motion, begin, points, heights)
        # A gait that did not close standing stops into this gesture's standing start, slowed;
        # not a gesture given a duration (slowing would lengthen it: its join stops the gait).
        unclosed = i > 0 and kinds[i - 1] == "locomotion" and i - 1 not in closing_at
        if unclosed and kinds[i] != "locomotion" and not object_taken and job.segment.duration is None:
            begin = slow_the_stop(begin)
        if i == 0:
            begin = 0  # the opening belongs to the first segment
        elif turned_from is not None:
            begin, turned_from = turned_from, None  # and so does the turn toward its place
        single = result.quality
        previous = result
        closing = closing_model(models.models) if i in closing_at else None
        if closing is not None:
            assert motion is not None
            begin = slow_the_stop(begin, add(standing_after(motion, closing), closing, "stand"))
        assert motion is not None
        entry_frames = (begin, motion.n_frames - 1)
        asked = job.segment.steps if i == 1 and jobs[0].implicit else None
        if asked is not None and (landed := turn_landings(motion[: entry_frames[1] + 1], 0)) != asked:
            # A turn toward a place behind (as the walk starts, or on the spot, whose joins add
            # or merge landings) moves where the feet land: count them as the output's steps are.
            way = "turning as it starts" if start_turns else "turning on the spot first"
            raise _segment_error(plan, c, job.index, f"{way}, the walk lands {landed} steps, not {asked}")
        for s in sorted([job.index, *job.turns]):
            segment = job.segment if job.approach is not None and s == job.index else segments[s]
            is_turn = s != job.index
            timeline.append(
                TimelineEntry(
                    label=describe_segment(segment, vocabulary, "en"),
                    action=segment.action,
                    start_frame=entry_frames[0],
                    end_frame=entry_frames[1],
                    steps=None if is_turn else steps,
                    quality=None if is_turn else result.quality,
                    span=segment.span,
                )
            )
    assert motion is not None
    joins: list[JoinQuality] = []
    if len(used) == 1:
        # One segment: the whole output is the segment's, and so is its report.
        quality = single
    else:
        reference = chain_reference({m.action: m for m in used}.values())
        quality = quality_report([motion], reference) if reference is not None else None
        half = round(JOIN_WINDOW_SECONDS * motion.fps)
        for frame, k in join_frames:
            lo = max(0, frame - half)
            window = motion[lo : min(motion.n_frames, frame + half + 1)]
            local = join_reference(used[k - 1], used[k], window, frame - lo)
            report = quality_report([window], local) if local is not None else None
            joins.append(JoinQuality(frame, labels[k - 1], labels[k], report))
    failed = [(j, j.quality) for j in joins if j.quality is not None and not j.quality.natural]
    # A turning start is judged over the whole output as well: its pivot is where feet may slide.
    turned_badly = start_turns and quality is not None and not quality.natural
    if (
        not allow_unnatural
        and len(used) > 1
        and (failed or turned_badly or _one_kind_unnatural(quality, used))
    ):
        # Every segment passed on its own, so the joins are at fault: point at the whole chain.
        opening, last = segments[jobs[0].index], segments[-1]
        problems = [
            f"at frame {j.frame} ({j.before} -> {j.after}): {p}" for j, q in failed for p in q.problems
        ]
        if not failed and quality is not None:
            problems = quality.problems
        message = "the joined motion would not move like the training takes: " + "; ".join(problems)
        if opening.span is not None and last.span is not None:
            lo, hi = opening.span[0], last.span[1]
            word = plan.script[lo:hi] if plan.script is not None else None
            raise CommandError(message, offset=lo, end=hi, word=word)
        raise CommandError(message, path=f"/characters/{c}")
    name = plan.characters[c].name
    return CharacterMotion(
        name,
        motion.with_arrays(name=name or "character"),
        tuple(timeline),
        quality,
        tuple(joins),
        judged_as_whole=judged_as_whole(used),
    )


def _turn_toward_first_place(
    plan: Plan, c: int, models: ModelSet, points: Mapping[str, Point], start: Point, heading: float
) -> float | None:
    """Radians off ``heading`` of the place the character's first gait turns toward first
    (beyond ``START_CONE_DEG``: ``_jobs``), or None when it turns toward none."""
    try:
        jobs, heading = _jobs(plan, c, models, points, start, heading)
    except CommandError:
        return None  # every way of playing it refuses the same
    target = jobs[1].segment.target if jobs[0].implicit else None
    if target is None:
        return None
    return math.remainder(_heading_toward(start, _place(target, points)) - heading, 2.0 * math.pi)


def plan_motion(
    plan: Plan,
    models: ModelSet,
    *,
    points: Mapping[str, Sequence[float]] | None = None,
    start: Sequence[float] | Mapping[str | None, Sequence[float]] = (0.0, 0.0),
    heading: float | Mapping[str | None, float] = 0.0,
    allow_unnatural: bool = False,
) -> PlannedMotion:
    """One motion per character of ``plan``.

    Parameters
    ----------
    plan : from `parse` or `Plan.from_json`
    models : the actions that can play
    points : the scene's named points, name -> (x, z) metres, or (x, y, z) for an object y
        above the ground (a pick-up reaches it at that height; a gait goes to its (x, z))
    start : (x, z) metres where the pelvis starts: one point (the first character's; others
        stand ``CHARACTER_SPACING_M`` apart along +X), or character name -> point
    heading : degrees the character first faces (0 faces +Z, 90 faces +X), one or per name
    allow_unnatural : keep segments and joins whose quality report fails

    Raises
    ------
    CommandError
        an action without a model, an unknown point, an unreachable target (the model's words
        on what is reachable) or an unnatural result, at the segment's offsets in the script
        (or its JSON path for a plan without spans)
    """
    scene: dict[str, Point] = {}
    heights: dict[str, float] = {}  # an object's height above the ground, where a point gives one
    for name, p in (points or {}).items():
        values = [float(v) for v in p]
        if len(values) not in (2, 3) or not all(math.isfinite(v) for v in values):
            raise CommandError(
                f"point {name!r} must be two finite numbers (x, z) in metres, or three (x, y, z) for an "
                f"object y above the ground, got {p!r}"
            )
        scene[name] = (values[0], values[-1])
        if len(values) == 3:
            heights[name] = values[1]
    out = []
    for c, character in enumerate(plan.characters):
        if isinstance(start, Mapping):
            s0 = start.get(character.name, (CHARACTER_SPACING_M * c, 0.0))
        else:
            s0 = (float(start[0]) + CHARACTER_SPACING_M * c, float(start[1]))
        h0 = heading.get(character.name, 0.0) if isinstance(heading, Mapping) else heading
        point = (float(s0[0]), float(s0[1]))
        h = math.radians(float(h0))
        segments = plan.characters[c].segments
        tries = [e for e in ENDS if e == "none" or standing_ends_apply(segments, models.models, e)]
        if "stand" in tries:
            # A set that can stand begins and ends its characters standing, or refuses with the
            # standing way's reason: "run six steps to A" 7 m away played mid-stride from the
            # first frame, the character already running where it appeared.
            tries = [e for e in tries if e != "none"]
        plain = _plain_steps_to(plan, c, models, scene)
        if plain is not None and steps_reach.standing_reach(models.models, plain.action, 1) is not None:
            # N steps to a place start and end standing (the set can stand: no mid-stride way
            # above), or are refused with their reach (``steps_reach``).
            place = _place(plain.target, scene)  # type: ignore[arg-type]
            reach = steps_reach.standing_reach(models.models, plain.action, int(plain.steps or 0))
            far = steps_reach.distance(point, place)
            off_deg = abs(math.degrees(_off_heading(point, h, place)))
            # Up to the side the steps reach as far as straight on: a place there is walked to
            # by the start turning toward it as it steps off (``turning_start``). Behind, the
            # turn takes some of them (``steps_behind``). One or two steps off the heading step
            # round on the standing foot instead and state their reach toward the place
            # (``_play_short_walk``), nearer than this one. (Three there also would: their reach
            # toward it, 0.85-1.46 m with the benchmark's models, is wider than straight on,
            # 0.79-1.10, but at 1.37 m the pelvis jerks 1.31x the takes: held to straight on.)
            round_the_foot = off_deg > START_CONE_DEG and plain.steps in short_walks.STEPS
            if reach is not None and off_deg <= SIDE_DEG and not round_the_foot and not reach.covers(far):
                raise _segment_error(plan, c, 0, reach.refusal(far))
            if reach is not None and off_deg <= START_CONE_DEG:
                # Each way plays its own band: the idle's steps start from rest, so it never
                # walks as far as the start does (``StepsReach.ends_for``).
                way = reach.ends_for(far)
                tries = [e for e in tries if way is None or e == way] or tries
        # A place behind: the start turning as it steps off, else the turn on the spot before it.
        off = _turn_toward_first_place(plan, c, models, scene, point, h)
        behind = off is not None
        # Behind, the turning start first turns over both its steps (calmer), then over its first.
        ways = ((True, True), (True, False), (False, False))
        attempts = [(e, *way) for e in tries for way in (ways if e == "start" and behind else ways[1:2])]
        refusal: CommandError | None = None
        for ends, turning, split in attempts:
            try:
                played = _play_character(
                    plan,
                    c,
                    models,
                    scene,
                    point,
                    h,
                    allow_unnatural,
                    ends,
                    heights,
                    turning_start=turning,
                    split_turn=split,
                )
                break
            except CommandError as exc:
                # A start walks two steps straight on, a closing takes one step and moves no
                # further: a target behind, or one step or two to A, may be reachable only with
                # less of them (``standing_ends``). When none plays, the preferred way's reason
                # is the one to give (the last resort's is about playing mid-stride).
                refusal = refusal or exc
        else:
            assert refusal is not None
            raise refusal
        out.append(replace(played, ends=ends))
    return PlannedMotion(plan, tuple(out))


def _plain_steps_to(plan: Plan, c: int, models: ModelSet, points: Mapping[str, Point]) -> Segment | None:
    """The character's first segment when it is a plain "walk N steps to A" (no manner,
    duration or facing) of a gait in the set to a known place, and the character stands after
    it (the script ends there, or goes on with an action done standing), else None: the
    scripts whose steps from standing to standing have a reach (``steps_reach``)."""
    segments = plan.characters[c].segments
    vocabulary = default_vocabulary()
    after = vocabulary.actions.get(segments[1].action) if len(segments) > 1 else None
    if len(segments) > 1 and (after is None or after.kind not in BEGINS_STANDING):
        return None
    segment = segments[0]
    words = vocabulary.actions.get(segment.action)
    plain = not segment.knobs and segment.duration is None and segment.facing is None
    if words is None or words.kind != "locomotion" or segment.steps is None or not plain:
        return None
    if segment.action not in models.models or segment.target is None:
        return None  # the plan check's to refuse, with what the set plays
    if segment.target.point is not None and segment.target.point not in points:
        return None
    return segment


SIDE_DEG = 90.5
"""How far off the heading a place to the side may lie (90 degrees, and a point written to the
millimetre there)."""


def _reach_after_turn(
    plan: Plan,
    c: int,
    job: _Job,
    models: ModelSet,
    points: Mapping[str, Point],
    at: Point,
    turned: int,
    ends: str,
    off: float,
) -> None:
    """For a plain "walk N steps to A" that turned toward A on the spot first (``turned`` of its
    steps), a CommandError when the steps left cannot reach A from where the turn ends (with
    their reach), or reach it only the other way than ``ends`` (the caller then tries that).
    Only for a place to the side (``off``, radians from the heading the character first faced,
    at most ``SIDE_DEG``): behind is ``steps_behind``'s."""
    if _plain_steps_to(plan, c, models, points) is None or job.segment.steps is None:
        return
    if abs(math.degrees(off)) > SIDE_DEG:
        return
    left = int(job.segment.steps) - turned
    reach = steps_reach.standing_reach(models.models, job.segment.action, left) if left >= 1 else None
    if reach is None:
        return  # too few left: ``split_steps`` says how many the turn took
    far = steps_reach.distance(at, _place(job.segment.target, points))  # type: ignore[arg-type]
    turning = f"turning toward the place on the spot takes {turned} of the {job.segment.steps} steps; "
    if not reach.covers(far):
        raise _segment_error(
            plan, c, job.index, turning + reach.refusal(far).replace("the character stands", "the turn ends")
        )
    way = reach.ends_for(far)
    if way is not None and way != ends:
        opening = "the start-to-walk" if way == "start" else "the standing idle"
        raise _segment_error(plan, c, job.index, f"{turning}the {left} left walk {far:.2f} m from {opening}")


# -- picking up an object at a place (the geometry and the reach: ``semantics.pickup``) --------

REACH_TOLERANCE_M = 0.05
"""How near the object the hand must be at the grasp: the issue's 5 cm."""


def approach_job(plan: Plan, c: int, s: int, models: ModelSet) -> _Job:
    """The walk before "pick up the object at B" (segment ``s``), to be placed once the
    character's position is known (``place_approach``)."""
    segment = plan.characters[c].segments[s]
    if "walk" not in models.models:
        raise _segment_error(
            plan,
            c,
            s,
            f"{segment.action} at a place walks there first: the model set has no walk",
            models.actions,
        )
    return _Job(s, Segment("walk", target=segment.target, span=segment.span), approach=segment.target)


def place_approach(
    plan: Plan,
    c: int,
    job: _Job,
    pick: _Job,
    models: ModelSet,
    points: Mapping[str, Point],
    start: Point,
    heading: float,
) -> _Job | None:
    """The approach walk to the stance for the pick-up ``pick``: facing the way from ``start``
    to the object, where the take's hand lands on it. None when the character already stands
    near enough for the reach to make up the rest (``pickup.NEAR_M``), after another segment."""
    from motionmodel.semantics import pickup

    model = _model_of(plan, c, pick, models, default_vocabulary())
    grasp = pickup.grasp_of(model)
    assert job.approach is not None
    place = _place(job.approach, points)
    if job.index != 0 and pickup.hand_miss(grasp, start, heading, place) < pickup.NEAR_M:
        return None
    facing = _heading_toward(start, place)
    at = pickup.stance(grasp, place, facing)
    walk = replace(job.segment, target=Target(position=(round(at[0], 4), round(at[1], 4))))
    # Facing the object from the stance is facing the approach turned by the hand's angle.
    return replace(job, segment=walk, face=Target(position=place), turn=-pickup.reach_angle(grasp))


def reach_for_object(
    plan: Plan,
    c: int,
    job: _Job,
    model: DeformableModel,
    motion: Motion,
    begin: int,
    points: Mapping[str, Point],
    heights: Mapping[str, float] | None = None,
) -> Motion:
    """``motion`` (ending with the pick-up that begins at frame ``begin``) with the reaching
    hand on the object at the pick-up's grasp: at the point's height (``heights``, metres
    above the ground), else at the take's grasp height; a CommandError when the arm cannot
    reach it (for an object at a height, with the heights the hand reaches from there)."""
    from motionmodel.analysis.semantic_keyframes import body_tracks, grasps
    from motionmodel.semantics import pickup

    grasp = pickup.grasp_of(model)
    assert job.segment.target is not None
    height = job.segment.target.height
    if job.segment.target.point is not None:
        height = (heights or {}).get(job.segment.target.point)
    place = _place(job.segment.target, points)
    target = pickup.object_point(grasp, place, height)
    found = [g for g in grasps(body_tracks(motion[begin:])) if g.side in (grasp.side, "both")]
    if not found:
        raise _segment_error(plan, c, job.index, f"the {model.action} played shows no grasp to place")
    frame = begin + min(found, key=lambda g: g.value).frame
    if height is not None:
        lo, hi = pickup.reachable_heights(motion, grasp, frame, begin, place, REACH_TOLERANCE_M)
        if not lo <= height <= hi:
            reach = f"objects {lo:.2f}-{hi:.2f} m above the ground" if lo <= hi else "no height"
            raise _segment_error(
                plan,
                c,
                job.index,
                f"the object is {height:.2f} m above the ground: from where the walk ends the "
                f"{model.action} reaches {reach} (its hand no higher than its crouching shoulder)",
            )
    out = pickup.reach_object(motion, grasp, frame, begin, motion.n_frames - 1, target)
    miss = float(np.linalg.norm(pickup.hand_at(out, grasp, frame) - target))
    if miss > REACH_TOLERANCE_M:
        raise _segment_error(
            plan,
            c,
            job.index,
            f"the hand cannot reach the object from where the walk ends: {100 * miss:.0f} cm short "
            f"at the grasp (allowed {100 * REACH_TOLERANCE_M:.0f} cm)",
        )
    return out
