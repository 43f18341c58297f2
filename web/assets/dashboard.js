// The Aerie dashboard page: the plan and fleet state from /api/state and the /ws WebSocket,
// drawn on a map in arena (enu) coordinates, a fleet table, the RTK relay's health and the event
// log; mission commands POSTed to /api/command with the control token; the arena set-up (load an
// arena, drag its corners and keep-outs, plan, send) through /api/arena, /api/plan and
// /api/missions (web/README.md). Over a recorded flight (`aerie replay`, states carrying
// "replay"): play, pause, speed and a time slider through /api/replay, and no controls.
'use strict';

const COMMANDS = ['start', 'pause', 'resume', 'abort', 'land', 'return'];
const DANGER = new Set(['abort', 'land', 'return']);
const COLOURS = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#17becf', '#8c564b',
                 '#e377c2', '#7f7f7f', '#bcbd22'];
const TRAIL = 300;          // positions kept per MAV
const STALE_AFTER_S = 2;    // a link age above this greys the row
const CORRECTION_OLD_S = 10;
const MAX_EVENTS = 500;

const view = {
  plan: null,
  planVersion: 0,
  state: null,
  states: 0,                 // state documents received
  trails: new Map(),         // id -> [[east, north], ...]
  events: new Map(),         // seq -> event
  socket: null,
  // The arena set-up (GET /api/setup): the arena being edited, its last plan, the defaults.
  setup: { arena: null, arenaVersion: 0, plan: null, defaults: null, show: false },
  // The replay clock of the last state (null when live) and its count of jumps.
  replay: null,
  sliding: false,            // the slider is held: the states do not move it
};
window.aerieDashboard = view;

const $ = (sel) => document.querySelector(sel);
const colour = (id) => COLOURS[(id - 1) % COLOURS.length];
const fmt = (x, digits = 1) => (x === null || x === undefined || Number.isNaN(x)) ? '–' : Number(x).toFixed(digits);

function el(tag, attrs = {}, text) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v; else e.setAttribute(k, v);
  }
  if (text !== undefined) e.textContent = text;
  return e;
}

// --- data in ------------------------------------------------------------------------------------

function takePlan(plan, version) {
  view.plan = plan;
  view.planVersion = version;
  renderPlan();
}

function takeState(state) {
  if (state.replay && (!view.replay || view.replay.seeks !== state.replay.seeks)) {
    // A jump in the flight: trails and events start again from the new place.
    view.trails.clear();
    view.events.clear();
  }
  view.replay = state.replay || null;
  view.state = state;
  view.states += 1;
  for (const m of state.mavs) {
    if (!m.has_odometry) continue;
    let trail = view.trails.get(m.id);
    if (!trail) view.trails.set(m.id, trail = []);
    const p = [m.position[0], m.position[1]];
    const last = trail[trail.length - 1];
    if (!last || Math.hypot(last[0] - p[0], last[1] - p[1]) > 0.2) trail.push(p);
    if (trail.length > TRAIL) trail.shift();
  }
  for (const e of state.events) view.events.set(e.seq, e);
  while (view.events.size > MAX_EVENTS) view.events.delete(view.events.keys().next().value);
  // Drawn at the next frame, once however many states came before it.
  if (!renderQueued) {
    renderQueued = true;
    requestAnimationFrame(() => { renderQueued = false; render(); });
  }
}
let renderQueued = false;

async function loadState() {
  const res = await fetch('/api/state', { cache: 'no-store' });
  const doc = await res.json();
  if (doc.replay) startReplay(doc.replay);
  takePlan(doc.plan, doc.plan_version);
  takeState(doc);
  return doc;
}

function connect() {
  const ws = new WebSocket(`${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/ws`);
  view.socket = ws;
  ws.onopen = () => setLink('live', '');
  ws.onmessage = (msg) => {
    const doc = JSON.parse(msg.data);
    if (doc.type === 'plan') takePlan(doc.plan, doc.plan_version);
    else if (doc.type === 'state') takeState(doc);
  };
  ws.onclose = () => {
    setLink('disconnected: retrying', 'fault');
    setTimeout(connect, 1000);
  };
}

function setLink(text, cls) {
  const l = $('#link');
  l.textContent = text;
  l.className = cls;
}

// --- commands -----------------------------------------------------------------------------------

