// The cfplan viewer: a task's models and planned path in 3D, its CF sequence as a timeline,
// its contact state graph layered by dim W, and an execution's wrench and CF over time.
// It reads only the public API, as any client would. Frames: everything the API gives is in
// the environment (fixed model's) frame, z up; a pose's orientation is the quaternion
// {x, y, z, w} of the moving object's frame. Telemetry records carry a header
// {stamp, frame_id}, wrenches {force, torque, frame, ref_point} and the planned and achieved CF
// as {cf_index, label, pcs}.

import * as THREE from './vendor/three.min.js';

const $ = (id) => document.getElementById(id);
const params = new URLSearchParams(location.search);

/// What the page shows, for people reading the console and for the browser test.
const state = {
  ready: false,
  renderer: null,
  cfs: [],
  graph: null,
  execution: null,
  path: null,
  error: null,
};
window.cfplanViewer = state;

class HttpError extends Error {
  constructor(url, status, detail) {
    super(`${url}: HTTP ${status}${detail ? ` — ${detail}` : ''}`);
    this.status = status;
  }
}

async function fetchJson(url) {
  const r = await fetch(url, { headers: { accept: 'application/json' } });
  if (!r.ok) {
    let detail = '';
    try {
      detail = (await r.json()).detail || '';
    } catch (_) {
      // Not a problem document: the status says enough.
    }
    throw new HttpError(url, r.status, detail);
  }
  return r.json();
}

async function fetchNdjson(url) {
  const r = await fetch(url, { headers: { accept: 'application/x-ndjson' } });
  if (!r.ok) throw new HttpError(url, r.status, '');
  const text = await r.text();
  return text.split('\n').filter((l) => l.trim() !== '').map((l) => JSON.parse(l));
}

const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));

function setStatus(text) {
  $('status').textContent = text;
}

// ---------------------------------------------------------------------------------------------
// Models

/// Triangles of a polyhedron model ({vertices, faces}: one simple polygon per face, maybe
/// non-convex), each face triangulated in its own plane.
function modelTriangles(model) {
  const verts = model.vertices.map((v) => new THREE.Vector3(v[0], v[1], v[2]));
  const triangles = [];
  for (const face of model.faces) {
    const pts = face.map((i) => verts[i]);
    // Newell's normal of the polygon.
    const n = new THREE.Vector3();
    for (let i = 0; i < pts.length; i++) {
      const a = pts[i];
      const b = pts[(i + 1) % pts.length];
      n.x += (a.y - b.y) * (a.z + b.z);
      n.y += (a.z - b.z) * (a.x + b.x);
      n.z += (a.x - b.x) * (a.y + b.y);
    }
    if (n.lengthSq() === 0) continue;
    n.normalize();
    const u = Math.abs(n.x) < 0.9 ? new THREE.Vector3(1, 0, 0) : new THREE.Vector3(0, 1, 0);
    u.cross(n).normalize();
    const w = new THREE.Vector3().crossVectors(n, u);
    const contour = pts.map((p) => new THREE.Vector2(p.dot(u), p.dot(w)));
    for (const t of THREE.ShapeUtils.triangulateShape(contour, [])) {
      triangles.push({ points: [pts[t[0]], pts[t[1]], pts[t[2]]], normal: n });
    }
  }
  return triangles;
}

function modelEdges(model) {
  const seen = new Set();
  const segments = [];
  for (const face of model.faces) {
    for (let i = 0; i < face.length; i++) {
      const a = face[i];
      const b = face[(i + 1) % face.length];
      const key = a < b ? `${a},${b}` : `${b},${a}`;
      if (seen.has(key)) continue;
      seen.add(key);
      segments.push(model.vertices[a], model.vertices[b]);
    }
  }
  return segments;
}

