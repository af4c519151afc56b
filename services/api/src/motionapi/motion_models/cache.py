"""Loaded deformable models by id, one cache per API process (on the runtime, sized by a setting)."""

from __future__ import annotations

import uuid

from motionapi.cache import LoadedCache
from motionmodel.model.deformable import DeformableModel


class ModelCache(LoadedCache[uuid.UUID, DeformableModel]):
    """Loaded models by id. Models never change once stored, so an entry is valid for as long as
    the row exists (the tenant check comes first)."""
