from enum import StrEnum


class GetVideoTracksFormat(StrEnum):
    JSON = "json"
    MOT = "mot"

    def __str__(self) -> str:
        return str(self.value)
