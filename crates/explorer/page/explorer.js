// The explorer's page: three linked views of one sample set, all values from the server's exact API.
//
// State lives in `state`; every change of the points goes through `setPoints` or a drag, which
// asks for the new discrepancy (one request in flight at a time: while one is out, the latest
// points wait, so a drag never queues stale requests) and, after a short pause, for the slower
// views (the arrangement, the render). Numbers cross the wire as JSON doubles and are shown with
// JavaScript's shortest round-trip text, the same text the command line prints.
"use strict";

const $ = (id) => document.getElementById(id);
const HIGHLIGHT = "#e4002b"; // the witness, in every view
const HOVER = "#ff8c00"; // a hovered sample and its dual line

const state = {
  points: [],
  measure: "halfplane",
  result: null, // the last /api/discrepancy answer
  resultPoints: null, // the points it answers for
  arrangement: null,
  arrangementPoints: null,
  construction: null,
  step: 0,
  teaching: false,
  hover: null, // index of the hovered sample
  hoverLine: null, // index of the hovered dual line (arrangement order)
  drag: null,
  view: null, // dual view window {x0, x1, y0, y1}
  job: null, // AbortController of a running search or optimisation
  limits: null,
};
const stats = { roundTrips: [], lastError: null };
let dRequest = { inflight: false, pending: false };
let slowTimer = null;
let slowInflight = 0;

// ---------------------------------------------------------------- requests

async function api(path, body) {
  const response = await fetch(path, {
    method: body === undefined ? "GET" : "POST",
    headers: { "content-type": "application/json" },
    body: body === undefined ? undefined : JSON.stringify(body),
  });
  let json;
  try {
    json = await response.json();
  } catch (e) {
    throw new Error(`${path}: HTTP ${response.status}, not JSON`);
  }
  if (!response.ok) throw new Error(json.error || `HTTP ${response.status}`);
  return json;
}

function status(text, isError) {
  const s = $("status");
  s.textContent = text;
  s.className = isError ? "error" : "";
  if (isError) stats.lastError = text;
}

function samePoints(a, b) {
  if (!a || !b || a.length !== b.length) return false;
  for (let i = 0; i < a.length; i++) if (a[i][0] !== b[i][0] || a[i][1] !== b[i][1]) return false;
  return true;
}

function requestDiscrepancy() {
  if (state.points.length === 0) {
    state.result = null;
    state.resultPoints = [];
    drawAll();
    return;
  }
  if (dRequest.inflight) {
    dRequest.pending = true;
    return;
  }
  dRequest.inflight = true;
  const sent = state.points.map((p) => [p[0], p[1]]);
  const t0 = performance.now();
  api("/api/discrepancy", { points: sent, measure: state.measure })
    .then((answer) => {
      stats.roundTrips.push({ n: sent.length, ms: performance.now() - t0, dragging: state.drag !== null });
      if (stats.roundTrips.length > 2000) stats.roundTrips.shift();
      state.result = answer;
      state.resultPoints = sent;
      showValue();
      drawPixel();
      drawDual();
    })
    .catch((e) => status(e.message, true))
    .finally(() => {
      dRequest.inflight = false;
      if (dRequest.pending) {
        dRequest.pending = false;
        requestDiscrepancy();
      }
    });
}

function scheduleSlowViews() {
  clearTimeout(slowTimer);
  slowTimer = setTimeout(updateSlowViews, 120);
}

async function updateSlowViews() {
  const points = state.points.map((p) => [p[0], p[1]]);
  slowInflight++;
  try {
    await Promise.all([updateArrangement(points), updateRender(points)]);
  } finally {
    slowInflight--;
  }
}

async function updateArrangement(points) {
  const limit = state.limits ? state.limits.arrangement : 160;
  const distinct = new Set(points.map((p) => p[0] + "," + p[1])).size;
  if (points.length === 0 || distinct > limit) {
    state.arrangement = null;
    state.arrangementPoints = points;
    $("dual-info").textContent = points.length ? `The arrangement is drawn up to ${limit} distinct points.` : "";
    drawDual();
    return;
  }
  try {
    const answer = await api("/api/arrangement", { points });
    const fit = !state.arrangement || state.arrangement.lines.length !== answer.lines.length;
    state.arrangement = answer;
    state.arrangementPoints = points;
    if (fit || !state.view) fitDual();
    if (state.teaching) await updateConstruction(points);
    drawDual();
  } catch (e) {
    status(e.message, true);
  }
}