function meshObject(model, color, opacity) {
  const positions = [];
  for (const t of modelTriangles(model)) {
    for (const p of t.points) positions.push(p.x, p.y, p.z);
  }
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(positions, 3));
  geometry.computeVertexNormals();
  const material = new THREE.MeshStandardMaterial({
    color,
    side: THREE.DoubleSide,
    transparent: opacity < 1,
    opacity,
    roughness: 0.8,
    metalness: 0.0,
  });
  const group = new THREE.Group();
  group.add(new THREE.Mesh(geometry, material));
  const edges = new THREE.BufferGeometry();
  edges.setAttribute('position', new THREE.Float32BufferAttribute(modelEdges(model).flat(), 3));
  group.add(new THREE.LineSegments(edges, new THREE.LineBasicMaterial({ color: 0x222222 })));
  return group;
}

// ---------------------------------------------------------------------------------------------
// The path in time

/// The path's poses with a time each: the poses of the k-th CF of the path are spread over
/// that CF's planned span [start_time, start_time + duration] (from the task's summary).
function timedPoses(path, summary) {
  const spans = summary.contact_formations;
  const byCf = new Map();
  path.path.forEach((p, i) => {
    if (!byCf.has(p.cf_index)) byCf.set(p.cf_index, []);
    byCf.get(p.cf_index).push(i);
  });
  const out = [];
  path.path.forEach((p, i) => {
    const span = spans.find((s) => s.cf_index === p.cf_index);
    const members = byCf.get(p.cf_index);
    const j = members.indexOf(i);
    const start = span ? span.start_time : 0;
    const duration = span ? span.duration : 0;
    const t = members.length > 1 ? start + (duration * j) / (members.length - 1) : start;
    const o = p.pose.orientation;
    // {x, y, z, w}; the array [qx, qy, qz, qw] is the form before the conventions changed.
    const q = Array.isArray(o) ? o : [o.x, o.y, o.z, o.w];
    out.push({
      t,
      cf: p.cf_index,
      position: new THREE.Vector3(...p.pose.position),
      orientation: new THREE.Quaternion(q[0], q[1], q[2], q[3]),
    });
  });
  for (let i = 1; i < out.length; i++) out[i].t = Math.max(out[i].t, out[i - 1].t);
  return out;
}

function poseAt(poses, t) {
  if (t <= poses[0].t) return poses[0];
  for (let i = 1; i < poses.length; i++) {
    if (t <= poses[i].t) {
      const a = poses[i - 1];
      const b = poses[i];
      const s = b.t > a.t ? (t - a.t) / (b.t - a.t) : 1;
      return {
        t,
        cf: s < 1 ? a.cf : b.cf,
        position: a.position.clone().lerp(b.position, s),
        orientation: a.orientation.clone().slerp(b.orientation, s),
      };
    }
  }
  return poses[poses.length - 1];
}

// ---------------------------------------------------------------------------------------------
// The 3D scene: WebGL through three.js, or a flat-shaded canvas when WebGL is unavailable.

function createScene(models, poses) {
  const canvas = $('scene');
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xf4f6f8);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x888899, 1.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(2, -1, 4);
  scene.add(sun);

  const fixed = meshObject(models.fixed, 0x9aa7b4, 0.55);
  const moving = meshObject(models.moving, 0xe8853a, 1.0);
  scene.add(fixed);
  scene.add(moving);
  const line = new THREE.BufferGeometry().setFromPoints(poses.map((p) => p.position));
  scene.add(new THREE.Line(line, new THREE.LineBasicMaterial({ color: 0xcc3300 })));

  // Frame the fixed model and the path.
  const box = new THREE.Box3().setFromObject(fixed);
  for (const p of poses) box.expandByPoint(p.position);
  const sphere = box.getBoundingSphere(new THREE.Sphere());
  const radius = Math.max(sphere.radius, 1e-3);
  scene.add(new THREE.AxesHelper(radius * 0.3));
  const camera = new THREE.PerspectiveCamera(40, canvas.width / canvas.height, radius / 100, radius * 100);
  camera.up.set(0, 0, 1);
  const dir = new THREE.Vector3(1.0, 0.75, 0.8).normalize();
  camera.position.copy(sphere.center).addScaledVector(dir, radius * 2.6);
  camera.lookAt(sphere.center);

  let draw;
  try {
    const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    renderer.setSize(canvas.width, canvas.height, false);
    const controls = new THREE.OrbitControls(camera, canvas);
    controls.target.copy(sphere.center);
    controls.update();
    draw = () => renderer.render(scene, camera);
    controls.addEventListener('change', () => draw());
    state.renderer = 'webgl';
  } catch (e) {
    // No WebGL (a browser without GPU access): the same view, flat-shaded on a 2D canvas.
    const ctx = canvas.getContext('2d');
    const fixedTris = modelTriangles(models.fixed);
    const movingTris = modelTriangles(models.moving);
    draw = () => draw2d(ctx, canvas, camera, fixedTris, movingTris, moving, poses);
    state.renderer = 'canvas2d';
  }
  return {
    show(pose) {
      moving.position.copy(pose.position);
      moving.quaternion.copy(pose.orientation);
      moving.updateMatrixWorld(true);
      draw();
    },
  };
}