async function sendCommand(target, command, replyEl) {
  replyEl.className = 'reply';
  replyEl.textContent = `${command}: sending…`;
  const token = $('#token').value.trim();
  const headers = { 'Content-Type': 'application/json' };
  if (token) headers.Authorization = `Bearer ${token}`;
  let text, cls;
  try {
    const res = await fetch('/api/command', {
      method: 'POST', headers, body: JSON.stringify({ target, command }),
    });
    const body = await res.json();
    if (res.ok && body.accepted) {
      text = `${command}: accepted (command ${body.command_id})`;
      cls = 'accepted';
    } else if (body.accepted === false) {
      text = `${command}: refused: ${body.reason}`;
      cls = 'refused';
    } else {
      text = `${command}: ${res.status} ${body.error || res.statusText}`;
      cls = 'refused';
    }
  } catch (err) {
    text = `${command}: no answer (${err.message})`;
    cls = 'refused';
  }
  replyEl.className = `reply ${cls}`;
  replyEl.textContent = text;
  replyEl.title = text;  // whole, where a table cell cuts it
}

function commandButtons(target, replyEl, confirm) {
  const box = document.createDocumentFragment();
  for (const c of COMMANDS) {
    const b = el('button', { class: DANGER.has(c) ? 'danger' : '', 'data-command': c }, c);
    b.addEventListener('click', () => {
      if (confirm) confirm(c); else sendCommand(target, c, replyEl);
    });
    box.appendChild(b);
  }
  return box;
}

// Fleet-wide commands ask first.
function setupFleetControls() {
  const panel = $('#fleet-controls');
  const ask = panel.querySelector('.confirm');
  const reply = $('#fleet-reply');
  let pending = null;
  panel.querySelector('.buttons').appendChild(commandButtons('fleet', reply, (c) => {
    pending = c;
    ask.querySelector('.question').textContent = `Send ${c.toUpperCase()} to the whole fleet?`;
    ask.hidden = false;
  }));
  ask.querySelector('.yes').addEventListener('click', () => {
    ask.hidden = true;
    if (pending) sendCommand('fleet', pending, reply);
    pending = null;
  });
  ask.querySelector('.no').addEventListener('click', () => {
    ask.hidden = true;
    pending = null;
  });
}

// --- rendering ----------------------------------------------------------------------------------

function render() {
  const s = view.state;
  if (view.replay) renderReplay(view.replay);
  setText($('#clock'), `t = ${new Date(s.t * 1000).toISOString().substring(11, 21)}`);
  const t = s.totals;
  setText($('#totals'), `${t.mavs} MAVs · ${t.up} up · ${t.lost} lost · ` +
    `waypoints ${t.waypoints_done}/${t.waypoints_total} · objects ${t.objects_carried} carried, ` +
    `${t.objects_delivered} delivered · drop box ${s.semaphore_holder ?? 'free'}`);
  renderTable(s);
  renderRtk(s.rtk);
  renderEvents();
  drawMap();
}

// Sets an element's text and class, each only when it differs.
function setText(e, text, cls) {
  if (e.textContent !== text) e.textContent = text;
  if (cls !== undefined && e.className !== cls) e.className = cls;
}

// A fleet table cell: its class, and the text of its fixed box (also its title, as the box cuts
// a long text). Only what changed is written; a write lays out that box alone.
function setCell(td, text, cls) {
  if (td.className !== cls) td.className = cls;
  const box = td.firstChild;
  if (box.textContent !== text) {
    box.textContent = text;
    box.title = text;
  }
}

