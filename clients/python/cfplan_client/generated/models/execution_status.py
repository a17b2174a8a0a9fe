from enum import StrEnum

class ExecutionStatus(StrEnum):
    ABANDONED = "abandoned"
    FAILED = "failed"
    RUNNING = "running"
    SUCCEEDED = "succeeded"

    def __str__(self) -> str:
        return str(self.value)