function draw2d(ctx, canvas, camera, fixedTris, movingTris, moving, poses) {
  camera.updateMatrixWorld(true);
  const light = new THREE.Vector3(2, -1, 4).normalize();
  const items = [];
  const add = (tris, matrix, rgb, alpha) => {
    const normalMatrix = new THREE.Matrix3().getNormalMatrix(matrix);
    for (const t of tris) {
      const pts = t.points.map((p) => p.clone().applyMatrix4(matrix).project(camera));
      const n = t.normal.clone().applyMatrix3(normalMatrix).normalize();
      const shade = 0.45 + 0.55 * Math.abs(n.dot(light));
      const depth = (pts[0].z + pts[1].z + pts[2].z) / 3;
      items.push({ pts, depth, rgb: rgb.map((c) => Math.round(c * shade)), alpha });
    }
  };
  add(fixedTris, new THREE.Matrix4(), [154, 167, 180], 0.55);
  add(movingTris, moving.matrixWorld, [232, 133, 58], 1.0);
  items.sort((a, b) => b.depth - a.depth);
  ctx.fillStyle = '#f4f6f8';
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  const sx = (p) => ((p.x + 1) / 2) * canvas.width;
  const sy = (p) => ((1 - p.y) / 2) * canvas.height;
  for (const it of items) {
    ctx.beginPath();
    ctx.moveTo(sx(it.pts[0]), sy(it.pts[0]));
    ctx.lineTo(sx(it.pts[1]), sy(it.pts[1]));
    ctx.lineTo(sx(it.pts[2]), sy(it.pts[2]));
    ctx.closePath();
    ctx.fillStyle = `rgba(${it.rgb[0]},${it.rgb[1]},${it.rgb[2]},${it.alpha})`;
    ctx.fill();
  }
  ctx.strokeStyle = '#cc3300';
  ctx.beginPath();
  poses.forEach((p, i) => {
    const q = p.position.clone().project(camera);
    if (i === 0) ctx.moveTo(sx(q), sy(q));
    else ctx.lineTo(sx(q), sy(q));
  });
  ctx.stroke();
}

// ---------------------------------------------------------------------------------------------
// Timeline

function cfName(k) {
  return `CF${k + 1}`;
}

function buildTimeline(summary, onPick) {
  const list = $('timeline');
  list.replaceChildren();
  const total = summary.contact_formations.reduce((s, c) => s + c.duration, 0) || 1;
  for (const cf of summary.contact_formations) {
    const li = document.createElement('li');
    li.dataset.cfIndex = String(cf.cf_index);
    li.style.flexGrow = String(Math.max(cf.duration / total, 0.02));
    li.title = cf.label;
    const name = document.createElement('span');
    name.className = 'cf-name';
    name.textContent = `${cfName(cf.cf_index)} · W${cf.dim_wrench}/T${cf.dim_twist} · ${cf.duration.toFixed(2)} s`;
    const pcs = document.createElement('span');
    pcs.className = 'cf-pcs';
    pcs.textContent = cf.label;
    li.append(name, pcs);
    li.addEventListener('click', () => onPick(cf.start_time));
    list.append(li);
  }
  state.cfs = summary.contact_formations.map((c) => ({
    name: cfName(c.cf_index),
    label: c.label,
    dim_wrench: c.dim_wrench,
    dim_twist: c.dim_twist,
  }));
}

