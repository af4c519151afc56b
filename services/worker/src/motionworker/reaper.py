"""Re-queueing the jobs of dead workers: once when a worker starts, then every few seconds.

Any number of workers may reap at once: each re-queue is a compare-and-set on the job row.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable

log = logging.getLogger(__name__)


class PeriodicReaper(threading.Thread):
    """Calls ``reap`` every ``interval_s`` seconds until :meth:`stop`; an error is logged, not fatal."""

    def __init__(self, reap: Callable[[], object], interval_s: float) -> None:
        super().__init__(name="motionmodel-reaper", daemon=True)
        self.reap = reap
        self.interval_s = interval_s
        self._stopped = threading.Event()

    def run(self) -> None:
        while not self._stopped.wait(self.interval_s):
            try:
                self.reap()
            except Exception:
                # A database blip must not kill the loop: the next round retries.
                log.exception("reaping abandoned jobs failed")

    def stop(self) -> None:
        self._stopped.set()