async function updateConstruction(points) {
  const limit = state.limits ? state.limits.construction : 64;
  const distinct = new Set(points.map((p) => p[0] + "," + p[1])).size;
  if (distinct > limit) {
    state.construction = null;
    $("zone-info").textContent = `The construction is shown up to ${limit} distinct points.`;
    return;
  }
  state.construction = await api("/api/construction", { points });
  state.step = Math.min(state.step, state.construction.steps.length - 1);
  showStep();
}

async function updateRender(points) {
  const limit = state.limits ? state.limits.render : 1024;
  if (points.length === 0 || points.length > limit) return;
  try {
    const answer = await api("/api/render", { points, angle: Number($("angle").value) });
    drawRender(answer);
  } catch (e) {
    status(e.message, true);
  }
}

// Server-sent events over a POST, read with fetch so that Stop can abort it.
async function runJob(path, body, label) {
  if (state.job) return;
  const controller = new AbortController();
  state.job = controller;
  $("stop").disabled = false;
  $("search").disabled = $("optimize").disabled = true;
  $("progress").value = 0;
  status(`${label}…`);
  const t0 = performance.now();
  try {
    const response = await fetch(path, {
      method: "POST",
      headers: { "content-type": "application/json" },
      body: JSON.stringify(body),
      signal: controller.signal,
    });
    if (!response.ok) {
      const answer = await response.json();
      throw new Error(answer.error || `HTTP ${response.status}`);
    }
    const reader = response.body.getReader();
    const decoder = new TextDecoder();
    let buffer = "";
    let finished = false;
    while (!finished) {
      const { value, done } = await reader.read();
      if (done) break;
      buffer += decoder.decode(value, { stream: true });
      let cut;
      while ((cut = buffer.indexOf("\n\n")) >= 0) {
        const block = buffer.slice(0, cut);
        buffer = buffer.slice(cut + 2);
        let event = "message";
        let data = "";
        for (const line of block.split("\n")) {
          if (line.startsWith("event:")) event = line.slice(6).trim();
          else if (line.startsWith("data:")) data += line.slice(5).trim();
        }
        if (!data) continue;
        const payload = JSON.parse(data);
        if (event === "progress") {
          $("progress").value = payload.total ? payload.done / payload.total : 0;
          status(`${label}: ${payload.done.toLocaleString()} of ${payload.total.toLocaleString()}`);
        } else if (event === "result") {
          $("progress").value = 1;
          const seconds = ((performance.now() - t0) / 1000).toFixed(1);
          status(`${label}: done in ${seconds} s, ${payload.measure} = ${payload.discrepancy}`);
          setPoints(payload.points);
          finished = true;
        } else if (event === "error") {
          throw new Error(payload.error);
        }
      }
    }
  } catch (e) {
    if (e.name === "AbortError") status(`${label}: stopped`);
    else status(`${label}: ${e.message}`, true);
  } finally {
    state.job = null;
    $("stop").disabled = true;
    $("search").disabled = $("optimize").disabled = false;
  }
}

// ---------------------------------------------------------------- points

function setPoints(points) {
  state.points = points.map((p) => [p[0], p[1]]);
  state.hover = null;
  $("n").value = state.points.length || $("n").value;
  requestDiscrepancy();
  scheduleSlowViews();
  drawPixel();
}

function pointsChanged() {
  requestDiscrepancy();
  scheduleSlowViews();
  drawPixel();
}

function exportText() {
  const lines = [`# jaggies explorer, n = ${state.points.length}`];
  for (const [x, y] of state.points) lines.push(`${x} ${y}`);
  return lines.join("\n") + "\n";
}

// ---------------------------------------------------------------- pixel view

const PIXEL = { margin: 20, size: 440 };

function toPixelScreen(x, y) {
  return [PIXEL.margin + x * PIXEL.size, PIXEL.margin + (1 - y) * PIXEL.size];
}

function fromPixelScreen(sx, sy) {
  const clamp = (v) => Math.min(1, Math.max(0, v));
  return [clamp((sx - PIXEL.margin) / PIXEL.size), clamp(1 - (sy - PIXEL.margin) / PIXEL.size)];
}