function markTimeline(cfIndex) {
  for (const li of $('timeline').children) {
    li.classList.toggle('current', li.dataset.cfIndex === String(cfIndex));
  }
  const cf = state.cfs[cfIndex];
  $('current-cf').textContent = cf ? `${cf.name} ${cf.label}` : '';
}

// ---------------------------------------------------------------------------------------------
// The contact state graph, layered by dim W (most constrained on top), path highlighted

const pcKey = (pcs) =>
  pcs.map((p) => `${p.kind}|${p.moving}|${p.fixed}`).sort().join(';');

function buildGraph(graph, summary) {
  const svg = $('graph');
  const NS = 'http://www.w3.org/2000/svg';
  const layers = new Map();
  for (const n of graph.nodes) {
    if (!layers.has(n.dim_wrench)) layers.set(n.dim_wrench, []);
    layers.get(n.dim_wrench).push(n);
  }
  const dims = [...layers.keys()].sort((a, b) => b - a);
  const neighbours = new Map(graph.nodes.map((n) => [n.id, []]));
  for (const a of graph.arcs) {
    neighbours.get(a.from)?.push(a.to);
    neighbours.get(a.to)?.push(a.from);
  }
  // Order each layer by the barycentre of its neighbours in the layers above (two sweeps),
  // which keeps arcs short enough to follow.
  const slot = new Map();
  for (const d of dims) layers.get(d).forEach((n, i) => slot.set(n.id, i));
  for (let sweep = 0; sweep < 2; sweep++) {
    for (const d of dims) {
      const layer = layers.get(d);
      const bary = (n) => {
        const ns = neighbours.get(n.id).filter((m) => slot.has(m));
        return ns.length ? ns.reduce((s, m) => s + slot.get(m), 0) / ns.length : slot.get(n.id);
      };
      const keyed = layer.map((n) => [bary(n), n]);
      keyed.sort((a, b) => a[0] - b[0]);
      layers.set(d, keyed.map((k) => k[1]));
      layers.get(d).forEach((n, i) => slot.set(n.id, i));
    }
  }
  const widest = Math.max(...dims.map((d) => layers.get(d).length));
  const dx = 16;
  const dy = 90;
  const left = 70;
  const width = left + widest * dx + 40;
  const height = dims.length * dy + 40;
  svg.setAttribute('width', String(width));
  svg.setAttribute('height', String(height));
  svg.setAttribute('viewBox', `0 0 ${width} ${height}`);
  const pos = new Map();
  dims.forEach((d, row) => {
    const layer = layers.get(d);
    const offset = left + ((widest - layer.length) * dx) / 2;
    layer.forEach((n, i) => pos.set(n.id, [offset + i * dx, 30 + row * dy]));
  });

  // Which graph node each CF of the path is.
  const byKey = new Map(graph.nodes.map((n) => [pcKey(n.principal_contacts), n.id]));
  const pathNodes = summary.contact_formations.map((c) => (c.pcs ? byKey.get(pcKey(c.pcs)) : undefined));
  const onPath = new Set(pathNodes.filter((x) => x !== undefined));
  const pathArcs = new Set();
  for (let i = 1; i < pathNodes.length; i++) {
    if (pathNodes[i - 1] !== undefined && pathNodes[i] !== undefined) {
      pathArcs.add(`${pathNodes[i - 1]}-${pathNodes[i]}`);
      pathArcs.add(`${pathNodes[i]}-${pathNodes[i - 1]}`);
    }
  }
  svg.replaceChildren();
  dims.forEach((d, row) => {
    const t = document.createElementNS(NS, 'text');
    t.setAttribute('x', '4');
    t.setAttribute('y', String(34 + row * dy));
    t.setAttribute('class', 'layer-label');
    t.textContent = `dim W = ${d} (${layers.get(d).length})`;
    svg.append(t);
  });
  const drawArc = (a, highlighted) => {
    const [x1, y1] = pos.get(a.from);
    const [x2, y2] = pos.get(a.to);
    const l = document.createElementNS(NS, 'line');
    l.setAttribute('x1', x1); l.setAttribute('y1', y1);
    l.setAttribute('x2', x2); l.setAttribute('y2', y2);
    l.setAttribute('class', highlighted ? 'arc path' : 'arc');
    svg.append(l);
  };
  const highlightedArcs = [];
  for (const a of graph.arcs) {
    if (!pos.has(a.from) || !pos.has(a.to)) continue;
    if (pathArcs.has(`${a.from}-${a.to}`)) highlightedArcs.push(a);
    else drawArc(a, false);
  }
  highlightedArcs.forEach((a) => drawArc(a, true));
  for (const n of graph.nodes) {
    const [x, y] = pos.get(n.id);
    const c = document.createElementNS(NS, 'circle');
    c.setAttribute('cx', x); c.setAttribute('cy', y);
    c.setAttribute('r', onPath.has(n.id) ? '6' : '3.5');
    c.setAttribute('class', onPath.has(n.id) ? 'node path' : 'node');
    const title = document.createElementNS(NS, 'title');
    const margin = n.witness_margin !== undefined ? `, witness margin ${n.witness_margin}` : '';
    title.textContent = `node ${n.id}: ${n.label} (dim W ${n.dim_wrench}, dim T ${n.dim_twist}${margin})`;
    c.append(title);
    svg.append(c);
  }
  // One label per node of the path, naming every time the path visits it ("CF3, CF5").
  const visits = new Map();
  pathNodes.forEach((id, k) => {
    if (id === undefined) return;
    if (!visits.has(id)) visits.set(id, []);
    visits.get(id).push(cfName(k));
  });
  for (const [id, names] of visits) {
    const [x, y] = pos.get(id);
    const t = document.createElementNS(NS, 'text');
    t.setAttribute('x', String(x + 7)); t.setAttribute('y', String(y - 7));
    t.setAttribute('class', 'node-label');
    t.textContent = names.join(', ');
    svg.append(t);
  }
  $('graph-info').textContent =
    `${graph.nodes.length} nodes, ${graph.arcs.length} arcs${graph.partial ? ' (partial: a limit was reached)' : ''}; ` +
    `${onPath.size} of the path's ${pathNodes.length} CFs found in the graph. Hover a node for its contacts.`;
  state.graph = { nodes: graph.nodes.length, arcs: graph.arcs.length, pathNodes: onPath.size };
}