function renderTable(s) {
  const body = $('#fleet tbody');
  const seen = new Set();
  for (const m of s.mavs) {
    seen.add(String(m.id));
    let row = body.querySelector(`tr[data-id="${m.id}"]`);
    if (!row) {
      // Each cell's content in a box of fixed size (dashboard.css): see setCell.
      row = el('tr', { 'data-id': m.id });
      for (let i = 0; i < 11; ++i) row.appendChild(el('td')).appendChild(el('div', { class: 'c' }));
      const actions = el('td', { class: 'actions' });
      const box = actions.appendChild(el('div', { class: 'c' }));
      const reply = el('span', { class: 'reply' });
      box.appendChild(commandButtons(m.id, reply, null));
      box.appendChild(reply);
      row.appendChild(actions);
      body.appendChild(row);
    }
    const stale = m.link !== 'UP' || (m.link_age_s ?? Infinity) > STALE_AFTER_S;
    const cells = [
      [m.id, ''],
      [m.link, m.link === 'LOST' ? 'fault' : ''],
      [fmt(m.link_age_s, 1), 'num'],
      [m.mission_state || '–', m.autonomous_fallback ? 'fault' : ''],
      [m.battery_voltage > 0 ? `${fmt(100 * m.battery_remaining, 0)} % ${fmt(m.battery_voltage, 1)} V` : '–',
       m.battery_voltage > 0 && m.battery_remaining < 0.2 ? 'fault' : 'num'],
      [m.rtk_fix ? `${m.rtk_fix} (${m.rtk_satellites})` : '–',
       m.rtk_fix && m.rtk_fix !== 'FIXED' ? 'warn' : ''],
      [fmt(m.rtk_correction_age_s, 1),
       m.rtk_correction_age_s !== null && m.rtk_correction_age_s > CORRECTION_OLD_S ? 'fault' : 'num'],
      [m.estimator_health || '–', m.estimator_health && m.estimator_health !== 'OK' ? 'fault' : ''],
      [`${m.waypoint_index}/${m.waypoint_count}`, 'num'],
      [`${m.objects_carried} / ${m.objects_delivered}`, 'num'],
      [m.semaphore_holder ? 'holder' : '', m.semaphore_holder ? 'good' : ''],
    ];
    cells.forEach(([text, cls], i) => setCell(row.children[i], String(text), cls));
    const rowClass = stale ? 'stale' : '';
    if (row.className !== rowClass) row.className = rowClass;
    if (!row.children[0].style.color) row.children[0].style.color = colour(m.id);
  }
  for (const row of [...body.children]) if (!seen.has(row.dataset.id)) row.remove();
}

function dl(pairs) {
  const d = el('dl', { class: 'kv' });
  for (const [k, v, cls] of pairs) {
    d.appendChild(el('dt', {}, k));
    d.appendChild(el('dd', { class: cls || '' }, v));
  }
  return d;
}

// Shows `blocks` ([[title, pairs]...], pairs as dl's) in `box`: built again only when the titles
// or keys change, otherwise only the values that changed are written.
function renderBlocks(box, blocks) {
  const shape = JSON.stringify(blocks.map(([title, pairs]) => [title, pairs.map((p) => p[0])]));
  if (box.dataset.shape !== shape) {
    box.replaceChildren(...blocks.flatMap(([title, pairs]) => [el('h3', {}, title), dl(pairs)]));
    box.dataset.shape = shape;
    return;
  }
  blocks.forEach(([, pairs], b) => {
    const values = box.children[2 * b + 1].querySelectorAll('dd');
    pairs.forEach(([, v, cls], i) => setText(values[i], v, cls || ''));
  });
}

function renderRtk(rtk) {
  const box = $('#rtk-body');
  if (!rtk) {
    if (box.dataset.shape !== 'none') {
      box.textContent = 'no relay on this ground station';
      box.dataset.shape = 'none';
    }
    return;
  }
  const s = rtk.source;
  const blocks = [[`source ${s.url}`, [
    ['state', s.state, s.state === 'CONNECTED' ? 'good' : 'fault'],
    ['rate', `${fmt(s.bytes_per_s, 0)} B/s · ${fmt(s.frames_per_s, 1)} frames/s`],
    ['newest frame', s.last_frame_age_s === null ? 'none yet' : `${fmt(s.last_frame_age_s, 1)} s ago`,
     s.last_frame_age_s === null || s.last_frame_age_s > CORRECTION_OLD_S ? 'fault' : ''],
    ['frames', `${s.frames} (${s.crc_errors} CRC errors, ${s.skipped_bytes} bytes skipped)`,
     s.crc_errors > 0 ? 'warn' : ''],
    ['reconnects', String(s.reconnects)],
    ...(s.last_error ? [['last error', s.last_error, s.state === 'CONNECTED' ? 'warn' : 'fault']] : []),
  ]]];
  for (const [name, l] of Object.entries(rtk.links)) {
    blocks.push([`link ${name}`, l.enabled ? [
      ['rate', `${fmt(l.bytes_per_s, 0)} B/s · ${fmt(l.frames_per_s, 1)} frames/s`],
      ['newest frame', l.last_frame_age_s === null ? 'none yet' : `${fmt(l.last_frame_age_s, 1)} s ago`],
      ['sent', `${l.frames} frames, ${l.bytes} bytes`],
      ['send failures', String(l.send_failures), l.send_failures > 0 ? 'fault' : ''],
    ] : [['state', 'disabled', 'stale']]]);
  }
  renderBlocks(box, blocks);
}

