"""Command scripts into lexemes that keep their character offsets, for English and Chinese alike.

English words are matched as phrases (longest first, "pick up", "with long strides"), with the
third-person -s of a verb removed ("A walks"). Chinese has no spaces, so a run of Han characters
is cut by forward maximum matching against the same lexicon, numerals read as numbers
("二十", "两"). Words outside the lexicon are names (of points or characters) in English; in
Chinese, names are the Latin letters and digits between the characters ("到达点A"), and the
scene's points and the cast's names when they are listed ("小明走到门口").
"""

from __future__ import annotations

import functools
import re
from collections.abc import Collection
from dataclasses import dataclass
from typing import Any

from motionmodel.errors import CommandError
from motionmodel.semantics.vocabulary import Vocabulary

# Lexeme kinds
VERB, NUM, UNIT, COUNT, TO, AT, TOWARD, FACE, FOR, DIR, SIDE = (
    "verb", "number", "unit", "count", "to", "at", "toward", "face", "for", "direction", "side"
)  # fmt: skip
MANNER, KNOB, IS, TIMES, FILLER, OBJECT, THEN, CHARSEP, COLON, COORD, NAME = (
    "manner", "knob", "is", "times", "filler", "object", "then", "charsep", "colon", "coordinates", "name"
)  # fmt: skip

EN_NUMBERS = [
    "zero",
    "one",
    "two",
    "three",
    "four",
    "five",
    "six",
    "seven",
    "eight",
    "nine",
    "ten",
    "eleven",
    "twelve",
    "thirteen",
    "fourteen",
    "fifteen",
    "sixteen",
    "seventeen",
    "eighteen",
    "nineteen",
    "twenty",
]
ZH_DIGITS = {
    "零": 0,
    "一": 1,
    "二": 2,
    "两": 2,
    "三": 3,
    "四": 4,
    "五": 5,
    "六": 6,
    "七": 7,
    "八": 8,
    "九": 9,
}
ZH_NUMERAL_CHARS = frozenset(ZH_DIGITS) | {"十", "百"}

# The grammar's own words (the vocabulary file holds the actions, objects, manners and knobs).
GRAMMAR_EN: dict[str, tuple[str, Any]] = {
    **{w: (NUM, float(i)) for i, w in enumerate(EN_NUMBERS)},
    **dict.fromkeys(("step", "steps", "pace", "paces"), (UNIT, "steps")),
    **dict.fromkeys(("second", "seconds", "s", "sec", "secs"), (UNIT, "seconds")),
    **dict.fromkeys(("minute", "minutes", "min", "mins"), (UNIT, "minutes")),
    **dict.fromkeys(("time", "times"), (UNIT, "times")),
    **dict.fromkeys(("degree", "degrees", "deg"), (UNIT, "degrees")),
    "once": (COUNT, 1), "twice": (COUNT, 2), "thrice": (COUNT, 3),
    "to": (TO, None), "into": (TO, None), "until": (TO, None), "up to": (TO, None),
    "at": (AT, None), "by": (AT, None), "near": (AT, None), "from": (AT, None),
    "towards": (TOWARD, None), "toward": (TOWARD, None),
    "face": (FACE, None), "facing": (FACE, None), "to face": (FACE, None), "looking at": (FACE, None),
    "for": (FOR, None),
    "left": (DIR, "left"), "right": (DIR, "right"), "around": (DIR, "around"), "back": (DIR, "around"),
    "the left": (DIR, "left"), "the right": (DIR, "right"),
    **{f"{the}{s} {part}": (SIDE, s) for the in ("", "the ", "his ", "her ", "their ")
       for s in ("left", "right") for part in ("hand", "arm", "foot", "leg")},
    **{f"{the}both {part}": (SIDE, "both") for the in ("", "the ", "his ", "her ")
       for part in ("hands", "arms")},
    "is": (IS, None), "of": (IS, None), "=": (IS, None),
    "times": (UNIT, "times"),
    "the": (FILLER, None), "point": (FILLER, None), "with": (FILLER, None), "using": (FILLER, None),
    "character": (FILLER, None), "please": (FILLER, None),
    # walking forward is what walking is
    "forward": (FILLER, None), "forwards": (FILLER, None), "ahead": (FILLER, None),
    "straight": (FILLER, None), "straight ahead": (FILLER, None),
    "then": (THEN, None), "and": (THEN, None), "and then": (THEN, None), "after that": (THEN, None),
    "next": (THEN, None), "afterwards": (THEN, None),
}  # fmt: skip
GRAMMAR_ZH: dict[str, tuple[str, Any]] = {
    "步": (UNIT, "steps"), "秒": (UNIT, "seconds"), "秒钟": (UNIT, "seconds"),
    "分钟": (UNIT, "minutes"), "次": (UNIT, "times"), "下": (UNIT, "times"), "遍": (UNIT, "times"),
    "度": (UNIT, "degrees"),
    "到": (TO, None), "到达": (TO, None), "至": (TO, None),
    "在": (AT, None), "于": (AT, None),
    "向": (TOWARD, None), "朝": (TOWARD, None), "对着": (TOWARD, None), "对": (TOWARD, None),
    "面向": (FACE, None), "面对": (FACE, None), "朝向": (FACE, None),
    "左": (DIR, "left"), "右": (DIR, "right"), "后": (DIR, "around"),
    "转身": (DIR, "around"), "掉头": (DIR, "around"), "回头": (DIR, "around"),
    "向前": (FILLER, None), "往前": (FILLER, None), "一直": (FILLER, None), "笔直": (FILLER, None),
    "左手": (SIDE, "left"), "右手": (SIDE, "right"), "双手": (SIDE, "both"), "两只手": (SIDE, "both"),
    "左脚": (SIDE, "left"), "右脚": (SIDE, "right"), "左腿": (SIDE, "left"), "右腿": (SIDE, "right"),
    "为": (IS, None), "是": (IS, None), "乘以": (TIMES, None), "乘": (TIMES, None), "倍": (FILLER, None),
    "点": (FILLER, None), "处": (FILLER, None), "用": (FILLER, None), "地": (FILLER, None),
    "的": (FILLER, None),
    "持续": (FOR, None), "请": (FILLER, None), "角色": (FILLER, None), "人物": (FILLER, None),
    "然后": (THEN, None), "接着": (THEN, None), "之后": (THEN, None), "再": (THEN, None),
    "随后": (THEN, None), "并": (THEN, None), "和": (THEN, None),
}  # fmt: skip
PUNCT = {
    ",": THEN, "，": THEN, "、": THEN, ".": THEN, "。": THEN, "!": THEN, "！": THEN,
    ";": CHARSEP, "；": CHARSEP, "\n": CHARSEP, ":": COLON, "：": COLON,
}  # fmt: skip