// ---------------------------------------------------------------------------------------------
// Execution plots (2D canvas)

function plotSeries(canvas, series, { yLabel, xLabel, yTicks }) {
  const ctx = canvas.getContext('2d');
  const w = canvas.width;
  const h = canvas.height;
  const m = { l: 60, r: 130, t: 10, b: 30 };
  ctx.fillStyle = '#fff';
  ctx.fillRect(0, 0, w, h);
  const xs = series.flatMap((s) => s.points.map((p) => p[0]));
  const ys = series.flatMap((s) => s.points.map((p) => p[1])).filter(Number.isFinite);
  if (xs.length === 0) return;
  const x0 = Math.min(...xs);
  const x1 = Math.max(...xs, x0 + 1e-9);
  let y0 = Math.min(...ys, 0);
  let y1 = Math.max(...ys, 0);
  if (y1 - y0 < 1e-9) { y0 -= 1; y1 += 1; }
  const px = (x) => m.l + ((x - x0) / (x1 - x0)) * (w - m.l - m.r);
  const py = (y) => h - m.b - ((y - y0) / (y1 - y0)) * (h - m.t - m.b);
  ctx.strokeStyle = '#888';
  ctx.strokeRect(m.l, m.t, w - m.l - m.r, h - m.t - m.b);
  ctx.fillStyle = '#333';
  ctx.font = '11px sans-serif';
  ctx.fillText(xLabel, w - m.r - 60, h - 6);
  if (!yTicks) ctx.fillText(yLabel, 4, m.t + 10);
  const ticks = yTicks || [y0, (y0 + y1) / 2, y1].map((v) => [v, v.toFixed(1)]);
  for (const [v, text] of ticks) ctx.fillText(text, 4, py(v) + 4);
  ctx.fillText(x0.toFixed(1), m.l, h - 14);
  ctx.fillText(x1.toFixed(1), w - m.r - 20, h - 14);
  series.forEach((s, k) => {
    ctx.strokeStyle = s.color;
    ctx.fillStyle = s.color;
    ctx.setLineDash(s.dash || []);
    if (s.dots) {
      for (const [x, y] of s.points) ctx.fillRect(px(x) - 1, py(y) - 1, 2.5, 2.5);
    } else {
      ctx.beginPath();
      s.points.forEach(([x, y], i) => (i === 0 ? ctx.moveTo(px(x), py(y)) : ctx.lineTo(px(x), py(y))));
      ctx.stroke();
    }
    ctx.setLineDash([]);
    ctx.fillText(s.name, w - m.r + 8, m.t + 14 + 14 * k);
  });
}