function renderPlan() {
  const box = $('#plan-body');
  box.replaceChildren();
  const p = view.plan;
  if (!p) {
    box.textContent = 'no missions on this ground station';
    drawMap();
    return;
  }
  const f = p.figures || {};
  box.appendChild(dl([
    ['missions', String(p.missions.length)],
    ['makespan', `${fmt(f.makespan_s, 0)} s`],
    ['imbalance', fmt(f.imbalance, 3)],
    ['path length', `${fmt(f.total_length_m, 0)} m`],
    ['re-plans', String(p.replans)],
  ]));
  drawMap();
}

function renderEvents() {
  const list = $('#events');
  const text = $('#event-filter').value.trim().toLowerCase();
  const level = $('#event-level').value;
  // Built again only when an event came or the filter changed.
  let newest = 0;
  for (const seq of view.events.keys()) newest = Math.max(newest, seq);
  const shown = `${newest} ${view.events.size} ${level} ${text}`;
  if (list.dataset.shown === shown) return;
  list.dataset.shown = shown;
  const levels = level === 'WARNING' ? new Set(['WARNING', 'ERROR']) : level ? new Set([level]) : null;
  const rows = [...view.events.values()].sort((a, b) => b.seq - a.seq).filter((e) =>
    (!levels || levels.has(e.level)) &&
    (!text || e.text.toLowerCase().includes(text) || String(e.agent) === text));
  list.replaceChildren(...rows.slice(0, 200).map((e) => el('li', { class: e.level },
    `${new Date(e.t * 1000).toISOString().substring(11, 21)} ${e.agent ? `MAV ${e.agent}` : 'GS   '} ${e.text}`)));
}

// --- map ----------------------------------------------------------------------------------------

// What the map shows: the arena being set up with its last plan (no progress), or the running
// plan.
function shownPlan() {
  const s = view.setup;
  if (s.show && s.arena) return { arena: s.arena, missions: s.plan ? s.plan.missions : [], live: false };
  return view.plan ? { arena: view.plan.arena, missions: view.plan.missions, live: true } : null;
}

let mapTransform = null;     // {b, scale, ox, oy} of the last drawing
let frozenBounds = null;     // the bounds kept while a corner is dragged
let dragging = null;         // {ring: [[e, n]...], index, moved}

function bounds() {
  if (frozenBounds) return frozenBounds;
  const pts = [];
  const shown = shownPlan();
  if (shown) pts.push(...shown.arena.boundary);
  if (view.state) for (const m of view.state.mavs) if (m.has_odometry) pts.push(m.position);
  if (!pts.length) return null;
  let [x0, y0, x1, y1] = [Infinity, Infinity, -Infinity, -Infinity];
  for (const p of pts) {
    x0 = Math.min(x0, p[0]); x1 = Math.max(x1, p[0]);
    y0 = Math.min(y0, p[1]); y1 = Math.max(y1, p[1]);
  }
  const pad = Math.max(5, 0.05 * Math.max(x1 - x0, y1 - y0));
  return [x0 - pad, y0 - pad, x1 + pad, y1 + pad];
}

