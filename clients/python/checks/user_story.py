"""The whole user story with the Python client against a live server (run by tests/clients.rs):

    python user_story.py URL TASK.json

Submits the planning task, follows it by server-sent events, pages the setpoints, streams
them as NDJSON (whole, resumed, and through a connection that breaks), fetches the path, the
graph (JSON and DOT) and the models, and checks that every answer decodes into the generated
model types with no field the OpenAPI document does not name. Prints one line
`python user story ok: {...}` (JSON) at the end; any failed check raises.
"""

from __future__ import annotations

import json
import math
import sys
import time
from typing import Any

import attrs
import httpx

from cfplan_client import Cfplan, CfplanError, StreamBroken
from cfplan_client.generated.models import (
    ContactStateGraph,
    PathView,
    Setpoint,
    TaskModelsView,
    TaskStatus,
)
from cfplan_client.generated.types import Unset


def undocumented(value: Any, at: str = "$") -> list[str]:
    """Where `value` (a decoded generated model, recursively) holds fields that the document
    does not name: the generated models keep those in `additional_properties`."""
    found: list[str] = []
    if attrs.has(type(value)):
        names = [f.name for f in attrs.fields(type(value))]
        extra = getattr(value, "additional_properties", None)
        # A class with no field but `additional_properties` is a map the document declares
        # (`additionalProperties: {schema}`, e.g. `face_names`): its entries are its content.
        if extra and names != ["additional_properties"]:
            found.append(f"{at}: {sorted(extra)}")
        for name in names:
            if name != "additional_properties":
                found += undocumented(getattr(value, name), f"{at}.{name}")
    elif isinstance(value, list):
        for i, item in enumerate(value):
            found += undocumented(item, f"{at}[{i}]")
            if len(found) > 5:
                break
    elif isinstance(value, dict):
        for k, item in value.items():
            found += undocumented(item, f"{at}.{k}")
    return found


def strictly(value: Any, what: str) -> Any:
    """`value`, after checking that it decoded with nothing left over."""
    left = undocumented(value)
    assert not left, f"{what} carries fields the OpenAPI document does not name: {left}"
    return value


class CutOnce(httpx.BaseTransport):
    """A transport in front of the live server that breaks the first setpoint stream after
    `after` lines, as a dropped connection would; it records each stream request's `from`."""

    def __init__(self, after: int):
        self.inner = httpx.HTTPTransport()
        self.after = after
        self.froms: list[int] = []

    def handle_request(self, request: httpx.Request) -> httpx.Response:
        response = self.inner.handle_request(request)
        if not request.url.path.endswith("/setpoints"):
            return response
        self.froms.append(int(request.url.params.get("from", "0")))
        if len(self.froms) > 1:
            return response
        after, body = self.after, response.stream

        class Broken(httpx.SyncByteStream):
            def __iter__(self):
                seen = 0
                for chunk in body:
                    end = 0
                    while (i := chunk.find(b"\n", end)) >= 0:
                        seen, end = seen + 1, i + 1
                        if seen == after:
                            yield chunk[:end]
                            raise httpx.ReadError("connection reset (test)")
                    yield chunk

            def close(self):
                body.close()

        return httpx.Response(response.status_code, headers=response.headers, stream=Broken())


START = time.monotonic()


def phase(name: str) -> None:
    """Notes on stderr how long the story has run when `name` is done."""
    print(f"{time.monotonic() - START:6.2f} s  {name}", file=sys.stderr)