async function showExecution(executionId, summary) {
  const execution = await fetchJson(`/v1/executions/${encodeURIComponent(executionId)}`);
  const records = await fetchNdjson(`/v1/executions/${encodeURIComponent(executionId)}/telemetry`);
  $('execution-panel').hidden = false;
  $('execution-id').textContent = `${executionId} (${execution.status})`;
  const colours = ['#c0392b', '#27ae60', '#2c60c0'];
  const axes = ['x', 'y', 'z'];
  const series = [];
  axes.forEach((a, i) => {
    series.push({ name: `f${a} in W`, color: colours[i], points: records.map((r) => [r.t, r.wrench_in_w?.force?.[i]]) });
    series.push({ name: `f${a} desired`, color: colours[i], dash: [4, 3], points: records.map((r) => [r.t, r.desired_wrench?.force?.[i]]) });
  });
  plotSeries($('wrench-plot'), series, { yLabel: 'N', xLabel: 't [s]' });

  const labels = summary.contact_formations.map((c) => c.label);
  // A CF the path visits twice (CF3 and CF5 of the paper task) is drawn at the visit planned.
  const plannedIndex = (r) => r.planned_cf?.cf_index;
  const achievedIndex = (r) => {
    const a = r.achieved_cf;
    if (!a) return undefined;
    if (typeof a.cf_index === 'number') return a.cf_index;
    if (labels[plannedIndex(r)] === a.label) return plannedIndex(r);
    const k = labels.indexOf(a.label);
    return k >= 0 ? k : -1;
  };
  const cfSeries = [
    { name: 'planned CF', color: '#2c60c0', points: records.map((r) => [r.t, plannedIndex(r)]) },
    { name: 'achieved CF', color: '#d35400', dots: true, points: records.map((r) => [r.t, achievedIndex(r)]) },
  ];
  const recognised = records.some((r) => r.recognised_cf !== undefined);
  if (recognised) {
    cfSeries.push({ name: 'recognised CF', color: '#16a085', dots: true, points: records.map((r) => [r.t, typeof r.recognised_cf === 'number' ? r.recognised_cf : labels.indexOf(r.recognised_cf)]) });
  }
  const ticks = [[-1, 'other']].concat(labels.map((_, k) => [k, cfName(k)]));
  plotSeries($('cf-plot'), cfSeries, { yLabel: 'CF', xLabel: 't [s]', yTicks: ticks });
  const matched = records.filter((r) => r.achieved_matches).length;
  $('execution-info').textContent =
    `${records.length} telemetry records; the achieved CF is the planned one on ${records.length ? ((100 * matched) / records.length).toFixed(1) : 0} % of them.`;
  const finite = (points) => points.filter(([, y]) => Number.isFinite(y)).length;
  state.execution = {
    id: executionId,
    status: execution.status,
    records: records.length,
    // How many values each plot read from the records (the browser test checks the layout).
    wrench_values: series.reduce((n, s) => n + finite(s.points), 0),
    planned_cf_values: finite(cfSeries[0].points),
    achieved_cf_values: finite(cfSeries[1].points),
  };
}