function drawMap() {
  const canvas = $('#map');
  const g = canvas.getContext('2d');
  g.clearRect(0, 0, canvas.width, canvas.height);
  const b = bounds();
  if (!b) return;
  const scale = Math.min(canvas.width / (b[2] - b[0]), canvas.height / (b[3] - b[1]));
  const ox = (canvas.width - scale * (b[2] - b[0])) / 2;
  const oy = (canvas.height - scale * (b[3] - b[1])) / 2;
  mapTransform = { b, scale, ox, oy };
  const px = (p) => [ox + scale * (p[0] - b[0]), canvas.height - oy - scale * (p[1] - b[1])];
  const ring = (pts) => {
    g.beginPath();
    pts.forEach((p, i) => { const [x, y] = px(p); if (i) g.lineTo(x, y); else g.moveTo(x, y); });
    g.closePath();
  };
  const line = (pts) => {
    g.beginPath();
    pts.forEach((p, i) => { const [x, y] = px(p); if (i) g.lineTo(x, y); else g.moveTo(x, y); });
  };

  const p = shownPlan();
  const handles = [];
  if (p) {
    ring(p.arena.boundary);
    g.fillStyle = '#fbfcf8'; g.fill();
    g.strokeStyle = '#333'; g.lineWidth = 2; g.stroke();
    for (const m of p.missions) {
      for (const r of m.regions || []) {
        ring(r);
        g.fillStyle = colour(m.id) + '22'; g.fill();
        g.strokeStyle = colour(m.id) + '88'; g.lineWidth = 1; g.stroke();
      }
    }
    for (const k of [...p.arena.keepouts.map((k) => k.ring), ...p.arena.holes]) {
      ring(k);
      g.fillStyle = '#c6282840'; g.fill();
      g.strokeStyle = '#c62828'; g.lineWidth = 1.5; g.stroke();
    }
    for (const m of p.missions) {
      if (!m.path || m.path.length < 2) continue;
      const row = p.live && view.state && view.state.mavs.find((v) => v.id === m.id);
      const done = row && row.mission_id === m.mission_id ? Math.min(row.waypoint_index, m.path.length - 1) : 0;
      line(m.path);
      g.strokeStyle = colour(m.id) + '77'; g.lineWidth = 1; g.setLineDash([4, 3]); g.stroke();
      g.setLineDash([]);
      if (done > 0) {
        line(m.path.slice(0, done + 1));
        g.strokeStyle = colour(m.id); g.lineWidth = 2.5; g.stroke();
      }
    }
    if (p.arena.dropbox) {
      const [x, y] = px(p.arena.dropbox);
      g.fillStyle = '#6d4c41'; g.fillRect(x - 6, y - 6, 12, 12);
      g.fillStyle = '#000'; g.font = '11px sans-serif'; g.fillText('drop box', x + 8, y + 4);
    }
    for (const [id, l] of Object.entries(p.arena.launches)) {
      const [x, y] = px(l);
      g.strokeStyle = colour(Number(id)); g.lineWidth = 1.5;
      g.beginPath(); g.arc(x, y, 5, 0, 2 * Math.PI); g.stroke();
    }
    if (!p.live) {
      // The corners the operator may drag: the boundary's and every keep-out's.
      const rings = [['arena', 'arena', p.arena.boundary],
                     ...p.arena.keepouts.map((k) => ['keepout', k.name, k.ring])];
      for (const [kind, name, r] of rings) {
        r.forEach((q, index) => {
          const [x, y] = px(q);
          g.fillStyle = '#fff'; g.strokeStyle = kind === 'arena' ? '#333' : '#c62828'; g.lineWidth = 1.5;
          g.fillRect(x - 4, y - 4, 8, 8); g.strokeRect(x - 4, y - 4, 8, 8);
          handles.push({ kind, name, index, x: Math.round(x * 10) / 10, y: Math.round(y * 10) / 10 });
        });
      }
    }
  }
  // The corners that can be dragged (canvas pixels), for scripts and tests.
  canvas.dataset.handles = JSON.stringify(handles);

  const drawn = [];
  if (view.state) {
    // The trails, one path per colour: a stroke each costs far more than its segments.
    const trails = new Map();
    for (const m of view.state.mavs) {
      const trail = view.trails.get(m.id) || [];
      if (!m.has_odometry || trail.length < 2) continue;
      if (!trails.has(colour(m.id))) trails.set(colour(m.id), []);
      trails.get(colour(m.id)).push(trail);
    }
    g.lineWidth = 1.5;
    for (const [c, list] of trails) {
      g.beginPath();
      for (const trail of list) {
        trail.forEach((q, i) => { const [x, y] = px(q); if (i) g.lineTo(x, y); else g.moveTo(x, y); });
      }
      g.strokeStyle = c + 'bb'; g.stroke();
    }
    for (const m of view.state.mavs) {
      if (!m.has_odometry) continue;
      const [x, y] = px(m.position);
      const speed = Math.hypot(m.velocity[0], m.velocity[1]);
      const heading = speed > 0.1 ? Math.atan2(m.velocity[1], m.velocity[0]) : Math.PI / 2;
      g.save();
      g.translate(x, y);
      g.rotate(-heading);
      g.beginPath(); g.moveTo(11, 0); g.lineTo(-7, 6); g.lineTo(-4, 0); g.lineTo(-7, -6); g.closePath();
      g.fillStyle = m.link === 'UP' ? colour(m.id) : '#9aa1ad'; g.fill();
      g.strokeStyle = '#000'; g.lineWidth = 1; g.stroke();
      g.restore();
      g.fillStyle = '#000'; g.font = 'bold 12px sans-serif';
      g.fillText(`${m.id}`, x + 9, y - 8);
      drawn.push({ id: m.id, x: Math.round(x * 10) / 10, y: Math.round(y * 10) / 10 });
    }
  }
  // What the map shows, for scripts and tests: the MAVs drawn and where (canvas pixels).
  canvas.dataset.mavs = JSON.stringify(drawn);
  // The legend's entries are kept and their text rewritten where it changed.
  const legend = $('#map-legend');
  const byId = new Map(view.state ? view.state.mavs.map((m) => [m.id, m]) : []);
  drawn.forEach((d, k) => {
    let entry = legend.children[k];
    if (!entry || entry.dataset.id !== String(d.id)) {
      entry = el('span', { 'data-id': d.id });
      const i = el('i'); i.style.background = colour(d.id);
      entry.append(i, document.createTextNode(''));
      legend.insertBefore(entry, legend.children[k] || null);
    }
    const m = byId.get(d.id);
    setText(entry.lastChild, `MAV ${d.id} (${fmt(m.position[0], 1)}, ${fmt(m.position[1], 1)}) m, ${fmt(m.position[2], 1)} m up`);
  });
  while (legend.children.length > drawn.length) legend.lastChild.remove();
}