function canvasPosition(canvas, event) {
  const r = canvas.getBoundingClientRect();
  return [((event.clientX - r.left) * canvas.width) / r.width, ((event.clientY - r.top) * canvas.height) / r.height];
}

function nearestPoint(sx, sy, radius) {
  let best = null;
  let bestDistance = radius * radius;
  state.points.forEach(([x, y], i) => {
    const [px, py] = toPixelScreen(x, y);
    const d = (px - sx) ** 2 + (py - sy) ** 2;
    if (d <= bestDistance) {
      best = i;
      bestDistance = d;
    }
  });
  return best;
}

function drawPixel() {
  const c = $("pixel");
  const g = c.getContext("2d");
  g.clearRect(0, 0, c.width, c.height);
  const [x0, y0] = toPixelScreen(0, 1);
  g.fillStyle = "#fafafa";
  g.fillRect(x0, y0, PIXEL.size, PIXEL.size);
  const current = samePoints(state.resultPoints, state.points) && state.result;
  const r = state.result;
  if (r) {
    const h = r.halfplane;
    g.globalAlpha = current ? 1 : 0.5;
    if (state.measure === "halfplane" || r.measured.measure !== "star") {
      g.fillStyle = "rgba(228, 0, 43, 0.16)";
      g.beginPath();
      h.polygon.forEach(([x, y], k) => {
        const [sx, sy] = toPixelScreen(x, y);
        if (k === 0) g.moveTo(sx, sy);
        else g.lineTo(sx, sy);
      });
      g.closePath();
      g.fill();
      if (h.chord) {
        g.strokeStyle = HIGHLIGHT;
        g.lineWidth = 2;
        g.beginPath();
        g.moveTo(...toPixelScreen(...h.chord[0]));
        g.lineTo(...toPixelScreen(...h.chord[1]));
        g.stroke();
      }
    }
    if (r.measured.measure === "star") {
      const [cx, cy] = r.measured.witness.corner;
      const [sx0, sy0] = toPixelScreen(0, cy);
      g.fillStyle = "rgba(0, 90, 200, 0.14)";
      g.strokeStyle = "#005ac8";
      g.lineWidth = 2;
      g.fillRect(sx0, sy0, cx * PIXEL.size, cy * PIXEL.size);
      g.strokeRect(sx0, sy0, cx * PIXEL.size, cy * PIXEL.size);
    }
    g.globalAlpha = 1;
  }
  g.strokeStyle = "#333";
  g.lineWidth = 1;
  g.strokeRect(x0, y0, PIXEL.size, PIXEL.size);
  const radius = state.points.length > 256 ? 2 : 4;
  const through = r && current ? r.halfplane.witness.through.map((p) => p[0] + "," + p[1]) : [];
  state.points.forEach(([x, y], i) => {
    const [sx, sy] = toPixelScreen(x, y);
    g.beginPath();
    g.arc(sx, sy, i === state.hover ? radius + 2 : radius, 0, 2 * Math.PI);
    g.fillStyle = i === state.hover ? HOVER : "#1a1a1a";
    g.fill();
    if (through.includes(x + "," + y)) {
      g.beginPath();
      g.arc(sx, sy, radius + 4, 0, 2 * Math.PI);
      g.strokeStyle = HIGHLIGHT;
      g.lineWidth = 2;
      g.stroke();
    }
  });
}

function showValue() {
  const r = state.result;
  if (!r) {
    $("d-value").textContent = "…";
    return;
  }
  const m = r.measured;
  $("d-name").textContent = m.measure === "halfplane" ? "D" : m.measure;
  $("d-value").textContent = String(m.discrepancy);
  // A long exact value is cut for the eye; the whole of it is in the title (and in `data-exact`).
  const exact = m.exact || "";
  $("d-exact").dataset.exact = exact;
  $("d-exact").title = exact ? `exact ${exact}` : "";
  $("d-exact").textContent = exact
    ? `exact ${exact.length > 40 ? exact.slice(0, 18) + "…" + exact.slice(-18) + ` (${exact.length} characters)` : exact}`
    : m.squared ? "(squared, as scipy)" : "";
  const h = r.halfplane;
  let words = m.witness ? m.witness.description : `half-plane D = ${h.discrepancy}`;
  if (m.measure !== "halfplane") words += `; half-plane D = ${h.discrepancy}`;
  $("witness-text").textContent = words;
  const last = stats.roundTrips.slice(-20).map((t) => t.ms).sort((a, b) => a - b);
  if (last.length) {
    const median = last[Math.floor(last.length / 2)];
    $("latency").textContent = `round trip ${median.toFixed(1)} ms (median of the last ${last.length}), computed in ${(r.seconds * 1000).toFixed(2)} ms`;
  }
}

