"""Read rigs by id (``builtin:cmu`` or a stored rig's uuid), one cache per API process."""

from __future__ import annotations

from motionapi.cache import LoadedCache
from motionapi.rigs.reading import TargetRig


class RigCache(LoadedCache[str, TargetRig]):
    """Rigs never change once stored (there is no update), so an entry lasts as long as its row;
    callers check the tenant first."""
