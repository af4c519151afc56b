"""The command language's vocabulary: actions and their synonyms, manner words, knob names (as data)."""

from __future__ import annotations

import functools
import json
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from motionmodel.errors import CommandError

KINDS = ("locomotion", "turn", "stand", "gesture")
"""Action kinds: what a segment of that action may carry (steps and an end point for
locomotion, a turn or a facing for a turn, a duration for standing, a side, repetitions and a
place for a gesture)."""
SIDES = ("left", "right", "both")
LANGUAGES = ("en", "zh")


@dataclass(frozen=True)
class ActionWords:
    """One action of the vocabulary: its kind, the sides it accepts, and its synonyms."""

    name: str
    kind: str
    sides: tuple[str, ...]
    en: tuple[str, ...]
    zh: tuple[str, ...]
    takes_object: bool = False
    limb: str = "hand"


@dataclass(frozen=True)
class Manner:
    """Manner words ("slowly", "慢慢地") and the knob scales they mean, per action kind."""

    en: tuple[str, ...]
    zh: tuple[str, ...]
    scales: Mapping[str, Mapping[str, float]]


@dataclass(frozen=True)
class KnobWords:
    """A knob a script may set by name ("with speed 1.4", "速度为1.4") and the kinds it applies to."""

    name: str
    en: tuple[str, ...]
    zh: tuple[str, ...]
    kinds: tuple[str, ...]


@dataclass(frozen=True, eq=False)
class Vocabulary:
    """The words of the command language. Build with `Vocabulary.from_dict` or `default_vocabulary`."""

    actions: Mapping[str, ActionWords]
    objects_en: tuple[str, ...]
    objects_zh: tuple[str, ...]
    manners: tuple[Manner, ...]
    knobs: Mapping[str, KnobWords]

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], source: str = "vocabulary") -> Vocabulary:
        """Read a vocabulary from its JSON form (see ``semantics/vocabulary.json``)."""

        def words(
            entry: Mapping[str, Any], key: str, where: str, *, required: bool = True
        ) -> tuple[str, ...]:
            value = entry.get(key, [])
            if not isinstance(value, list) or not all(isinstance(w, str) and w.strip() for w in value):
                raise CommandError(f"{source}: {where}.{key} must be a list of non-empty strings")
            if required and not value:
                raise CommandError(f"{source}: {where}.{key} needs at least one word")
            return tuple(w.strip() if key == "zh" else " ".join(w.lower().split()) for w in value)

        if not isinstance(data.get("actions"), Mapping) or not data["actions"]:
            raise CommandError(f"{source}: 'actions' must map action names to their words")
        actions = {}
        for name, entry in data["actions"].items():
            where = f"actions.{name}"
            if not isinstance(entry, Mapping) or entry.get("kind") not in KINDS:
                raise CommandError(f"{source}: {where}.kind must be one of {', '.join(KINDS)}")
            sides = tuple(entry.get("sides", ()))
            if any(s not in SIDES for s in sides):
                raise CommandError(f"{source}: {where}.sides must be among {', '.join(SIDES)}")
            actions[name] = ActionWords(
                name,
                entry["kind"],
                sides,
                words(entry, "en", where),
                words(entry, "zh", where),
                takes_object=bool(entry.get("object", False)),
                limb=str(entry.get("limb", "hand")),
            )
            if actions[name].limb not in ("hand", "foot"):
                raise CommandError(f"{source}: {where}.limb must be hand or foot")
        objects = data.get("objects", {})
        manners = []
        for i, entry in enumerate(data.get("manners", [])):
            where = f"manners[{i}]"
            scales = {k: dict(entry[k]) for k in KINDS if k in entry}
            if not scales or any(
                not isinstance(v, int | float) or v <= 0 for s in scales.values() for v in s.values()
            ):
                raise CommandError(f"{source}: {where} needs positive knob scales for at least one kind")
            manners.append(Manner(words(entry, "en", where), words(entry, "zh", where), scales))
        knobs = {}
        for name, entry in data.get("knobs", {}).items():
            kinds = tuple(entry.get("kinds", ()))
            if not kinds or any(k not in KINDS for k in kinds):
                raise CommandError(f"{source}: knobs.{name}.kinds must be among {', '.join(KINDS)}")
            knobs[name] = KnobWords(
                name, words(entry, "en", f"knobs.{name}"), words(entry, "zh", f"knobs.{name}"), kinds
            )
        return cls(
            actions=actions,
            objects_en=words(objects, "en", "objects", required=False),
            objects_zh=words(objects, "zh", "objects", required=False),
            manners=tuple(manners),
            knobs=knobs,
        )

    def kind(self, action: str) -> str:
        return self.actions[action].kind

    def manner_for(self, kind: str, knobs: Mapping[str, float]) -> Manner | None:
        """The manner whose scales for ``kind`` are exactly ``knobs``, if any."""
        for manner in self.manners:
            if dict(manner.scales.get(kind, {})) == dict(knobs):
                return manner
        return None


def load_vocabulary(path: str | Path) -> Vocabulary:
    """Read a vocabulary JSON file."""
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise CommandError(f"{path}: cannot read the vocabulary: {exc}") from exc
    return Vocabulary.from_dict(data, source=str(path))


@functools.cache
def default_vocabulary() -> Vocabulary:
    """The vocabulary shipped with the library (``semantics/vocabulary.json``)."""
    text = resources.files("motionmodel.semantics").joinpath("vocabulary.json").read_text(encoding="utf-8")
    return Vocabulary.from_dict(json.loads(text), source="motionmodel/semantics/vocabulary.json")
