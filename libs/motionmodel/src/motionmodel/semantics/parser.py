"""Command scripts (English or Chinese) into plans: "walk four steps to A, then wave" -> `Plan`.

A script is characters separated by ";" (each optionally named: "A: walk to P; B: wave",
"A walks to P; B waves", "A走到P；B挥手"), each a sequence of segments separated by "then",
",", "然后", "，". Which names a script may give can be listed (the command's cast): another
name is then an error at its offset, and Chinese or multi-word names are recognised.
Inside a segment the words may come in any order around one verb, which is what lets the same
parser read "walk four steps to A" and "走四步到达点A" (and "在B点捡起物体") into one plan.
Hand-written rather than a grammar library: motionmodel depends on numpy, scipy and opencv
only, and the errors must point at the exact word.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Collection
from dataclasses import dataclass, field

from motionmodel.errors import CommandError
from motionmodel.semantics import lexer as lx_
from motionmodel.semantics.lexer import Lexeme, build_lexicon, lex
from motionmodel.semantics.plan import (
    CharacterPlan,
    Facing,
    Knob,
    Plan,
    Segment,
    SegmentProblem,
    Target,
    check_character_names,
    check_segment,
)
from motionmodel.semantics.vocabulary import Vocabulary, default_vocabulary

MAX_SCRIPT_CHARS = 10_000
_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_NOT_NAMES = (
    lx_.DIR,
    lx_.FACE,
    lx_.FILLER,
    lx_.COORD,
    lx_.TO,
    lx_.AT,
    lx_.TOWARD,
    lx_.THEN,
    lx_.CHARSEP,
    lx_.COLON,
)
"""Words that after a preposition keep their meaning instead of naming a point."""


def _error(message: str, lx: Lexeme, expected: tuple[str, ...] = ()) -> CommandError:
    return CommandError(message, offset=lx.start, end=lx.end, word=lx.text, expected=expected)


def _split(lexemes: list[Lexeme], kinds: tuple[str, ...]) -> list[list[Lexeme]]:
    groups: list[list[Lexeme]] = [[]]
    for lx in lexemes:
        if lx.kind in kinds:
            groups.append([])
        else:
            groups[-1].append(lx)
    return [g for g in groups if g]


@dataclass
class _Parts:
    """What one segment's words said, with the word that said each (errors point there)."""

    verb: Lexeme | None = None
    steps: tuple[int, Lexeme] | None = None
    duration: tuple[float, Lexeme] | None = None
    repetitions: tuple[int, Lexeme] | None = None
    degrees: tuple[float, Lexeme] | None = None
    places: dict[str, tuple[Target, Lexeme]] = field(default_factory=dict)  # to / at / toward
    direction: Lexeme | None = None
    side: Lexeme | None = None
    manners: list[Lexeme] = field(default_factory=list)
    knobs: list[tuple[Knob, Lexeme]] = field(default_factory=list)
    obj: Lexeme | None = None

    def once(self, name: str, value: object, lx: Lexeme) -> None:
        if getattr(self, name) is not None:
            raise _error(
                f"this segment already has its {name.replace('_', ' ')}; separate actions with 'then'", lx
            )
        setattr(self, name, value)


