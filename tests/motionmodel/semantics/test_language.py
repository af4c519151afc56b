"""The command language: scripts in English and Chinese into plans, plans to JSON and back, errors."""

from __future__ import annotations

import json

import jsonschema
import pytest

from motionmodel.errors import CommandError, MotionModelError
from motionmodel.model.knobs import KNOB_UNITS
from motionmodel.semantics import (
    PLAN_SCHEMA,
    TRAINABLE_ACTIONS,
    Facing,
    Knob,
    Plan,
    Segment,
    Target,
    default_vocabulary,
    describe,
    parse,
    plan_from_dict,
    trainable_actions,
)
from motionmodel.semantics.vocabulary import Vocabulary

VALIDATOR = jsonschema.Draft202012Validator(PLAN_SCHEMA)


def one(script: str, **kwargs) -> tuple[Segment, ...]:
    plan = parse(script, **kwargs)
    VALIDATOR.validate(plan.to_dict())
    assert len(plan.characters) == 1
    return plan.characters[0].segments


def test_the_schema_is_a_valid_draft_2020_12_schema():
    jsonschema.Draft202012Validator.check_schema(PLAN_SCHEMA)


def test_walk_four_steps_to_a_is_the_same_plan_in_both_languages():
    en = parse("walk four steps to A")
    zh = parse("走四步到达点A")
    assert en == zh
    assert en.characters[0].segments == (Segment("walk", steps=4, target=Target(point="A")),)
    assert en.characters[0].segments[0].span == (0, 20)
    assert zh.characters[0].segments[0].span == (0, 7)
    assert parse("walk 4 steps to point A") == parse("走4步到A") == parse("走四步到A点") == en


def test_the_papers_example():
    segments = one("走四步到达点A，然后在B点捡起物体")
    assert segments == (
        Segment("walk", steps=4, target=Target(point="A")),
        Segment("pick_up", target=Target(point="B")),
    )
    assert [s.span for s in segments] == [(0, 7), (10, 17)]
    assert parse("walk four steps to A, then pick up the object at B").characters[0].segments == segments


_OBJECT_AT_HEIGHT = Target(position=(1.0, 2.0), height=0.3)