// ---------------------------------------------------------------------------------------------

async function showPicker() {
  $('picker').hidden = false;
  const page = await fetchJson('/v1/tasks?limit=100');
  const list = $('task-list');
  for (const t of page.items) {
    const li = document.createElement('li');
    const a = document.createElement('a');
    a.href = `?task=${encodeURIComponent(t.id)}`;
    a.textContent = t.id;
    li.append(a, ` ${t.name} (${t.status})`);
    list.append(li);
  }
  if (page.items.length === 0) list.textContent = 'No tasks yet: POST one to /v1/tasks.';
}

async function waitForTask(id) {
  for (;;) {
    const task = await fetchJson(`/v1/tasks/${encodeURIComponent(id)}`);
    $('task-name').textContent = `${task.name} (${id})`;
    if (task.status !== 'queued' && task.status !== 'running') return task;
    setStatus(`${task.status} ${(100 * task.progress).toFixed(0)} %`);
    await sleep(500);
  }
}

async function showTask(id) {
  const task = await waitForTask(id);
  setStatus(task.status);
  if (task.status !== 'succeeded') {
    throw new Error(`task ${id} is ${task.status}: ${JSON.stringify(task.error ?? '')}`);
  }
  const summary = task.summary;
  const planning = summary.contact_formations.some((c) => Array.isArray(c.pcs));
  const path = await fetchJson(`/v1/tasks/${encodeURIComponent(id)}/path`);
  const poses = timedPoses(path, summary);
  const duration = poses.length ? poses[poses.length - 1].t : 0;
  state.path = {
    poses: poses.length,
    unit_quaternions: poses.filter((p) => Math.abs(p.orientation.length() - 1) < 1e-6).length,
  };

  let view = null;
  if (planning) {
    const models = await fetchJson(`/v1/tasks/${encodeURIComponent(id)}/models`);
    $('scene-panel').hidden = false;
    view = createScene(models, poses);
  }
  let playing = false;
  let t = 0;
  const show = (time) => {
    t = Math.min(Math.max(time, 0), duration);
    const pose = poseAt(poses, t);
    if (view) view.show(pose);
    markTimeline(pose.cf);
    $('clock').textContent = `t = ${t.toFixed(2)} / ${duration.toFixed(2)} s`;
    $('scrub').value = String(duration > 0 ? Math.round((1000 * t) / duration) : 0);
  };
  $('timeline-panel').hidden = false;
  buildTimeline(summary, (start) => show(start));
  $('scrub').addEventListener('input', (e) => show((Number(e.target.value) / 1000) * duration));
  $('play').addEventListener('click', () => {
    playing = !playing;
    $('play').textContent = playing ? 'Pause' : 'Play';
    if (playing && t >= duration) t = 0;
    let last = performance.now();
    const frame = (now) => {
      if (!playing) return;
      show(t + (now - last) / 1000);
      last = now;
      if (t >= duration) {
        playing = false;
        $('play').textContent = 'Play';
        return;
      }
      requestAnimationFrame(frame);
    };
    requestAnimationFrame(frame);
  });
  if (poses.length) show(0);

  if (planning) {
    const graph = await fetchJson(`/v1/tasks/${encodeURIComponent(id)}/graph`);
    $('graph-panel').hidden = false;
    buildGraph(graph, summary);
  }
  const execution = params.get('execution');
  if (execution) await showExecution(execution, summary);
}

async function main() {
  try {
    const task = params.get('task');
    if (task) await showTask(task);
    else await showPicker();
  } catch (e) {
    state.error = String(e.message || e);
    $('error').hidden = false;
    $('error').textContent = state.error;
    console.error(e);
  } finally {
    state.ready = true;
  }
}

main();
