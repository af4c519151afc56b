"""BVH read and write.

Reading converts once to the library's conventions: metres, quaternions, every joint's actual
local translation. Two things differ between real files and are detected per file (and can be
overridden): the length unit, and what position channels mean ("replace" the OFFSET, as the
Bandai files do, or "add" to it, as the iClone files do). Writing goes back to the file's own
units, channel layout and position convention, so a read -> write round trip reproduces the
channel values.
"""

from __future__ import annotations

import io
import math
import os
import re
import weakref
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO

import numpy as np

from motionmodel.core.motion import Motion
from motionmodel.core.rotations import (
    euler_from_quats,
    make_continuous,
    quat_multiply,
    quats_about_axis,
    quats_from_euler,
)
from motionmodel.core.skeleton import (
    POSITION_CHANNELS,
    ROTATION_CHANNELS,
    EndSite,
    PositionMode,
    Skeleton,
)
from motionmodel.errors import BVHParseError
from motionmodel.io.bvh_layout import ChannelLayout, channel_layout
from motionmodel.io.bvh_positions import detect_position_mode, position_channels

Source = str | os.PathLike[str] | IO[bytes] | IO[str] | bytes

# Length units a BVH may use, with metres per unit and the plausible standing height of an
# adult in that unit. Detection picks the unit whose range holds the skeleton's height.
UNITS: dict[str, float] = {
    "m": 1.0,
    "cm": 0.01,
    "mm": 0.001,
    "inch": 0.0254,
    "inch/0.45": 0.0254 / 0.45,  # CMU's ASF/BVH unit: 1/0.45 inch
}
_HEIGHT_RANGES: list[tuple[str, float, float]] = [
    ("m", 0.3, 3.0),
    ("inch/0.45", 12.0, 45.0),
    ("inch", 45.0, 100.0),
    ("cm", 100.0, 300.0),
    ("mm", 1000.0, 3000.0),
]
_CHANNEL_NAMES = {c.lower(): c for c in POSITION_CHANNELS + ROTATION_CHANNELS}
MAX_JOINTS = 10_000
# Frame counts above 10**12 are no clip (and Python refuses to convert 4,300+ digit strings).
_MAX_FRAME_DIGITS = 12
# Channel counts, by their only valid spellings: str.isdigit accepts superscripts ("⁶"), int() does not.
_CHANNEL_COUNTS = {str(n): n for n in range(7)}
_TOKEN = re.compile(r"\S+")


def _float(text: str) -> float:
    """``float(text)`` for the numbers files hold: ASCII, no underscores. Python's float also
    takes other scripts' digits ("٣") and "1_0", which numpy's row reader refuses; accepting
    them here would make the header and the rows disagree on what a number is."""
    if not text.isascii() or "_" in text:
        raise ValueError(text)
    return float(text)


# --------------------------------------------------------------------------- header parsing
@dataclass
class BVHHeader:
    """A BVH file's HIERARCHY and MOTION header, in the file's units, with the lines they are on.

    ``read_bvh`` hands it to its ``check_header`` hook before reading any frame data, so that a
    caller can refuse a file by its header alone (``motionmodel.io.checked`` does).
    """

    names: list[str] = field(default_factory=list)
    parents: list[int] = field(default_factory=list)
    offsets: list[tuple[float, float, float]] = field(default_factory=list)
    channels: list[tuple[str, ...]] = field(default_factory=list)
    end_sites: list[tuple[int, tuple[float, float, float]]] = field(default_factory=list)
    joint_lines: list[int] = field(default_factory=list)  # 1-based line of each joint's name
    site_lines: list[int] = field(default_factory=list)  # 1-based line of each End Site's OFFSET
    n_frames: int = 0
    frame_time: float = 0.0
    frames_line: int = 0  # 1-based line of the frame count
    frame_time_line: int = 0  # 1-based line of the frame time
    data_line: int = 0  # 0-based index of the first MOTION data line

    @property
    def n_channels(self) -> int:
        return sum(len(c) for c in self.channels)


_Header = BVHHeader


