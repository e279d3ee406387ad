// Copyright 2026 The neuroarm_ros authors. SPDX-License-Identifier: Apache-2.0
// The neuroarm view page: draws what /api/events streams, sends goals, reset and pause.
'use strict';

const SPEED_SPAN = 5.0;           // s of hand speed shown
const EXTENT = { xmin: -0.55, xmax: 0.85, zmin: -0.85, zmax: 0.70 };   // m, the plane shown

// Everything the page knows; also read by the browser test (window.neuroarmView).
const view = {
  ns: null, config: null, snap: null, samples: [], frames: 0, events: 0,
  lastClick: null, source: null,
};
window.neuroarmView = view;

const $ = (id) => document.getElementById(id);

function fitCanvas(canvas) {
  const ratio = window.devicePixelRatio || 1;
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (canvas.width !== Math.round(w * ratio) || canvas.height !== Math.round(h * ratio)) {
    canvas.width = Math.round(w * ratio);
    canvas.height = Math.round(h * ratio);
  }
  const ctx = canvas.getContext('2d');
  ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
  return { ctx, w, h };
}

// --- the sagittal plane -----------------------------------------------------------------
function planeScale(w, h) {
  const s = Math.min(w / (EXTENT.xmax - EXTENT.xmin), h / (EXTENT.zmax - EXTENT.zmin));
  const ox = (w - s * (EXTENT.xmax - EXTENT.xmin)) / 2 - s * EXTENT.xmin;
  const oz = (h - s * (EXTENT.zmax - EXTENT.zmin)) / 2 + s * EXTENT.zmax;
  return { s, ox, oz };
}

// World (x, z) m -> canvas CSS pixels, and back.
view.toCanvas = function (x, z) {
  const c = $('plane');
  const { s, ox, oz } = planeScale(c.clientWidth, c.clientHeight);
  return [ox + s * x, oz - s * z];
};
view.toWorld = function (px, pz) {
  const c = $('plane');
  const { s, ox, oz } = planeScale(c.clientWidth, c.clientHeight);
  return [(px - ox) / s, (oz - pz) / s];
};

// The still part of the plane (workspace, grid, axes, trunk), drawn once per size.
let background = null;

function drawBackground(w, h, ratio) {
  const key = `${w}x${h}@${ratio}:${view.config ? view.config.namespace : ''}`;
  if (background && background.key === key) return background.canvas;
  const canvas = document.createElement('canvas');
  canvas.width = Math.round(w * ratio);
  canvas.height = Math.round(h * ratio);
  const ctx = canvas.getContext('2d');
  ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
  const P = (x, z) => view.toCanvas(x, z);
  const { s } = planeScale(w, h);
  const cfg = view.config;
  if (cfg && cfg.workspace) {
    const ws = cfg.workspace, cell = ws.cell;
    ctx.fillStyle = '#e8edf5';
    ws.columns.forEach((col, i) => {
      for (let k = 0; k < col.length; k++) {
        if (col[k] === '1') {
          const [px, pz] = P(ws.origin[0] + i * cell, ws.origin[1] + (k + 1) * cell);
          ctx.fillRect(px, pz, s * cell + 0.6, s * cell + 0.6);
        }
      }
    });
  }
  ctx.strokeStyle = 'rgba(0,0,0,0.06)';       // 10 cm grid
  ctx.lineWidth = 1;
  for (let x = -0.5; x <= 0.85; x += 0.1) {
    const [px] = P(x, 0); ctx.beginPath(); ctx.moveTo(px, 0); ctx.lineTo(px, h); ctx.stroke();
  }
  for (let z = -0.8; z <= 0.7; z += 0.1) {
    const [, pz] = P(0, z); ctx.beginPath(); ctx.moveTo(0, pz); ctx.lineTo(w, pz); ctx.stroke();
  }
  ctx.strokeStyle = 'rgba(0,0,0,0.25)';
  ctx.beginPath(); ctx.moveTo(...P(-0.5, 0)); ctx.lineTo(...P(0.85, 0)); ctx.stroke();
  ctx.beginPath(); ctx.moveTo(...P(0, -0.85)); ctx.lineTo(...P(0, 0.7)); ctx.stroke();
  ctx.fillStyle = '#8a919c';
  ctx.font = '11px system-ui, sans-serif';
  ctx.fillText('x forward', ...P(0.66, -0.035));
  ctx.fillText('z up', ...P(0.012, 0.66));
  ctx.fillText('10 cm grid', 8, h - 8);
  ctx.fillText('shoulder', ...P(-0.14, 0.03));
  background = { key, canvas };
  return canvas;
}

