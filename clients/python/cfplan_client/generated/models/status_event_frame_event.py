from enum import StrEnum

class StatusEventFrameEvent(StrEnum):
    STATUS = "status"

    def __str__(self) -> str:
        return str(self.value)