class _Tokens:
    """The header's words up to MOTION, each with its 1-based line, read by index.

    A plain list and ``str.split`` keep the tokenizer at a few hundred nanoseconds a word (the
    iClone headers hold 1,600 of them); columns, needed only for error messages, are found
    again from the line when an error is raised. Lines are split as the parser reaches them, a
    whole line at a time, so a header refused at its 1,001st joint is not split to its end.
    """

    def __init__(self, lines: list[str], source: str | None) -> None:
        self.lines = lines
        self.source = source
        self.words: list[str] = []
        self.line_of: list[int] = []
        self.pos = 0
        self._next_line = 0  # index of the next line to split
        self._done = False  # MOTION or the end of the file reached

    def _fill(self, k: int) -> bool:
        """Split lines until word ``k`` exists; False if the header ends first."""
        words, line_of, lines = self.words, self.line_of, self.lines
        while len(words) <= k and not self._done:
            i = self._next_line
            if i >= len(lines):
                self._done = True
                break
            self._next_line = i + 1
            line = lines[i]
            found = line.split()
            if not found:
                continue
            if "MOTION" in line.upper():
                stop = next((n for n, w in enumerate(found) if w.upper() == "MOTION"), None)
                if stop is not None:
                    words.extend(found[: stop + 1])
                    line_of.extend([i + 1] * (stop + 1))
                    self._done = True
                    break
            words.extend(found)
            line_of.extend([i + 1] * len(found))
        return len(words) > k

    @property
    def last_line(self) -> int:
        return self.line_of[self.pos - 1] if self.pos else 1

    def column(self, k: int) -> int | None:
        line = self.line_of[k]
        first = k
        while first > 0 and self.line_of[first - 1] == line:
            first -= 1
        return _column_of_value(self.lines[line - 1], k - first)

    def error(self, message: str, k: int | None = None, **what: str) -> BVHParseError:
        """The error at word ``k`` (or after the last word read); ``what`` is field and expected."""
        if k is None:
            return BVHParseError(message, line=self.last_line, column=None, source=self.source, **what)
        return BVHParseError(message, line=self.line_of[k], column=self.column(k), source=self.source, **what)

    def next(self, expected: str) -> int:
        """Index of the next word (consumed)."""
        k = self.pos
        if k >= len(self.words) and not self._fill(k):
            raise self.error(f"file ends early: expected {expected}")
        self.pos = k + 1
        return k

    def peek_upper(self) -> str | None:
        if self.pos >= len(self.words) and not self._fill(self.pos):
            return None
        return self.words[self.pos].upper()

    def expect(self, keyword: str) -> int:
        k = self.next(repr(keyword))
        if self.words[k].upper() != keyword.upper():
            raise self.error(f"expected {keyword!r}, found {self.words[k][:40]!r}", k)
        return k

    def number(self, what: str) -> float:
        k = self.next(what)
        text = self.words[k]
        try:
            value = _float(text)
        except ValueError:
            raise self.error(f"expected {what} (a number), found {text[:40]!r}", k) from None
        if not math.isfinite(value):
            raise self.error(f"{what} must be finite, found {text[:40]!r}", k)
        return value

    def name_from(self, first: int) -> str:
        """A joint name starting at word ``first``: the words up to the end of its line or a '{'."""
        words, line_of, line = self.words, self.line_of, self.line_of[first]
        end = first + 1
        while end < len(words) and line_of[end] == line and words[end] != "{":
            end += 1
        self.pos = max(self.pos, end)
        return " ".join(words[first:end])


def _parse_offset(tokens: _Tokens) -> tuple[float, float, float]:
    tokens.expect("OFFSET")
    return (tokens.number("OFFSET x"), tokens.number("OFFSET y"), tokens.number("OFFSET z"))


def _parse_channels(tokens: _Tokens) -> tuple[str, ...]:
    tokens.expect("CHANNELS")
    count_k = tokens.next("channel count")
    count_text = tokens.words[count_k]
    count = _CHANNEL_COUNTS.get(count_text)
    if count is None:
        raise tokens.error(f"expected a channel count from 0 to 6, found {count_text[:40]!r}", count_k)
    names = []
    for _ in range(count):
        k = tokens.next("a channel name")
        name = _CHANNEL_NAMES.get(tokens.words[k].lower())
        if name is None:
            raise tokens.error(
                f"unknown channel {tokens.words[k][:40]!r}; expected one of "
                f"{', '.join(POSITION_CHANNELS + ROTATION_CHANNELS)}",
                k,
            )
        names.append(name)
    if len(set(names)) != len(names):
        raise tokens.error(f"repeated channel in {' '.join(names)}", count_k)
    return tuple(names)


def _parse_joints(tokens: _Tokens, header: _Header, root_k: int, max_joints: int) -> None:
    """The root joint and everything below it, with an explicit stack (no recursion, so any
    depth parses: limiting depth is the caller's decision)."""
    stack: list[int] = []

    def open_joint(name_k: int) -> None:
        if len(header.names) >= max_joints:
            raise tokens.error(
                f"more than {max_joints} joints",
                name_k,
                field="JOINT",
                expected=f"at most {max_joints} joints",
            )
        header.joint_lines.append(tokens.line_of[name_k])
        header.parents.append(stack[-1] if stack else -1)
        stack.append(len(header.names))
        header.names.append(tokens.name_from(name_k))
        tokens.expect("{")
        header.offsets.append(_parse_offset(tokens))
        header.channels.append(_parse_channels(tokens) if tokens.peek_upper() == "CHANNELS" else ())

    open_joint(root_k)
    while stack:
        k = tokens.next("JOINT, End Site or '}'")
        word = tokens.words[k].upper()
        if word == "}":
            stack.pop()
        elif word == "JOINT":
            open_joint(tokens.next("a joint name"))
        elif word == "END":
            tokens.expect("Site")
            tokens.expect("{")
            header.end_sites.append((stack[-1], _parse_offset(tokens)))
            header.site_lines.append(tokens.line_of[tokens.pos - 4])
            tokens.expect("}")
        else:
            raise tokens.error(f"expected JOINT, End Site or '}}', found {tokens.words[k][:40]!r}", k)


