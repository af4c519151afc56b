from enum import StrEnum


class TrainRequestAction(StrEnum):
    RUN = "run"
    WALK = "walk"

    def __str__(self) -> str:
        return str(self.value)
