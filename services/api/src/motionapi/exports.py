"""Encoding outputs for a response, with FBX on a bounded pool of its own.

FBX goes through Blender (1.6 s for a 273-frame walk, 5.6 s for a 2,752-frame CMU clip), so
requests for it must not take every request thread: at most ``workers`` conversions run and
``waiting`` more queue; anything beyond is answered 503 with Retry-After at once, and a request
whose conversion is not done within ``timeout_s`` (queueing included) is a 504. Every other
format is encoded in the request's own thread, as before.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable, Sequence
from concurrent.futures import Future, ThreadPoolExecutor
from concurrent.futures import TimeoutError as FutureTimeout
from typing import Any

from motionapi.formats import Format
from motionmodel.core.motion import Motion, Scene
from motionmodel.errors import FBXExportError, FBXTimeout, FBXToolMissing
from motionmodel.io.export import encode_motion
from motionstore.errors import TimedOut, Unavailable

log = logging.getLogger(__name__)


class FBXPool:
    """Runs FBX conversions on ``workers`` threads of its own, with ``waiting`` more queued."""

    def __init__(self, *, workers: int, waiting: int, timeout_s: float) -> None:
        self.workers, self.waiting, self.timeout_s = workers, waiting, timeout_s
        self._executor = ThreadPoolExecutor(max_workers=workers, thread_name_prefix="fbx")
        # Released when a conversion ends, not when its request gives up: a conversion that ran
        # past the request's limit still holds its Blender process until the library kills it.
        self._slots = threading.BoundedSemaphore(workers + waiting)

    def run(self, convert: Callable[[], bytes]) -> bytes:
        """``convert()`` on the pool; 503 when every slot is taken, 504 past ``timeout_s``."""
        if not self._slots.acquire(blocking=False):
            raise Unavailable(
                f"all {self.workers} FBX converters are busy and {self.waiting} requests wait for "
                "one; retry after a few seconds"
            )
        try:
            future: Future[bytes] = self._executor.submit(convert)
        except BaseException:
            self._slots.release()
            raise
        future.add_done_callback(lambda _: self._slots.release())
        try:
            return future.result(timeout=self.timeout_s)
        except FutureTimeout:
            future.cancel()  # still queued: never starts; running: the library's limit ends it
            raise TimedOut(f"the FBX conversion did not finish within {self.timeout_s:g} s") from None

    def close(self) -> None:
        self._executor.shutdown(wait=False, cancel_futures=True)


def _fbx(source: Motion | Scene | Sequence[Motion], timeout_s: float, options: dict[str, Any]) -> bytes:
    try:
        return encode_motion(source, "fbx", timeout_s=timeout_s, **options)
    except FBXToolMissing as exc:
        raise Unavailable(f"FBX export is not available on this server: {exc}") from None
    except FBXTimeout as exc:
        raise TimedOut(str(exc)) from None
    except FBXExportError as exc:
        raise RuntimeError(f"FBX export failed: {exc}") from None  # ours, not the client's: a 500


def encode_output(
    source: Motion | Scene | Sequence[Motion], fmt: Format, *, fbx: FBXPool | None, **options: Any
) -> bytes:
    """``source`` as ``fmt`` (`motionmodel.io.export.encode_motion`), FBX on ``fbx``'s pool."""
    if fmt.name != "fbx":
        return encode_motion(source, fmt.name, **options)
    if fbx is None:
        raise ValueError("an FBX export needs the FBX pool")
    pool = fbx
    return pool.run(lambda: _fbx(source, pool.timeout_s, options))
