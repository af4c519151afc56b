"""Property tests: plans generated from the grammar, written in both languages, read back equal."""

from __future__ import annotations

import jsonschema
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from motionmodel.errors import CommandError
from motionmodel.semantics import (
    PLAN_SCHEMA,
    CharacterPlan,
    Facing,
    Knob,
    Plan,
    Segment,
    Target,
    default_vocabulary,
    describe,
    parse,
)
from motionmodel.semantics.describe import _RESERVED

VOCABULARY = default_vocabulary()
VALIDATOR = jsonschema.Draft202012Validator(PLAN_SCHEMA)
BY_KIND = {
    kind: sorted(a for a, w in VOCABULARY.actions.items() if w.kind == kind)
    for kind in ("locomotion", "turn", "stand", "gesture")
}

names = st.from_regex(r"[A-Z][A-Za-z0-9_]{0,4}", fullmatch=True).filter(lambda n: n.lower() not in _RESERVED)
positions = st.tuples(
    *[st.floats(-1e4, 1e4, allow_nan=False, allow_subnormal=False).map(lambda v: round(v, 3))] * 2
)
targets = st.one_of(names.map(lambda n: Target(point=n)), positions.map(lambda p: Target(position=p)))
durations = st.one_of(
    st.integers(1, 600).map(float), st.floats(0.05, 600, allow_subnormal=False).map(lambda v: round(v, 2))
).filter(lambda v: 0 < v <= 600)
knob_numbers = st.floats(0.05, 50, allow_subnormal=False).map(lambda v: round(v, 3)).filter(lambda v: v > 0)


def knob_sets(kind: str) -> st.SearchStrategy[tuple[Knob, ...]]:
    usable = sorted(n for n, k in VOCABULARY.knobs.items() if kind in k.kinds)
    manners = [m.scales[kind] for m in VOCABULARY.manners if kind in m.scales]
    one_knob = st.one_of(
        st.sampled_from(manners).map(lambda s: [Knob(n, scale=float(v)) for n, v in s.items()]),
        st.builds(lambda n, v: [Knob(n, scale=v)], st.sampled_from(usable), knob_numbers),
        st.builds(lambda n, v: [Knob(n, value=v)], st.sampled_from(usable), knob_numbers),
    )

    def merge(groups: list[list[Knob]]) -> tuple[Knob, ...]:
        seen: dict[str, Knob] = {}
        for group in groups:
            if not any(k.name in seen for k in group):
                seen.update({k.name: k for k in group})
        return tuple(seen[n] for n in sorted(seen))

    return st.lists(one_knob, max_size=3).map(merge)


@st.composite
def segments(draw: st.DrawFn) -> Segment:
    kind = draw(st.sampled_from(["locomotion", "locomotion", "turn", "stand", "gesture", "gesture"]))
    action = draw(st.sampled_from(BY_KIND[kind]))
    maybe = lambda s: draw(st.none() | s)  # noqa: E731
    toward = maybe(targets.map(lambda t: Facing(toward=t)))
    if kind == "locomotion":
        return Segment(
            action,
            steps=maybe(st.integers(1, 100)),
            target=maybe(targets),
            facing=toward,
            knobs=draw(knob_sets(kind)),
            duration=maybe(durations),
        )
    if kind == "turn":
        turn = st.one_of(
            st.sampled_from([90.0, -90.0, 180.0, -180.0]),
            st.floats(-360, 360, allow_subnormal=False).map(lambda v: round(v, 2)).filter(lambda v: v != 0),
        )
        facing = draw(st.one_of(targets.map(lambda t: Facing(toward=t)), turn.map(lambda v: Facing(turn=v))))
        return Segment(action, facing=facing, duration=maybe(durations))
    if kind == "stand":
        return Segment(action, facing=toward, duration=maybe(durations))
    sides = VOCABULARY.actions[action].sides
    return Segment(
        action,
        target=maybe(targets),
        facing=toward,
        knobs=draw(knob_sets(kind)),
        duration=maybe(durations),
        repetitions=maybe(st.integers(1, 50)),
        side=maybe(st.sampled_from(sides)) if sides else None,
    )


@st.composite
def plans(draw: st.DrawFn) -> Plan:
    n = draw(st.integers(1, 3))
    character_names = (
        draw(st.lists(names, min_size=n, max_size=n, unique=True)) if n > 1 else [draw(st.none() | names)]
    )
    return Plan(
        tuple(
            CharacterPlan(name, tuple(draw(st.lists(segments(), min_size=1, max_size=4))))
            for name in character_names
        )
    )


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(plans(), st.sampled_from(["en", "zh"]))
def test_describe_then_parse_gives_the_plan_back(plan, language):
    script = describe(plan, language)
    parsed = parse(script)
    assert parsed == plan, script
    data = parsed.to_dict()
    VALIDATOR.validate(data)
    back = Plan.from_json(parsed.to_json())
    assert back == plan and back.to_dict() == data  # spans survive JSON too
    for character in parsed.characters:
        for segment in character.segments:
            start, end = segment.span
            assert 0 <= start < end <= len(script)


@settings(max_examples=100, deadline=None)
@given(plans())
def test_english_and_chinese_scripts_give_one_plan(plan):
    assert parse(describe(plan, "en")) == parse(describe(plan, "zh"))


@settings(max_examples=100, deadline=None)
@given(plans(), st.sampled_from(["en", "zh"]), st.data())
def test_an_unknown_action_inserted_between_segments_is_found_where_it_is(plan, language, data):
    script = describe(plan, language)
    then = ", then " if language == "en" else "，然后"
    cuts = [i + len(then) for i in range(len(script)) if script.startswith(then, i)] + [0]
    at = data.draw(st.sampled_from(cuts))
    word, after = ("dance", then) if language == "en" else ("跳舞", then)
    broken = script[:at] + word + after + script[at:]
    try:
        parse(broken)
    except CommandError as err:
        assert (err.offset, err.end, err.word) == (at, at + len(word), word)
    else:
        raise AssertionError(f"{broken!r} parsed")


WORDS = [
    "walk", "to", "A", "then", ",", "four", "steps", "wave", "twice", "for", "3", "seconds", "left",
    "turn", "(1, 2)", "slowly", "with", "the", "right", "hand", ";", "B", ":", "走", "四步", "到达点",
    "然后", "，", "挥手", "三秒", "向左转", "鞠躬", "两次", "(", "xyz", "跳舞", "慢慢地", "speed", "1.5",
]  # fmt: skip


@settings(max_examples=200, deadline=None)
@given(st.lists(st.sampled_from(WORDS), max_size=12), st.sampled_from([" ", ""]))
def test_any_script_parses_or_fails_with_an_offset_inside_it(words, joiner):
    text = joiner.join(words)
    try:
        plan = parse(text)
    except CommandError as err:
        assert err.offset is not None and err.end is not None
        assert 0 <= err.offset <= err.end <= len(text)
        assert err.offset < len(text) or text == ""
        assert text[err.offset : err.end] == err.word or (err.word == text and err.offset == 0)
    else:
        VALIDATOR.validate(plan.to_dict())
        assert parse(describe(plan, "en")) == plan
