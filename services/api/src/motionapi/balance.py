"""Evens the requests in flight over the API's processes: one with more than another closes connections.

uvicorn's processes share one listening socket and each keeps the connections it accepted: 32
keep-alive clients split 20/12 and 8/24 over two processes, and since each process is one core
(the GIL), the one holding more connections answered each of them that much later. Closing a
connection after N requests (nginx's ``keepalive_requests``) does not even this out: both
processes answer at the same rate, so both close at the same rate and nothing pulls the split
toward even (tried with N = 50: it wandered between 14/18 and 6/26).
Here the decision depends on the load instead. Every process writes its requests in flight,
averaged over the last ``TAU_S`` seconds, into its slot of a small file shared by the processes
(the count of the moment swings by several as responses leave and the next requests wait to be
read: deciding on it closed one response in three). A response leaving a process whose average
is more than ``margin`` above the least loaded live process's carries ``Connection: close``, at
most one every ``CLOSE_EVERY_S``. Its client reconnects at once, and the closing process, awake
and holding its GIL, mostly accepts it again (about 5 closes in 6 came back: with one close per
``TAU_S``, 2/30 took 28 s to reach 11/21); at one per ``CLOSE_EVERY_S`` 7/25 reached 16/16 in
3 s. Further off it closes sooner (the period divided by how far above the margin it is): at a
fixed period, 128 clients were still 28/100 to 31/97 after 5 s. Within the margin only the
averages' noise closes any (54-59 reconnects in 20 s of 4,300-4,500 requests).
"""

from __future__ import annotations

import fcntl
import mmap
import os
import struct
import time
from collections.abc import Callable
from math import exp
from pathlib import Path
from typing import Any

from motionstore.jobs.lifecycle import pid_alive

_SLOT = struct.Struct("=qqdd")  # pid, requests in flight, their average until the time, the time
TAU_S = 0.5  # seconds the load is averaged over
CLOSE_EVERY_S = 0.1  # seconds between two closes of one process


def create_board(path: Path, processes: int) -> None:
    """A board of ``processes`` empty slots at ``path`` (by the parent, before it starts them)."""
    path.write_bytes(bytes(_SLOT.size * processes))


class LoadBoard:
    """This process's slot on the shared board, and what the other processes' slots say.

    Used from one thread (the event loop's): ``enter``/``leave`` around every request."""

    def __init__(self, path: Path, clock: Callable[[], float] = time.monotonic) -> None:
        self._clock = clock  # CLOCK_MONOTONIC: one clock for every process of the machine
        self._file = path.open("r+b")
        self._map = mmap.mmap(self._file.fileno(), 0)
        self.slots = len(self._map) // _SLOT.size
        self.in_flight = 0
        self._mean = 0.0
        self._since = clock()
        self.slot = self._claim()

    def _claim(self) -> int:
        """The first slot that is free or whose process has gone, taken under a file lock (the
        processes start at once; a restarted one takes its predecessor's slot)."""
        fcntl.flock(self._file, fcntl.LOCK_EX)
        try:
            for k in range(self.slots):
                pid = _SLOT.unpack_from(self._map, k * _SLOT.size)[0]
                if pid == 0 or not pid_alive(pid):
                    _SLOT.pack_into(self._map, k * _SLOT.size, os.getpid(), 0, 0.0, self._since)
                    return k
        finally:
            fcntl.flock(self._file, fcntl.LOCK_UN)
        raise RuntimeError(f"the load board {self._file.name} has no free slot of {self.slots}")

    def _change(self, step: int) -> None:
        now = self._clock()
        self._mean = _averaged(self.in_flight, self._mean, now - self._since)
        self._since = now
        self.in_flight += step
        _SLOT.pack_into(self._map, self.slot * _SLOT.size, os.getpid(), self.in_flight, self._mean, now)

    def enter(self) -> None:
        self._change(1)

    def leave(self) -> None:
        self._change(-1)

    def mean(self) -> float:
        """This process's requests in flight, averaged over the last ``TAU_S`` seconds."""
        return _averaged(self.in_flight, self._mean, self._clock() - self._since)

    def least_other(self) -> float | None:
        """The least averaged load of another live process (None without one). A slot still
        naming a process that has gone is emptied when it would have counted."""
        now = self._clock()
        least: tuple[float, int, int] | None = None  # (load, pid, slot)
        for k in range(self.slots):
            if k == self.slot:
                continue
            pid, count, mean, since = _SLOT.unpack_from(self._map, k * _SLOT.size)
            load = _averaged(count, mean, now - since)
            if pid != 0 and (least is None or load < least[0]):
                least = (load, pid, k)
        if least is not None and not pid_alive(least[1]):
            _SLOT.pack_into(self._map, least[2] * _SLOT.size, 0, 0, 0.0, 0.0)
            return self.least_other()
        return None if least is None else least[0]

    def close(self) -> None:
        _SLOT.pack_into(self._map, self.slot * _SLOT.size, 0, 0, 0.0, 0.0)
        self._map.close()
        self._file.close()


def _averaged(count: int, mean: float, elapsed: float) -> float:
    """An exponential average over ``TAU_S`` of a count that was ``mean`` on average, then held
    ``count`` for ``elapsed`` seconds."""
    return count + (mean - count) * exp(-max(elapsed, 0.0) / TAU_S)


class BalanceMiddleware:
    """Counts this process's requests in flight on the board; a response that leaves it more
    than ``margin`` above the least loaded process says ``Connection: close`` (at most one per
    ``CLOSE_EVERY_S``, divided by how many requests it is above the margin)."""

    def __init__(
        self, app: Any, board: LoadBoard, margin: int, clock: Callable[[], float] = time.monotonic
    ) -> None:
        self.app = app
        self.board = board
        self.margin = margin
        self._clock = clock
        self._quiet_until = 0.0
        self.closed = 0

    def _should_close(self) -> bool:
        now = self._clock()
        if now < self._quiet_until:
            return False
        least = self.board.least_other()
        excess = 0.0 if least is None else self.board.mean() - least - self.margin
        if excess <= 0:
            return False
        # The further off, the sooner the next close (128 clients split 31/97 stayed far off
        # for seconds at a fixed period); near the margin, one close per CLOSE_EVERY_S.
        self._quiet_until = now + CLOSE_EVERY_S / max(excess, 1.0)
        self.closed += 1
        return True

    async def __call__(self, scope: Any, receive: Any, send: Any) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return

        async def send_closing(message: Any) -> None:
            if message["type"] == "http.response.start" and self._should_close():
                message = {**message, "headers": [*message.get("headers", []), (b"connection", b"close")]}
            await send(message)

        self.board.enter()
        try:
            await self.app(scope, receive, send_closing)
        finally:
            self.board.leave()