function drawPlane() {
  const plane = $('plane');
  const { ctx, w, h } = fitCanvas(plane);
  const P = (x, z) => view.toCanvas(x, z);
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.clearRect(0, 0, plane.width, plane.height);
  ctx.drawImage(drawBackground(w, h, plane.width / w), 0, 0);
  ctx.setTransform(plane.width / w, 0, 0, plane.height / h, 0, 0);
  ctx.lineCap = 'round';

  const snap = view.snap;
  if (!snap) return;
  // minimum-jerk straight path and the goal
  if (snap.goal) {
    if (snap.start) {
      ctx.setLineDash([6, 5]); ctx.strokeStyle = '#888'; ctx.lineWidth = 1.6;
      ctx.beginPath(); ctx.moveTo(...P(...snap.start)); ctx.lineTo(...P(...snap.goal)); ctx.stroke();
      ctx.setLineDash([]);
    }
    ctx.fillStyle = '#2f9e44';
    ctx.beginPath(); ctx.arc(...P(...snap.goal), 7, 0, 2 * Math.PI); ctx.fill();
    ctx.strokeStyle = '#fff'; ctx.lineWidth = 2;
    ctx.beginPath(); ctx.arc(...P(...snap.goal), 3, 0, 2 * Math.PI); ctx.stroke();
  }
  // the refused goal
  if (snap.refused && snap.refused.goal) {
    const [px, pz] = P(...snap.refused.goal);
    ctx.strokeStyle = '#c92a2a'; ctx.lineWidth = 3;
    ctx.beginPath(); ctx.moveTo(px - 7, pz - 7); ctx.lineTo(px + 7, pz + 7);
    ctx.moveTo(px + 7, pz - 7); ctx.lineTo(px - 7, pz + 7); ctx.stroke();
  }
  // hand path of the current reach
  const path = view.samples.filter((p) => p[0] >= snap.reach_seq);
  if (path.length > 1) {
    ctx.strokeStyle = '#1f6feb'; ctx.lineWidth = 2;
    ctx.beginPath(); ctx.moveTo(...P(path[0][2], path[0][3]));
    for (const p of path) ctx.lineTo(...P(p[2], p[3]));
    ctx.stroke();
  }
  // the stick figure
  if (snap.joints) {
    ctx.strokeStyle = '#d9822b'; ctx.lineWidth = 9; ctx.lineJoin = 'round';
    ctx.beginPath(); ctx.moveTo(...P(...snap.joints[0]));
    for (const j of snap.joints.slice(1)) ctx.lineTo(...P(...j));
    ctx.stroke();
    snap.joints.forEach((j, i) => {
      ctx.fillStyle = i === 3 ? '#1d2330' : '#ffffff';
      ctx.strokeStyle = '#1d2330'; ctx.lineWidth = 2;
      ctx.beginPath(); ctx.arc(...P(...j), i === 0 ? 6 : 4.5, 0, 2 * Math.PI);
      ctx.fill(); ctx.stroke();
    });
  }
}

