from enum import StrEnum

class Frame(StrEnum):
    ENVIRONMENT = "environment"
    FLANGE = "flange"
    OBJECT = "object"
    ROBOT_BASE = "robot_base"
    SENSOR = "sensor"

    def __str__(self) -> str:
        return str(self.value)
