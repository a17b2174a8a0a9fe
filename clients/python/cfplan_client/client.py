"""`Cfplan`: the generated operations with their answers checked, plus the streams that the
generated client cannot express (NDJSON setpoints, server-sent events, Graphviz text)."""

from __future__ import annotations

import json
import time
from collections.abc import Iterator, Mapping
from typing import Any, TypeVar
from urllib.parse import quote

import httpx

from .generated import AuthenticatedClient, Client
from .generated.api.setpoints import get_setpoints
from .generated.api.tasks import create_task, get_graph, get_path, get_task, get_task_models
from .generated.models import (
    ContactStateGraph,
    Created,
    ExplicitPathTaskBody,
    GraphFormat,
    PathView,
    PlanningTaskBody,
    Problem,
    Setpoint,
    SetpointPage,
    StatusEventFrame,
    StatusEventFrameEvent,
    TaskEvent,
    TaskModelsView,
    TaskStatus,
    TaskView,
)
from .generated.types import Response
from .sse import parse_sse

T = TypeVar("T")

#: The states after which a task no longer changes.
FINAL = (TaskStatus.SUCCEEDED, TaskStatus.FAILED, TaskStatus.CANCELLED)


class CfplanError(Exception):
    """The service answered with an error: `status` is the HTTP status, `problem` the
    decoded RFC 9457 problem (None when the body was not one)."""

    def __init__(self, status: int, problem: Problem | None, body: bytes = b""):
        self.status = status
        self.problem = problem
        detail = problem.detail if problem is not None else body[:500].decode("utf-8", "replace")
        super().__init__(f"HTTP {status}: {detail}")


class StreamBroken(Exception):
    """The setpoint stream broke `attempts` times in a row without delivering a setpoint;
    `next_seq` is where a later `stream_setpoints(task_id, from_seq=next_seq)` resumes."""

    def __init__(self, next_seq: int, attempts: int, cause: Exception):
        self.next_seq = next_seq
        self.attempts = attempts
        super().__init__(
            f"the setpoint stream broke {attempts} times at seq {next_seq}: {cause!r}"
        )


def _problem_of(status: int, body: bytes) -> CfplanError:
    """The error for an answer with `status` and `body` (a problem, or anything else)."""
    try:
        problem = Problem.from_dict(json.loads(body))
    except (ValueError, KeyError, TypeError):
        problem = None
    return CfplanError(status, problem, body)


def _parsed(response: Response[Any], kind: type[T]) -> T:
    """The decoded body of a generated operation's `response` when it is a `kind`, else the
    service's problem as a `CfplanError`."""
    if 200 <= response.status_code < 300 and isinstance(response.parsed, kind):
        return response.parsed
    raise _problem_of(int(response.status_code), response.content)


