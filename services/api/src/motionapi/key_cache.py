"""Authenticated API keys remembered for a few seconds, so a request's key costs no query.

Each request used to look its key up (one query for the key, one for the tenant) before doing
anything else: on a warm ``GET /v1/motions/{id}`` that was two of its three queries. A key seen
within ``ttl_s`` is answered from here. The price is stated in the setting: a key revoked in the
database keeps working in each API process for at most ``ttl_s`` seconds. Only successful lookups
are kept (a wrong key always reaches the database), under the key's SHA-256 digest, never the key.
"""

from __future__ import annotations

import threading
import time
from collections import OrderedDict
from collections.abc import Callable

from motionstore.tenants import keys
from motionstore.tenants.tables import Tenant


class KeyCache:
    """At most ``size`` keys -> their tenant (detached: only its columns are read), each for ``ttl_s``."""

    def __init__(self, ttl_s: float, size: int = 10_000, clock: Callable[[], float] = time.monotonic) -> None:
        self.ttl_s = ttl_s
        self.size = size
        self._clock = clock
        self._entries: OrderedDict[str, tuple[float, Tenant]] = OrderedDict()
        self._lock = threading.Lock()

    def get(self, plaintext: str) -> Tenant | None:
        """The tenant of a key authenticated less than ``ttl_s`` ago, or None."""
        if self.ttl_s <= 0:
            return None
        digest = keys.digest_key(plaintext)
        with self._lock:
            entry = self._entries.get(digest)
            if entry is None:
                return None
            if self._clock() >= entry[0]:
                del self._entries[digest]
                return None
            self._entries.move_to_end(digest)
            return entry[1]

    def put(self, plaintext: str, tenant: Tenant) -> None:
        if self.ttl_s <= 0:
            return
        digest = keys.digest_key(plaintext)
        with self._lock:
            self._entries[digest] = (self._clock() + self.ttl_s, tenant)
            self._entries.move_to_end(digest)
            while len(self._entries) > self.size:
                self._entries.popitem(last=False)
