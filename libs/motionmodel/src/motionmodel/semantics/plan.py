"""The typed plan a command script becomes: characters, their segments, and the JSON form of both.

A plan is what the planner consumes and what a client may send instead of a script. Equality
ignores where a segment came from in the script (``span``), so "walk four steps to A" and
"走四步到达点A" give equal plans.
"""

from __future__ import annotations

import json
import math
from collections.abc import Collection
from dataclasses import dataclass, field
from typing import Any

from motionmodel.errors import CommandError
from motionmodel.semantics.vocabulary import SIDES, Vocabulary, default_vocabulary

PLAN_VERSION = 1
MAX_STEPS = 100
MAX_REPETITIONS = 50
MAX_DURATION_S = 600.0
MAX_TURN_DEG = 360.0
MAX_COORDINATE_M = 1e4


@dataclass(frozen=True)
class Target:
    """A place: a named point of the request's scene, or a world (x, z) position in metres;
    ``height``: an object's height above the ground at the position (to pick up), metres."""

    point: str | None = None
    position: tuple[float, float] | None = None
    height: float | None = None


@dataclass(frozen=True)
class Facing:
    """Where a character ends up facing: toward a place, or turned by ``turn`` degrees
    (positive is to the left, counter-clockwise seen from above with Y up)."""

    toward: Target | None = None
    turn: float | None = None


@dataclass(frozen=True)
class Knob:
    """A named knob of the action's model: ``scale`` times the model's mean attribute, or an
    absolute ``value`` in the knob's unit (m/s for speed, m for stride, ...)."""

    name: str
    scale: float | None = None
    value: float | None = None


@dataclass(frozen=True)
class Segment:
    """One action of one character.

    Attributes
    ----------
    action : the vocabulary's action name ("walk", "wave", "turn", ...)
    steps : exactly this many foot plants (locomotion only)
    target : where the pelvis ends (locomotion), or where the action happens (a gesture)
    facing : the facing at the end (a turn's whole content; optional elsewhere)
    knobs : model knobs, sorted by name
    duration : seconds the segment lasts
    repetitions : how many times a gesture is done
    side : which hand (or foot, for a kick): "left", "right" or "both"
    span : (start, end) character offsets of the segment in its script; not compared
    """

    action: str
    steps: int | None = None
    target: Target | None = None
    facing: Facing | None = None
    knobs: tuple[Knob, ...] = ()
    duration: float | None = None
    repetitions: int | None = None
    side: str | None = None
    span: tuple[int, int] | None = field(default=None, compare=False)


@dataclass(frozen=True)
class CharacterPlan:
    """The segments of one character, in order; ``name`` is None for a script's only, unnamed character."""

    name: str | None
    segments: tuple[Segment, ...]


@dataclass(frozen=True)
class Plan:
    """A whole command: one plan per character. ``script`` (not compared) is the text it came from."""

    characters: tuple[CharacterPlan, ...]
    script: str | None = field(default=None, compare=False)

    def to_dict(self) -> dict[str, Any]:
        return plan_to_dict(self)

    def to_json(self) -> str:
        return json.dumps(plan_to_dict(self), ensure_ascii=False)

    @classmethod
    def from_dict(cls, data: Any, **kwargs: Any) -> Plan:
        return plan_from_dict(data, **kwargs)

    @classmethod
    def from_json(cls, text: str, **kwargs: Any) -> Plan:
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise CommandError(
                f"the plan is not JSON: {exc.msg} at line {exc.lineno}, column {exc.colno}"
            ) from exc
        return plan_from_dict(data, **kwargs)


# ---------------------------------------------------------------- checks shared with the parser


class SegmentProblem(Exception):
    """A rule a segment breaks, naming the field at fault (the parser maps it to the word)."""

    def __init__(self, field_name: str, message: str, expected: tuple[str, ...] = ()) -> None:
        super().__init__(message)
        self.field_name = field_name
        self.message = message
        self.expected = expected


def check_target(target: Target, points: Collection[str] | None, field_name: str) -> None:
    if (target.point is None) == (target.position is None):
        raise SegmentProblem(field_name, "a place is either a named point or a position, not both or neither")
    if target.point is not None and points is not None and target.point not in points:
        raise SegmentProblem(
            field_name, f"the scene has no point {target.point!r}", tuple(sorted(points)) or ("(no points)",)
        )
    if target.position is not None and not all(
        math.isfinite(v) and abs(v) <= MAX_COORDINATE_M for v in target.position
    ):
        raise SegmentProblem(field_name, f"a position must be finite metres within {MAX_COORDINATE_M:g} m")
    height = target.height
    if height is not None and (target.position is None or not 0.0 <= height <= MAX_COORDINATE_M):
        raise SegmentProblem(
            field_name, "a height is finite metres above the ground (0 or more) at a position"
        )