_TOKEN = re.compile(
    r"(?P<space>[ \t\r\u3000]+)"
    r"|(?P<number>-?\d+(?:\.\d+)?)"
    r"|(?P<word>[A-Za-z_][A-Za-z0-9_]*)"
    r"|(?P<han>[\u3400-\u4dbf\u4e00-\u9fff]+)"
    r"|(?P<paren>[(（])"
    r"|(?P<punct>[,，、.。!！;；\n:：=])"
)
_NUM = r"-?\d+(?:\.\d+)?"
_COORD = re.compile(
    rf"[(（]\s*(?P<x>{_NUM})\s*[,，]\s*(?P<second>{_NUM})\s*(?:[,，]\s*(?P<z>{_NUM})\s*)?[)）]"
)
"""(x, z) on the ground, or (x, y, z) for an object y metres above it (as a scene point is)."""


@dataclass(frozen=True)
class Lexeme:
    """A word or phrase of the script: its kind, meaning, ``text`` and offsets [start, end)."""

    kind: str
    value: Any
    text: str
    start: int
    end: int


@dataclass(frozen=True, eq=False)
class Lexicon:
    """Phrase tables built from a vocabulary (and the scene's point names)."""

    en: dict[tuple[str, ...], list[tuple[str, Any]]]
    zh: dict[str, list[tuple[str, Any]]]
    en_longest: int
    zh_longest: int


def _split_preposition(phrase: str, table: dict[str, tuple[str, Any]], lang: str) -> tuple[str, str] | None:
    """A synonym like "go to" or "走到" is the verb followed by a preposition: (verb part, prep)."""
    for prep, (kind, _) in table.items():
        if kind not in (TO, TOWARD):
            continue
        if lang == "en" and phrase.endswith(" " + prep) and phrase != prep:
            return phrase[: -len(prep) - 1], prep
        if lang == "zh" and phrase.endswith(prep) and phrase != prep:
            return phrase[: -len(prep)], prep
    return None


