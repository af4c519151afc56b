"""Domain errors raised by repositories and services; the API maps each to one HTTP status."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


class DomainError(Exception):
    """Base of the errors a service raises on purpose. ``code`` is stable and machine-readable."""

    code = "error"

    def __init__(self, detail: str, **extra: Any) -> None:
        super().__init__(detail)
        self.detail = detail
        self.extra = extra


class NotFound(DomainError):
    """The resource does not exist, or belongs to another tenant (the two are indistinguishable)."""

    code = "not-found"


class Conflict(DomainError):
    """The request is valid but clashes with the resource's current state."""

    code = "conflict"


class LimitExceeded(DomainError):
    """A size or count limit was exceeded (body size, files in a zip, uncompressed bytes)."""

    code = "limit-exceeded"


class Unauthorized(DomainError):
    """No API key, or one that does not match a live key."""

    code = "unauthorized"


class UnsupportedMediaType(DomainError):
    """The upload's content type is not one the operation accepts."""

    code = "unsupported-media-type"


class NotAcceptable(DomainError):
    """None of the formats the client accepts is one the operation can answer in."""

    code = "not-acceptable"


class Unavailable(DomainError):
    """A dependency (database, broker) cannot be reached right now."""

    code = "unavailable"


class TimedOut(DomainError):
    """Work the request asked for did not finish within its time limit (an FBX conversion)."""

    code = "timeout"


@dataclass(frozen=True)
class FileProblem:
    """What is wrong with one uploaded file: its name, the line/column when known, and the field
    (a header keyword, a bound such as ``frame_time``) with what was expected there."""

    file: str
    reason: str
    line: int | None = None
    column: int | None = None
    field: str | None = None
    expected: str | None = None

    def to_dict(self) -> dict[str, Any]:
        out = {"file": self.file, "line": self.line, "column": self.column, "reason": self.reason}
        if self.field is not None:
            out["field"] = self.field
        if self.expected is not None:
            out["expected"] = self.expected
        return out


class InvalidInput(DomainError):
    """Bad input in one or more files; each :class:`FileProblem` names the file, line and reason."""

    code = "invalid-input"

    def __init__(self, detail: str, problems: list[FileProblem] | None = None) -> None:
        super().__init__(detail)
        self.problems = list(problems or [])


class UnnaturalOutput(InvalidInput):
    """A synthesis request whose output would fail its quality report: a 422 carrying the
    report (``quality``), which the client may override with ``allow_unnatural``."""

    code = "unnatural-motion"

    def __init__(self, detail: str, quality: dict[str, Any]) -> None:
        super().__init__(detail)
        self.extra = {"quality": quality}


class InvalidCommand(InvalidInput):
    """A command that cannot be understood or carried out: a 422 carrying where (``character``,
    ``field``, the script's ``offset``/``end``/``word`` or the plan's JSON ``path``) and what
    would have been understood there (``expected``)."""

    code = "invalid-command"

    def __init__(self, detail: str, *, field: str, where: dict[str, Any]) -> None:
        super().__init__(detail, [FileProblem(file=field, reason=str(where.get("message", detail)))])
        self.extra = {"field": field, **where}