class _Parser:
    def __init__(
        self,
        text: str,
        vocabulary: Vocabulary,
        actions: Collection[str] | None,
        points: Collection[str] | None,
        characters: Collection[str] | None = None,
    ) -> None:
        self.text = text
        self.vocabulary = vocabulary
        self.actions = None if actions is None else frozenset(actions)
        self.points = None if points is None else frozenset(points)
        self.characters = None if characters is None else frozenset(characters)
        self.understood = (
            tuple(sorted(self.actions)) if self.actions is not None else tuple(vocabulary.actions)
        )

    def _unknown_word(self, lx: Lexeme, next_lx: Lexeme | None = None) -> CommandError:
        words = [w for a in self.understood for w in self.vocabulary.actions[a].en]
        close = difflib.get_close_matches(lx.text.lower(), words, n=1, cutoff=0.7)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        if next_lx is not None and next_lx.kind == lx_.VERB:
            hint += "; separate characters with ';'"
        return _error(f"unknown word {lx.text!r}{hint}", lx, self.understood)

    # ------------------------------------------------------------ words of one segment

    def _place(self, group: list[Lexeme], k: int, parts: _Parts) -> int:
        """Read the place after a preposition at ``group[k]``; return the index after it."""
        prep = group[k]
        j = k + 1
        while j < len(group) and group[j].kind == lx_.FILLER:
            j += 1
        if prep.kind == lx_.TO and j < len(group) and group[j].kind == lx_.FACE:
            return j  # "turn to face B": the facing word reads the place
        nxt = group[j] if j < len(group) else None
        if nxt is not None and nxt.kind == lx_.DIR and prep.kind in (lx_.TO, lx_.TOWARD):
            parts.once("direction", nxt, nxt)  # "turn to the left", "向左转"
            return j + 1
        if nxt is not None and nxt.kind == lx_.NAME:
            target = Target(point=str(nxt.value))
        elif nxt is not None and nxt.kind == lx_.COORD:
            numbers = nxt.value  # (x, z) or (x, y, z)
            height = numbers[1] if len(numbers) == 3 else None
            target = Target(position=(numbers[0], numbers[-1]), height=height)
        elif nxt is not None and _IDENTIFIER.fullmatch(nxt.text) and nxt.kind not in _NOT_NAMES:
            target = Target(point=nxt.text)  # a name that is also a word ("to S", "to One")
            while j + 1 < len(group) and group[j + 1].start == nxt.start:
                j += 1  # the rest of a word that read as two lexemes
        else:
            shown = tuple(sorted(self.points)) if self.points is not None else ("A", "the door", "(3, 4)")
            raise _error(f"expected a point's name or (x, z) after {prep.text!r}", nxt or prep, shown)
        if target.point is not None and self.points is not None and target.point not in self.points:
            raise _error(f"the scene has no point {target.point!r}", nxt, tuple(sorted(self.points)))
        slot = {lx_.TO: "to", lx_.AT: "at", lx_.TOWARD: "toward", lx_.FACE: "toward"}[prep.kind]
        if slot in parts.places:
            raise _error("this segment already has a place; separate actions with 'then'", prep)
        place_lx = Lexeme(nxt.kind, nxt.value, self.text[prep.start : nxt.end], prep.start, nxt.end)
        parts.places[slot] = (target, place_lx)
        return j + 1

    def _number(self, group: list[Lexeme], k: int, parts: _Parts) -> int:
        num = group[k]
        unit = group[k + 1] if k + 1 < len(group) and group[k + 1].kind == lx_.UNIT else None
        if unit is None:
            raise _error(
                "a number needs a unit after it",
                num,
                ("steps", "seconds", "times", "degrees", "步", "秒", "次"),
            )
        value = float(num.value)
        whole = Lexeme(lx_.NUM, value, self.text[num.start : unit.end], num.start, unit.end)
        if value < 0:
            raise _error(f"{unit.value} cannot be negative", whole)
        if unit.value in ("steps", "times"):
            if value != int(value):
                raise _error(f"{unit.value} are counted in whole numbers", whole)
            if unit.value == "steps":
                parts.once("steps", (int(value), whole), whole)
            else:
                parts.once("repetitions", (int(value), whole), whole)
        elif unit.value in ("seconds", "minutes"):
            parts.once("duration", (value * (60.0 if unit.value == "minutes" else 1.0), whole), whole)
        else:
            parts.once("degrees", (value, whole), whole)
        return k + 2

    def _knob(self, group: list[Lexeme], k: int, parts: _Parts) -> int:
        name_lx = group[k]
        j = k + 1
        mode = "value"
        if j < len(group) and group[j].kind == lx_.IS:
            j += 1
        elif j < len(group) and (
            group[j].kind == lx_.TIMES or (group[j].kind == lx_.UNIT and group[j].value == "times")
        ):
            mode = "scale"
            j += 1
        if j >= len(group) or group[j].kind != lx_.NUM:
            raise _error(
                f"expected a number after {name_lx.text!r}", group[j] if j < len(group) else name_lx,
                (f"{name_lx.text} 1.4", f"{name_lx.text} times 0.8"),
            )  # fmt: skip
        value = float(group[j].value)
        knob = Knob(str(name_lx.value), **{mode: value})
        whole = Lexeme(lx_.KNOB, knob, self.text[name_lx.start : group[j].end], name_lx.start, group[j].end)
        parts.knobs.append((knob, whole))
        return j + 1

    def _parts(self, group: list[Lexeme]) -> _Parts:
        parts = _Parts()
        k = 0
        while k < len(group):
            lx = group[k]
            kind = lx.kind
            if kind == lx_.VERB:
                if parts.verb is None or parts.verb.value != lx.value:
                    parts.once("verb", lx, lx)  # the same action twice ("站着等") is one
            elif kind == lx_.NUM:
                k = self._number(group, k, parts)
                continue
            elif kind == lx_.COUNT:
                parts.once("repetitions", (int(lx.value), lx), lx)
            elif kind == lx_.FOR:
                nxt = group[k + 1 : k + 3]
                if len(nxt) < 2 or nxt[0].kind != lx_.NUM or nxt[1].value not in ("seconds", "minutes"):
                    raise _error(f"expected a duration after {lx.text!r}", lx, ("for 3 seconds", "持续3秒"))
            elif kind in (lx_.TO, lx_.AT, lx_.TOWARD, lx_.FACE):
                k = self._place(group, k, parts)
                continue
            elif kind == lx_.DIR:
                parts.once("direction", lx, lx)
            elif kind == lx_.SIDE:
                parts.once("side", lx, lx)
            elif kind == lx_.MANNER:
                parts.manners.append(lx)
            elif kind == lx_.KNOB:
                k = self._knob(group, k, parts)
                continue
            elif kind == lx_.OBJECT:
                parts.once("obj", lx, lx)
            elif kind == lx_.FILLER:
                pass
            elif kind == lx_.NAME and k + 1 < len(group) and group[k + 1].text in ("点", "处"):
                # "A点" names a place by itself ("捡起A点的物体"): read as "在A点"
                at = Lexeme(lx_.AT, None, lx.text, lx.start, lx.end)
                k = self._place([*group[:k], at, *group[k:]], k, parts) - 1
                continue
            elif kind == lx_.NAME:
                raise self._unknown_word(lx, next_lx=group[k + 1] if k + 1 < len(group) else None)
            elif kind == lx_.COORD:
                raise _error("a position needs 'to' or 'at' before it", lx, ("to (3, 4)", "到(3, 4)"))
            elif kind == lx_.UNIT:
                raise _error(f"{lx.text!r} needs a number before it", lx, ("four steps", "3 seconds", "四步"))
            else:
                raise _error(f"unexpected {lx.text!r}", lx, self.understood)
            k += 1
        return parts

    # ------------------------------------------------------------ one segment

    def segment(self, group: list[Lexeme]) -> Segment:
        p = self._parts(group)
        origins: dict[str, Lexeme] = {}
        if p.verb is not None:
            action = str(p.verb.value)
            origins["action"] = p.verb
        elif p.direction is not None or "toward" in p.places:
            action = "turn"  # "face B", "向左" alone
            origins["action"] = p.direction or p.places["toward"][1]
        else:
            raise _error("no action here", group[0], self.understood)
        words = self.vocabulary.actions[action]
        kind = words.kind
        shown = p.verb.text if p.verb is not None else words.en[0]

        target = facing = side = None
        places = dict(p.places)
        if kind == "locomotion":
            if "at" in places:
                raise _error(f"say where {shown!r} ends with 'to'", places["at"][1], ("to A", "到A"))
            target = places.pop("to", None)
            facing = places.pop("toward", None)
        elif kind == "gesture":
            target = places.pop("at", None)
            # "wave to B", "向B挥手": toward the point
            toward = [places.pop(s) for s in ("to", "toward") if s in places]
            if len(toward) > 1:
                raise _error("this segment already faces a place", toward[1][1])
            facing = toward[0] if toward else None
        else:  # turn, stand
            if "at" in places:
                target = places.pop("at")
            toward = [places.pop(s) for s in ("to", "toward") if s in places]
            if len(toward) > 1:
                raise _error("this segment already faces a place", toward[1][1])
            facing = toward[0] if toward else None
        if target is not None:
            origins["target"] = target[1]
        facing_value = None
        if facing is not None:
            facing_value = Facing(toward=facing[0])
            origins["facing"] = facing[1]

        if p.direction is not None:
            d = p.direction
            if kind == "gesture" and d.value in ("left", "right"):
                side = (str(d.value), d)
            elif kind == "turn":
                if facing_value is not None:
                    raise _error("turn either toward a place or by a direction, not both", d)
                degrees = p.degrees[0] if p.degrees is not None else (180.0 if d.value == "around" else 90.0)
                if d.value == "around" and p.degrees is not None:
                    raise _error("'around' is half a turn; give left or right with degrees", p.degrees[1])
                facing_value = Facing(turn=degrees if d.value != "right" else -degrees)
                origins["facing"] = p.degrees[1] if p.degrees is not None else d
            else:
                hint = (" (say 'turn left, then walk', or 'sidestep left')") if kind == "locomotion" else ""
                raise _error(f"{shown!r} does not take a direction{hint}", d)
        elif p.degrees is not None:
            raise _error("turn left or right by how many degrees?", p.degrees[1], ("turn left 45 degrees",))
        if p.degrees is not None and kind != "turn":
            raise _error(f"{shown!r} does not turn by degrees", p.degrees[1])
        if p.side is not None:
            if side is not None:
                raise _error("this segment already has a side", p.side)
            side = (str(p.side.value), p.side)
        if side is not None:
            origins["side"] = side[1]
        if p.obj is not None and not words.takes_object:
            raise _error(
                f"{shown!r} takes no object",
                p.obj,
                tuple(a for a, w in self.vocabulary.actions.items() if w.takes_object),
            )

        knobs: dict[str, tuple[Knob, Lexeme]] = {}
        for m in p.manners:
            manner = self.vocabulary.manners[int(m.value)]
            scales = manner.scales.get(kind)
            if not scales:
                raise _error(f"{m.text!r} does not apply to {shown!r}", m)
            for name, scale in scales.items():
                if name in knobs:
                    raise _error(f"{m.text!r}: the {name} knob is already set", m)
                knobs[name] = (Knob(name, scale=float(scale)), m)
        for knob, lx in p.knobs:
            if knob.name in knobs:
                raise _error(f"{lx.text!r}: the {knob.name} knob is already set", lx)
            knobs[knob.name] = (knob, lx)
        if knobs:
            origins["knobs"] = next(iter(knobs.values()))[1]
        for name in ("steps", "duration", "repetitions"):
            value = getattr(p, name)
            if value is not None:
                origins[name] = value[1]

        segment = Segment(
            action=action,
            steps=p.steps[0] if p.steps else None,
            target=target[0] if target else None,
            facing=facing_value,
            knobs=tuple(knobs[name][0] for name in sorted(knobs)),
            duration=p.duration[0] if p.duration else None,
            repetitions=p.repetitions[0] if p.repetitions else None,
            side=side[0] if side else None,
            span=(group[0].start, group[-1].end),
        )
        try:
            check_segment(segment, self.vocabulary, self.actions, self.points)
        except SegmentProblem as problem:
            if problem.field_name.startswith("knobs/"):
                at = knobs[segment.knobs[int(problem.field_name.split("/")[1])].name][1]
            else:
                at = origins.get(problem.field_name, origins["action"])
            raise _error(problem.message, at, problem.expected) from None
        return segment

    # ------------------------------------------------------------ the whole script

    def _check_character(self, name_lx: Lexeme) -> None:
        """A clause's character must be one of the listed ones (when they are listed)."""
        if self.characters is not None and name_lx.text not in self.characters:
            known = tuple(sorted(self.characters))
            shown = ", ".join(known) if known else "none"
            raise _error(
                f"no character {name_lx.text!r} in this command (its characters: {shown})", name_lx, known
            )

    def plan(self) -> Plan:
        text = self.text
        if len(text) > MAX_SCRIPT_CHARS:
            raise CommandError(
                f"a script may have at most {MAX_SCRIPT_CHARS} characters",
                offset=MAX_SCRIPT_CHARS,
                end=len(text),
                word=text[MAX_SCRIPT_CHARS : MAX_SCRIPT_CHARS + 20],
            )
        lexicon = build_lexicon(self.vocabulary, self.points, self.characters)
        try:
            lexemes = lex(text, lexicon, self.vocabulary)
        except CommandError as err:
            if err.word is None or not err.message.startswith("unknown word"):
                raise
            before = text[: err.offset].rstrip()
            if self.characters is not None and (not before or before[-1] in ";；\n"):
                # where a character's name goes: a Chinese name the cast does not have ("小刚挥手")
                known = tuple(sorted(self.characters))
                raise CommandError(
                    f"unknown word {err.word!r}: no character of this command (its characters: "
                    f"{', '.join(known) or 'none'}) and no action",
                    offset=err.offset,
                    end=err.end,
                    word=err.word,
                    expected=known,
                ) from None
            # the lexer knows the vocabulary, not which of its actions this model set has
            raise CommandError(
                err.message, offset=err.offset, end=err.end, word=err.word, expected=self.understood
            ) from None
        if not any(lx.kind not in (lx_.THEN, lx_.CHARSEP) for lx in lexemes):
            raise CommandError(
                "the script says nothing to do", offset=0, end=len(text), word=text, expected=self.understood
            )
        characters = []
        name_lexemes: list[Lexeme | None] = []
        for clause in _split(lexemes, (lx_.CHARSEP,)):
            k = 0
            if (
                len(clause) > 1
                and clause[1].kind == lx_.COLON
                and (clause[0].kind == lx_.NAME or _IDENTIFIER.fullmatch(clause[0].text))
            ):
                k = 2  # "A: walk", also "S: wave" where S is a word too, and "小明：挥手"
                name_lx: Lexeme | None = clause[0]
            else:
                while k < len(clause) and clause[k].kind == lx_.FILLER:
                    k += 1  # "character A walks"
                name_lx = None
                if k + 1 < len(clause) and clause[k].kind == lx_.NAME:
                    head = []
                    for lx in clause[k + 1 :]:
                        if lx.kind == lx_.THEN:
                            break
                        head.append(lx)
                    if not any(lx.kind == lx_.VERB for lx in head):
                        raise self._unknown_word(clause[k])
                    name_lx = clause[k]  # "A walks to P"
                    k += 1
                elif k < len(clause) and clause[k].kind == lx_.COLON:
                    raise _error("a character's name comes before ':'", clause[k], ("A: walk to P",))
            if name_lx is not None:
                self._check_character(name_lx)
            rest = clause[k:] if name_lx is not None else clause
            colon = next((lx for lx in rest if lx.kind == lx_.COLON), None)
            if colon is not None:
                raise _error("':' follows a character's name at the start", colon, ("A: walk to P; B: wave",))
            groups = _split(rest, (lx_.THEN,))
            if not groups:
                raise _error("this character has nothing to do", name_lx or clause[0], self.understood)
            segments = tuple(self.segment(g) for g in groups)
            characters.append(CharacterPlan(None if name_lx is None else name_lx.text, segments))
            name_lexemes.append(name_lx)

        def name_error(i: int) -> CommandError:
            lx = name_lexemes[i]
            if lx is None:
                first = characters[i].segments[0].span or (0, 0)
                return CommandError("", offset=first[0], end=first[1], word=text[first[0] : first[1]])
            return _error("", lx)

        check_character_names(characters, name_error)
        return Plan(tuple(characters), script=text)


