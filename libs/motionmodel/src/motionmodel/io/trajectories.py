"""Pedestrian paths on disk: ETH/UCY annotations, ``frame id x y`` text, MOTChallenge text, tracks JSON.

Every reader returns a list of :class:`Trajectory`, one per pedestrian, sorted by id, each with
strictly increasing frame numbers. Image coordinates are pixels with (0, 0) the top-left corner,
x to the right and y down; ground coordinates are metres.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

import numpy as np

from motionmodel.errors import MotionShapeError, TrajectoryParseError

TRACKS_JSON_FORMAT = "motionmodel.tracks/1"


@dataclass(frozen=True, eq=False)
class Trajectory:
    """One pedestrian's path.

    Attributes
    ----------
    id : int
        Identity, unique within a file or a tracking result.
    frames : array, shape (n,), int
        Frame numbers, strictly increasing (0-based video frames for tracks; as stored otherwise).
    image : array, shape (n, 2) or None
        Image point per frame (the feet for tracks), pixels (x right, y down).
    ground : array, shape (n, 2) or None
        Ground-plane position per frame, metres.
    boxes : array, shape (n, 4) or None
        Image boxes (left, top, width, height), pixels.
    scores : array, shape (n,) or None
        Detection confidence per frame (NaN where the frame was filled in).
    interpolated : array, shape (n,), bool
        True where the frame was filled in by the offline pass rather than detected.
    """

    id: int
    frames: np.ndarray
    image: np.ndarray | None = None
    ground: np.ndarray | None = None
    boxes: np.ndarray | None = None
    scores: np.ndarray | None = None
    interpolated: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=bool))

    def __post_init__(self) -> None:
        frames = np.asarray(self.frames, dtype=np.int64).reshape(-1)
        n = frames.shape[0]
        if n and np.any(np.diff(frames) <= 0):
            raise MotionShapeError(f"trajectory {self.id}: frames must be strictly increasing")
        object.__setattr__(self, "frames", frames)
        for name, width in (("image", 2), ("ground", 2), ("boxes", 4)):
            value = getattr(self, name)
            if value is None:
                continue
            arr = np.asarray(value, dtype=np.float64)
            if arr.shape != (n, width):
                raise MotionShapeError(
                    f"trajectory {self.id}: {name} must be ({n}, {width}), got {arr.shape}"
                )
            object.__setattr__(self, name, arr)
        if self.scores is not None:
            scores = np.asarray(self.scores, dtype=np.float64).reshape(-1)
            if scores.shape != (n,):
                raise MotionShapeError(f"trajectory {self.id}: scores must be ({n},), got {scores.shape}")
            object.__setattr__(self, "scores", scores)
        interp = np.asarray(self.interpolated, dtype=bool).reshape(-1)
        if interp.shape[0] == 0:
            interp = np.zeros(n, dtype=bool)
        if interp.shape != (n,):
            raise MotionShapeError(f"trajectory {self.id}: interpolated must be ({n},), got {interp.shape}")
        object.__setattr__(self, "interpolated", interp)

    def __len__(self) -> int:
        return int(self.frames.shape[0])

    @property
    def first_frame(self) -> int:
        return int(self.frames[0])

    @property
    def last_frame(self) -> int:
        return int(self.frames[-1])

    def with_ground(self, ground: np.ndarray) -> Trajectory:
        """The same trajectory with ground positions (n, 2) in metres."""
        return Trajectory(
            self.id, self.frames, self.image, ground, self.boxes, self.scores, self.interpolated
        )


def _trajectories_from_rows(
    frames: np.ndarray,
    ids: np.ndarray,
    *,
    image: np.ndarray | None = None,
    ground: np.ndarray | None = None,
    boxes: np.ndarray | None = None,
    scores: np.ndarray | None = None,
    source: str,
) -> list[Trajectory]:
    """Group per-row arrays by id into trajectories, frames sorted; duplicate (id, frame) is an error."""
    out: list[Trajectory] = []
    for pid in np.unique(ids):
        rows = np.flatnonzero(ids == pid)
        order = rows[np.argsort(frames[rows], kind="stable")]
        f = frames[order]
        dup = np.flatnonzero(np.diff(f) == 0)
        if dup.size:
            raise TrajectoryParseError(
                f"id {int(pid)} has two rows for frame {int(f[dup[0]])}", source=source
            )
        out.append(
            Trajectory(
                int(pid),
                f,
                image=None if image is None else image[order],
                ground=None if ground is None else ground[order],
                boxes=None if boxes is None else boxes[order],
                scores=None if scores is None else scores[order],
            )
        )
    return out


def _load_table(path: str | Path, *, min_columns: int, delimiter: str | None = None) -> np.ndarray:
    """Numeric rows of a text table as (N, C) float64; blank lines and ``#`` comments skipped."""
    source = str(path)
    rows: list[list[float]] = []
    linenos: list[int] = []
    width: int | None = None
    with open(path, encoding="utf-8") as handle:
        try:
            for lineno, line in enumerate(handle, start=1):
                text = line.split("#", 1)[0].strip()
                if not text:
                    continue
                parts = text.split(delimiter) if delimiter else text.replace(",", " ").split()
                try:
                    values = [float(p) for p in parts if p.strip() != ""]
                except ValueError:
                    bad = next(p for p in parts if not _is_float(p))
                    raise TrajectoryParseError(
                        f"not a number: {bad.strip()[:40]!r}", line=lineno, source=source
                    ) from None
                if len(values) < min_columns:
                    raise TrajectoryParseError(
                        f"expected at least {min_columns} columns, got {len(values)}",
                        line=lineno,
                        source=source,
                    )
                if width is None:
                    width = len(values)
                elif len(values) != width:
                    raise TrajectoryParseError(
                        f"expected {width} columns like the first row, got {len(values)}",
                        line=lineno,
                        source=source,
                    )
                rows.append(values)
                linenos.append(lineno)
        except UnicodeDecodeError as exc:
            raise TrajectoryParseError(f"not a text file: {exc}", source=source) from exc
    if not rows:
        raise TrajectoryParseError("no data rows", source=source)
    table = np.asarray(rows, dtype=np.float64)
    if not np.all(np.isfinite(table)):
        row = int(np.flatnonzero(~np.all(np.isfinite(table), axis=1))[0])
        raise TrajectoryParseError("non-finite value", line=linenos[row], source=source)
    return table