class Cfplan:
    """A client of one cfplan server at `base_url` (e.g. `http://127.0.0.1:8080`).

    `token` is sent as `Authorization: Bearer` (a server started with `CFPLAN_TOKEN` needs it
    for submissions); `timeout` bounds each request (s), except the reads of the event stream,
    which waits as long as the task runs; `retries` is how often `stream_setpoints` reconnects
    without progress before it gives up; `transport` replaces httpx's (tests).
    """

    def __init__(
        self,
        base_url: str,
        *,
        token: str | None = None,
        timeout: float = 30.0,
        retries: int = 5,
        transport: httpx.BaseTransport | None = None,
    ):
        args: dict[str, Any] = {"transport": transport} if transport is not None else {}
        common: dict[str, Any] = {
            "base_url": base_url.rstrip("/"),
            "timeout": httpx.Timeout(timeout),
            "raise_on_unexpected_status": True,
            "httpx_args": args,
        }
        #: The generated client, for operations this wrapper does not name.
        self.client: Client | AuthenticatedClient = (
            AuthenticatedClient(token=token, **common) if token else Client(**common)
        )
        self.timeout = timeout
        self.retries = retries

    @property
    def http(self) -> httpx.Client:
        """The generated client's httpx client (base URL, token and timeout set)."""
        return self.client.get_httpx_client()

    def close(self) -> None:
        """Closes the connections."""
        self.http.close()

    def __enter__(self) -> Cfplan:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # Tasks ---------------------------------------------------------------------------------

    def submit(
        self, task: str | bytes | Mapping[str, Any] | ExplicitPathTaskBody | PlanningTaskBody
    ) -> str:
        """Submits a task (JSON text, a dict, or a generated body) and returns its id. A dict
        with `path` is an explicit-path task, any other a planning task (`TaskBody`)."""
        if isinstance(task, (str, bytes)):
            task = json.loads(task)
        if isinstance(task, Mapping):
            form = ExplicitPathTaskBody if "path" in task else PlanningTaskBody
            task = form.from_dict(task)
        created = create_task.sync_detailed(client=self.client, body=task)
        return _parsed(created, Created).id

    def task(self, task_id: str) -> TaskView:
        """The task's state, progress and (once succeeded) summary."""
        return _parsed(get_task.sync_detailed(task_id, client=self.client), TaskView)

    def events(self, task_id: str) -> Iterator[TaskEvent]:
        """The task's status events (`GET /v1/tasks/{id}/events`, server-sent events): the
        current state first, then every change; the iterator ends after a final state.

        The generated `task_events` cannot read an event stream (it decodes the whole body as
        one frame), so the stream is read here with httpx; each frame is decoded as the
        generated `StatusEventFrame` and its data as the generated `TaskEvent`.
        """
        url = f"/v1/tasks/{quote(task_id, safe='')}/events"
        timeout = httpx.Timeout(self.timeout, read=None)
        headers = {"accept": "text/event-stream"}
        with self.http.stream("GET", url, headers=headers, timeout=timeout) as r:
            if r.status_code != 200:
                raise _problem_of(r.status_code, r.read())
            for raw in parse_sse(r.iter_lines()):
                if raw.event != StatusEventFrameEvent.STATUS.value:
                    continue  # an event kind this client does not know
                frame = StatusEventFrame.from_dict({"event": raw.event, "data": raw.data})
                event = TaskEvent.from_dict(json.loads(frame.data))
                yield event
                if event.status in FINAL:
                    return

    def wait(self, task_id: str) -> TaskView:
        """Follows the task's events to its final state and returns its view."""
        for _ in self.events(task_id):
            pass
        return self.task(task_id)

    # Results -------------------------------------------------------------------------------

    def setpoint_page(self, task_id: str, offset: int = 0, limit: int = 1000) -> SetpointPage:
        """A page of the setpoints (`offset`, at most `limit` of them; the server caps
        `limit` at 10 000)."""
        r = get_setpoints.sync_detailed(task_id, client=self.client, offset=offset, limit=limit)
        return _parsed(r, SetpointPage)

    def stream_setpoints(self, task_id: str, from_seq: int = 0) -> Iterator[Setpoint]:
        """Every setpoint from `from_seq` on, in order, from the NDJSON stream
        (`GET /v1/tasks/{id}/setpoints?from=SEQ`), each decoded as the generated `Setpoint`.

        Resumable: when the connection breaks, the stream is asked again from the setpoint
        after the last one delivered, up to `retries` times in a row without progress (then
        `StreamBroken`); a consumer that stops may resume with `from_seq` itself. The
        generated `get_setpoints` reads only the paged JSON form (it would parse the stream
        as one JSON document), so the stream is read here with httpx.
        """
        url = f"/v1/tasks/{quote(task_id, safe='')}/setpoints"
        next_seq, total, failures = from_seq, None, 0
        while total is None or next_seq < total:
            try:
                params = {"from": next_seq}
                headers = {"accept": "application/x-ndjson"}
                with self.http.stream("GET", url, params=params, headers=headers) as r:
                    if r.status_code != 200:
                        raise _problem_of(r.status_code, r.read())
                    total = int(r.headers["x-setpoint-count"])
                    for line in r.iter_lines():
                        if not line.strip():
                            continue
                        setpoint = Setpoint.from_dict(json.loads(line))
                        if setpoint.seq != next_seq:
                            raise CfplanError(
                                200, None, f"seq {setpoint.seq} where {next_seq} was due".encode()
                            )
                        next_seq += 1
                        failures = 0
                        yield setpoint
                if next_seq < total:
                    raise httpx.RemoteProtocolError(
                        f"the stream ended at seq {next_seq} of {total}"
                    )
            except (httpx.TransportError, json.JSONDecodeError) as e:
                failures += 1
                if failures > self.retries:
                    raise StreamBroken(next_seq, failures, e) from e
                time.sleep(min(0.05 * 2**failures, 2.0))

    def path(self, task_id: str) -> PathView:
        """The task's compliant path (poses with their CFs)."""
        return _parsed(get_path.sync_detailed(task_id, client=self.client), PathView)

    def graph(self, task_id: str) -> ContactStateGraph:
        """The task's contact state graph (planning tasks)."""
        r = get_graph.sync_detailed(task_id, client=self.client, format_=GraphFormat.JSON)
        return _parsed(r, ContactStateGraph)

    def graph_dot(self, task_id: str) -> str:
        """The contact state graph as Graphviz DOT text. The generated `get_graph` decodes
        every 200 as JSON, so the DOT form is read here with httpx."""
        url = f"/v1/tasks/{quote(task_id, safe='')}/graph"
        r = self.http.get(url, params={"format": GraphFormat.DOT.value})
        if r.status_code != 200 or not r.headers.get("content-type", "").startswith(
            "text/vnd.graphviz"
        ):
            raise _problem_of(r.status_code, r.content)
        return r.text

    def models(self, task_id: str) -> TaskModelsView:
        """The moving and the fixed model of a planning task, as resolved for it."""
        return _parsed(get_task_models.sync_detailed(task_id, client=self.client), TaskModelsView)
