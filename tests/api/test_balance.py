"""The load board and the balance middleware: the busier process closes connections, the other does not."""

from __future__ import annotations

import asyncio
import os
import struct
import subprocess
import sys
from pathlib import Path
from typing import Any

from fastapi.testclient import TestClient

from motionapi.app import create_app
from motionapi.balance import CLOSE_EVERY_S, TAU_S, BalanceMiddleware, LoadBoard, create_board

from .conftest import RecordingQueue, make_settings


class FakeClock:
    def __init__(self) -> None:
        self.now = 1000.0

    def __call__(self) -> float:
        return self.now


def boards(tmp_path: Path, clock: FakeClock, n: int = 2) -> list[LoadBoard]:
    path = tmp_path / "load"
    create_board(path, n)
    return [LoadBoard(path, clock=clock) for _ in range(n)]


def test_each_board_takes_its_own_slot_and_a_full_board_says_so(tmp_path: Path) -> None:
    clock = FakeClock()
    a, b = boards(tmp_path, clock)
    assert {a.slot, b.slot} == {0, 1}
    try:
        LoadBoard(tmp_path / "load", clock=clock)
    except RuntimeError as exc:
        assert "no free slot of 2" in str(exc)
    else:
        raise AssertionError("a third board found a slot on a board of two")


def test_the_other_process_s_load_is_its_average_over_the_last_tau(tmp_path: Path) -> None:
    clock = FakeClock()
    a, b = boards(tmp_path, clock)
    for _ in range(4):
        a.enter()
    assert b.least_other() == 0.0  # just entered: the average has not moved yet
    clock.now += 10 * TAU_S
    assert abs(b.least_other() - 4.0) < 1e-3  # read without a itself writing again
    assert abs(a.mean() - 4.0) < 1e-3
    assert a.least_other() == 0.0
    a.leave()
    clock.now += TAU_S
    assert 3.0 < b.least_other() < 3.5  # on its way from 4 to 3


def test_a_slot_of_a_process_that_has_gone_is_emptied_and_taken_again(tmp_path: Path) -> None:
    clock = FakeClock()
    path = tmp_path / "load"
    create_board(path, 2)
    mine = LoadBoard(path, clock=clock)
    # A process that has exited: its pid is free, its slot still names it.
    gone = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True
    )
    pid = int(gone.stdout)
    with path.open("r+b") as f:
        f.seek(struct.calcsize("=qqdd") * (1 - mine.slot))
        f.write(struct.pack("=qqdd", pid, 0, 0.0, clock.now))
    assert mine.least_other() is None  # the dead process does not count as an idle one
    assert LoadBoard(path, clock=clock).slot == 1 - mine.slot


async def _ok_app(scope: Any, receive: Any, send: Any) -> None:
    await send({"type": "http.response.start", "status": 200, "headers": [(b"content-length", b"0")]})
    await send({"type": "http.response.body", "body": b""})


def respond(middleware: BalanceMiddleware) -> list[tuple[bytes, bytes]]:
    """The response headers of one request through ``middleware``."""
    sent: list[dict[str, Any]] = []

    async def send(message: dict[str, Any]) -> None:
        sent.append(message)

    async def receive() -> dict[str, Any]:
        return {"type": "http.request", "body": b""}

    asyncio.run(middleware({"type": "http"}, receive, send))
    return list(sent[0]["headers"])


CLOSE = (b"connection", b"close")


def test_the_busier_process_closes_a_connection_at_most_every_so_often_and_the_idler_none(
    tmp_path: Path,
) -> None:
    clock = FakeClock()
    busy_board, idle_board = boards(tmp_path, clock)
    for _ in range(5):  # five requests in flight in the busy process, none in the other
        busy_board.enter()
    clock.now += 10 * TAU_S
    busy = BalanceMiddleware(_ok_app, board=busy_board, margin=1, clock=clock)
    idle = BalanceMiddleware(_ok_app, board=idle_board, margin=1, clock=clock)
    assert CLOSE in respond(busy)
    assert CLOSE not in respond(busy)  # within CLOSE_EVERY_S of the last close
    assert CLOSE not in respond(idle)
    clock.now += CLOSE_EVERY_S
    assert CLOSE in respond(busy)
    assert (busy.closed, idle.closed) == (2, 0)
    assert busy_board.in_flight == 5  # every request left the count it entered


def test_a_process_within_the_margin_of_the_other_closes_nothing(tmp_path: Path) -> None:
    clock = FakeClock()
    a, _other = boards(tmp_path, clock)
    a.enter()
    clock.now += 10 * TAU_S
    middleware = BalanceMiddleware(_ok_app, board=a, margin=1, clock=clock)
    for _ in range(3):
        assert CLOSE not in respond(middleware)  # an average of 1 in flight against 0: within 1
        clock.now += TAU_S
    assert middleware.closed == 0


def test_an_app_given_a_board_counts_its_requests_there_and_frees_its_slot_at_shutdown(
    tmp_path: Path,
) -> None:
    path = tmp_path / "load"
    create_board(path, 2)
    app = create_app(make_settings(tmp_path, load_board=path), queue=RecordingQueue())
    other = LoadBoard(path)
    with TestClient(app) as client:
        assert client.get("/healthz").status_code == 200
        pid, in_flight, mean, _ = struct.unpack_from("=qqdd", path.read_bytes(), 0)
        assert (pid, in_flight) == (os.getpid(), 0) and mean > 0.0  # counted, and left again
        mine = other.slot
    assert other.least_other() is None  # the app closed: only this board's own slot is left
    assert mine == 1
    off = create_app(
        make_settings(tmp_path / "off", load_board=path, api_balance_margin=0), queue=RecordingQueue()
    )
    with TestClient(off):
        assert other.least_other() is None  # margin 0: balancing off, no slot taken


def test_the_further_above_the_margin_the_sooner_the_next_close(tmp_path: Path) -> None:
    clock = FakeClock()
    busy_board, _idle = boards(tmp_path, clock)
    for _ in range(41):  # 40 above the margin of 1
        busy_board.enter()
    clock.now += 10 * TAU_S
    busy = BalanceMiddleware(_ok_app, board=busy_board, margin=1, clock=clock)
    assert CLOSE in respond(busy)
    clock.now += CLOSE_EVERY_S / 30  # after a thirtieth of the period: 40 above allows it
    assert CLOSE in respond(busy)
    assert busy.closed == 2