def check_segment(
    segment: Segment,
    vocabulary: Vocabulary,
    actions: Collection[str] | None = None,
    points: Collection[str] | None = None,
) -> None:
    """Raise `SegmentProblem` if ``segment`` is not a plan anyone can carry out.

    ``actions`` are the actions the model set can play (None: the whole vocabulary) and
    ``points`` the scene's named points (None: any name).
    """
    a = segment.action
    if a not in vocabulary.actions:
        raise SegmentProblem("action", f"unknown action {a!r}", tuple(vocabulary.actions))
    if actions is not None and a not in actions:
        raise SegmentProblem("action", f"the model set has no {a!r} model", tuple(sorted(actions)))
    words = vocabulary.actions[a]
    kind = words.kind
    shown = words.en[0]
    if segment.steps is not None:
        if kind != "locomotion":
            raise SegmentProblem("steps", f"{shown!r} takes no steps; only walking and running do")
        if not 1 <= segment.steps <= MAX_STEPS:
            raise SegmentProblem("steps", f"a step count must be between 1 and {MAX_STEPS}")
    if segment.repetitions is not None:
        if kind != "gesture":
            raise SegmentProblem("repetitions", f"{shown!r} is not repeated; give steps or a duration")
        if not 1 <= segment.repetitions <= MAX_REPETITIONS:
            raise SegmentProblem("repetitions", f"repetitions must be between 1 and {MAX_REPETITIONS}")
    if segment.duration is not None and not 0 < segment.duration <= MAX_DURATION_S:
        raise SegmentProblem("duration", f"a duration must be above 0 and at most {MAX_DURATION_S:g} s")
    if segment.side is not None:
        if segment.side not in SIDES:
            raise SegmentProblem("side", f"a side is one of {', '.join(SIDES)}")
        if segment.side not in words.sides:
            choice = f"only {', '.join(words.sides)}" if words.sides else "no side"
            raise SegmentProblem("side", f"{shown!r} takes {choice}, not {segment.side!r}", words.sides)
    if segment.target is not None:
        if kind in ("turn", "stand"):
            raise SegmentProblem("target", f"{shown!r} happens where the character is; walk there first")
        check_target(segment.target, points, "target")
        if segment.target.height is not None and not words.takes_object:
            raise SegmentProblem(
                "target", f"{shown!r} goes to a place on the ground [x, z]: a height [x, y, z] is an object's"
            )
    facing = segment.facing
    if facing is not None:
        if (facing.toward is None) == (facing.turn is None):
            raise SegmentProblem("facing", "a facing is either toward a place or a turn, not both or neither")
        if facing.toward is not None:
            check_target(facing.toward, points, "facing")
            if facing.toward.height is not None:
                raise SegmentProblem("facing", "a facing is toward a place on the ground, [x, z]")
        if facing.turn is not None:
            if kind != "turn":
                raise SegmentProblem("facing", f"{shown!r} cannot turn by an angle; add 'then turn ...'")
            if not math.isfinite(facing.turn) or not 0 < abs(facing.turn) <= MAX_TURN_DEG:
                raise SegmentProblem("facing", f"a turn must be above 0 and at most {MAX_TURN_DEG:g} degrees")
    elif kind == "turn":
        raise SegmentProblem("action", "turn which way? say left, right, around, or toward a point")
    names = [k.name for k in segment.knobs]
    if len(set(names)) != len(names):
        raise SegmentProblem("knobs", "a knob is set twice")
    for i, knob in enumerate(segment.knobs):
        at = f"knobs/{i}"
        words_k = vocabulary.knobs.get(knob.name)
        if words_k is None:
            raise SegmentProblem(at, f"unknown knob {knob.name!r}", tuple(vocabulary.knobs))
        if kind not in words_k.kinds:
            usable = tuple(k for k, w in vocabulary.knobs.items() if kind in w.kinds)
            raise SegmentProblem(at, f"{shown!r} has no {knob.name!r} knob", usable)
        if (knob.scale is None) == (knob.value is None):
            raise SegmentProblem(at, f"knob {knob.name!r} needs a scale or a value, not both")
        given = knob.scale if knob.scale is not None else knob.value
        if given is None or not math.isfinite(given) or given <= 0:
            raise SegmentProblem(at, f"knob {knob.name!r} must be a positive number")


