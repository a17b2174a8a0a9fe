// The whole user story with a TypeScript client against a live server (run by tests/clients.rs):
//
//     node user_story.js URL
//
// The types come from the OpenAPI document (openapi-typescript writes `schema.ts` beside this
// file, a source that tsc checks too); calls go through openapi-fetch; the test compiles this with `tsc --strict`. The
// task is `task.ts` (the fixture `cube_corner.json`, written there by the test as a typed
// literal, so tsc checks the fixture against the document's `PlanningTaskBody`).
//
// openapi-fetch decodes JSON only: the event stream (text/event-stream) and the setpoint
// stream (application/x-ndjson) are read with `parseAs: "stream"` and parsed here, then typed
// with the document's `StatusEventFrame` / `TaskEvent` / `Setpoint`; the DOT graph with
// `parseAs: "text"`. Prints `typescript user story ok: {...}` at the end; a failed check throws.

import createClient from "openapi-fetch";
import type { components, paths } from "./schema.js";
import { task } from "./task.js";

type Schemas = components["schemas"];
type Setpoint = Schemas["Setpoint"];
type TaskEvent = Schemas["TaskEvent"];
type StatusEventFrame = Schemas["StatusEventFrame"];

function check(ok: boolean, what: string): asserts ok {
  if (!ok) throw new Error(`check failed: ${what}`);
}

/** The lines of a streamed body, without their line ends. */
async function* lines(body: ReadableStream<Uint8Array>): AsyncGenerator<string> {
  const decoder = new TextDecoder();
  let pending = "";
  for await (const chunk of body as unknown as AsyncIterable<Uint8Array>) {
    pending += decoder.decode(chunk, { stream: true });
    let nl: number;
    while ((nl = pending.indexOf("\n")) >= 0) {
      yield pending.slice(0, nl).replace(/\r$/, "");
      pending = pending.slice(nl + 1);
    }
  }
  pending += decoder.decode();
  if (pending !== "") yield pending;
}

/** The frames of an event stream: `event:` and `data:` lines up to a blank line. */
async function* frames(body: ReadableStream<Uint8Array>): AsyncGenerator<StatusEventFrame> {
  let event = "";
  let data: string[] = [];
  for await (const line of lines(body)) {
    if (line === "") {
      if (data.length > 0 && event === "status") yield { event, data: data.join("\n") };
      event = "";
      data = [];
    } else if (line.startsWith(":")) {
      continue; // keep-alive
    } else {
      const colon = line.indexOf(":");
      const field = colon < 0 ? line : line.slice(0, colon);
      const value = colon < 0 ? "" : line.slice(colon + 1).replace(/^ /, "");
      if (field === "event") event = value;
      if (field === "data") data.push(value);
    }
  }
}

/** A `TaskEvent` from a frame's data, its fields checked. */
function taskEvent(frame: StatusEventFrame): TaskEvent {
  const e = JSON.parse(frame.data) as TaskEvent;
  check(typeof e.id === "string" && typeof e.progress === "number", `an event ${frame.data}`);
  check(["queued", "running", "succeeded", "failed", "cancelled"].includes(e.status), e.status);
  return e;
}