function setupPixel() {
  const c = $("pixel");
  c.addEventListener("contextmenu", (e) => e.preventDefault());
  c.addEventListener("pointerdown", (e) => {
    const [sx, sy] = canvasPosition(c, e);
    const i = nearestPoint(sx, sy, 9);
    if (e.button === 2) {
      if (i !== null) {
        state.points.splice(i, 1);
        state.hover = null;
        pointsChanged();
      }
      return;
    }
    if (e.button !== 0) return;
    if (i === null) {
      state.points.push(fromPixelScreen(sx, sy));
      state.drag = state.points.length - 1;
      $("n").value = state.points.length;
      pointsChanged();
    } else {
      state.drag = i;
    }
    state.hover = state.drag;
    c.setPointerCapture(e.pointerId);
  });
  c.addEventListener("pointermove", (e) => {
    const [sx, sy] = canvasPosition(c, e);
    if (state.drag !== null) {
      state.points[state.drag] = fromPixelScreen(sx, sy);
      pointsChanged();
      return;
    }
    const i = nearestPoint(sx, sy, 9);
    if (i !== state.hover) {
      state.hover = i;
      state.hoverLine = null;
      drawPixel();
      drawDual();
    }
  });
  const end = (e) => {
    if (state.drag === null) return;
    state.drag = null;
    if (c.hasPointerCapture(e.pointerId)) c.releasePointerCapture(e.pointerId);
    pointsChanged();
  };
  c.addEventListener("pointerup", end);
  c.addEventListener("pointercancel", end);
  c.addEventListener("pointerleave", () => {
    if (state.drag === null && state.hover !== null) {
      state.hover = null;
      drawPixel();
      drawDual();
    }
  });
  window.addEventListener("keydown", (e) => {
    if (e.target instanceof HTMLInputElement || e.target instanceof HTMLTextAreaElement) return;
    if ((e.key === "Delete" || e.key === "Backspace") && state.hover !== null && state.drag === null) {
      state.points.splice(state.hover, 1);
      state.hover = null;
      pointsChanged();
      e.preventDefault();
    }
  });
}

// ---------------------------------------------------------------- dual view

function viridis(t) {
  // A few stops of matplotlib's viridis, interpolated.
  const stops = [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]];
  const u = Math.min(1, Math.max(0, t)) * (stops.length - 1);
  const k = Math.min(stops.length - 2, Math.floor(u));
  const f = u - k;
  const c = stops[k].map((v, j) => Math.round(v + f * (stops[k + 1][j] - v)));
  return `rgb(${c[0]}, ${c[1]}, ${c[2]})`;
}

function fitDual() {
  const a = state.arrangement;
  if (!a) return;
  let xs = a.vertices.map((v) => v.at[0]);
  let ys = a.vertices.map((v) => v.at[1]);
  const w = state.result && samePoints(state.resultPoints, state.points) && state.result.halfplane.dual.vertex;
  // The middle 90% when a few crossings lie far away (nearly parallel dual lines).
  const window = (values) => {
    values.sort((p, q) => p - q);
    const lo = values[0];
    const hi = values[values.length - 1];
    const k = Math.floor(values.length / 20);
    const qlo = values[k];
    const qhi = values[values.length - 1 - k];
    return hi - lo <= 3 * (qhi - qlo) ? [lo, hi] : [qlo, qhi];
  };
  let x0 = -1, x1 = 1, y0 = -1, y1 = 1;
  if (xs.length >= 1) {
    [x0, x1] = window(xs);
    [y0, y1] = window(ys);
  }
  if (!(x1 > x0)) { x0 -= 1; x1 += 1; }
  if (!(y1 > y0)) { y0 -= 1; y1 += 1; }
  // The witness's vertex is always in view, however far it lies.
  if (w) {
    x0 = Math.min(x0, w[0]);
    x1 = Math.max(x1, w[0]);
    y0 = Math.min(y0, w[1]);
    y1 = Math.max(y1, w[1]);
  }
  const px = 0.08 * (x1 - x0);
  const py = 0.08 * (y1 - y0);
  state.view = { x0: x0 - px, x1: x1 + px, y0: y0 - py, y1: y1 + py };
}

