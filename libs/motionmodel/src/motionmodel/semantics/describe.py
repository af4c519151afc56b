"""Plans back into scripts, English or Chinese: a response's summary, which parses back to the plan."""

from __future__ import annotations

import re
from decimal import Decimal

from motionmodel.errors import CommandError
from motionmodel.semantics import lexer as lx_
from motionmodel.semantics.plan import Facing, Knob, Plan, Segment, Target
from motionmodel.semantics.vocabulary import Vocabulary, default_vocabulary

_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_LETTER = re.compile(r"[A-Z][0-9]*")
_LOOSE_SPACE = re.compile(r"(?<=[A-Za-z0-9_)]) (?![A-Za-z0-9_(.])")
"""A space after a Latin name is needed only where a Latin letter, a digit or a bracket follows."""
_ZH_DIGITS = "零一二三四五六七八九"
_RESERVED = {
    phrase
    for phrase, (kind, _) in lx_.GRAMMAR_EN.items()
    if kind in (lx_.DIR, lx_.FACE, lx_.FILLER, lx_.TO, lx_.AT, lx_.TOWARD, lx_.THEN)
}
"""Words a point cannot be called in a script (they keep their meaning after "to")."""


def _num(x: float) -> str:
    """The shortest text that reads back as exactly ``x`` (no exponent: the scripts have none)."""
    if x == int(x) and abs(x) < 1e15:
        return str(int(x))
    return format(Decimal(repr(x)), "f")


def _en_count(n: int, one: str, many: str) -> str:
    word = lx_.EN_NUMBERS[n] if n < len(lx_.EN_NUMBERS) else str(n)
    return f"{word} {one if n == 1 else many}"


def _zh_int(n: int, measure: bool = True) -> str:
    """1..999 as Chinese numerals (两 before a measure word: 两步, 两次)."""
    if n == 2 and measure:
        return "两"
    if n >= 1000:
        return str(n)
    hundreds, tens, ones = n // 100, n // 10 % 10, n % 10
    out = ""
    if hundreds:
        out += _ZH_DIGITS[hundreds] + "百"
        if tens == 0 and ones:
            out += "零"
    if tens:
        out += ("" if tens == 1 and not hundreds else _ZH_DIGITS[tens]) + "十"
    if ones:
        out += _ZH_DIGITS[ones]
    return out


def _zh_amount(x: float) -> str:
    return _zh_int(int(x)) if x == int(x) and 1 <= x < 1000 else _num(x)


def _check_name(name: str, what: str) -> None:
    if name.lower() in _RESERVED or not name.strip() or re.search(r"[;；,，:：()（）]", name):
        raise CommandError(f"{what} {name!r} cannot be written in a script; send the plan as JSON")


def _place_en(t: Target) -> str:
    if t.point is not None:
        _check_name(t.point, "the point")
        # "to the door" for a common noun, "to A" for a letter
        return f"the {t.point}" if t.point.islower() and t.point.isalpha() else t.point
    return _position(t)


def _place_zh(t: Target, before: str = "", after: str = "") -> str:
    """A place in Chinese between ``before`` and ``after`` (点A, 在B点); a Latin name with nothing
    after it gets a space, so that digits that follow do not join it."""
    if t.point is not None:
        _check_name(t.point, "the point")
        tail = after or (" " if _IDENTIFIER.fullmatch(t.point) else "")
        return f"{before}{t.point}{tail}"
    return f"{before}{_position(t)}{after}"


def _position(t: Target) -> str:
    """(x, z), or (x, y, z) for an object at a height."""
    x, z = t.position or (0.0, 0.0)
    if t.height is None:
        return f"({_num(x)}, {_num(z)})"
    return f"({_num(x)}, {_num(t.height)}, {_num(z)})"


def _manner_words(
    kind: str, knobs: tuple[Knob, ...], vocabulary: Vocabulary, lang: str
) -> tuple[list[str], list[str]]:
    """Manner words for the knobs a manner means exactly, and explicit phrases for the rest."""
    left = {k.name: k for k in knobs}
    words = []
    for manner in vocabulary.manners:
        scales = manner.scales.get(kind, {})
        if scales and all(
            n in left and left[n].scale is not None and left[n].scale == float(v) for n, v in scales.items()
        ):
            words.append(manner.en[0] if lang == "en" else manner.zh[0])
            for n in scales:
                del left[n]
    explicit = []
    for knob in left.values():
        kw = vocabulary.knobs[knob.name]
        if lang == "en":
            amount = f"times {_num(knob.scale)}" if knob.scale is not None else _num(knob.value or 0.0)
            explicit.append(f"with {kw.en[0]} {amount}")
        else:
            amount = f"乘以{_num(knob.scale)}" if knob.scale is not None else f"为{_num(knob.value or 0.0)}"
            explicit.append(f"{kw.zh[0]}{amount}")
    return words, explicit


def _side_en(side: str, limb: str) -> str:
    return "with both hands" if side == "both" else f"with the {side} {limb}"