# ---------------------------------------------------------------- JSON


def _target_to_dict(t: Target) -> dict[str, Any]:
    if t.point is not None:
        return {"point": t.point}
    x, z = t.position or (0.0, 0.0)
    return {"position": [x, z] if t.height is None else [x, t.height, z]}


def _segment_to_dict(s: Segment) -> dict[str, Any]:
    out: dict[str, Any] = {"action": s.action}
    if s.steps is not None:
        out["steps"] = s.steps
    if s.target is not None:
        out["target"] = _target_to_dict(s.target)
    if s.facing is not None:
        out["facing"] = (
            {"toward": _target_to_dict(s.facing.toward)}
            if s.facing.toward is not None
            else {"turn": s.facing.turn}
        )
    if s.knobs:
        out["knobs"] = [
            {"name": k.name, "scale": k.scale} if k.scale is not None else {"name": k.name, "value": k.value}
            for k in s.knobs
        ]
    for name in ("duration", "repetitions", "side"):
        if getattr(s, name) is not None:
            out[name] = getattr(s, name)
    if s.span is not None:
        out["span"] = list(s.span)
    return out


def plan_to_dict(plan: Plan) -> dict[str, Any]:
    """The plan's JSON form (`PLAN_SCHEMA`); absent fields are left out."""
    out: dict[str, Any] = {
        "version": PLAN_VERSION,
        "characters": [
            {"name": c.name, "segments": [_segment_to_dict(s) for s in c.segments]} for c in plan.characters
        ],
    }
    if plan.script is not None:
        out["script"] = plan.script
    return out


class _Reader:
    """Typed access to a JSON value with the JSON pointer of every error."""

    def __init__(self, path: str = "") -> None:
        self.path = path

    def fail(self, message: str, path: str | None = None) -> CommandError:
        return CommandError(message, path=path if path is not None else (self.path or "/"))

    def obj(self, value: Any, path: str, allowed: Collection[str], required: Collection[str] = ()) -> dict:
        if not isinstance(value, dict):
            raise self.fail("expected an object", path)
        extra = sorted(set(value) - set(allowed))
        if extra:
            raise CommandError(
                f"unknown field {extra[0]!r}", path=path or "/", expected=tuple(sorted(allowed))
            )
        for name in required:
            if name not in value:
                raise self.fail(f"missing field {name!r}", path or "/")
        return value

    def number(self, value: Any, path: str) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
            raise self.fail("expected a finite number", path)
        return float(value)

    def integer(self, value: Any, path: str) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.fail("expected an integer", path)
        return value

    def string(self, value: Any, path: str) -> str:
        if not isinstance(value, str) or not value:
            raise self.fail("expected a non-empty string", path)
        return value


def _target_from(r: _Reader, value: Any, path: str) -> Target:
    d = r.obj(value, path, ("point", "position"))
    if len(d) != 1:
        raise r.fail("a place has exactly one of 'point' or 'position'", path)
    if "point" in d:
        return Target(point=r.string(d["point"], path + "/point"))
    pos = d["position"]
    if not isinstance(pos, list) or len(pos) not in (2, 3):
        raise r.fail("a position is [x, z] metres, or [x, y, z] for an object y above it", path + "/position")
    values = [r.number(v, f"{path}/position/{i}") for i, v in enumerate(pos)]
    height = values[1] if len(values) == 3 else None
    return Target(position=(values[0], values[-1]), height=height)


_SEGMENT_FIELDS = ("action", "steps", "target", "facing", "knobs", "duration", "repetitions", "side", "span")