function toDualScreen(x, y) {
  const c = $("dual");
  const v = state.view;
  return [((x - v.x0) / (v.x1 - v.x0)) * c.width, ((v.y1 - y) / (v.y1 - v.y0)) * c.height];
}

function fromDualScreen(sx, sy) {
  const c = $("dual");
  const v = state.view;
  return [v.x0 + (sx / c.width) * (v.x1 - v.x0), v.y1 - (sy / c.height) * (v.y1 - v.y0)];
}

function lineIndexOfPoint(i) {
  const a = state.arrangement;
  if (!a || i === null || !state.points[i]) return null;
  const [x, y] = state.points[i];
  const k = a.lines.findIndex((l) => l.point[0] === x && l.point[1] === y);
  return k < 0 ? null : k;
}

function drawDualLine(g, line, width, colour, xFrom, xTo) {
  const v = state.view;
  const span = v.x1 - v.x0;
  const a = xFrom === undefined ? v.x0 - span : Math.max(xFrom, v.x0 - span);
  const b = xTo === undefined ? v.x1 + span : Math.min(xTo, v.x1 + span);
  g.strokeStyle = colour;
  g.lineWidth = width;
  g.beginPath();
  g.moveTo(...toDualScreen(a, line.slope * a + line.intercept));
  g.lineTo(...toDualScreen(b, line.slope * b + line.intercept));
  g.stroke();
}

function drawDual() {
  const c = $("dual");
  const g = c.getContext("2d");
  g.clearRect(0, 0, c.width, c.height);
  const a = state.arrangement;
  if (!a || !state.view) return;
  const teaching = state.teaching && state.construction && state.construction.lines.length === a.lines.length;
  const inserted = teaching ? state.step : a.lines.length - 1;
  const hovered = state.hoverLine !== null ? state.hoverLine : lineIndexOfPoint(state.hover);
  a.lines.forEach((line, k) => {
    if (k > inserted) return;
    if (teaching && k === inserted) return;
    drawDualLine(g, line, k === hovered ? 2.5 : 1, k === hovered ? HOVER : "#9a9a9a");
  });
  if (teaching) {
    const step = state.construction.steps[inserted];
    const xOf = (v) => (v === "-inf" ? -Infinity : v === "+inf" ? Infinity : v[0]);
    for (const e of step.edges) {
      if (e.line === null) continue;
      const [p, q] = [xOf(e.from), xOf(e.to)].sort((s, t) => s - t);
      drawDualLine(g, a.lines[e.line], 4, "rgba(255, 140, 0, 0.75)", p === -Infinity ? undefined : p, q === Infinity ? undefined : q);
    }
    drawDualLine(g, a.lines[inserted], 2.5, "#005ac8");
  }
  const radius = a.vertices.length > 3000 ? 1.5 : 3;
  for (const v of a.vertices) {
    if (v.lines[0] > inserted || v.lines[1] > inserted) continue;
    const [sx, sy] = toDualScreen(...v.at);
    if (sx < -5 || sy < -5 || sx > c.width + 5 || sy > c.height + 5) continue;
    g.beginPath();
    g.arc(sx, sy, radius, 0, 2 * Math.PI);
    // In teaching mode the levels belong to the finished arrangement; the walk is the point.
    g.fillStyle = teaching ? "#555" : viridis(a.max_level ? v.level / a.max_level : 0);
    g.fill();
  }
  const r = state.result;
  const current = r && samePoints(state.resultPoints, state.arrangementPoints);
  if (current && r.halfplane.dual.vertex && !teaching) {
    const [sx, sy] = toDualScreen(...r.halfplane.dual.vertex);
    g.beginPath();
    g.arc(sx, sy, 9, 0, 2 * Math.PI);
    g.strokeStyle = "#000";
    g.lineWidth = 1.5;
    g.stroke();
    g.beginPath();
    g.arc(sx, sy, 6.5, 0, 2 * Math.PI);
    g.fillStyle = HIGHLIGHT;
    g.fill();
  }
  // A level legend.
  g.font = "11px system-ui, sans-serif";
  g.fillStyle = "#333";
  if (!teaching) {
    for (let k = 0; k < 60; k++) {
      g.fillStyle = viridis(k / 59);
      g.fillRect(c.width - 80 + k, c.height - 18, 1, 8);
    }
    g.fillStyle = "#333";
    g.fillText(`level 0 … ${a.max_level}`, c.width - 80, c.height - 22);
  }
  showDualInfo(current ? r : null);
}