def parse(
    text: str,
    *,
    actions: Collection[str] | None = None,
    points: Collection[str] | None = None,
    characters: Collection[str] | None = None,
    vocabulary: Vocabulary | None = None,
) -> Plan:
    """The plan a command script asks for.

    Parameters
    ----------
    text : the script, English or Chinese ("walk four steps to A, then wave", "走四步到达点A")
    actions : the actions the model set can play (the vocabulary's names); None allows every
        action of the vocabulary. An action outside it is an error naming the ones there are.
    points : the scene's named points; None allows any name. Multi-word and Chinese names
        ("front door", "门口") are recognised only when listed here.
    characters : the names the script may give its characters ("A walks to P; B waves");
        None allows any one-word Latin name. Another name is an error at its offset listing
        these; Chinese and multi-word names ("小明") are recognised only when listed here.
    vocabulary : the words; `default_vocabulary()` if omitted

    Raises
    ------
    CommandError
        with the character ``offset`` and ``end`` of the word at fault, the ``word`` and what
        would have been ``expected`` there.
    """
    if not isinstance(text, str):
        raise CommandError(f"a script is text, got {type(text).__name__}")
    vocabulary = vocabulary or default_vocabulary()
    if actions is not None:
        unknown = sorted(set(actions) - set(vocabulary.actions))
        if unknown:
            raise CommandError(
                f"the vocabulary has no action {unknown[0]!r}", expected=tuple(vocabulary.actions)
            )
    for kind, names in (("point", points), ("character", characters)):
        bad = [p for p in names or () if not isinstance(p, str) or not p.strip()]
        if bad:
            raise CommandError(f"a {kind}'s name must be non-empty text, got {bad[0]!r}")
    return _Parser(text, vocabulary, actions, points, characters).plan()