def _parse_header(lines: list[str], source: str | None, max_joints: int = MAX_JOINTS) -> _Header:
    fast = _parse_header_lines(lines, source, max_joints)
    if fast is not None:
        header, motion_line = fast
        _parse_motion_header(lines, motion_line, source, header)
        return header
    return _parse_header_tokens(lines, source, max_joints)


def _channels_of(words: list[str]) -> tuple[str, ...] | None:
    if len(words) < 2 or len(words) != 2 + _CHANNEL_COUNTS.get(words[1], -9):
        return None
    names = tuple(_CHANNEL_NAMES.get(w.lower(), "") for w in words[2:])
    return names if all(names) and len(set(names)) == len(names) else None


def _parse_header_lines(lines: list[str], source: str | None, max_joints: int) -> tuple[_Header, int] | None:
    """The hierarchy read line by line when it has the usual layout, else None.

    One statement per line (``JOINT name``, ``{``, ``OFFSET x y z``, ``CHANNELS n ...``,
    ``End Site``, ``}``), as every exporter writes it. This costs about one ``str.split``
    a line instead of Python work per word. Anything else, valid or not, returns None and is
    left to the word-by-word parser, which also produces the precise error messages; so this
    path only ever returns what that parser would. The checks run in the order of how often
    each statement comes (a joint's lines, then its body), exact-case spellings are tried
    before ``upper()``, and each distinct CHANNELS line is interpreted once (a file has one
    or two: 100 joints cost 2 interpretations, not 100).
    """
    header = _Header()
    names, parents, offsets, channels = header.names, header.parents, header.offsets, header.channels
    joint_lines = header.joint_lines
    stack: list[int] = []
    layouts: dict[tuple[str, ...], tuple[str, ...] | None] = {}
    expect = "hierarchy"
    for number, line in enumerate(lines, start=1):
        words = line.split()
        if not words:
            continue
        first = words[0]
        if expect == "channels":
            expect = "body"
            if first == "CHANNELS" or first.upper() == "CHANNELS":
                key = tuple(words)
                if key not in layouts:
                    layouts[key] = _channels_of(words)
                chans = layouts[key]
                if chans is None:
                    return None
                channels.append(chans)
                continue
            channels.append(())
        if expect == "body":
            if len(words) == 1:
                if first != "}":
                    return None
                stack.pop()
                expect = "body" if stack else "motion"
                continue
            key_word = first if first in ("JOINT", "End") else first.upper()
            if key_word == "JOINT" and stack:
                if len(words) == 2:
                    name = words[1]
                    if name == "{" or name.upper() == "MOTION":
                        return None
                elif "{" in words or any(w.upper() == "MOTION" for w in words):
                    return None
                else:
                    name = " ".join(words[1:])
                if len(names) >= max_joints:
                    # Every line so far was valid, so the word-by-word parser would stop here too.
                    raise BVHParseError(
                        f"more than {max_joints} joints",
                        line=number,
                        column=_column_of_value(line, 1),
                        source=source,
                        field="JOINT",
                        expected=f"at most {max_joints} joints",
                    )
                parents.append(stack[-1])
                names.append(name)
                joint_lines.append(number)
                expect = "open joint"
            elif key_word in ("End", "END") and len(words) == 2 and words[1].upper() == "SITE":
                expect = "open site"
            else:
                return None
        elif expect == "open joint" or expect == "open site":
            if len(words) != 1 or first != "{":
                return None
            if expect == "open joint":
                stack.append(len(names) - 1)
                expect = "joint offset"
            else:
                expect = "site offset"
        elif expect == "joint offset" or expect == "site offset":
            if len(words) != 4 or (first != "OFFSET" and first.upper() != "OFFSET"):
                return None
            try:
                offset = (_float(words[1]), _float(words[2]), _float(words[3]))
            except ValueError:
                return None
            if not math.isfinite(offset[0] + offset[1] + offset[2]):
                return None
            if expect == "joint offset":
                offsets.append(offset)
                expect = "channels"
            else:
                header.end_sites.append((stack[-1], offset))
                header.site_lines.append(number)
                expect = "close site"
        elif expect == "close site":
            if len(words) != 1 or first != "}":
                return None
            expect = "body"
        elif expect == "hierarchy":
            if len(words) != 1 or first.upper() != "HIERARCHY":
                return None
            expect = "root"
        elif expect == "root":
            if first.upper() != "ROOT" or len(words) < 2:
                return None
            if "{" in words or any(w.upper() == "MOTION" for w in words):
                return None
            parents.append(-1)
            names.append(" ".join(words[1:]))
            joint_lines.append(number)
            expect = "open joint"
        else:  # expect == "motion"
            return (header, number) if len(words) == 1 and first.upper() == "MOTION" else None
    return None


