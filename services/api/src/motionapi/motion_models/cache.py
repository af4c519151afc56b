"""Loaded deformable models by id, one cache per API process (on the runtime, sized by a setting)."""

from __future__ import annotations

import threading
import uuid
from collections import OrderedDict
from collections.abc import Callable

from motionmodel.model.deformable import DeformableModel


class ModelCache:
    """Loaded models by id, least recently used dropped past ``size``. Models never change once
    stored, so an entry is valid for as long as the row exists (the tenant check comes first)."""

    def __init__(self, size: int) -> None:
        self.size = size
        self._models: OrderedDict[uuid.UUID, DeformableModel] = OrderedDict()
        self._lock = threading.Lock()
        self.loads = 0

    def get(self, model_id: uuid.UUID, load: Callable[[], DeformableModel]) -> DeformableModel:
        with self._lock:
            if model_id in self._models:
                self._models.move_to_end(model_id)
                return self._models[model_id]
        model = load()
        with self._lock:
            self.loads += 1
            self._models[model_id] = model
            while len(self._models) > self.size:
                self._models.popitem(last=False)
        return model