def _segment_from(r: _Reader, value: Any, path: str) -> Segment:
    d = r.obj(value, path, _SEGMENT_FIELDS, ("action",))
    facing = None
    if "facing" in d:
        f = r.obj(d["facing"], path + "/facing", ("toward", "turn"))
        if len(f) != 1:
            raise r.fail("a facing has exactly one of 'toward' or 'turn'", path + "/facing")
        facing = (
            Facing(toward=_target_from(r, f["toward"], path + "/facing/toward"))
            if "toward" in f
            else Facing(turn=r.number(f["turn"], path + "/facing/turn"))
        )
    knobs = []
    if "knobs" in d:
        if not isinstance(d["knobs"], list):
            raise r.fail("expected a list of knobs", path + "/knobs")
        for i, k in enumerate(d["knobs"]):
            kp = f"{path}/knobs/{i}"
            k = r.obj(k, kp, ("name", "scale", "value"), ("name",))
            if ("scale" in k) == ("value" in k):
                raise r.fail("a knob has exactly one of 'scale' or 'value'", kp)
            number = {key: r.number(k[key], f"{kp}/{key}") for key in ("scale", "value") if key in k}
            knobs.append(Knob(name=r.string(k["name"], kp + "/name"), **number))
    span = None
    if "span" in d:
        s = d["span"]
        if not isinstance(s, list) or len(s) != 2:
            raise r.fail("a span is [start, end]", path + "/span")
        start, end = (r.integer(s[0], path + "/span/0"), r.integer(s[1], path + "/span/1"))
        if not 0 <= start <= end:
            raise r.fail("a span needs 0 <= start <= end", path + "/span")
        span = (start, end)
    return Segment(
        action=r.string(d["action"], path + "/action"),
        steps=r.integer(d["steps"], path + "/steps") if "steps" in d else None,
        target=_target_from(r, d["target"], path + "/target") if "target" in d else None,
        facing=facing,
        knobs=tuple(sorted(knobs, key=lambda k: k.name)),
        duration=r.number(d["duration"], path + "/duration") if "duration" in d else None,
        repetitions=r.integer(d["repetitions"], path + "/repetitions") if "repetitions" in d else None,
        side=r.string(d["side"], path + "/side") if "side" in d else None,
        span=span,
    )


def plan_from_dict(
    data: Any,
    *,
    vocabulary: Vocabulary | None = None,
    actions: Collection[str] | None = None,
    points: Collection[str] | None = None,
    characters: Collection[str] | None = None,
) -> Plan:
    """A plan from its JSON form, checked like a parsed script (errors carry a JSON pointer);
    ``characters`` (None: any) are the names its characters may have."""
    vocabulary = vocabulary or default_vocabulary()
    r = _Reader()
    d = r.obj(data, "", ("version", "characters", "script"), ("characters",))
    if "version" in d and d["version"] != PLAN_VERSION:
        raise r.fail(f"this library reads plan version {PLAN_VERSION}", "/version")
    chars = d["characters"]
    if not isinstance(chars, list) or not chars:
        raise r.fail("expected a non-empty list of characters", "/characters")
    out = []
    for i, c in enumerate(chars):
        cp = f"/characters/{i}"
        c = r.obj(c, cp, ("name", "segments"), ("segments",))
        name = None if c.get("name") is None else r.string(c["name"], cp + "/name")
        if name is not None and characters is not None and name not in characters:
            known = tuple(sorted(characters))
            raise CommandError(
                f"no character {name!r} in this command (its characters: {', '.join(known) or 'none'})",
                path=cp + "/name",
                expected=known,
            )
        segs = c["segments"]
        if not isinstance(segs, list) or not segs:
            raise r.fail("expected a non-empty list of segments", cp + "/segments")
        segments = []
        for j, s in enumerate(segs):
            sp = f"{cp}/segments/{j}"
            segment = _segment_from(r, s, sp)
            try:
                check_segment(segment, vocabulary, actions, points)
            except SegmentProblem as p:
                raise CommandError(p.message, path=f"{sp}/{p.field_name}", expected=p.expected) from None
            segments.append(segment)
        out.append(CharacterPlan(name, tuple(segments)))
    check_character_names(out, lambda i: CommandError("", path=f"/characters/{i}/name"))
    script = d.get("script")
    if script is not None and not isinstance(script, str):
        raise r.fail("expected a string", "/script")
    return Plan(tuple(out), script=script)


def check_character_names(characters: list[CharacterPlan], error_at: Any) -> None:
    """Several characters all need names, each its own; ``error_at(i)`` makes the error for character i."""
    seen: dict[str, int] = {}
    for i, c in enumerate(characters):
        problem = None
        if c.name is None and len(characters) > 1:
            problem = "with several characters, each needs a name ('A: walk to P; B: wave')"
        elif c.name is not None and c.name in seen:
            problem = f"character {c.name!r} is given two scripts"
        if problem:
            err = error_at(i)
            raise CommandError(problem, offset=err.offset, end=err.end, word=err.word, path=err.path)
        if c.name is not None:
            seen[c.name] = i