async function main(url: string): Promise<void> {
  const api = createClient<paths>({ baseUrl: url });

  // Submit the planning task.
  const created = await api.POST("/v1/tasks", { body: task });
  check(created.response.status === 202 && created.data !== undefined, "submitted");
  const id = created.data.id;
  const onTask = { params: { path: { id } } };

  // Follow it by server-sent events to its final state.
  const ev = await api.GET("/v1/tasks/{id}/events", { ...onTask, parseAs: "stream" });
  check(ev.response.status === 200 && ev.data != null, "the event stream opens");
  check(ev.response.headers.get("content-type") === "text/event-stream", "SSE content type");
  const events: TaskEvent[] = [];
  for await (const frame of frames(ev.data)) events.push(taskEvent(frame));
  const last = events[events.length - 1];
  check(last !== undefined && last.status === "succeeded" && last.progress === 1, "succeeded");
  check(events.every((e, i) => i === 0 || e.progress >= events[i - 1]!.progress), "progress");

  const view = await api.GET("/v1/tasks/{id}", onTask);
  check(view.data !== undefined && view.data.summary != null, "a summary");
  const summary = view.data.summary;
  const cfs = summary.contact_formations;
  check(cfs.length >= 2 && cfs.every((c) => c.dim_wrench + c.dim_twist === 6), "the CFs");
  const count = summary.setpoint_count;

  // Page the setpoints.
  const paged: Setpoint[] = [];
  while (paged.length < count) {
    const page = await api.GET("/v1/tasks/{id}/setpoints", {
      params: { path: { id }, query: { offset: paged.length, limit: 997 } },
      headers: { accept: "application/json" },
    });
    check(page.data !== undefined && "items" in page.data, "a page");
    check(page.data.total === count && page.data.offset === paged.length, "page bounds");
    check(page.data.items.length > 0, "a page has items");
    paged.push(...page.data.items);
  }
  check(paged.every((s, i) => s.seq === i), "paged seqs run 0..count");
  check(
    paged.every(
      (s) =>
        s.pose.position.length === 3 &&
        Math.abs(Math.hypot(s.pose.orientation.x, s.pose.orientation.y, s.pose.orientation.z, s.pose.orientation.w) - 1) < 1e-6,
    ),
    "poses are a position and a unit quaternion {x, y, z, w}",
  );
  check(
    paged.every((s) => s.header.stamp === s.t && s.header.frame_id === "environment"),
    "each setpoint's header is {stamp: t, frame_id: environment}",
  );

  // Stream them (NDJSON), and resume from a sequence number.
  async function stream(from: number): Promise<Setpoint[]> {
    const r = await api.GET("/v1/tasks/{id}/setpoints", {
      params: { path: { id }, query: { from } },
      headers: { accept: "application/x-ndjson" },
      parseAs: "stream",
    });
    check(r.response.status === 200 && r.data != null, "the setpoint stream opens");
    check(Number(r.response.headers.get("x-setpoint-count")) === count, "X-Setpoint-Count");
    const out: Setpoint[] = [];
    for await (const line of lines(r.data)) if (line !== "") out.push(JSON.parse(line) as Setpoint);
    return out;
  }
  const streamed = await stream(0);
  check(streamed.length === count, `streamed ${streamed.length} of ${count}`);
  check(JSON.stringify(streamed) === JSON.stringify(paged), "the stream is the pages");
  const k = count - Math.floor(count / 3);
  const resumed = await stream(k);
  check(resumed.length === count - k && resumed[0]!.seq === k, "resumed from k");

  // The path, the graph (JSON and DOT), the models.
  const path = await api.GET("/v1/tasks/{id}/path", onTask);
  check(path.data !== undefined && path.data.id === id, "the path");
  const labels = path.data.contact_formations;
  check(cfs.every((c) => labels[c.cf_index] === c.label), "the path names the summary's CFs");
  const graph = await api.GET("/v1/tasks/{id}/graph", {
    params: { path: { id }, query: { format: "json" } },
  });
  check(typeof graph.data === "object", "the graph as JSON");
  const nodeLabels = new Set(graph.data.nodes.map((n) => n.label));
  check(cfs.every((c) => nodeLabels.has(c.label)), "the path's CFs are nodes of the graph");
  const dot = await api.GET("/v1/tasks/{id}/graph", {
    params: { path: { id }, query: { format: "dot" } },
    parseAs: "text",
  });
  check(typeof dot.data === "string" && /^\s*(strict\s+)?(di)?graph/.test(dot.data), "DOT");
  const models = await api.GET("/v1/tasks/{id}/models", onTask);
  check(models.data !== undefined, "the models");
  for (const m of [models.data.moving, models.data.fixed]) {
    check(m.faces.length >= 4 && m.vertices.every((v) => v.length === 3), "a model");
  }

  // Errors are typed problems.
  const missing = await api.GET("/v1/tasks/{id}", { params: { path: { id: "no-such-task" } } });
  check(missing.response.status === 404 && missing.error !== undefined, "404");
  check(missing.error.type === "urn:cfplan:problem:not-found", missing.error.type);

  console.log(
    "typescript user story ok:",
    JSON.stringify({
      task: id,
      events: events.length,
      setpoints: count,
      cfs: cfs.map((c) => c.label),
      dims: cfs.map((c) => [c.dim_wrench, c.dim_twist]),
      path_points: path.data.path.length,
      graph_nodes: graph.data.nodes.length,
      graph_arcs: graph.data.arcs.length,
      dot_bytes: dot.data.length,
    }),
  );
}

const url = process.argv[2];
if (url === undefined) throw new Error("usage: node user_story.js URL");
main(url).catch((e: unknown) => {
  console.error(e);
  process.exit(1);
});