def _is_float(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _integer_column(table: np.ndarray, column: int, name: str, source: str) -> np.ndarray:
    values = table[:, column]
    rounded = np.round(values)
    # Beyond 2**53 a float no longer holds every integer (and past 2**63 the cast is undefined).
    bad = np.flatnonzero((np.abs(values - rounded) > 1e-6) | (np.abs(values) > _MAX_INTEGER))
    if bad.size:
        raise TrajectoryParseError(
            f"{name} must be an integer of magnitude at most 2**53, "
            f"got {values[bad[0]]:g} (data row {bad[0] + 1})",
            line=None,
            source=source,
        )
    return rounded.astype(np.int64)


def read_eth_obsmat(path: str | Path) -> list[Trajectory]:
    """Read an ETH (EWAP) ``obsmat.txt``: ``frame id x z y vx vz vy``, metres.

    Returns
    -------
    list of Trajectory with ``ground`` (n, 2) = (x, y) metres and ``frames`` the video frame numbers.
    """
    source = str(path)
    table = _load_table(path, min_columns=8)
    if table.shape[1] != 8:
        raise TrajectoryParseError(
            f"an obsmat has 8 columns (frame id x z y vx vz vy), got {table.shape[1]}", source=source
        )
    frames = _integer_column(table, 0, "frame", source)
    ids = _integer_column(table, 1, "id", source)
    return _trajectories_from_rows(frames, ids, ground=table[:, [2, 4]], source=source)


def read_frame_id_xy(path: str | Path) -> list[Trajectory]:
    """Read the standard ``frame id x y`` text (tab-, space- or comma-separated), metres.

    This is the format of the ETH/UCY trajectory-prediction splits (``sgan_format``).
    """
    source = str(path)
    table = _load_table(path, min_columns=4)
    if table.shape[1] != 4:
        raise TrajectoryParseError(f"expected 4 columns (frame id x y), got {table.shape[1]}", source=source)
    frames = _integer_column(table, 0, "frame", source)
    ids = _integer_column(table, 1, "id", source)
    return _trajectories_from_rows(frames, ids, ground=table[:, 2:4], source=source)


_MAX_INTEGER = 2.0**53
# A UCY spline interpolated onto more frames than this (a week at 30 fps) is a broken file.
MAX_SPLINE_FRAMES = 20_000_000

# The UCY spline files store points centred in a 720x576 frame with y up.
UCY_FRAME_SIZE = (720, 576)


def read_ucy_vsp(
    path: str | Path, *, vsp_to_world: np.ndarray | None = None, frame_size: tuple[int, int] = UCY_FRAME_SIZE
) -> list[Trajectory]:
    """Read a UCY "Crowds-by-Example" ``annotation.vsp`` (splines of ``x y frame gaze`` control points).

    Each spline's control points are linearly interpolated onto every integer frame between its
    first and last control point.

    Parameters
    ----------
    path : path of the ``.vsp`` file.
    vsp_to_world : array, shape (3, 3), optional
        Maps ``[x_vsp, y_vsp, 1]`` to world metres (``H_ucy_vsp_to_world.txt``); if given, ``ground`` is set.
    frame_size : (width, height) of the video the spline coordinates are centred in, pixels.

    Returns
    -------
    list of Trajectory, ids 1.. in spline order, ``image`` in pixels (``col = x + w/2``, ``row = h/2 - y``).
    """
    source = str(path)
    with open(path, encoding="utf-8", errors="replace") as handle:
        lines = handle.read().splitlines()
    pos = 0

    def header(kind: str) -> int:
        nonlocal pos
        while pos < len(lines) and not lines[pos].strip():
            pos += 1
        if pos >= len(lines):
            raise TrajectoryParseError(f"file ends where {kind} was expected", line=pos, source=source)
        head = lines[pos].split("-", 1)[0].strip()
        # ASCII digits only (int() also takes other scripts' digits, and fails on 4,300+ of them);
        # a count can be no larger than the lines left to hold what it counts.
        if not (head.isascii() and head.isdigit()) or len(head) > 9 or int(head) > len(lines) - pos:
            raise TrajectoryParseError(
                f"expected {kind} (a whole number no larger than the lines that follow), "
                f"got {lines[pos][:80]!r}",
                line=pos + 1,
                source=source,
            )
        pos += 1
        return int(head)

    n_splines = header("the number of splines")
    half_w, half_h = frame_size[0] / 2.0, frame_size[1] / 2.0
    out: list[Trajectory] = []
    for spline in range(n_splines):
        n_points = header(f"the number of control points of spline {spline + 1}")
        if n_points == 0:
            raise TrajectoryParseError(f"spline {spline + 1} has no control points", line=pos, source=source)
        first_line = pos + 1
        pts = np.empty((n_points, 3))
        for k in range(n_points):
            if pos >= len(lines):
                raise TrajectoryParseError(f"spline {spline + 1} ends early", line=pos, source=source)
            # Coordinates may be negative, so split on the " - (2D point" marker rather than on "-".
            fields = lines[pos].split(" - ", 1)[0].split()
            try:
                pts[k] = [float(fields[0]), float(fields[1]), float(fields[2])]
            except (ValueError, IndexError):
                raise TrajectoryParseError(
                    f"expected 'x y frame gaze', got {lines[pos][:40]!r}", line=pos + 1, source=source
                ) from None
            pos += 1
        if not np.isfinite(pts).all():
            row = int(np.flatnonzero(~np.isfinite(pts).all(axis=1))[0])
            raise TrajectoryParseError(
                f"spline {spline + 1}: a control point is not finite", line=first_line + row, source=source
            )
        if pts[:, 2].max() - pts[:, 2].min() > MAX_SPLINE_FRAMES:
            raise TrajectoryParseError(
                f"spline {spline + 1} spans {pts[:, 2].max() - pts[:, 2].min():.3g} frames; "
                f"expected at most {MAX_SPLINE_FRAMES:,}",
                line=first_line,
                source=source,
            )
        order = np.argsort(pts[:, 2], kind="stable")
        pts = pts[order]
        keep = np.concatenate([[True], np.diff(pts[:, 2]) > 0])
        pts = pts[keep]
        frames = np.arange(math.ceil(pts[0, 2]), math.floor(pts[-1, 2]) + 1)
        x = np.interp(frames, pts[:, 2], pts[:, 0])
        y = np.interp(frames, pts[:, 2], pts[:, 1])
        image = np.stack([x + half_w, half_h - y], axis=1)
        ground = None
        if vsp_to_world is not None:
            h = np.asarray(vsp_to_world, dtype=np.float64)
            hom = np.stack([x, y, np.ones_like(x)], axis=1) @ h.T
            ground = hom[:, :2] / hom[:, 2:3]
        out.append(Trajectory(spline + 1, frames, image=image, ground=ground))
    return out


MOT_COLUMNS = ("frame", "id", "bb_left", "bb_top", "bb_width", "bb_height", "conf", "x", "y", "z")


@dataclass(frozen=True)
class MOTTable:
    """Rows of a MOTChallenge text file, struct of arrays.

    Attributes
    ----------
    frames : (N,) int, 1-based.   ids : (N,) int (-1 for detections).
    boxes : (N, 4) float, (left, top, width, height) pixels.   scores : (N,) float (the ``conf`` column).
    extra : (N, k) float, the columns after ``conf`` (world x, y, z; or class and visibility for MOT17).
    """

    frames: np.ndarray
    ids: np.ndarray
    boxes: np.ndarray
    scores: np.ndarray
    extra: np.ndarray

    def __len__(self) -> int:
        return int(self.frames.shape[0])

    def select(self, mask: np.ndarray) -> MOTTable:
        return MOTTable(
            self.frames[mask], self.ids[mask], self.boxes[mask], self.scores[mask], self.extra[mask]
        )

    def in_frame(self, frame: int) -> MOTTable:
        return self.select(self.frames == frame)


def read_mot(path: str | Path) -> MOTTable:
    """Read a MOTChallenge text file (``frame,id,left,top,width,height,conf[,x,y,z]``), 7 to 10 columns."""
    source = str(path)
    table = _load_table(path, min_columns=6)
    frames = _integer_column(table, 0, "frame", source)
    ids = _integer_column(table, 1, "id", source)
    scores = table[:, 6] if table.shape[1] > 6 else np.ones(len(table))
    if np.any(table[:, 4] <= 0) or np.any(table[:, 5] <= 0):
        line = int(np.flatnonzero((table[:, 4] <= 0) | (table[:, 5] <= 0))[0]) + 1
        raise TrajectoryParseError(f"box width and height must be positive (data row {line})", source=source)
    return MOTTable(frames, ids, table[:, 2:6].copy(), scores.copy(), table[:, 7:].copy())


def mot_from_trajectories(tracks: Iterable[Trajectory], *, frame_offset: int = 1) -> MOTTable:
    """Flatten tracks with boxes into MOT rows.

    ``frame_offset`` turns the tracks' 0-based frames into MOT's 1-based ones.
    """
    frames, ids, boxes, scores, extra = [], [], [], [], []
    for t in tracks:
        if t.boxes is None:
            raise MotionShapeError(f"trajectory {t.id} has no boxes; MOT text needs them")
        n = len(t)
        frames.append(t.frames + frame_offset)
        ids.append(np.full(n, t.id, dtype=np.int64))
        boxes.append(t.boxes)
        sc = np.ones(n) if t.scores is None else np.where(np.isfinite(t.scores), t.scores, 1.0)
        scores.append(sc)
        world = np.full((n, 3), -1.0)
        if t.ground is not None:
            world[:, :2] = t.ground
            world[:, 2] = 0.0
        extra.append(world)
    if not frames:
        empty = np.zeros(0)
        return MOTTable(
            empty.astype(np.int64), empty.astype(np.int64), np.zeros((0, 4)), empty, np.zeros((0, 3))
        )
    order_f = np.concatenate(frames)
    order_i = np.concatenate(ids)
    order = np.lexsort((order_i, order_f))
    return MOTTable(
        order_f[order],
        order_i[order],
        np.concatenate(boxes)[order],
        np.concatenate(scores)[order],
        np.concatenate(extra)[order],
    )


def format_mot(table: MOTTable) -> str:
    """MOTChallenge text, 10 columns, one row per box (world x, y, z = -1 when unknown)."""
    extra = np.full((len(table), 3), -1.0)
    k = min(3, table.extra.shape[1]) if table.extra.ndim == 2 else 0
    if k:
        extra[:, :k] = table.extra[:, :k]
    lines = [
        f"{f},{i},{b[0]:.2f},{b[1]:.2f},{b[2]:.2f},{b[3]:.2f},{s:.4g},{e[0]:.4g},{e[1]:.4g},{e[2]:.4g}"
        for f, i, b, s, e in zip(table.frames, table.ids, table.boxes, table.scores, extra, strict=True)
    ]
    return "\n".join(lines) + ("\n" if lines else "")


def write_mot(tracks: Iterable[Trajectory] | MOTTable, path: str | Path) -> None:
    """Write tracks (0-based frames) or a MOT table as MOTChallenge text."""
    table = tracks if isinstance(tracks, MOTTable) else mot_from_trajectories(tracks)
    Path(path).write_text(format_mot(table), encoding="utf-8")


def _list_or_none(arr: np.ndarray | None, decimals: int) -> list[Any] | None:
    if arr is None:
        return None
    rounded = np.round(arr, decimals)
    return (
        [None if isinstance(v, float) and math.isnan(v) else v for v in rounded.tolist()]
        if arr.ndim == 1
        else rounded.tolist()
    )


def tracks_to_dict(
    tracks: Sequence[Trajectory],
    *,
    meta: Mapping[str, Any] | None = None,
    extras: Mapping[int, Mapping[str, Any]] | None = None,
) -> dict[str, Any]:
    """A JSON-ready dict: ``{"format", "meta", "tracks": [...]}``.

    Each track is ``{id, frames, boxes, feet, ground, scores, interpolated}``, plus whatever
    ``extras[id]`` holds for it (e.g. per-frame ``speed`` and ``heading``).

    ``feet`` is the ``image`` point; frames are 0-based video frames.
    """
    items = []
    for t in tracks:
        items.append(
            {
                "id": t.id,
                "frames": t.frames.tolist(),
                "boxes": _list_or_none(t.boxes, 2),
                "feet": _list_or_none(t.image, 2),
                "ground": _list_or_none(t.ground, 4),
                "scores": _list_or_none(t.scores, 4),
                "interpolated": t.interpolated.tolist(),
                **(extras or {}).get(t.id, {}),
            }
        )
    return {"format": TRACKS_JSON_FORMAT, "meta": dict(meta or {}), "tracks": items}


def tracks_from_dict(data: Mapping[str, Any], *, source: str = "<tracks>") -> list[Trajectory]:
    """Inverse of :func:`tracks_to_dict`; raises TrajectoryParseError naming the track and field."""
    if not isinstance(data, Mapping) or data.get("format") != TRACKS_JSON_FORMAT:
        raise TrajectoryParseError(
            f"expected a JSON object with format {TRACKS_JSON_FORMAT!r}", source=source
        )
    items = data.get("tracks")
    if not isinstance(items, list):
        raise TrajectoryParseError("'tracks' must be a list", source=source)
    out = []
    for k, item in enumerate(items):
        try:

            def arr(name: str, item: Mapping[str, Any] = item) -> np.ndarray | None:
                value = item.get(name)
                return None if value is None else np.asarray(value, dtype=np.float64)

            out.append(
                Trajectory(
                    int(item["id"]),
                    np.asarray(item["frames"], dtype=np.int64),
                    image=arr("feet"),
                    ground=arr("ground"),
                    boxes=arr("boxes"),
                    scores=arr("scores"),
                    interpolated=np.asarray(item.get("interpolated") or [], dtype=bool),
                )
            )
        except (KeyError, TypeError, ValueError, OverflowError, AttributeError) as exc:
            # AttributeError: a track that is not an object; OverflowError: an id or frame
            # beyond int64 (or infinite).
            raise TrajectoryParseError(f"track {k}: {exc}", source=source) from exc
    return out


def write_tracks_json(
    tracks: Sequence[Trajectory],
    path: str | Path | IO[str],
    *,
    meta: Mapping[str, Any] | None = None,
    extras: Mapping[int, Mapping[str, Any]] | None = None,
) -> None:
    """Write tracks as JSON (see :func:`tracks_to_dict`)."""
    payload = tracks_to_dict(tracks, meta=meta, extras=extras)
    if isinstance(path, (str, Path)):
        with open(path, "w", encoding="utf-8") as handle:
            json.dump(payload, handle, separators=(",", ":"))
    else:
        json.dump(payload, path, separators=(",", ":"))


def read_tracks_json(path: str | Path) -> list[Trajectory]:
    """Read a tracks JSON file written by :func:`write_tracks_json`."""
    source = str(path)
    try:
        with open(path, encoding="utf-8") as handle:
            data = json.load(handle)
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise TrajectoryParseError(f"not JSON: {exc}", source=source) from exc
    return tracks_from_dict(data, source=source)


TRAJECTORY_FORMATS = ("ucy", "tracks-json", "eth", "frame-id-x-y", "mot")


def detect_trajectory_format(path: str | Path) -> str:
    """Which of :data:`TRAJECTORY_FORMATS` a file is, by name and by its columns.

    ``*.vsp`` -> UCY splines; ``*.json`` -> tracks JSON; 8 whitespace-separated columns -> ETH
    obsmat; 4 columns -> ``frame id x y``; 7-10 comma-separated columns -> MOTChallenge boxes.
    """
    p = Path(path)
    if p.suffix.lower() == ".vsp":
        return "ucy"
    if p.suffix.lower() == ".json":
        return "tracks-json"
    table = _load_table(p, min_columns=4)
    if table.shape[1] == 8 and "," not in _first_data_line(p):
        return "eth"
    if table.shape[1] == 4:
        return "frame-id-x-y"
    if 7 <= table.shape[1] <= 10:
        return "mot"
    raise TrajectoryParseError(
        f"cannot tell the format from {table.shape[1]} columns (expected 4, 8 or 7-10 with commas)",
        source=str(p),
    )


def read_trajectories(path: str | Path, *, fmt: str | None = None, **kwargs: Any) -> list[Trajectory]:
    """Read any supported trajectory file; ``fmt`` (one of :data:`TRAJECTORY_FORMATS`) or detected.

    MOT boxes become trajectories with ``boxes`` and their feet points as ``image`` (0-based frames).
    ``kwargs`` go to :func:`read_ucy_vsp`.
    """
    p = Path(path)
    fmt = fmt or detect_trajectory_format(p)
    if fmt == "ucy":
        return read_ucy_vsp(p, **kwargs)
    if fmt == "tracks-json":
        return read_tracks_json(p)
    if fmt == "eth":
        return read_eth_obsmat(p)
    if fmt == "frame-id-x-y":
        return read_frame_id_xy(p)
    if fmt == "mot":
        mot = read_mot(p)
        feet = np.stack([mot.boxes[:, 0] + mot.boxes[:, 2] / 2, mot.boxes[:, 1] + mot.boxes[:, 3]], axis=1)
        return _trajectories_from_rows(
            mot.frames - 1, mot.ids, image=feet, boxes=mot.boxes, scores=mot.scores, source=str(p)
        )
    raise TrajectoryParseError(
        f"unknown trajectory format {fmt!r}; expected one of {TRAJECTORY_FORMATS}", source=str(p)
    )


def _first_data_line(path: Path) -> str:
    with open(path, encoding="utf-8", errors="replace") as handle:
        for line in handle:
            if line.strip() and not line.lstrip().startswith("#"):
                return line
    return ""