// --- arena set-up -------------------------------------------------------------------------------

async function api(method, path, body, contentType = 'application/json') {
  const token = $('#token').value.trim();
  const headers = {};
  if (body !== undefined) headers['Content-Type'] = contentType;
  if (token) headers.Authorization = `Bearer ${token}`;
  const res = await fetch(path, { method, headers, body, cache: 'no-store' });
  let doc = null;
  try { doc = await res.json(); } catch (err) { doc = { error: res.statusText }; }
  return { ok: res.ok, status: res.status, doc };
}

function setupReply(text, cls) {
  const r = $('#setup-reply');
  r.className = `reply ${cls || ''}`;
  r.textContent = text;
}

function takeSetup(doc) {
  const s = view.setup;
  s.arena = doc.arena;
  s.arenaVersion = doc.arena_version;
  s.plan = doc.plan;
  if (!s.defaults) {
    s.defaults = doc.defaults;
    const d = doc.defaults;
    $('#setup-mavs').value = d.mavs;
    $('#setup-mavs').max = d.fleet_ids.length;
    $('#setup-altitude').value = d.altitudes[0];
    $('#setup-step').value = d.altitudes.length > 1 ? d.altitudes[1] - d.altitudes[0] : 1;
    $('#setup-fov').value = d.fov_deg;
    $('#setup-overlap').value = d.overlap;
  }
  renderSetup();
}

function renderSetup() {
  const box = $('#setup-body');
  box.replaceChildren();
  const s = view.setup;
  if (!s.arena) {
    box.textContent = 'no missions on this ground station';
    return;
  }
  const a = s.arena;
  const header = `arena ${a.boundary.length} corners, ${a.keepouts.length} keep-outs (${a.keepouts.map((k) => k.name).join(', ')})`;
  if (!s.plan) {
    box.textContent = `${header}; not planned yet`;
  } else {
    const f = s.plan.figures;
    box.appendChild(el('div', {}, header));
    box.appendChild(dl([
      ['MAVs', String(s.plan.missions.length)],
      ['area', `${fmt(f.area_m2, 0)} m²`],
      ['makespan', `${fmt(f.makespan_s, 0)} s`],
      ['imbalance', fmt(f.imbalance, 3)],
      ['path length', `${fmt(f.total_length_m, 0)} m`],
      ['sharing', `${f.strategy} (${f.decomposition})`],
      ['planned in', `${fmt(f.planning_ms, 0)} ms`],
      ...s.plan.missions.map((m) => [`MAV ${m.id}`,
        `${fmt(m.altitude_m, 1)} m up, ${fmt(m.area_m2, 0)} m², ${fmt(m.time_s, 0)} s`]),
      ...f.warnings.map((w) => ['warning', w, 'warn']),
    ]));
  }
  $('#map').classList.toggle('editing', s.show);
  drawMap();
}