// --- hand speed --------------------------------------------------------------------------
function drawSpeed() {
  const { ctx, w, h } = fitCanvas($('speed'));
  ctx.clearRect(0, 0, w, h);
  const left = 34, right = 8, top = 8, bottom = 22;
  const snap = view.snap;
  const t1 = snap ? Math.max(snap.t, SPEED_SPAN) : SPEED_SPAN, t0 = t1 - SPEED_SPAN;
  const pts = view.samples.filter((p) => p[1] >= t0);
  const vmax = Math.max(0.5, ...pts.map((p) => p[4])) * 1.1;
  const X = (t) => left + (w - left - right) * (t - t0) / SPEED_SPAN;
  const Y = (v) => h - bottom - (h - top - bottom) * v / vmax;
  ctx.strokeStyle = '#e3e6eb'; ctx.fillStyle = '#8a919c'; ctx.lineWidth = 1;
  ctx.font = '11px system-ui, sans-serif';
  const step = vmax > 2 ? 1 : vmax > 1 ? 0.5 : 0.25;
  for (let v = 0; v <= vmax; v += step) {
    ctx.beginPath(); ctx.moveTo(left, Y(v)); ctx.lineTo(w - right, Y(v)); ctx.stroke();
    ctx.fillText(v.toFixed(2), 2, Y(v) + 4);
  }
  for (let t = Math.ceil(t0); t <= t1; t += 1) ctx.fillText(`${t} s`, X(t) - 8, h - 6);
  if (pts.length > 1) {
    ctx.strokeStyle = '#1f6feb'; ctx.lineWidth = 1.8;
    ctx.beginPath(); ctx.moveTo(X(pts[0][1]), Y(pts[0][4]));
    for (const p of pts) ctx.lineTo(X(p[1]), Y(p[4]));
    ctx.stroke();
  }
}

// --- activations -------------------------------------------------------------------------
function drawActivations() {
  const { ctx, w, h } = fitCanvas($('activations'));
  ctx.clearRect(0, 0, w, h);
  const names = (view.config && view.config.muscles) || [];
  const a = (view.snap && view.snap.activations) || [];
  const label = 118, rowH = h / Math.max(names.length, 1);
  ctx.font = '12px system-ui, sans-serif';
  names.forEach((name, i) => {
    const y = i * rowH + rowH * 0.2, bh = rowH * 0.6, value = a[i] || 0;
    ctx.fillStyle = '#4b5563'; ctx.fillText(name.replace('_', ' '), 2, y + bh * 0.75);
    ctx.fillStyle = '#eef0f3'; ctx.fillRect(label, y, w - label - 44, bh);
    ctx.fillStyle = i % 2 ? '#e8590c' : '#f08c00';
    ctx.fillRect(label, y, (w - label - 44) * Math.min(Math.max(value, 0), 1), bh);
    ctx.fillStyle = '#4b5563'; ctx.fillText(value.toFixed(2), w - 38, y + bh * 0.75);
  });
}

// --- status ------------------------------------------------------------------------------
function num(text, digits) {
  const v = parseFloat(text);
  return Number.isFinite(v) ? v.toFixed(digits) : '–';
}

function drawStatus() {
  const snap = view.snap;
  if (!snap) return;
  const s = snap.status || {};
  const parts = [`t ${snap.t.toFixed(2)} s`, s.mode || 'mode ?', `${num(s.rate_hz, 1)} Hz`,
                 `late ${s.late_commands ?? '–'}`, `missed ${s.missed_commands ?? '–'}`];
  if (snap.hand && snap.goal) {
    const err = Math.hypot(snap.hand[0] - snap.goal[0], snap.hand[1] - snap.goal[1]);
    parts.splice(1, 0, `goal (${snap.goal[0].toFixed(2)}, ${snap.goal[1].toFixed(2)}) m`,
                 `error ${(err * 1000).toFixed(1)} mm`);
  }
  let html = parts.join(' · ');
  if (s.stale === 'True') html += '<span class="flag">STALE</span>';
  if (s.paused === 'True') html += '<span class="flag paused">paused</span>';
  if (s.diverged === 'True') html += '<span class="flag">DIVERGED</span>';
  if (!s.mode) html += ' <span class="muted">(no plant diagnostics yet)</span>';
  $('status').innerHTML = html;
  $('pause').textContent = s.paused === 'True' ? 'Resume' : 'Pause';
  const r = snap.refused;
  $('refused').textContent = !r ? '' : `refused goal${r.goal ? ` (${r.goal[0].toFixed(2)}, ${r.goal[1].toFixed(2)}) m` : ''}: `
    + `${r.reason}${r.confirmed ? ' (refused by the posture network)' : ''}`;
  const seq = snap.sequence || {};
  $('reach').textContent = seq.last_reach ? `goal publisher: ${seq.last_reach}` : '';
}

