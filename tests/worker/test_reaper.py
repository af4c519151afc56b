"""The periodic reaper keeps calling through errors and stops when told."""

from __future__ import annotations

import threading

from motionworker.reaper import PeriodicReaper


def test_reaper_repeats_survives_errors_and_stops() -> None:
    calls: list[int] = []
    third = threading.Event()

    def reap() -> None:
        calls.append(1)
        if len(calls) == 3:
            third.set()
        if len(calls) == 1:
            raise RuntimeError("database blip")

    reaper = PeriodicReaper(reap, interval_s=0.01)
    reaper.start()
    assert third.wait(timeout=30), "reaper stopped after an error"
    reaper.stop()
    reaper.join(timeout=30)
    assert not reaper.is_alive()
    count = len(calls)
    assert count >= 3
    threading.Event().wait(0.05)
    assert len(calls) == count