// The arena in the keys of Aerie's arena YAML (JSON is YAML), as POST /api/arena reads it.
function arenaDocument(a) {
  const doc = {
    origin: { latitude: a.origin.latitude_deg, longitude: a.origin.longitude_deg, height: a.origin.height_m },
    arena: { enu: a.boundary },
  };
  if (a.holes.length) doc.arena.holes = a.holes.map((h) => ({ enu: h }));
  if (a.keepouts.length) doc.keepouts = a.keepouts.map((k) => ({ name: k.name, enu: k.ring }));
  if (a.dropbox) doc.dropbox = { enu: a.dropbox };
  const launches = Object.entries(a.launches);
  if (launches.length) doc.launches = launches.map(([id, p]) => ({ agent: Number(id), enu: p }));
  return JSON.stringify(doc);
}

async function postArena(text, what) {
  setupReply(`${what}: sending…`);
  try {
    const r = await api('POST', '/api/arena', text, 'application/yaml');
    if (!r.ok) {
      setupReply(`${what}: ${r.status} ${r.doc.error}`, 'refused');
      await loadSetup();  // back to what the ground station holds
      return;
    }
    view.setup.show = true;
    $('#setup-show').checked = true;
    takeSetup(r.doc);
    setupReply(`${what}: arena set`, 'accepted');
  } catch (err) {
    setupReply(`${what}: no answer (${err.message})`, 'refused');
  }
}

async function planSetup() {
  const num = (sel) => Number($(sel).value);
  const body = {
    mavs: num('#setup-mavs'), altitude_m: num('#setup-altitude'), altitude_step_m: num('#setup-step'),
    fov_deg: num('#setup-fov'), overlap: num('#setup-overlap'),
  };
  setupReply('plan: planning…');
  try {
    const r = await api('POST', '/api/plan', JSON.stringify(body));
    if (!r.ok) {
      setupReply(`plan: ${r.status} ${r.doc.error}`, 'refused');
      return;
    }
    view.setup.plan = r.doc;
    view.setup.show = true;
    $('#setup-show').checked = true;
    renderSetup();
    setupReply(`plan: makespan ${fmt(r.doc.figures.makespan_s, 0)} s among ${r.doc.missions.length} MAVs`, 'accepted');
  } catch (err) {
    setupReply(`plan: no answer (${err.message})`, 'refused');
  }
}

async function sendSetup() {
  setupReply('send: sending…');
  try {
    const r = await api('POST', '/api/missions', '{}');
    if (!r.ok) {
      setupReply(`send: ${r.status} ${r.doc.error}`, 'refused');
      return;
    }
    setupReply(`send: missions ${r.doc.sent.map((m) => `${m.mission_id} to MAV ${m.id}`).join(', ')}`, 'accepted');
    view.setup.show = false;
    $('#setup-show').checked = false;
    await loadSetup();
  } catch (err) {
    setupReply(`send: no answer (${err.message})`, 'refused');
  }
}

async function loadSetup() {
  const r = await api('GET', '/api/setup');
  if (r.ok) takeSetup(r.doc);
  else renderSetup();
}

// Canvas pixels of a mouse event.
function canvasPoint(ev) {
  const canvas = $('#map');
  const rect = canvas.getBoundingClientRect();
  return [(ev.clientX - rect.left) * canvas.width / rect.width,
          (ev.clientY - rect.top) * canvas.height / rect.height];
}

function toEnu([x, y]) {
  const { b, scale, ox, oy } = mapTransform;
  const canvas = $('#map');
  return [Math.round(100 * (b[0] + (x - ox) / scale)) / 100,
          Math.round(100 * (b[1] + (canvas.height - oy - y) / scale)) / 100];
}