function showDualInfo(r) {
  const a = state.arrangement;
  if (!a) return;
  let text = `${a.counts.lines} dual lines, ${a.counts.vertices} vertices, ${a.counts.edges} edges, ${a.counts.faces} faces; levels 0 to ${a.max_level}.`;
  if (r) {
    const d = r.halfplane.dual;
    if (d.vertex) {
      text += ` The witness's line is the vertex (${d.vertex[0].toPrecision(6)}, ${d.vertex[1].toPrecision(6)}), circled in red: level ${d.level} (${d.level} of ${r.halfplane.n} samples strictly below the line, ${d.on} on it)`;
      text += d.of_samples ? "." : ", where a sample's line meets the dual of a point of the pixel's boundary.";
    } else {
      text += ` The witness's line is vertical: ${d.why}.`;
    }
  }
  $("dual-info").textContent = text;
}

function setupDual() {
  const c = $("dual");
  let pan = null;
  c.addEventListener("wheel", (e) => {
    if (!state.view) return;
    e.preventDefault();
    const [sx, sy] = canvasPosition(c, e);
    const [x, y] = fromDualScreen(sx, sy);
    const f = Math.exp(e.deltaY * 0.0015);
    const v = state.view;
    state.view = { x0: x + (v.x0 - x) * f, x1: x + (v.x1 - x) * f, y0: y + (v.y0 - y) * f, y1: y + (v.y1 - y) * f };
    drawDual();
  }, { passive: false });
  c.addEventListener("pointerdown", (e) => {
    if (!state.view) return;
    pan = { at: canvasPosition(c, e), view: { ...state.view } };
    c.setPointerCapture(e.pointerId);
  });
  c.addEventListener("pointermove", (e) => {
    const [sx, sy] = canvasPosition(c, e);
    if (pan) {
      const v = pan.view;
      const dx = ((sx - pan.at[0]) / c.width) * (v.x1 - v.x0);
      const dy = ((sy - pan.at[1]) / c.height) * (v.y1 - v.y0);
      state.view = { x0: v.x0 - dx, x1: v.x1 - dx, y0: v.y0 + dy, y1: v.y1 + dy };
      drawDual();
      return;
    }
    // Hover: the nearest dual line within 5 pixels highlights it and its sample.
    const a = state.arrangement;
    if (!a || !state.view) return;
    const v = state.view;
    let best = null;
    let bestDistance = 5;
    a.lines.forEach((l, k) => {
      // The distance in screen pixels from the pointer to the line's drawn segment.
      const [ax, ay] = toDualScreen(v.x0, l.slope * v.x0 + l.intercept);
      const [bx, by] = toDualScreen(v.x1, l.slope * v.x1 + l.intercept);
      const d = Math.abs((bx - ax) * (ay - sy) - (ax - sx) * (by - ay)) / Math.hypot(bx - ax, by - ay);
      if (d < bestDistance) {
        best = k;
        bestDistance = d;
      }
    });
    if (best !== state.hoverLine) {
      state.hoverLine = best;
      if (best !== null) {
        const p = a.lines[best].point;
        state.hover = state.points.findIndex((q) => q[0] === p[0] && q[1] === p[1]);
        if (state.hover < 0) state.hover = null;
      } else {
        state.hover = null;
      }
      drawPixel();
      drawDual();
    }
  });
  const end = (e) => {
    pan = null;
    if (c.hasPointerCapture(e.pointerId)) c.releasePointerCapture(e.pointerId);
  };
  c.addEventListener("pointerup", end);
  c.addEventListener("pointercancel", end);
  c.addEventListener("dblclick", () => {
    fitDual();
    drawDual();
  });
}

