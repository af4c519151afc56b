"""Authenticated API keys remembered for a few seconds, so a request's key costs no query.

Each request used to look its key up (one query for the key, one for the tenant) before doing
anything else: on a warm ``GET /v1/motions/{id}`` that was two of its three queries. A key seen
within ``ttl_s`` is answered from here. The price is stated in the setting: a key revoked in the
database keeps working in each API process for at most ``ttl_s`` seconds. Only successful lookups
are kept (a wrong key always reaches the database), under the key's SHA-256 digest, never the key.

When an entry expires, every request holding that key misses at the same moment (32 clients
sharing one key all asked the database within a few milliseconds, every ``ttl_s``):
``authenticate`` runs one lookup per key at a time, and the requests that miss meanwhile wait
for its answer instead of asking again.
"""

from __future__ import annotations

import asyncio
import threading
import time
from collections import OrderedDict
from collections.abc import Awaitable, Callable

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
        self._lookups: dict[str, asyncio.Task[Tenant | None]] = {}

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

    async def authenticate(
        self, plaintext: str, look_up: Callable[[], Awaitable[Tenant | None]]
    ) -> Tenant | None:
        """The key's tenant: remembered, else from ``look_up()`` (remembered when found), run
        once for all the requests of this event loop that miss this key while it runs."""
        tenant = self.get(plaintext)
        if tenant is not None:
            return tenant
        digest = keys.digest_key(plaintext)
        lookup = self._lookups.get(digest)
        # (A lookup left pending by a loop that has since closed, as a test client's may, is not waited on.)
        if lookup is None or lookup.get_loop() is not asyncio.get_running_loop():
            lookup = asyncio.ensure_future(self._look_up(plaintext, look_up))
            self._lookups[digest] = lookup
            lookup.add_done_callback(lambda done: self._finished(digest, done))
        # Shielded: one waiter's cancellation (its client went away) must not cancel the others'.
        return await asyncio.shield(lookup)

    def _finished(self, digest: str, lookup: asyncio.Task[Tenant | None]) -> None:
        self._lookups.pop(digest, None)
        if not lookup.cancelled():
            lookup.exception()  # retrieved: every waiter may have gone, and each that stayed raises it

    async def _look_up(
        self, plaintext: str, look_up: Callable[[], Awaitable[Tenant | None]]
    ) -> Tenant | None:
        tenant = await look_up()
        if tenant is not None:
            self.put(plaintext, tenant)
        return tenant

    def put(self, plaintext: str, tenant: Tenant) -> None:
        if self.ttl_s <= 0:
            return
        digest = keys.digest_key(plaintext)
        with self._lock:
            self._entries[digest] = (self._clock() + self.ttl_s, tenant)
            self._entries.move_to_end(digest)
            while len(self._entries) > self.size:
                self._entries.popitem(last=False)