@pytest.mark.parametrize(
    ("script", "expected"),
    [
        ("go to the door", Segment("walk", target=Target(point="door"))),
        ("stroll to (3, -4.5)", Segment("walk", target=Target(position=(3.0, -4.5)))),
        ("走到（3，4）", Segment("walk", target=Target(position=(3.0, 4.0)))),
        ("pick up the object at (1, 0.3, 2)", Segment("pick_up", target=_OBJECT_AT_HEIGHT)),
        ("在（1，0.3，2）捡起物体", Segment("pick_up", target=_OBJECT_AT_HEIGHT)),
        ("jog to B", Segment("run", target=Target(point="B"))),
        ("跑到B", Segment("run", target=Target(point="B"))),
        ("turn left", Segment("turn", facing=Facing(turn=90.0))),
        ("向左转", Segment("turn", facing=Facing(turn=90.0))),
        ("turn right 45 degrees", Segment("turn", facing=Facing(turn=-45.0))),
        ("向右转四十五度", Segment("turn", facing=Facing(turn=-45.0))),
        ("turn around", Segment("turn", facing=Facing(turn=180.0))),
        ("face B", Segment("turn", facing=Facing(toward=Target(point="B")))),
        ("面向B", Segment("turn", facing=Facing(toward=Target(point="B")))),
        ("wave for 3 seconds", Segment("wave", duration=3.0)),
        ("挥手三秒", Segment("wave", duration=3.0)),
        ("bow twice", Segment("bow", repetitions=2)),
        ("鞠躬两次", Segment("bow", repetitions=2)),
        ("punch three times with the left hand", Segment("punch", repetitions=3, side="left")),
        ("用左手出拳三次", Segment("punch", repetitions=3, side="left")),
        ("wave with the right hand", Segment("wave", side="right")),
        ("raise both hands", Segment("raise_hand", side="both")),
        ("举起右手", Segment("raise_hand", side="right")),
        ("kick with the right foot", Segment("kick", side="right")),
        ("slowly walk to A", Segment("walk", target=Target(point="A"), knobs=(Knob("speed", scale=0.75),))),
        ("慢慢地走到A", Segment("walk", target=Target(point="A"), knobs=(Knob("speed", scale=0.75),))),
        ("快速地跑到B", Segment("run", target=Target(point="B"), knobs=(Knob("speed", scale=1.3),))),
        ("run quickly to B", Segment("run", target=Target(point="B"), knobs=(Knob("speed", scale=1.3),))),
        ("walk with long strides", Segment("walk", knobs=(Knob("stride", scale=1.15),))),
        ("大步走", Segment("walk", knobs=(Knob("stride", scale=1.15),))),
        ("walk with speed 1.4", Segment("walk", knobs=(Knob("speed", value=1.4),))),
        ("走 速度为1.4", Segment("walk", knobs=(Knob("speed", value=1.4),))),
        ("wave slowly", Segment("wave", knobs=(Knob("duration", scale=1.33),))),
        ("wait 2 seconds", Segment("stand", duration=2.0)),
        ("等两秒", Segment("stand", duration=2.0)),
        ("stand for 1.5 minutes", Segment("stand", duration=90.0)),
        ("walk backwards three steps", Segment("walk_backward", steps=3)),
        ("后退三步", Segment("walk_backward", steps=3)),
        ("sidestep left two steps", Segment("sidestep_left", steps=2)),
        ("walk twenty steps", Segment("walk", steps=20)),
        ("走二十步", Segment("walk", steps=20)),
        ("走十二步", Segment("walk", steps=12)),
        ("wave to B", Segment("wave", facing=Facing(toward=Target(point="B")))),
        ("向B挥手", Segment("wave", facing=Facing(toward=Target(point="B")))),
        (
            "walk to A facing B",
            Segment("walk", target=Target(point="A"), facing=Facing(toward=Target(point="B"))),
        ),
        ("say goodbye", Segment("bye")),
        ("走到达点A", Segment("walk", target=Target(point="A"))),  # 走|到达, not 走到|达
        ("转身", Segment("turn", facing=Facing(turn=180.0))),
        ("向后转", Segment("turn", facing=Facing(turn=180.0))),
        ("站着等三秒", Segment("stand", duration=3.0)),  # the same action twice is one
        ("捡起A点的物体", Segment("pick_up", target=Target(point="A"))),
        ("walk forward 3 steps", Segment("walk", steps=3)),
        ("向前走三步", Segment("walk", steps=3)),
    ],
)
def test_phrases(script, expected):
    assert one(script) == (expected,)


def test_sequences_in_both_languages():
    script_en = "walk to A, then wave with the right hand, then run to B, then bow"
    script_zh = "走到A，然后用右手挥手，然后跑到B，然后鞠躬"
    expected = (
        Segment("walk", target=Target(point="A")),
        Segment("wave", side="right"),
        Segment("run", target=Target(point="B")),
        Segment("bow"),
    )
    assert one(script_en) == one(script_zh) == expected
    assert one("walk to A and then wave. bow") == (expected[0], Segment("wave"), Segment("bow"))


def test_several_characters():
    plan = parse("A walks to P; B waves")
    assert [c.name for c in plan.characters] == ["A", "B"]
    assert plan.characters[0].segments == (Segment("walk", target=Target(point="P")),)
    assert plan.characters[1].segments == (Segment("wave"),)
    assert parse("A: walk to P; B: wave") == parse("A：走到P；B：挥手") == plan
    assert parse("A picks up the box at Q").characters[0].segments == (
        Segment("pick_up", target=Target(point="Q")),
    )