def _parse_header_tokens(lines: list[str], source: str | None, max_joints: int) -> _Header:
    tokens = _Tokens(lines, source)
    first = tokens.next("HIERARCHY")
    if tokens.words[first].upper() != "HIERARCHY":
        raise tokens.error(f"not a BVH file: expected 'HIERARCHY', found {tokens.words[first][:40]!r}", first)
    header = _Header()
    tokens.expect("ROOT")
    _parse_joints(tokens, header, tokens.next("the root joint's name"), max_joints)
    k = tokens.next("MOTION")
    word = tokens.words[k].upper()
    if word == "ROOT":
        raise tokens.error("files with several ROOT hierarchies are not supported", k)
    if word != "MOTION":
        raise tokens.error(f"expected 'MOTION' after the hierarchy, found {tokens.words[k][:40]!r}", k)
    _parse_motion_header(lines, tokens.line_of[k], source, header)
    return header


def _parse_motion_header(lines: list[str], motion_line: int, source: str | None, header: _Header) -> None:
    """Read 'Frames: N' and 'Frame Time: dt' after MOTION (1-based ``motion_line``) into
    ``header``, with their lines and where the data start."""
    words: list[tuple[str, int]] = []
    i = motion_line  # 0-based index of the line after MOTION
    while i < len(lines) and len(words) < 5:
        words.extend((w, i + 1) for w in lines[i].replace(":", ": ").split())
        i += 1

    def fail(message: str, line: int, field: str = "Frames") -> BVHParseError:
        return BVHParseError(message, line=line, source=source, field=field)

    if len(words) < 2 or words[0][0].lower() != "frames:":
        line = words[0][1] if words else motion_line + 1
        raise fail("expected 'Frames: N' after MOTION", line)
    frames_text, frames_line = words[1]
    if not (frames_text.isascii() and frames_text.isdigit()):
        raise fail(f"expected a whole number of frames, found {frames_text[:40]!r}", frames_line)
    if len(frames_text) > _MAX_FRAME_DIGITS:
        raise fail(
            f"frame count of {len(frames_text)} digits; expected at most {_MAX_FRAME_DIGITS}", frames_line
        )
    if len(words) < 5 or words[2][0].lower() != "frame" or words[3][0].lower() != "time:":
        raise fail("expected 'Frame Time: seconds' after the frame count", words[-1][1], "Frame Time")
    time_text, time_line = words[4]
    try:
        frame_time = _float(time_text)
    except ValueError:
        message = f"expected the frame time in seconds, found {time_text[:40]!r}"
        raise fail(message, time_line, "Frame Time") from None
    # 1 / frame_time is the motion's fps: a subnormal frame time (5e-324) would make it infinite.
    if not (math.isfinite(frame_time) and frame_time > 0 and math.isfinite(1.0 / frame_time)):
        message = f"frame time must be a positive number of seconds, found {time_text[:40]!r}"
        raise fail(message, time_line, "Frame Time")
    header.n_frames, header.frame_time = int(frames_text), frame_time
    header.frames_line, header.frame_time_line = frames_line, time_line
    header.data_line = time_line  # data start on the line after Frame Time


# --------------------------------------------------------------------------- motion block
def _parse_values(lines: list[str], header: _Header, source: str | None) -> np.ndarray:
    """The MOTION rows as a (frames, channels) array, checked row by row on failure."""
    n_channels = sum(len(c) for c in header.channels)
    data_lines = lines[header.data_line :]
    # Trailing blank lines are common; interior ones are not, and are errors below.
    end = len(data_lines)
    while end > 0 and not data_lines[end - 1].strip():
        end -= 1
    data_lines = data_lines[:end]
    if len(data_lines) != header.n_frames:
        _raise_row_error(data_lines, header, n_channels, source)
    if header.n_frames == 0:
        return np.zeros((0, n_channels))
    try:
        values = np.loadtxt(data_lines, dtype=np.float64, ndmin=2, comments=None)
    except ValueError:
        _raise_row_error(data_lines, header, n_channels, source)
    if values.shape != (header.n_frames, n_channels):
        _raise_row_error(data_lines, header, n_channels, source)
    # A finite sum means every value is finite (NaN and inf propagate); one reduction instead
    # of a boolean array. Only a sum that overflows or a real NaN takes the exact check.
    if not math.isfinite(float(values.sum())) and not np.isfinite(values).all():
        row, col = np.argwhere(~np.isfinite(values))[0]
        raise BVHParseError(
            f"channel value {values[row, col]} is not finite (frame {row}, channel {col + 1})",
            line=header.data_line + int(row) + 1,
            column=_column_of_value(data_lines[row], int(col)),
            source=source,
        )
    return values


def _column_of_value(line: str, index: int) -> int | None:
    for i, m in enumerate(_TOKEN.finditer(line)):
        if i == index:
            return m.start() + 1
    return None