@functools.lru_cache(maxsize=32)
def _vocabulary_tables(vocabulary: Vocabulary) -> tuple[dict, dict]:
    en: dict[tuple[str, ...], list[tuple[str, Any]]] = {tuple(k.split()): [v] for k, v in GRAMMAR_EN.items()}
    zh: dict[str, list[tuple[str, Any]]] = {k: [v] for k, v in GRAMMAR_ZH.items()}

    def add_en(phrase: str, meaning: list[tuple[str, Any]]) -> None:
        en[tuple(phrase.split())] = meaning

    for name, words in vocabulary.actions.items():
        for w in words.en:
            split = _split_preposition(w, GRAMMAR_EN, "en")
            add_en(w, [(VERB, name)] + ([GRAMMAR_EN[split[1]]] if split else []))
        for w in words.zh:
            split = _split_preposition(w, GRAMMAR_ZH, "zh")
            zh[w] = [(VERB, name)] + ([GRAMMAR_ZH[split[1]]] if split else [])
    for i, manner in enumerate(vocabulary.manners):
        for w in manner.en:
            add_en(w, [(MANNER, i)])
        for w in manner.zh:
            zh[w] = [(MANNER, i)]
    for name, k in vocabulary.knobs.items():
        for w in k.en:
            add_en(w, [(KNOB, name)])
        for w in k.zh:
            zh[w] = [(KNOB, name)]
    for w in vocabulary.objects_en:
        add_en(w, [(OBJECT, None)])
    for w in vocabulary.objects_zh:
        zh[w] = [(OBJECT, None)]
    return en, zh


def build_lexicon(
    vocabulary: Vocabulary, points: Collection[str] | None = None, characters: Collection[str] | None = None
) -> Lexicon:
    """The phrase tables for ``vocabulary``; the scene's ``points`` and the command's
    ``characters`` are names, matched before words."""
    return _lexicon(vocabulary, frozenset(points or ()) | frozenset(characters or ()))


@functools.lru_cache(maxsize=64)
def _lexicon(vocabulary: Vocabulary, points: frozenset[str]) -> Lexicon:
    # Cached: a scene's points (and a cast's names) repeat across requests, and building the
    # tables is most of the cost of parsing a short script.
    en_base, zh_base = _vocabulary_tables(vocabulary)
    en, zh = dict(en_base), dict(zh_base)
    for p in sorted(points):
        key = " ".join(p.lower().split())
        if re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*( [A-Za-z_][A-Za-z0-9_]*)*", key):
            en[tuple(key.split())] = [(NAME, p)]
            en[("the", *key.split())] = [(NAME, p)]
        elif re.fullmatch(r"[\u3400-\u4dbf\u4e00-\u9fff]+", p):
            zh[p] = [(NAME, p)]
    return Lexicon(
        en=en,
        zh=zh,
        en_longest=max(len(k) for k in en),
        zh_longest=max(len(k) for k in zh),
    )


def _zh_number(text: str) -> int:
    """A Chinese numeral below 1000: 四, 十二, 二十, 两百零五."""
    total, current = 0, 0
    for ch in text:
        if ch == "百":
            total += (current or 1) * 100
            current = 0
        elif ch == "十":
            total += (current or 1) * 10
            current = 0
        else:
            current = current * 10 + ZH_DIGITS[ch] if ch == "零" else ZH_DIGITS[ch]
    return total + current


def _deinflect(word: str) -> list[str]:
    out = []
    if word.endswith("es") and len(word) > 3:
        out.append(word[:-2])
    if word.endswith("s") and len(word) > 2:
        out.append(word[:-1])
    return out


def _unknown(text: str, start: int, end: int, vocabulary: Vocabulary) -> CommandError:
    return CommandError(
        f"unknown word {text[start:end]!r}",
        offset=start,
        end=end,
        word=text[start:end],
        expected=tuple(vocabulary.actions),
    )