def test_listed_characters_check_the_names_a_script_gives_and_read_chinese_ones():
    plan = parse("A walks to P; B waves")
    assert parse("A走到P；B挥手", characters=["A", "B"]) == plan
    xiao = parse("小明走到P；小红：挥手", characters=["小明", "小红"])
    assert [c.name for c in xiao.characters] == ["小明", "小红"]
    assert [c.segments for c in xiao.characters] == [c.segments for c in plan.characters]
    for script, offset, word in (("A walks to P; C waves", 14, "C"), ("A：走到P；C：挥手", 6, "C")):
        with pytest.raises(CommandError, match="no character 'C' in this command") as info:
            parse(script, characters=["A", "B"])
        assert (info.value.offset, info.value.word, info.value.expected) == (offset, word, ("A", "B"))
    assert parse("walk to P", characters=["A"]).characters[0].name is None  # unnamed: the caller's
    with pytest.raises(CommandError, match="no character of this command") as info:
        parse("小明走到P；小刚挥手", characters=["小明", "小红"])
    assert (info.value.offset, info.value.word, info.value.expected) == (6, "小刚", ("小明", "小红"))
    plan_json = {"characters": [{"name": "C", "segments": [{"action": "bow"}]}]}
    with pytest.raises(CommandError, match="no character 'C'") as info:
        Plan.from_dict(plan_json, characters=["A"])
    assert info.value.path == "/characters/0/name"
    assert Plan.from_dict(plan_json, characters=["C"]).characters[0].name == "C"


def test_trainable_actions_are_the_gaits_their_starts_standing_and_every_gesture_side():
    names = trainable_actions()
    assert names is TRAINABLE_ACTIONS or names == TRAINABLE_ACTIONS
    assert len(set(names)) == len(names)
    assert {"walk", "run", "walk_start", "run_start", "stand", "wave", "wave_right", "bow"} <= set(names)
    assert {"kick_left", "punch_right", "raise_hand_both", "guide_left"} <= set(names)
    assert not {"turn", "bow_left", "guide_both", "kick_both"} & set(names)  # no model, or no such side


def test_scene_points_allow_multi_word_and_chinese_names():
    points = ["front door", "门口", "A"]
    assert one("walk to the front door", points=points) == (
        Segment("walk", target=Target(point="front door")),
    )
    assert one("走到门口", points=points) == (Segment("walk", target=Target(point="门口")),)


@pytest.mark.parametrize(
    ("script", "word", "fragment"),
    [
        ("wlak to A", "wlak", "did you mean 'walk'"),
        ("walk to A then dance", "dance", "unknown word"),
        ("走四步到达点A，然后跳舞", "跳舞", "unknown word"),
        ("wave four steps", "four steps", "takes no steps"),
        ("bow with the right hand", "the right hand", "takes no side"),
        ("walk twice", "twice", "not repeated"),
        ("turn", "turn", "which way"),
        ("walk to A to B", "to", "already has a place"),
        ("walk 2.5 steps", "2.5 steps", "whole numbers"),
        ("walk 0 steps", "0 steps", "between 1 and 100"),
        ("walk -3 steps", "-3 steps", "cannot be negative"),
        ("turn left -45 degrees", "-45 degrees", "cannot be negative"),
        ("walk 101 steps", "101 steps", "between 1 and 100"),
        ("wave for 0 seconds", "0 seconds", "duration"),
        ("walk four", "four", "needs a unit"),
        ("walk steps", "steps", "needs a number"),
        ("walk slowly quickly", "quickly", "already set"),
        ("bow with long strides", "with long strides", "does not apply"),
        ("kick the ball", "the ball", "takes no object"),
        ("walk left", "left", "sidestep"),
        ("walk at A", "at A", "ends with 'to'"),
        ("turn around 30 degrees", "30 degrees", "half a turn"),
        ("walk to", "walk to", "after 'walk to'"),
        ("walk to A B waves", "B", "separate characters"),
        ("walk (3, 4)", "(3, 4)", "needs 'to' or 'at'"),
        ("walk to (3, 4", "(", "(x, z)"),
        ("walk to (1, 2, 3, 4)", "(", "(x, y, z)"),
        ("walk to (1, 0.3, 2)", "walk to (1, 0.3, 2)", "a height [x, y, z] is an object's"),
        ("walk # A", "#", "unexpected character"),
        ("A: walk; A: run", "A", "two scripts"),
        ("A: walk; run", "run", "each needs a name"),
        ("A:", "A", "nothing to do"),
    ],
)
def test_errors_point_at_the_word(script, word, fragment):
    with pytest.raises(CommandError) as info:
        parse(script)
    err = info.value
    assert isinstance(err, MotionModelError) and isinstance(err, ValueError)
    assert err.word == word
    assert err.offset is not None and err.end is not None
    assert script[err.offset : err.end] == word
    assert fragment in str(err)


