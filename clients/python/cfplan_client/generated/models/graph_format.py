from enum import StrEnum

class GraphFormat(StrEnum):
    DOT = "dot"
    JSON = "json"

    def __str__(self) -> str:
        return str(self.value)