def lex(text: str, lexicon: Lexicon, vocabulary: Vocabulary) -> list[Lexeme]:
    """The lexemes of ``text``; a character or word the language does not know raises `CommandError`."""
    raw: list[tuple[str, int, int]] = []  # (group, start, end)
    out: list[Lexeme] = []
    pos = 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None:
            raise CommandError(
                f"unexpected character {text[pos]!r}",
                offset=pos,
                end=pos + 1,
                word=text[pos],
                expected=("words", "numbers", "(x, z)", ", ; :"),
            )
        group = m.lastgroup or ""
        if group == "paren":
            c = _COORD.match(text, pos)
            if c is None:
                raise CommandError(
                    "a position is written (x, z), two numbers in metres, "
                    "or (x, y, z) for an object y above it",
                    offset=pos,
                    end=pos + 1,
                    word=text[pos],
                    expected=("(3, 4)", "(-2.5, 1)", "(3, 0.4, 4)"),
                )
            raw.append(("coord", pos, c.end()))
            pos = c.end()
            continue
        if group != "space":
            raw.append((group, m.start(), m.end()))
        pos = m.end()

    i = 0
    while i < len(raw):
        group, start, end = raw[i]
        if group == "coord":
            c = _COORD.match(text, start)
            assert c is not None  # matched above
            numbers = tuple(float(v) for v in (c["x"], c["second"], c["z"]) if v is not None)
            out.append(Lexeme(COORD, numbers, text[start:end], start, end))
        elif group == "number":
            out.append(Lexeme(NUM, float(text[start:end]), text[start:end], start, end))
        elif group == "punct":
            kind = PUNCT.get(text[start], IS)
            out.append(Lexeme(kind, None, text[start:end], start, end))
        elif group == "han":
            out += _lex_han(text, start, end, lexicon, vocabulary)
        else:  # a run of English words, matched as the longest phrase at each word
            n = 0
            while i + n < len(raw) and raw[i + n][0] == "word":
                n += 1
            words = [text[s:e].lower() for _, s, e in raw[i : i + n]]
            j = 0
            while j < n:
                matched = _match_en(words, j, lexicon)
                if matched is None:
                    s, e = raw[i + j][1], raw[i + j][2]
                    out.append(Lexeme(NAME, text[s:e], text[s:e], s, e))
                    j += 1
                    continue
                length, meaning = matched
                s, e = raw[i + j][1], raw[i + j + length - 1][2]
                out += [Lexeme(kind, value, text[s:e], s, e) for kind, value in meaning]
                j += length
            i += n
            continue
        i += 1
    return out


def _match_en(words: list[str], j: int, lexicon: Lexicon) -> tuple[int, list[tuple[str, Any]]] | None:
    for length in range(min(lexicon.en_longest, len(words) - j), 0, -1):
        phrase = tuple(words[j : j + length])
        if phrase in lexicon.en:
            return length, lexicon.en[phrase]
        # "A walks", "B picks up": a verb phrase whose first word has a third-person -s
        for base in _deinflect(phrase[0]):
            meaning = lexicon.en.get((base, *phrase[1:]))
            if meaning is not None and meaning[0][0] == VERB:
                return length, meaning
    return None


def _han_options(text: str, pos: int, end: int, lexicon: Lexicon) -> list[tuple[int, list[tuple[str, Any]]]]:
    """Every word that can start at ``pos``, longest first: lexicon entries and a numeral run."""
    options = [
        (length, lexicon.zh[text[pos : pos + length]])
        for length in range(min(lexicon.zh_longest, end - pos), 0, -1)
        if text[pos : pos + length] in lexicon.zh
    ]
    stop = pos
    while stop < end and text[stop] in ZH_NUMERAL_CHARS:
        stop += 1
    if stop > pos:
        options.append((stop - pos, [(NUM, float(_zh_number(text[pos:stop])))]))
        options.sort(key=lambda o: -o[0])
    return options


def _lex_han(text: str, start: int, end: int, lexicon: Lexicon, vocabulary: Vocabulary) -> list[Lexeme]:
    """Cut a run of Han characters into the fewest words that cover it (ties: longest first).

    Plain forward maximum matching reads "走到达点A" as 走到|达|点|A and fails on 达; the
    fewest-words cut is 走|到达|点|A.
    """
    inf = end - start + 1
    best = [inf] * (end - start + 1)
    best[end - start] = 0
    pick: dict[int, tuple[int, list[tuple[str, Any]]]] = {}
    for pos in range(end - 1, start - 1, -1):
        for length, meaning in _han_options(text, pos, end, lexicon):
            if best[pos + length - start] + 1 < best[pos - start]:
                best[pos - start] = best[pos + length - start] + 1
                pick[pos] = (length, meaning)
    if best[0] >= inf:
        # The unknown word starts at the furthest point any cut reaches, and runs to the next known one.
        reach = {start}
        for pos in range(start, end):
            if pos in reach:
                reach.update(pos + n for n, _ in _han_options(text, pos, end, lexicon))
        bad = max(reach)
        stop = bad + 1
        while stop < end and not _han_options(text, stop, end, lexicon):
            stop += 1
        raise _unknown(text, bad, stop, vocabulary)
    out = []
    pos = start
    while pos < end:
        length, meaning = pick[pos]
        out += [Lexeme(kind, value, text[pos : pos + length], pos, pos + length) for kind, value in meaning]
        pos += length
    return out


def _match_zh(text: str, pos: int, end: int, lexicon: Lexicon) -> tuple[int, list[tuple[str, Any]]] | None:
    for length in range(min(lexicon.zh_longest, end - pos), 0, -1):
        meaning = lexicon.zh.get(text[pos : pos + length])
        if meaning is not None:
            return length, meaning
    return None