def test_unknown_actions_and_points_list_what_there_is():
    with pytest.raises(CommandError) as info:
        parse("walk to A, then wave", actions=["walk", "run"])
    assert info.value.word == "wave" and info.value.offset == 16
    assert info.value.expected == ("run", "walk")
    with pytest.raises(CommandError) as info:
        parse("走到A，然后跳舞", actions=["walk", "run"])
    assert (info.value.offset, info.value.word, info.value.expected) == (6, "跳舞", ("run", "walk"))
    with pytest.raises(CommandError) as info:
        parse("走到C", points=["A", "B"])
    assert info.value.offset == 2 and info.value.word == "C" and info.value.expected == ("A", "B")
    with pytest.raises(CommandError, match="no action 'fly'"):
        parse("walk", actions=["fly"])
    body = json.loads(json.dumps(info.value.to_dict()))
    assert body["offset"] == 2 and body["expected"] == ["A", "B"]


def test_empty_and_oversized_scripts():
    for text in ("", "  ", ", then ;"):
        with pytest.raises(CommandError, match="nothing to do") as info:
            parse(text)
        assert info.value.offset == 0
    with pytest.raises(CommandError, match="at most") as info:
        parse("walk, " * 3000)
    assert info.value.offset == 10_000


def test_plan_json_round_trip_keeps_spans_and_validates():
    plan = parse("A: slowly walk four steps to (3, -4) facing B, then wave twice; B: bow")
    data = plan.to_dict()
    VALIDATOR.validate(data)
    back = Plan.from_json(plan.to_json())
    assert back == plan and back.to_dict() == data
    assert back.script == plan.script


@pytest.mark.parametrize(
    ("data", "path"),
    [
        ({}, "/"),
        ({"characters": []}, "/characters"),
        ({"characters": [{"segments": [{"action": "fly"}]}]}, "/characters/0/segments/0/action"),
        ({"characters": [{"segments": [{"action": "wave", "steps": 3}]}]}, "/characters/0/segments/0/steps"),
        (
            {"characters": [{"segments": [{"action": "walk", "steps": "3"}]}]},
            "/characters/0/segments/0/steps",
        ),
        (
            {"characters": [{"segments": [{"action": "walk", "target": {}}]}]},
            "/characters/0/segments/0/target",
        ),
        (
            {"characters": [{"segments": [{"action": "walk", "target": {"position": [1, "x"]}}]}]},
            "/characters/0/segments/0/target/position/1",
        ),
        (
            {"characters": [{"segments": [{"action": "walk", "knobs": [{"name": "speed", "scale": -1}]}]}]},
            "/characters/0/segments/0/knobs/0",
        ),
        ({"characters": [{"segments": [{"action": "walk", "speed": 2}]}]}, "/characters/0/segments/0"),
        ({"characters": [{"segments": [{"action": "turn"}]}]}, "/characters/0/segments/0/action"),
        (
            {"characters": [{"segments": [{"action": "bow", "side": "left"}]}]},
            "/characters/0/segments/0/side",
        ),
        ({"version": 2, "characters": [{"segments": [{"action": "bow"}]}]}, "/version"),
        (
            {
                "characters": [
                    {"name": "A", "segments": [{"action": "bow"}]},
                    {"name": "A", "segments": [{"action": "bow"}]},
                ]
            },
            "/characters/1/name",
        ),
    ],
)
def test_plans_sent_as_json_are_checked(data, path):
    with pytest.raises(CommandError) as info:
        plan_from_dict(data)
    assert info.value.path == path


