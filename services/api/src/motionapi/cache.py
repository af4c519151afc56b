"""A small least-recently-used cache of loaded objects, one per process (models, rigs)."""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Callable, Hashable
from typing import Generic, TypeVar

K = TypeVar("K", bound=Hashable)
V = TypeVar("V")


class LoadedCache(Generic[K, V]):
    """Loaded objects by key, the least recently used dropped past ``size``. For objects that
    never change once stored, so an entry is valid for as long as its row exists (callers check
    the tenant first). Two threads missing one key at once may both load it; the later wins."""

    def __init__(self, size: int) -> None:
        self.size = size
        self._items: OrderedDict[K, V] = OrderedDict()
        self._lock = threading.Lock()
        self.loads = 0

    def get(self, key: K, load: Callable[[], V]) -> V:
        with self._lock:
            if key in self._items:
                self._items.move_to_end(key)
                return self._items[key]
        value = load()
        with self._lock:
            self.loads += 1
            self._items[key] = value
            while len(self._items) > self.size:
                self._items.popitem(last=False)
        return value