// Draw at the display's frame rate, but only when something new came.
let drawn = -1;
function frame() {
  if (view.events !== drawn) {
    drawn = view.events;
    view.frames += 1;
    drawPlane();
    drawSpeed();
    drawActivations();
    drawStatus();
  }
  window.requestAnimationFrame(frame);
}

// --- data ----------------------------------------------------------------------------------
function onSnapshot(snap) {
  view.events += 1;
  const last = view.samples.length ? view.samples[view.samples.length - 1] : null;
  if (last && snap.samples.length && snap.samples[0][1] < last[1] - 1e-9) view.samples = [];
  for (const p of snap.samples) view.samples.push(p);
  const keep = snap.t - SPEED_SPAN - 1;
  let cut = 0;
  while (cut < view.samples.length && view.samples[cut][1] < keep
         && view.samples[cut][0] < snap.reach_seq) cut += 1;
  if (cut) view.samples.splice(0, cut);
  if (view.samples.length > 6000) view.samples.splice(0, view.samples.length - 6000);
  view.snap = snap;
  const arms = snap.arms || [];
  const select = $('arm');
  const shown = Array.from(select.options).map((o) => o.value);
  const want = Array.from(new Set([view.ns, ...arms]));
  if (want.join() !== shown.join()) {
    select.innerHTML = '';
    for (const ns of want) select.add(new Option(ns, ns, false, ns === view.ns));
  }
}

async function post(path, body) {
  const res = await fetch(path, { method: 'POST', headers: { 'Content-Type': 'application/json' },
                                  body: JSON.stringify({ ns: view.ns, ...body }) });
  const answer = await res.json();
  if (!res.ok) throw new Error(answer.error || res.statusText);
  return answer;
}

function say(text) { $('message').textContent = text; }

async function follow(ns) {
  view.ns = ns;
  view.samples = [];
  view.snap = null;
  if (view.source) view.source.close();
  view.config = await (await fetch(`/api/config?ns=${encodeURIComponent(ns)}`)).json();
  view.source = new EventSource(`/api/events?ns=${encodeURIComponent(ns)}`);
  view.source.onmessage = (ev) => onSnapshot(JSON.parse(ev.data));
  view.source.onerror = () => { $('status').textContent = 'connection to the view lost; retrying…'; };
}

async function start() {
  const arms = await (await fetch('/api/arms')).json();
  if (arms.foxglove) $('foxglove').textContent = `Foxglove: ${arms.foxglove}`;
  const wanted = new URLSearchParams(window.location.search).get('ns');
  await follow(wanted || arms.default);
  $('arm').addEventListener('change', (ev) => follow(ev.target.value));
  $('plane').addEventListener('click', async (ev) => {
    const rect = $('plane').getBoundingClientRect();
    const [x, z] = view.toWorld(ev.clientX - rect.left, ev.clientY - rect.top);
    view.lastClick = [x, z];
    try {
      const answer = await post('/api/goal', { x, z });
      say(answer.refused ? `sent goal (${x.toFixed(3)}, ${z.toFixed(3)}) m on ${answer.topic}; `
                           + `the arm will refuse it: ${answer.refused}`
                         : `sent goal (${x.toFixed(3)}, ${z.toFixed(3)}) m on ${answer.topic}`);
    } catch (err) { say(`goal not sent: ${err.message}`); }
  });
  $('reset').addEventListener('click', async () => {
    try { say(`reset: ${(await post('/api/reset', {})).message}`); } catch (err) { say(err.message); }
  });
  $('pause').addEventListener('click', async () => {
    const paused = view.snap && view.snap.status && view.snap.status.paused === 'True';
    try { say(`pause: ${(await post('/api/pause', { pause: !paused })).message}`); } catch (err) { say(err.message); }
  });
  window.requestAnimationFrame(frame);
}

// The view may still be starting: try again until it answers.
function boot() {
  start().catch(() => {
    $('status').textContent = 'waiting for neuroarm view…';
    window.setTimeout(boot, 1000);
  });
}
boot();