def main(url: str, task_file: str) -> None:
    with open(task_file) as f:
        task_text = f.read()
    api = Cfplan(url)

    # Submit the planning task and follow it by server-sent events.
    task_id = api.submit(task_text)
    events = list(api.events(task_id))
    assert events, "no events"
    assert events[-1].status == TaskStatus.SUCCEEDED, events[-1]
    assert events[-1].progress == 1.0, events[-1]
    progress = [e.progress for e in events]
    assert progress == sorted(progress), progress
    assert all(e.id == task_id for e in events)
    for e in events:
        strictly(e, "an event")
    phase("submitted and followed to its end by SSE")

    view = strictly(api.wait(task_id), "the task")  # final already: one event, then the view
    assert view.status == TaskStatus.SUCCEEDED, view
    summary = view.summary
    assert not isinstance(summary, Unset), "a succeeded task has a summary"
    cfs = summary.contact_formations
    assert len(cfs) >= 2, cfs
    for cf in cfs:
        assert cf.dim_wrench + cf.dim_twist == 6, cf
    count = summary.setpoint_count
    assert count > 100, count

    # Page the setpoints (a page size that does not divide the count).
    paged: list[Setpoint] = []
    limit = 997
    while len(paged) < count:
        page = api.setpoint_page(task_id, offset=len(paged), limit=limit)
        assert page.total == count and page.offset == len(paged), page
        assert 0 < len(page.items) <= limit
        paged += page.items
    assert [s.seq for s in paged] == list(range(count))
    for i in (0, count // 2, count - 1):
        strictly(paged[i], f"setpoint {i} of a page")
    assert [s.t for s in paged] == sorted(s.t for s in paged), "time goes backwards"
    assert {s.cf for s in paged} <= {cf.cf_index for cf in cfs}
    for s in paged[:: max(1, count // 50)]:
        q = s.pose.orientation
        assert abs(math.sqrt(q.x**2 + q.y**2 + q.z**2 + q.w**2) - 1) < 1e-6, s.pose
        assert s.header.stamp == s.t and s.header.frame_id.value == "environment", s.header
    phase("setpoints paged")

    # Stream them (NDJSON): the same setpoints as the pages, field for field.
    streamed = list(api.stream_setpoints(task_id))
    assert len(streamed) == count, (len(streamed), count)
    assert streamed == paged, "the stream differs from the pages"

    # Resume from a sequence number.
    k = count - count // 10
    resumed = list(api.stream_setpoints(task_id, from_seq=k))
    assert [s.seq for s in resumed] == list(range(k, count))
    assert resumed == paged[k:]

    # A connection that breaks mid-stream: the iterator asks again from where it was.
    start, cut_after = max(count - 600, 0), min(300, count // 2)
    cut = CutOnce(after=cut_after)
    with Cfplan(url, transport=cut) as flaky:
        again = list(flaky.stream_setpoints(task_id, from_seq=start))
    assert cut.froms == [start, start + cut_after], cut.froms
    assert again == paged[start:], "the resumed stream differs from the pages"

    # One that never comes back gives up, saying where to resume.
    with Cfplan("http://127.0.0.1:9", retries=2) as nowhere:
        try:
            next(nowhere.stream_setpoints(task_id, from_seq=5))
            raise AssertionError("a stream from a closed port delivered a setpoint")
        except StreamBroken as e:
            assert e.next_seq == 5 and e.attempts == 3, e

    phase("setpoints streamed (whole, resumed, cut)")

    # The path, the graph (JSON and DOT) and the models.
    path: PathView = strictly(api.path(task_id), "the path")
    assert path.id == task_id
    assert len(path.path) >= len(cfs)
    assert [cf.label for cf in cfs] == [path.contact_formations[cf.cf_index] for cf in cfs]
    graph: ContactStateGraph = strictly(api.graph(task_id), "the graph")
    labels = {n.label for n in graph.nodes}
    assert {cf.label for cf in cfs} <= labels, "a CF of the path is not in the graph"
    assert all(0 <= a.from_ < len(graph.nodes) and 0 <= a.to < len(graph.nodes) for a in graph.arcs)
    dot = api.graph_dot(task_id)
    assert dot.lstrip().startswith(("digraph", "graph", "strict")), dot[:80]
    assert dot.rstrip().endswith("}"), dot[-80:]
    models: TaskModelsView = strictly(api.models(task_id), "the models")
    for name, m in (("moving", models.moving), ("fixed", models.fixed)):
        assert len(m.faces) >= 4 and len(m.vertices) >= 4, name
        assert all(len(v) == 3 for v in m.vertices), name
        assert all(0 <= i < len(m.vertices) for f in m.faces for i in f), name

    # Errors come back as typed problems.
    try:
        api.task("no-such-task")
        raise AssertionError("an unknown task was found")
    except CfplanError as e:
        assert e.status == 404 and e.problem is not None, e
        assert e.problem.type_ == "urn:cfplan:problem:not-found", e.problem

    api.close()
    phase("path, graph, models, problem")
    print(
        "python user story ok:",
        json.dumps(
            {
                "task": task_id,
                "events": len(events),
                "setpoints": count,
                "cfs": [cf.label for cf in cfs],
                "dims": [[cf.dim_wrench, cf.dim_twist] for cf in cfs],
                "path_points": len(path.path),
                "graph_nodes": len(graph.nodes),
                "graph_arcs": len(graph.arcs),
                "dot_bytes": len(dot),
            }
        ),
    )


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
