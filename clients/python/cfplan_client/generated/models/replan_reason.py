from enum import StrEnum

class ReplanReason(StrEnum):
    DEVIATION = "deviation"
    GUARD_TIMEOUT = "guard-timeout"
    MANUAL = "manual"
    WRENCH_LIMIT = "wrench-limit"

    def __str__(self) -> str:
        return str(self.value)