function showStep() {
  const cons = state.construction;
  if (!cons) return;
  const k = state.step;
  const s = cons.steps[k];
  const p = cons.lines[k].point;
  $("step-label").textContent = `line ${k + 1} of ${cons.steps.length}`;
  if (k === 0) {
    $("zone-info").textContent = `The dual line of (${p[0]}, ${p[1]}) is drawn across the empty frame: no walk.`;
  } else {
    const ratio = (s.visits / k).toFixed(2);
    $("zone-info").textContent =
      `Inserting the dual line of (${p[0]}, ${p[1]}) (blue) into the arrangement of ${k} lines: its zone walk ` +
      `visited ${s.visits} half-edges (orange; ${ratio} per line already there). The zone theorem bounds the ` +
      `zone of a line among ${k} lines by ${s.bound} edges (6 per line), so the walk costs O(${k}).`;
  }
  drawDual();
}

// ---------------------------------------------------------------- render view

function drawRender(answer) {
  const scale = 4;
  const paint = (canvas, colour) => {
    const g = canvas.getContext("2d");
    const image = g.createImageData(answer.width * scale, answer.height * scale);
    for (let j = 0; j < answer.height; j++) {
      for (let i = 0; i < answer.width; i++) {
        const [r, gg, b] = colour(j * answer.width + i);
        for (let dy = 0; dy < scale; dy++) {
          for (let dx = 0; dx < scale; dx++) {
            const o = 4 * ((j * scale + dy) * answer.width * scale + i * scale + dx);
            image.data[o] = r;
            image.data[o + 1] = gg;
            image.data[o + 2] = b;
            image.data[o + 3] = 255;
          }
        }
      }
    }
    g.putImageData(image, 0, 0);
  };
  const srgb = (v) => {
    const c = v <= 0.0031308 ? 12.92 * v : 1.055 * Math.pow(v, 1 / 2.4) - 0.055;
    return Math.round(255 * Math.min(1, Math.max(0, c)));
  };
  paint($("render"), (k) => {
    const v = srgb(answer.image[k]);
    return [v, v, v];
  });
  const worst = Math.max(1e-12, answer.max);
  paint($("heat"), (k) => {
    const e = answer.error[k] / worst; // −1 … 1
    const t = Math.min(1, Math.abs(e));
    return e >= 0 ? [255, Math.round(255 * (1 - t)), Math.round(255 * (1 - t))] : [Math.round(255 * (1 - t)), Math.round(255 * (1 - t)), 255];
  });
  const d = state.result ? state.result.halfplane.discrepancy : null;
  $("render-info").textContent =
    `RMSE ${answer.rmse.toPrecision(4)}, largest pixel error ${answer.max.toPrecision(4)}` +
    (d !== null ? ` (never above the half-plane D = ${d}: every pixel sees one straight edge)` : "") +
    `. Heat map: red too bright, blue too dark, full colour at ±${answer.max.toPrecision(3)}.`;
}

// ---------------------------------------------------------------- toolbar

function readPermalink() {
  const hash = decodeURIComponent(location.hash.slice(1));
  if (!hash) return null;
  const fields = Object.fromEntries(hash.split("&").map((kv) => kv.split("=")));
  if (fields.m) state.measure = fields.m;
  if (!fields.p) return null;
  const points = fields.p.split(";").filter((s) => s).map((s) => s.split(",").map(Number));
  if (points.some((p) => p.length !== 2 || p.some((v) => !Number.isFinite(v)))) {
    status("The link's points are not pairs of numbers; a generated set is shown instead.", true);
    return null;
  }
  return points;
}

function permalink() {
  const p = state.points.map(([x, y]) => `${x},${y}`).join(";");
  return `${location.origin}${location.pathname}#m=${state.measure}&p=${p}`;
}

async function importText(text, name) {
  $("import-error").textContent = "";
  try {
    const answer = await api("/api/parse", { text, name });
    $("import-dialog").hidden = true;
    setPoints(answer.points);
    status(`Imported ${answer.points.length} points from ${name}.`);
  } catch (e) {
    $("import-error").textContent = e.message;
    status(`Import: ${e.message}`, true);
  }
}

