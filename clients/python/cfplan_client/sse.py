"""A server-sent events parser (the WHATWG event-stream format), for `Cfplan.events`.

Written here rather than taken from a package because it is thirty lines and the wrapper's
only other dependencies are those of the generated client (httpx, attrs).
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from dataclasses import dataclass


@dataclass(frozen=True)
class SseFrame:
    """One dispatched event: its name (`message` when the stream names none) and its data
    (the `data:` lines joined with newlines)."""

    event: str
    data: str


def parse_sse(lines: Iterable[str]) -> Iterator[SseFrame]:
    """The events of a `text/event-stream` body given as lines (without their line ends).

    A blank line dispatches the event gathered since the previous one; `:` lines are comments
    (keep-alives); `id:` and `retry:` are read and ignored; an event without data is not
    dispatched, as the format says.
    """
    event = ""
    data: list[str] = []
    for line in lines:
        if line == "":
            if data:
                yield SseFrame(event or "message", "\n".join(data))
            event, data = "", []
            continue
        if line.startswith(":"):
            continue
        field, _, value = line.partition(":")
        if value.startswith(" "):
            value = value[1:]
        if field == "event":
            event = value
        elif field == "data":
            data.append(value)
    if data:
        yield SseFrame(event or "message", "\n".join(data))
