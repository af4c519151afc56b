from enum import StrEnum


class UploadVideoBodyHomographyOrder(StrEnum):
    ROWCOL = "rowcol"
    XY = "xy"

    def __str__(self) -> str:
        return str(self.value)
