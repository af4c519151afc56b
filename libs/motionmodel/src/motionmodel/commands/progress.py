"""A one-line progress bar on stderr for long commands, drawn only when stderr is a terminal.

Library functions report progress through a callback (``progress(done, total)``) and never
print; a command passes a :class:`ProgressBar` as that callback. Piped or redirected, the bar
stays silent, so logs and scripts see only the command's own output. Written here rather than
taken from tqdm: the numeric core's only dependencies are numeric, and this is all it needs.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from types import TracebackType
from typing import TextIO

WIDTH = 24
"""Characters of the bar itself; the line stays under 80 columns with the counts beside it."""

REDRAW_EVERY_S = 0.1


def _clock(seconds: float) -> str:
    minutes, secs = divmod(round(seconds), 60)
    hours, minutes = divmod(minutes, 60)
    return f"{hours}:{minutes:02d}:{secs:02d}" if hours else f"{minutes}:{secs:02d}"


class ProgressBar:
    """``label [#########---------]  45%  123/270 frames  12.3/s  0:12 left`` on one line.

    Call it as ``bar(done, total)`` (``total`` 0 or None when unknown: then only the count and
    the rate show), and use it as a context manager so the line ends cleanly. ``stream``
    defaults to ``sys.stderr``; nothing is written unless it is a TTY (or ``force``).
    """

    def __init__(
        self,
        label: str,
        *,
        total: int | None = None,
        unit: str = "",
        stream: TextIO | None = None,
        force: bool = False,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.label = label
        self.total = total
        self.unit = unit
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = force or bool(getattr(self.stream, "isatty", lambda: False)())
        self._now = clock
        self._start = self._now()
        self._last_draw = -float("inf")
        self._drawn = 0  # characters of the last line drawn, to blank a longer one
        self.done = 0

    def __call__(self, done: int, total: int | None = None) -> None:
        self.done = done
        if total:
            self.total = total
        if not self.enabled:
            return
        now = self._now()
        finished = bool(self.total) and done >= (self.total or 0)
        if finished or now - self._last_draw >= REDRAW_EVERY_S:
            self._last_draw = now
            self._draw(now)

    def advance(self, steps: int = 1) -> None:
        """One more item done (for loops over files)."""
        self(self.done + steps)

    def line(self, now: float | None = None) -> str:
        """The text of the bar as it stands."""
        elapsed = (self._now() if now is None else now) - self._start
        rate = self.done / elapsed if elapsed > 0 else 0.0
        unit = f" {self.unit}" if self.unit else ""
        speed = "" if rate == 0 else f"  {rate:.1f}/s" if rate >= 1 else f"  {1 / rate:.1f} s each"
        if not self.total:
            return f"{self.label}  {self.done}{unit}{speed}"
        fraction = min(1.0, self.done / self.total)
        filled = round(fraction * WIDTH)
        left = (self.total - self.done) / rate if rate > 0 else None
        eta = f"  {_clock(left)} left" if left is not None and fraction < 1 else ""
        return (
            f"{self.label} [{'#' * filled}{'-' * (WIDTH - filled)}] {fraction:4.0%}"
            f"  {self.done}/{self.total}{unit}{speed}{eta}"
        )

    def _draw(self, now: float) -> None:
        text = self.line(now)
        self.stream.write("\r" + text + " " * max(0, self._drawn - len(text)))
        self.stream.flush()
        self._drawn = len(text)

    def close(self) -> None:
        """Draw the final state and end the line (nothing when disabled or never drawn)."""
        if self.enabled and self._drawn:
            self._draw(self._now())
            self.stream.write("\n")
            self.stream.flush()
            self._drawn = 0

    def __enter__(self) -> ProgressBar:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        self.close()