def test_the_schema_rejects_what_from_dict_rejects_structurally():
    bad = [
        {},
        {"characters": []},
        {"characters": [{"segments": [{"action": "walk", "steps": 0}]}]},
        {"characters": [{"segments": [{"action": "walk", "target": {"point": "A", "position": [1, 2]}}]}]},
        {"characters": [{"segments": [{"action": "walk", "knobs": [{"name": "speed"}]}]}]},
        {"characters": [{"segments": [{"action": "walk", "speed": 2}]}]},
        {"characters": [{"segments": [{"action": "wave", "side": "middle"}]}]},
    ]
    for data in bad:
        assert not VALIDATOR.is_valid(data), data
        with pytest.raises(CommandError):
            plan_from_dict(data)


def test_plans_from_json_honour_actions_and_points():
    data = parse("walk to A, then wave").to_dict()
    with pytest.raises(CommandError) as info:
        plan_from_dict(data, actions=["walk"])
    assert info.value.path == "/characters/0/segments/1/action"
    with pytest.raises(CommandError) as info:
        plan_from_dict(data, points=["B"])
    assert info.value.path == "/characters/0/segments/0/target"


def test_describe_writes_both_languages():
    plan = parse("走四步到达点A，然后在B点捡起物体")
    assert describe(plan, "zh") == "走四步到达点A，然后在B点捡起物体"
    assert describe(plan, "en") == "walk four steps to A, then pick up the object at B"
    plan = parse("A walks to P; B waves with the left hand three times")
    assert describe(plan) == "A: walk to P; B: wave with the left hand three times"
    assert describe(plan, "zh") == "A：走到点P；B：用左手挥手三次"
    with pytest.raises(CommandError, match="cannot be written"):
        describe(
            Plan(
                (
                    parse("walk to A")
                    .characters[0]
                    .__class__(None, (Segment("walk", target=Target(point="left")),)),
                )
            )
        )


def test_the_vocabulary_file():
    vocabulary = default_vocabulary()
    # every knob a script names is one the models have
    assert set(vocabulary.knobs) <= set(KNOB_UNITS)
    # every synonym of every action reads back as that action alone, in both languages
    for name, words in vocabulary.actions.items():
        for word in (*words.en, *words.zh):
            if words.kind == "turn":
                word += " left" if word.isascii() else "左"
            (segment,) = one(word if not word.endswith((" to", "到")) else word + " A")
            assert segment.action == name, word
    with pytest.raises(CommandError, match="kind"):
        Vocabulary.from_dict({"actions": {"fly": {"kind": "flying", "en": ["fly"], "zh": ["飞"]}}})
    with pytest.raises(CommandError, match="en"):
        Vocabulary.from_dict({"actions": {"fly": {"kind": "locomotion", "en": [], "zh": ["飞"]}}})


def test_a_custom_vocabulary():
    vocabulary = Vocabulary.from_dict(
        {"actions": {"hop": {"kind": "locomotion", "en": ["hop", "bounce"], "zh": ["跳", "蹦"]}}}
    )
    assert parse("bounce three steps to A", vocabulary=vocabulary) == parse(
        "跳三步到A", vocabulary=vocabulary
    )
    with pytest.raises(CommandError, match="unknown word"):
        parse("walk", vocabulary=vocabulary)