def _raise_row_error(data_lines: list[str], header: _Header, n_channels: int, source: str | None) -> None:
    """Find the first offending MOTION row (slow path, only on error) and raise."""
    first = header.data_line + 1  # 1-based line of the first data row
    for i, line in enumerate(data_lines[: header.n_frames]):
        fields = line.split()
        if len(fields) != n_channels:
            raise BVHParseError(
                f"frame {i} has {len(fields)} values, expected {n_channels} (one per channel)",
                line=first + i,
                source=source,
            )
        for k, text in enumerate(fields):
            try:
                value = _float(text)
            except ValueError:
                raise BVHParseError(
                    f"expected a number, found {text[:40]!r}",
                    line=first + i,
                    column=_column_of_value(line, k),
                    source=source,
                ) from None
            if not np.isfinite(value):
                raise BVHParseError(
                    f"channel value {text[:40]!r} is not finite",
                    line=first + i,
                    column=_column_of_value(line, k),
                    source=source,
                )
    n = len(data_lines)
    if n < header.n_frames:
        raise BVHParseError(
            f"the header says Frames: {header.n_frames} but the file holds {n} frame rows (truncated file?)",
            line=first + n,
            source=source,
        )
    raise BVHParseError(
        f"the header says Frames: {header.n_frames} but the file holds {n} frame rows",
        line=first + header.n_frames,
        source=source,
    )


# --------------------------------------------------------------------------- conventions
def _chain_height(
    parents: list[int],
    offsets: list[tuple[float, float, float]],
    leaves: list[tuple[int, tuple[float, float, float]]],
) -> float:
    """Body height from bone lengths alone: longest leaf chain up plus down from the branch point.

    Orientation-free (rest poses lie along any axis), so it serves unit detection before we
    know what the channels mean. Plain lists and ``math.hypot``: for a hundred bones numpy's
    call overhead costs more than the arithmetic.
    """
    n = len(parents)
    dist = [0.0] * n
    children = [0] * n
    for j in range(1, n):
        dist[j] = dist[parents[j]] + math.hypot(*offsets[j])
        children[parents[j]] += 1
    leaf_dist = [dist[p] + math.hypot(*o) for p, o in leaves]
    if not leaf_dist:
        return max(dist, default=0.0)
    # Two longest chains through different children of the first branching joint.
    branch = 0
    while branch < n and children[branch] == 1:
        branch += 1
    if branch >= n:
        return float(max(leaf_dist))
    base = dist[branch]
    best: dict[int, float] = {}
    for (p, _), d in zip(leaves, leaf_dist, strict=True):
        j = p
        while j != -1 and parents[j] != branch and j != branch:
            j = parents[j]
        if j == branch or j == -1:
            continue
        best[j] = max(best.get(j, 0.0), d - base)
    top = sorted(best.values(), reverse=True)
    return float(sum(top[:2])) if top else float(max(leaf_dist))


def detect_unit(height_in_file_units: float) -> str:
    """The length unit whose plausible human height range holds ``height_in_file_units``."""
    for name, lo, hi in _HEIGHT_RANGES:
        if lo <= height_in_file_units <= hi:
            return name
    if not 0.0 < height_in_file_units < math.inf:
        return _HEIGHT_RANGES[0][0]  # no bones at all (or overflowing ones): metres, as before
    # Out of every range (a child, a giant, a prop): take the nearest range.
    logs = [
        min(abs(np.log(height_in_file_units / lo)), abs(np.log(height_in_file_units / hi)))
        for _, lo, hi in _HEIGHT_RANGES
    ]
    return _HEIGHT_RANGES[int(np.argmin(logs))][0]


def _find_pelvis(parents: np.ndarray) -> int:
    """The joint where the body branches (legs and spine): first joint with 2+ children."""
    counts = np.bincount(parents[1:], minlength=len(parents))
    j = 0
    while j < len(parents) and counts[j] == 1:
        j = int(np.flatnonzero(parents == j)[0])
    return j if j < len(parents) else 0


# --------------------------------------------------------------------------- public API
def _read_text(source: Source, source_name: str | None = None) -> tuple[str, str | None]:
    name: str | None
    if isinstance(source, bytes):
        raw, name = source, source_name
    elif isinstance(source, str | os.PathLike):
        path = Path(source)
        name = str(path)
        raw = path.read_bytes()
    else:
        name = getattr(source, "name", None)
        data = source.read()
        if isinstance(data, str):
            return data, source_name or (str(name) if name else None)
        raw = data
    name = source_name or name
    if b"\x00" in raw[:65536]:
        raise BVHParseError("not a BVH file: binary data (NUL bytes)", line=1, source=name)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        text = raw.decode("latin-1")
    return text, name


