"""The export formats as HTTP sees them: picking one from ``?format=`` or ``Accept``, and naming the
file (the encoding itself is ``motionmodel.io.export.encode_motion``; framework-free)."""

from __future__ import annotations

from dataclasses import dataclass

from motionmodel.io.export import FORMATS, ExportFormat
from motionstore.errors import NotAcceptable

# The library's formats (name, media type, suffix): one list for export, synthesis and negotiation.
Format = ExportFormat


@dataclass(frozen=True)
class Export:
    """Bytes ready to send, with what to call them."""

    data: bytes
    format: Format
    filename: str


def safe_filename(name: str, suffix: str) -> str:
    stem = "".join(c if c.isalnum() or c in "-_." else "_" for c in name).strip("._") or "motion"
    return stem + suffix


def _accepted(accept: str) -> list[tuple[float, int, str]]:
    """The media ranges of an Accept header as (q, order, range), best first."""
    ranges = []
    for order, part in enumerate(accept.split(",")):
        media, *params = (p.strip() for p in part.split(";"))
        q = 1.0
        for param in params:
            key, _, value = param.partition("=")
            if key.strip() == "q":
                try:
                    q = float(value)
                except ValueError:
                    q = 0.0
        if media and q > 0:
            ranges.append((-q, order, media.lower()))
    return [(-q, order, media) for q, order, media in sorted(ranges)]


def wants_json(accept: str | None) -> bool:
    """``Accept`` names JSON before any motion format (a plain ``*/*`` does not)."""
    if not accept:
        return False
    first = accept.split(",")[0].split(";")[0].strip().lower()
    return first == "application/json"


def negotiate(requested: str | None, accept: str | None, offered: tuple[str, ...], default: str) -> Format:
    """The format to answer in: ``?format=`` if given, else the best match of ``Accept``.

    Raises a 406 when neither names one of ``offered`` (``*/*`` or no header gives ``default``).
    """
    if requested is not None:
        if requested not in offered:
            raise NotAcceptable(f"format must be one of {', '.join(offered)}, got {requested!r}")
        return FORMATS[requested]
    if not accept:
        return FORMATS[default]
    for _, _, media in _accepted(accept):
        if media in ("*/*", "*"):
            return FORMATS[default]
        for name in offered:
            fmt = FORMATS[name]
            kind = fmt.media_type.split("/")[0]
            if media in (fmt.media_type, f"{kind}/*"):
                return fmt
    types = ", ".join(FORMATS[n].media_type for n in offered)
    raise NotAcceptable(f"cannot answer with any type in Accept: {accept!r}; offered: {types}")