function setupMapEditing() {
  const canvas = $('#map');
  canvas.addEventListener('mousedown', (ev) => {
    const s = view.setup;
    if (!s.show || !s.arena || !mapTransform) return;
    const [x, y] = canvasPoint(ev);
    let best = null;
    for (const h of JSON.parse(canvas.dataset.handles || '[]')) {
      const d = Math.hypot(h.x - x, h.y - y);
      if (d <= 10 && (!best || d < best.d)) best = { ...h, d };
    }
    if (!best) return;
    const ring = best.kind === 'arena' ? s.arena.boundary : s.arena.keepouts.find((k) => k.name === best.name).ring;
    dragging = { ring, index: best.index, moved: false };
    frozenBounds = mapTransform.b;
    ev.preventDefault();
  });
  canvas.addEventListener('mousemove', (ev) => {
    if (!dragging) return;
    dragging.ring[dragging.index] = toEnu(canvasPoint(ev));
    dragging.moved = true;
    view.setup.plan = null;  // the plan was of the arena before the move
    drawMap();
  });
  const drop = () => {
    if (!dragging) return;
    const moved = dragging.moved;
    dragging = null;
    frozenBounds = null;
    if (moved) postArena(arenaDocument(view.setup.arena), 'corner moved');
  };
  canvas.addEventListener('mouseup', drop);
  canvas.addEventListener('mouseleave', drop);
}

function setupArenaPanel() {
  $('#arena-file').addEventListener('change', async (ev) => {
    const file = ev.target.files[0];
    if (file) await postArena(await file.text(), file.name);
  });
  $('#setup-show').addEventListener('change', (ev) => {
    view.setup.show = ev.target.checked;
    renderSetup();
  });
  $('#setup-plan').addEventListener('click', planSetup);
  $('#setup-send').addEventListener('click', sendSetup);
  $('#setup-running').addEventListener('click', async () => {
    const running = view.plan && view.plan.arena;
    if (running) await postArena(arenaDocument(running), 'running arena');
  });
  setupMapEditing();
}

// --- replay -------------------------------------------------------------------------------------

function clockText(t) {
  return new Date(t * 1000).toISOString().substring(11, 21);
}

function startReplay(r) {
  document.body.classList.add('replay');
  $('#replay-bar').hidden = false;
  $('#replay-source').textContent = `${r.source} · flight ${r.flight} (${r.flight_name})`;
  const slider = $('#replay-slider');
  slider.min = r.start;
  slider.max = r.end;
  slider.addEventListener('input', () => {
    view.sliding = true;
    $('#replay-time').textContent = `${clockText(Number(slider.value))} / ${clockText(r.end)}`;
  });
  slider.addEventListener('change', async () => {
    await replayRequest({ t: Number(slider.value) });
    view.sliding = false;
  });
  $('#replay-play').addEventListener('click', () => replayRequest({ playing: !view.replay.playing }));
  $('#replay-speed').addEventListener('change', (ev) => replayRequest({ speed: Number(ev.target.value) }));
}

async function replayRequest(body) {
  const out = $('#replay-reply');
  try {
    const r = await api('POST', '/api/replay', JSON.stringify(body));
    out.className = r.ok ? 'reply' : 'reply refused';
    out.textContent = r.ok ? '' : `replay: ${r.doc.error || r.status}`;
  } catch (err) {
    out.className = 'reply refused';
    out.textContent = `replay: no answer (${err.message})`;
  }
}

function renderReplay(r) {
  $('#replay-play').textContent = r.playing ? 'Pause' : 'Play';
  const speed = $('#replay-speed');
  if (Number(speed.value) !== r.speed) {
    if (![...speed.options].some((o) => Number(o.value) === r.speed))
      speed.appendChild(el('option', { value: r.speed }, `${r.speed}×`));
    speed.value = String(r.speed);
  }
  if (!view.sliding) {
    $('#replay-slider').value = r.t;
    $('#replay-time').textContent = `${clockText(r.t)} / ${clockText(r.end)}` +
      ` (${fmt(r.t - r.start, 1)} s of ${fmt(r.end - r.start, 1)} s)`;
  }
  setLink(r.playing ? `replay ×${r.speed}` : 'replay paused', r.playing ? '' : 'stale');
}

// --- start --------------------------------------------------------------------------------------

$('#token').value = sessionStorage.getItem('aerie-token') || '';
$('#token').addEventListener('change', () => sessionStorage.setItem('aerie-token', $('#token').value.trim()));
$('#event-filter').addEventListener('input', renderEvents);
$('#event-level').addEventListener('change', renderEvents);
setupFleetControls();
setupArenaPanel();
loadState()
  .then((doc) => { if (!doc.replay) return loadSetup().catch(() => setupReply('no set-up', 'refused')); })
  .catch(() => setLink('no state', 'fault'))
  .finally(connect);