def read_bvh(
    source: Source,
    *,
    unit: str | None = None,
    position_mode: PositionMode | None = None,
    name: str | None = None,
    source_name: str | None = None,
    max_joints: int = MAX_JOINTS,
    check_header: Callable[[BVHHeader, str], None] | None = None,
) -> Motion:
    """Read a BVH file into a :class:`Motion` (metres, quaternions).

    Parameters
    ----------
    source : a path, an open file (text or binary) or the file's bytes
    unit : the file's length unit, one of ``UNITS`` ("cm", "inch/0.45", "m", ...); detected
        from the skeleton's height when None
    position_mode : "replace" (position channels are the joint's translation) or "add" (they
        displace it from its OFFSET); detected when None from where the feet land
    name : the motion's name; the stem of ``source_name`` by default
    source_name : the file name errors cite; the path's (or the file object's name) by default
    max_joints : refuse a hierarchy with more joints, as soon as the parser reaches one more
    check_header : called with the parsed header and the length unit before any frame data are
        read, to refuse a file by its header (raise a :class:`BVHParseError` subclass)

    Raises
    ------
    BVHParseError
        naming the line (and column) and what was expected.
    """
    text, read_name = _read_text(source, source_name)
    source_name = source_name or read_name
    lines = text.splitlines()
    header = _parse_header(lines, source_name, max_joints)
    if unit is None:
        unit = detect_unit(_chain_height(header.parents, header.offsets, header.end_sites))
    if unit not in UNITS:
        raise BVHParseError(f"unknown unit {unit!r}; expected one of {', '.join(UNITS)}", source=source_name)
    if check_header is not None:
        check_header(header, unit)
    values = _parse_values(lines, header, source_name)
    scale = UNITS[unit]
    parents = np.asarray(header.parents, dtype=np.int64)
    offsets_file = np.asarray(header.offsets, dtype=np.float64)
    site_parents = [p for p, _ in header.end_sites]
    site_offsets = np.asarray([o for _, o in header.end_sites], dtype=np.float64).reshape(-1, 3)

    channels = tuple(header.channels)
    n_frames, n_joints = header.n_frames, len(header.names)
    layout = channel_layout(channels)
    rotations, source_euler = _rotations(values, layout, n_joints)
    positions = position_channels(values, layout)
    if position_mode is None:
        position_mode = detect_position_mode(
            parents, offsets_file, site_parents, site_offsets, rotations, positions
        )
    local = positions.local(offsets_file, position_mode)

    # A joint whose translation never changes is a bone, whatever its channels say: fold it
    # into the skeleton's offsets so that only truly moving joints (the Bandai Hips) remain.
    effective = offsets_file.copy()
    moving: dict[int, np.ndarray] = {}
    below_root = positions.joints != 0
    if n_frames and below_root.any():
        constant = (local == local[:1]).all(axis=(0, 2))
        effective[positions.joints[constant & below_root]] = local[0, constant & below_root]
        for i in np.flatnonzero(~constant & below_root):
            moving[int(positions.joints[i])] = local[:, i] * scale
    # The end sites' offsets are rows of one array, read-only like the skeleton's own arrays.
    site_metres = site_offsets * scale
    site_metres.setflags(write=False)
    skeleton = Skeleton(
        names=tuple(header.names),
        parents=parents,
        offsets=effective * scale,
        channels=channels,
        end_sites=tuple(map(EndSite, site_parents, site_metres)),
        pelvis=_find_pelvis(parents),
        unit=unit,
        metres_per_unit=scale,
        position_mode=position_mode,
        file_offsets=None if np.array_equal(effective, offsets_file) else offsets_file * scale,
    )
    if len(positions.joints) and positions.joints[0] == 0:
        root_pos = local[:, 0] * scale
    else:
        root_pos = np.broadcast_to(offsets_file[0] * scale, (n_frames, 3))
    if name is None:
        name = Path(source_name).stem if source_name else ""
    return Motion(
        skeleton,
        1.0 / header.frame_time,
        root_pos,
        rotations,
        moving,
        name,
        source_euler,
    )


def _rotations(values: np.ndarray, layout: ChannelLayout, n_joints: int) -> tuple[np.ndarray, np.ndarray]:
    """Every joint's rotation channels as quaternions (T, J, 4), continuous in time, and the
    raw angles (T, J, 3).

    One conversion per Euler order. When every joint shares one order (the usual case) it
    runs once over all joints, and the raw angles are a view of ``values``: no copies, no
    identity fill that would be overwritten.
    """
    n_frames = len(values)
    if len(layout.euler) == 1 and not layout.partial and len(layout.euler[0].joints) == n_joints:
        group = layout.euler[0]
        angles = group.angles(values)
        return quats_from_euler(angles, group.order, continuous=True), angles
    rotations = np.empty((n_frames, n_joints, 4))
    rotations[:] = (0.0, 0.0, 0.0, 1.0)
    source_euler = np.zeros((n_frames, n_joints, 3))
    for j, axes, columns in layout.partial:
        # Fewer than three rotation channels (hand-made files): compose the axes given.
        for axis, i in zip(axes, columns, strict=True):
            rotations[:, j] = quat_multiply(
                rotations[:, j], quats_about_axis(axis, values[:, i], degrees=True)
            )
    for group in layout.euler:
        angles = group.angles(values)
        source_euler[:, group.joints] = angles
        rotations[:, group.joints] = quats_from_euler(angles, group.order)
    return make_continuous(rotations, inplace=True), source_euler


