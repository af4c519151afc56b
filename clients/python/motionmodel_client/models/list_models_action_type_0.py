from enum import StrEnum


class ListModelsActionType0(StrEnum):
    RUN = "run"
    WALK = "walk"

    def __str__(self) -> str:
        return str(self.value)