def _side_zh(side: str, limb: str) -> str:
    return (
        "用双手"
        if side == "both"
        else "用" + {"left": "左", "right": "右"}[side] + ("脚" if limb == "foot" else "手")
    )


def _turn_en(f: Facing) -> str:
    if f.toward is not None:
        return f"toward {_place_en(f.toward)}"
    turn = f.turn or 0.0
    if turn == 180.0:
        return "around"
    return ("left" if turn > 0 else "right") + ("" if abs(turn) == 90.0 else f" {_num(abs(turn))} degrees")


def _turn_zh(f: Facing) -> str:
    if f.toward is not None:
        return _place_zh(f.toward, "转向")
    turn = f.turn or 0.0
    if turn == 180.0:
        return "向后转"
    side = "向左转" if turn > 0 else "向右转"
    return side + ("" if abs(turn) == 90.0 else f"{_zh_amount(abs(turn))}度")


def describe_segment(segment: Segment, vocabulary: Vocabulary, lang: str) -> str:
    words = vocabulary.actions[segment.action]
    kind = words.kind
    manners, explicit = _manner_words(kind, segment.knobs, vocabulary, lang)
    if lang == "en":
        parts = [*manners, words.en[0]]
        if kind == "turn" and segment.facing is not None:
            parts.append(_turn_en(segment.facing))
        if words.takes_object:
            parts.append("the object")
        if segment.side is not None:
            parts.append(_side_en(segment.side, words.limb))
        if segment.steps is not None:
            parts.append(_en_count(segment.steps, "step", "steps"))
        if segment.target is not None:
            parts.append(("to " if kind == "locomotion" else "at ") + _place_en(segment.target))
        if segment.facing is not None and kind != "turn" and segment.facing.toward is not None:
            parts.append(f"facing {_place_en(segment.facing.toward)}")
        if segment.repetitions is not None:
            r = segment.repetitions
            parts.append({1: "once", 2: "twice"}.get(r) or _en_count(r, "time", "times"))
        if segment.duration is not None:
            d = segment.duration
            parts.append(
                "for " + (_en_count(int(d), "second", "seconds") if d == int(d) else f"{_num(d)} seconds")
            )
        return " ".join(parts + explicit)
    parts = list(manners)
    if kind == "gesture":
        if segment.target is not None:
            parts.append(_place_zh(segment.target, "在", "点" if segment.target.point is not None else ""))
        if segment.facing is not None and segment.facing.toward is not None:
            parts.append(_place_zh(segment.facing.toward, "向"))
        if segment.side is not None:
            parts.append(_side_zh(segment.side, words.limb))
    if kind == "turn" and segment.facing is not None:
        parts.append(_turn_zh(segment.facing))
    else:
        parts.append(words.zh[0])
    if words.takes_object:
        parts.append(vocabulary.objects_zh[0] if vocabulary.objects_zh else "")
    if segment.steps is not None:
        parts.append(f"{_zh_int(segment.steps)}步")
    if segment.target is not None and kind == "locomotion":
        letter = segment.target.point is not None and _LETTER.fullmatch(segment.target.point)
        # 走四步到达点A (the paper's words), 走到点A, 跑到门口
        parts.append(
            _place_zh(segment.target, ("到达" if segment.steps else "到") + ("点" if letter else ""))
        )
    if segment.facing is not None and kind in ("locomotion", "stand") and segment.facing.toward is not None:
        parts.append(_place_zh(segment.facing.toward, "面向"))
    if segment.repetitions is not None:
        parts.append(f"{_zh_int(segment.repetitions)}次")
    if segment.duration is not None:
        parts.append(f"{_zh_amount(segment.duration)}秒")
    text = "".join(parts).rstrip() + (" " + " ".join(explicit) if explicit else "")
    return _LOOSE_SPACE.sub("", text.strip())


def describe(plan: Plan, language: str = "en", *, vocabulary: Vocabulary | None = None) -> str:
    """The plan as a script in ``language`` ("en" or "zh") that `parse` reads back to an equal plan.

    Canonical words are the first synonym of each entry of the vocabulary; manner words are
    used where a knob is exactly what one means ("slowly"), explicit knob phrases otherwise
    ("with speed 1.4", "速度为1.4"). A point named like a grammar word ("left", "the") cannot
    be written and raises `CommandError`; multi-word and Chinese point names read back when
    the scene's points are given to `parse`.
    """
    if language not in ("en", "zh"):
        raise CommandError(f"describe writes 'en' or 'zh', not {language!r}")
    vocabulary = vocabulary or default_vocabulary()
    then, charsep, colon = (", then ", "; ", ": ") if language == "en" else ("，然后", "；", "：")
    out = []
    for c in plan.characters:
        text = then.join(describe_segment(s, vocabulary, language) for s in c.segments)
        if c.name is not None:
            if not _IDENTIFIER.fullmatch(c.name):
                raise CommandError(
                    f"the character {c.name!r} cannot be named in a script; send the plan as JSON"
                )
            text = f"{c.name}{colon}{text}"
        out.append(text)
    return charsep.join(out)