# --------------------------------------------------------------------------- writing
def _continuous_euler(quats: np.ndarray, order: str) -> np.ndarray:
    """Euler angles (T, ..., 3), degrees in [-180, 180), on a branch that changes smoothly in T.

    Every rotation has two Tait-Bryan solutions, e = (a, b, c) and alt = (a + 180, 180 - b,
    c + 180). Taking, frame by frame, the one nearer the previous frame's angles is what
    capture software does; the map e -> alt preserves the wrapped distance, so that greedy
    choice is exactly "switch branch wherever alt[t] is nearer e[t-1] than e[t] is", and the
    branch at each frame is the parity of those switches: one compiled pass with the
    conversion (core/kernels.py), for any number of joints at once (the axes after the first).
    """
    return euler_from_quats(quats, order, continuous=True)


def _prefer_source_angles(source: np.ndarray, quats: np.ndarray, order: str) -> np.ndarray:
    """The source file's angles (T, ..., 3) on every frame where they still give the motion's
    rotation, a continuous branch elsewhere. An unchanged clip keeps its source angles on every
    frame, and then no branch is computed at all."""
    same = np.abs(np.sum(quats_from_euler(source, order) * quats, axis=-1)) > 1.0 - 1e-12
    if same.all():
        return np.array(source)
    out = _continuous_euler(quats, order)
    out[same] = source[same]
    return out


@dataclass(frozen=True, eq=False)
class _WritePlan:
    """What writing a skeleton's motion as BVH takes that no frame changes: the text up to the
    MOTION block, the Euler conversions by joint group, and which column of each joint's
    [x y z | angles] every channel reads. Built once per skeleton, rotation order and whether
    the motion keeps its source angles (building it cost a 4-cycle synthesis a third of its
    BVH time)."""

    hierarchy: str
    groups: tuple[tuple[str, bool, np.ndarray], ...]  # (Euler order, from the source angles, joints)
    file_offsets: np.ndarray  # (J, 3), file units
    columns: np.ndarray  # (channels,), int, into the (T, 6 J) per-joint values


# Skeletons are immutable (their arrays are read-only), so a plan stays valid while one lives.
_PLANS: weakref.WeakKeyDictionary[Skeleton, dict[tuple[str | None, bool], _WritePlan]] = (
    weakref.WeakKeyDictionary()
)


def _write_plan(sk: Skeleton, rotation_order: str | None, has_source: bool) -> _WritePlan:
    plans = _PLANS.get(sk)
    if plans is None:
        plans = _PLANS.setdefault(sk, {})
    plan = plans.get((rotation_order, has_source))
    if plan is None:
        plan = plans[(rotation_order, has_source)] = _build_write_plan(sk, rotation_order, has_source)
    return plan


def _build_write_plan(sk: Skeleton, rotation_order: str | None, has_source: bool) -> _WritePlan:
    layout: list[tuple[str, ...]] = []
    # Joints by (Euler order, keeps its source angles): each group converted in one call.
    groups: dict[tuple[str, bool], list[int]] = {}
    for j in range(sk.n_joints):
        chans = sk.channels[j]
        if rotation_order is not None and (any(c in ROTATION_CHANNELS for c in chans) or not chans):
            positions = [c for c in chans if c in POSITION_CHANNELS]
            if not chans and j == 0:
                positions = list(POSITION_CHANNELS)
            chans = (*positions, *(f"{a}rotation" for a in rotation_order.upper()))
        layout.append(chans)
        rot = [c for c in chans if c in ROTATION_CHANNELS]
        if rot:
            order = _full_order(rot)
            from_source = has_source and chans == sk.channels[j] and len(rot) == 3
            groups.setdefault((order, from_source), []).append(j)
    # Each channel is one column of a joint's [x y z | its rotation channels' angles]: the
    # values are one gather (a column at a time, with a stack, cost as much as the conversion).
    columns: list[int] = []
    for j, chans in enumerate(layout):
        rot = [c for c in chans if c in ROTATION_CHANNELS]
        columns += (
            6 * j + ("XYZ".index(c[0]) if c in POSITION_CHANNELS else 3 + rot.index(c)) for c in chans
        )
    scale = sk.metres_per_unit
    return _WritePlan(
        hierarchy=_hierarchy_text(sk, layout),
        groups=tuple(
            (order, from_source, np.array(joints, dtype=np.intp))
            for (order, from_source), joints in groups.items()
        ),
        file_offsets=(sk.offsets if sk.file_offsets is None else sk.file_offsets) / scale,
        columns=np.array(columns, dtype=np.intp),
    )