function setupToolbar(info) {
  for (const kind of info.kinds) $("kind").add(new Option(kind, kind, kind === "jittered", kind === "jittered"));
  $("kind").add(new Option("atlas (best known)", "atlas"));
  for (const m of info.measures) $("measure").add(new Option(m, m));
  $("measure").value = state.measure;
  $("generate").addEventListener("click", async () => {
    try {
      const n = Number($("n").value);
      if ($("kind").value === "atlas") {
        // The measure's best known set, from the atlas built into the server.
        const measure = state.measure;
        const answer = await api("/api/best", { n, measure });
        status(`the atlas's best known ${measure} set of ${n} points: ${answer.value} (${answer.method}, ${answer.budget})`);
        setPoints(answer.points);
        return;
      }
      const answer = await api("/api/generate", { kind: $("kind").value, n, seed: Number($("seed").value) });
      status(`${$("kind").value}, n = ${n}, seed ${$("seed").value}`);
      setPoints(answer.points);
    } catch (e) {
      status(e.message, true);
    }
  });
  $("measure").addEventListener("change", () => {
    state.measure = $("measure").value;
    requestDiscrepancy();
  });
  $("search").addEventListener("click", () =>
    runJob("/api/search", { kind: $("kind").value, n: Number($("n").value), candidates: Number($("candidates").value), seed: Number($("seed").value), measure: state.measure }, "search"));
  $("optimize").addEventListener("click", () =>
    runJob("/api/optimize", { points: state.points, evaluations: Number($("evaluations").value), seed: Number($("seed").value), measure: state.measure }, "optimise"));
  $("stop").addEventListener("click", () => state.job && state.job.abort());
  $("import").addEventListener("click", () => {
    $("import-dialog").hidden = false;
    $("import-error").textContent = "";
  });
  $("import-close").addEventListener("click", () => ($("import-dialog").hidden = true));
  $("import-read").addEventListener("click", () => importText($("import-text").value, "pasted text"));
  $("import-file").addEventListener("change", async () => {
    const file = $("import-file").files[0];
    if (file) importText(await file.text(), file.name);
  });
  $("export").addEventListener("click", () => {
    const text = exportText();
    $("export-text").value = text;
    $("export-download").href = URL.createObjectURL(new Blob([text], { type: "text/plain" }));
    $("export-dialog").hidden = false;
  });
  $("export-close").addEventListener("click", () => ($("export-dialog").hidden = true));
  $("permalink").addEventListener("click", async () => {
    const link = permalink();
    history.replaceState(null, "", link);
    try {
      await navigator.clipboard.writeText(link);
      status("The permalink is in the address bar and on the clipboard.");
    } catch (e) {
      status("The permalink is in the address bar.");
    }
  });
  $("teaching").addEventListener("change", async () => {
    state.teaching = $("teaching").checked;
    $("teaching-panel").hidden = !state.teaching;
    if (state.teaching) {
      state.step = 0;
      try {
        await updateConstruction(state.points.map((p) => [p[0], p[1]]));
      } catch (e) {
        status(e.message, true);
      }
    }
    drawDual();
  });
  $("step-prev").addEventListener("click", () => {
    state.step = Math.max(0, state.step - 1);
    showStep();
  });
  $("step-next").addEventListener("click", () => {
    if (state.construction) state.step = Math.min(state.construction.steps.length - 1, state.step + 1);
    showStep();
  });
  $("angle").addEventListener("input", () => {
    $("angle-value").textContent = `${$("angle").value}°`;
    clearTimeout(slowTimer);
    slowTimer = setTimeout(() => updateRender(state.points.map((p) => [p[0], p[1]])), 40);
  });
}

function drawAll() {
  showValue();
  drawPixel();
  drawDual();
}

async function start() {
  setupPixel();
  setupDual();
  let info;
  try {
    info = await api("/api/info");
  } catch (e) {
    status(`Cannot reach the server: ${e.message}`, true);
    return;
  }
  state.limits = info.limits;
  const linked = readPermalink();
  setupToolbar(info);
  if (linked) {
    setPoints(linked);
  } else {
    $("generate").click();
  }
}

// What the browser test reads: the state, the view transforms and the round trips measured.
window.explorer = {
  state,
  stats,
  exportText,
  toPixelScreen,
  toDualScreen,
  idle: () => !dRequest.inflight && !dRequest.pending && slowInflight === 0 &&
    samePoints(state.resultPoints, state.points) && samePoints(state.arrangementPoints, state.points),
};

start();