def _channel_values(motion: Motion, plan: _WritePlan) -> np.ndarray:
    """The MOTION block's values (T, channels), in file units and degrees."""
    sk = motion.skeleton
    local = motion.local_translations() / sk.metres_per_unit
    euler = np.zeros((motion.n_frames, sk.n_joints, 3))
    for order, from_source, joints in plan.groups:
        if from_source:
            assert motion.source_euler is not None
            angles = _prefer_source_angles(motion.source_euler[:, joints], motion.rotations[:, joints], order)
        else:
            angles = _continuous_euler(motion.rotations[:, joints], order)
        euler[:, joints] = angles
    translations = local - plan.file_offsets if sk.position_mode == "add" else local
    per_joint = np.concatenate([translations, euler], axis=2).reshape(motion.n_frames, 6 * sk.n_joints)
    return per_joint[:, plan.columns]


def _full_order(rotation_channels: list[str]) -> str:
    """The Euler order of a joint's rotation channels, completed with the missing axes."""
    order = "".join(c[0] for c in rotation_channels)
    return order + "".join(a for a in "XYZ" if a not in order)


def _fmt(x: float) -> str:
    text = f"{x:.10g}"
    return "0" if text == "-0" else text


def _hierarchy_text(sk: Skeleton, layout: list[tuple[str, ...]]) -> str:
    """The HIERARCHY section: joints, offsets in file units, ``layout``'s channels, end sites."""
    out = io.StringIO()
    write = out.write
    write("HIERARCHY\n")
    children: list[list[int]] = [[] for _ in range(sk.n_joints)]
    for j in range(1, sk.n_joints):
        children[int(sk.parents[j])].append(j)
    sites: dict[int, list[np.ndarray]] = {}
    for s in sk.end_sites:
        sites.setdefault(s.parent, []).append(s.offset)
    scale = sk.metres_per_unit

    offsets = sk.offsets if sk.file_offsets is None else sk.file_offsets
    # Depth first with an explicit stack (any depth): ("open", j) writes a joint's head and
    # schedules its children, then its end sites and closing brace as ("close", j).
    stack: list[tuple[bool, int, int]] = [(True, 0, 0)]
    while stack:
        opening, j, depth = stack.pop()
        pad = "\t" * depth
        if not opening:
            for site in sites.get(j, []):
                e = site / scale
                write(f"{pad}\tEnd Site\n{pad}\t{{\n")
                write(f"{pad}\t\tOFFSET {_fmt(e[0])} {_fmt(e[1])} {_fmt(e[2])}\n{pad}\t}}\n")
            write(f"{pad}}}\n")
            continue
        write(f"{pad}{'ROOT' if j == 0 else 'JOINT'} {sk.names[j]}\n{pad}{{\n")
        o = offsets[j] / scale
        write(f"{pad}\tOFFSET {_fmt(o[0])} {_fmt(o[1])} {_fmt(o[2])}\n")
        if layout[j]:
            write(f"{pad}\tCHANNELS {len(layout[j])} {' '.join(layout[j])}\n")
        stack.append((False, j, depth))
        stack.extend((True, c, depth + 1) for c in reversed(children[j]))
    return out.getvalue()


def format_bvh(motion: Motion, *, rotation_order: str | None = None, fps: float | None = None) -> str:
    """The motion as BVH text, in its skeleton's units, channel layout and position convention.

    Parameters
    ----------
    rotation_order : write every joint's rotations in this Euler order ("ZXY", ...) instead of
        the order each joint was read with
    fps : resample to this frame rate first
    """
    if rotation_order is not None:
        rotation_order = rotation_order.upper()
        if sorted(rotation_order) != ["X", "Y", "Z"]:
            raise ValueError(f"rotation_order must be a permutation of XYZ, got {rotation_order!r}")
    if fps is not None and abs(fps - motion.fps) > 1e-9:
        from motionmodel.core.ops import resample

        motion = resample(motion, fps)
    plan = _write_plan(motion.skeleton, rotation_order, motion.source_euler is not None)
    values = _channel_values(motion, plan)
    parts = [plan.hierarchy, f"MOTION\nFrames: {motion.n_frames}\nFrame Time: {1.0 / motion.fps:.8g}\n"]
    if values.size:
        # "%.6f" of each value, compiled; imported here so that reading BVH never loads numba.
        from motionmodel.io.decimal_text import format_rows

        parts.append(format_rows(values))
    return "".join(parts)


def write_bvh(
    motion: Motion,
    path: str | os.PathLike[str] | IO[str],
    *,
    rotation_order: str | None = None,
    fps: float | None = None,
) -> None:
    """Write ``motion`` as BVH to ``path`` (a path or a text file). See :func:`format_bvh`."""
    text = format_bvh(motion, rotation_order=rotation_order, fps=fps)
    if isinstance(path, str | os.PathLike):
        Path(path).write_text(text)
    else:
        path.write(text)
