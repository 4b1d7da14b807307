// The workbench page: the live view over a WebSocket, goals by clicking on the table, the job
// buttons, the state and the job log. Plain JavaScript, no build step, nothing from the internet.
'use strict';

const $ = (id) => document.getElementById(id);
const page = {
  frames: 0,
  state: null,
  pendingGoal: null,
  lastEvent: 0,
  ws: null,
  errors: 0
};
window.pushbench = page;  // for the browser tests and for the curious

// ---- errors, where the operator looks: above the view ----
let errorTimer = null;
function showError(text) {
  const e = $('error');
  e.textContent = text;
  e.hidden = false;
  page.errors++;
  clearTimeout(errorTimer);
  errorTimer = setTimeout(() => {
    e.hidden = true;
  }, 8000);
}

async function api(method, path, body, type) {
  const opts = {method, headers: {}};
  if (body !== undefined) {
    opts.body = type ? body : JSON.stringify(body);
    opts.headers['Content-Type'] = type || 'application/json';
  }
  let res;
  try {
    res = await fetch(path, opts);
  } catch (err) {
    showError(`${method} ${path}: the server does not answer (${err.message})`);
    throw err;
  }
  const text = await res.text();
  let json = null;
  try {
    json = JSON.parse(text);
  } catch (_) { /* not JSON */
  }
  if (!res.ok) {
    const msg = json && json.error ? json.error : `${res.status} ${res.statusText}`;
    showError(`${path.replace('/api/', '')}: ${msg}`);
    const err = new Error(msg);
    err.status = res.status;
    err.field = json && json.field;
    throw err;
  }
  return json;
}

// ---- the view ----
const img = $('frame');
const overlay = $('overlay');
let frameUrl = null;
let frameLoading = false;  // a frame is decoding; the next waits in nextFrame
let nextFrame = null;      // the newest frame that arrived while one decoded (older ones dropped)

// Shows a streamed frame. One decodes at a time and the newest waiting one follows it, so that
// on a slow machine the view still advances (a new src on every message would cancel each decode
// before it ends) and page.frames counts frames that are on screen, not frames received.
function showFrame(blob) {
  if (frameLoading) {
    nextFrame = blob;
    return;
  }
  frameLoading = true;
  const url = URL.createObjectURL(blob);
  const done = (shown) => {
    if (shown) {
      if (frameUrl) URL.revokeObjectURL(frameUrl);
      frameUrl = url;
      page.frames++;
      $('waiting').hidden = true;
    } else {
      URL.revokeObjectURL(url);
    }
    frameLoading = false;
    if (nextFrame) {
      const b = nextFrame;
      nextFrame = null;
      showFrame(b);
    }
  };
  img.onload = () => done(true);
  img.onerror = () => done(false);
  img.src = url;
}

function viewPoint(ev) {
  // Client pixels -> pixels of the streamed view.
  const r = img.getBoundingClientRect();
  const v = page.state ? page.state.view : {width: 1280, height: 720};
  return {
    u: (ev.clientX - r.left) * v.width / r.width,
    v: (ev.clientY - r.top) * v.height / r.height
  };
}

function toTable(p) {
  const v = page.state.view;
  return {x: (p.u - v.cx) / v.scale, y: (v.cy - p.v) / v.scale};
}

function toView(x, y) {
  const v = page.state.view;
  return {u: v.cx + x * v.scale, v: v.cy - y * v.scale};
}

function panelAt(p) {
  const panels = (page.state && page.state.panels) || [];
  return panels.find(
      (r) => r.id === 'panel' && p.u >= r.x && p.u <= r.x + r.w && p.v >= r.y && p.v <= r.y + r.h);
}

function onTable(t) {
  const tb = page.state.table;
  return Math.abs(t.x) <= tb.width / 2 && Math.abs(t.y) <= tb.height / 2;
}

// Where a goal leaves the object no room (the engine's one rule, whatever the method: beside
// the walls, the boxes and the table's edge): shaded, so that the operator sees where goals are
// possible for the object on the table now.
function roomShown() {
  const s = page.state;
  return !!(s && s.goal_room);
}
function drawRoom(g, sx, sy) {
  if (!roomShown()) return;
  const room = page.state.goal_room, tb = page.state.table;
  g.fillStyle = 'rgba(120, 40, 40, 0.28)';
  for (let j = 0; j < room.rows; ++j) {
    for (let i = 0; i < room.columns; ++i) {
      if (room.cells[j * room.columns + i] === '1') continue;
      const x0 = -tb.width / 2 + i * room.step, y1 = -tb.height / 2 + (j + 1) * room.step;
      const a = toView(x0, y1), b = toView(x0 + room.step, y1 - room.step);
      g.fillRect(a.u * sx, a.v * sy, (b.u - a.u) * sx, (b.v - a.v) * sy);
    }
  }
}

function drawOverlay() {
  const r = overlay.getBoundingClientRect();
  overlay.width = Math.round(r.width);
  overlay.height = Math.round(r.height);
  const g = overlay.getContext('2d');
  g.clearRect(0, 0, overlay.width, overlay.height);
  if (!page.state) return;
  const v = page.state.view;
  const sx = overlay.width / v.width, sy = overlay.height / v.height;
  drawRoom(g, sx, sy);
  if (!page.pendingGoal) return;
  // The goal as clicked, drawn at once; the engine's own goal appears in the frames.
  const p = toView(page.pendingGoal.x, page.pendingGoal.y);
  const rad = 0.022 * v.scale * sx;
  g.strokeStyle = page.pendingGoal.rejected ? '#c0392b' : '#149637';
  g.lineWidth = 2;
  g.setLineDash([5, 4]);
  g.beginPath();
  g.arc(p.u * sx, p.v * sy, rad, 0, 2 * Math.PI);
  g.stroke();
  g.setLineDash([]);
  g.beginPath();
  g.moveTo(p.u * sx - 8, p.v * sy);
  g.lineTo(p.u * sx + 8, p.v * sy);
  g.moveTo(p.u * sx, p.v * sy - 8);
  g.lineTo(p.u * sx, p.v * sy + 8);
  g.stroke();
  if (page.pendingGoal.theta !== undefined) {
    // The heading as an arrow of 7 cm, as the engine draws it.
    const th = page.pendingGoal.theta, len = 0.07 * v.scale * sx;
    const ex = p.u * sx + len * Math.cos(th), ey = p.v * sy - len * Math.sin(th);
    g.lineWidth = 3;
    g.beginPath();
    g.moveTo(p.u * sx, p.v * sy);
    g.lineTo(ex, ey);
    for (const side of [-1, 1]) {
      g.moveTo(ex, ey);
      g.lineTo(ex - 12 * Math.cos(th + side * 0.45), ey + 12 * Math.sin(th + side * 0.45));
    }
    g.stroke();
  }
}

// Mouse on the view: on a panel it drives the ImGui widgets; on the table a click sets a goal,
// and a drag from the goal gives it a heading (the direction of the drag).
let panelDown = false;
let goalDown = null;          // the press on the table: {t: table point, p: view point}
const kDragPx = 12;           // view pixels a press must move to count as a drag
function dragHeading(down, p) {
  // Heading in the table frame (rad): the view's v axis points down, the table's y up.
  if (Math.hypot(p.u - down.p.u, p.v - down.p.v) < kDragPx) return undefined;
  return Math.atan2(down.p.v - p.v, p.u - down.p.u);
}
// One input at a time, in order: fetches in flight together may reach the server in any order,
// and a release that overtakes its press loses the click.
let uiChain = Promise.resolve();
function sendUi(p, buttons) {
  uiChain = uiChain.then(() => api('POST', '/api/ui', {x: p.u, y: p.v, buttons}).catch(() => {}));
}
img.addEventListener('mousedown', (ev) => {
  ev.preventDefault();
  if (!page.state) return;
  const p = viewPoint(ev);
  if (panelAt(p)) {
    panelDown = true;
    sendUi(p, 1);
  } else if (ev.button === 0) {
    goalDown = {t: toTable(p), p};
  }
});
window.addEventListener('mouseup', (ev) => {
  if (!page.state) return;
  if (panelDown) {
    panelDown = false;
    sendUi(viewPoint(ev), 0);
  } else if (goalDown) {
    const down = goalDown;
    goalDown = null;
    setGoal(down.t, dragHeading(down, viewPoint(ev)));
  }
});
let lastMove = 0;
img.addEventListener('mousemove', (ev) => {
  if (!page.state) return;
  const p = viewPoint(ev);
  const now = performance.now();
  if ((panelAt(p) || panelDown) && now - lastMove > 40) {
    lastMove = now;
    sendUi(p, panelDown ? 1 : 0);
  }
});
// While dragging, the goal and its heading arrow follow the mouse (anywhere in the window).
window.addEventListener('mousemove', (ev) => {
  if (!goalDown || !page.state || !onTable(goalDown.t)) return;
  page.pendingGoal =
      {x: goalDown.t.x, y: goalDown.t.y, theta: dragHeading(goalDown, viewPoint(ev)), dragging: true};
  drawOverlay();
});
async function setGoal(t, theta) {
  if (!onTable(t)) {
    showError(`goal (${t.x.toFixed(3)}, ${t.y.toFixed(3)}) m is off the table`);
    return;
  }
  page.pendingGoal = {x: t.x, y: t.y, theta, rejected: false};
  drawOverlay();
  const body = {x: t.x, y: t.y, method: $('method').value};
  if (theta !== undefined) body.theta = theta;
  // A coverage needs a heading: the engine says so if there is none.
  const coverage = $('coverage').value;
  if (coverage !== '') body.coverage = Number(coverage);
  try {
    await api('POST', '/api/goal', body);
  } catch (err) {
    page.pendingGoal.rejected = true;
    drawOverlay();
  }
}
img.addEventListener('dragstart', (ev) => ev.preventDefault());
window.addEventListener('resize', drawOverlay);

// ---- the WebSocket: frames, state and events ----
function connect() {
  const ws =
      new WebSocket(`${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/ws`);
  ws.binaryType = 'blob';
  page.ws = ws;
  ws.onopen = () => {
    $('link').textContent = 'live';
    $('link').className = 'chip good';
  };
  ws.onclose = () => {
    $('link').textContent = 'reconnecting';
    $('link').className = 'chip bad';
    setTimeout(connect, 1000);
  };
  ws.onmessage = (m) => {
    if (typeof m.data !== 'string') {
      showFrame(m.data);
      return;
    }
    const msg = JSON.parse(m.data);
    if (msg.type === 'state')
      showState(msg.state);
    else if (msg.type === 'events')
      showEvents(msg.events);
  };
}

// ---- state and log ----
function fmt(x, d = 3) {
  return typeof x === 'number' ? x.toFixed(d) : '-';
}
function fillSelect(sel, names, current) {
  // A scene or object the server was started with from a file is not among the named ones: it
  // is listed too, so that the selector shows what is on the table.
  if (current && !names.includes(current)) names = [current, ...names];
  if (sel.dataset.names !== names.join('|')) {
    sel.innerHTML = '';
    for (const n of names) sel.add(new Option(n, n));
    sel.dataset.names = names.join('|');
  }
  if (document.activeElement !== sel) sel.value = current;
}
function setInput(id, value) {
  const e = $(id);
  if (document.activeElement !== e && e.dataset.edited !== '1') e.value = value;
}

function showState(s) {
  const first = !page.state;
  page.state = s;
  $('view').style.aspectRatio = `${s.view.width} / ${s.view.height}`;
  $('job').textContent =
      s.job.name === 'idle' ? 'idle' : `${s.job.name} #${s.job.id} ${s.job.phase || ''}`;
  $('job').className = s.job.name === 'idle' ? 'chip' : 'chip good';
  $('progress').value = s.job.progress;
  $('clock').textContent = `sim ${s.time.toFixed(1)} s, ${s.speed}x`;
  fillSelect($('object'), s.objects, s.object);
  fillSelect($('scene'), s.scenes, s.scene);
  setInput('k', s.params.k);
  setInput('kw', (s.params.kw * 100).toFixed(1));
  setInput('offset', (s.params.offset * 100).toFixed(1));
  setInput('speed', s.params.speed);
  $('strategy').textContent =
      `${s.strategy.samples} samples (${s.strategy.initial} initial, ` +
      `${s.strategy.collection}) in ${s.strategy.path}`;
  const t = s.tracking;
  const last = s.results.length ? s.results[s.results.length - 1] : null;
  const rows = [
    [
      'robot',
      `${fmt(s.robot.x)}, ${fmt(s.robot.y)} m, ${fmt(s.robot.theta * 180 / Math.PI, 1)} deg`
    ],
    [
      'object',
      `${fmt(s.object_pose.x)}, ${fmt(s.object_pose.y)} m, ${
          fmt(s.object_pose.theta * 180 / Math.PI, 1)} deg`
    ],
    [
      'goal',
      s.goal ? `${fmt(s.goal.x)}, ${fmt(s.goal.y)} m` +
              (s.goal.theta !== undefined ? `, ${fmt(s.goal.theta * 180 / Math.PI, 1)} deg` : '') :
               'none'
    ],
    [
      'coverage',
      s.coverage !== null && s.coverage !== undefined ?
          `${(s.coverage * 100).toFixed(1)} %` +
              (s.goal_tolerance && s.goal_tolerance.coverage !== null ?
                   ` (asked ${(s.goal_tolerance.coverage * 100).toFixed(1)} %)` :
                   '') :
          'none (a goal with a heading has one)'
    ],
    [
      'tracking',
      `${s.tracker}: robot ${t.robot_fresh ? 'fresh' : 'stale'} (${
          (t.robot_age * 1000).toFixed(0)} ms), ` +
          `object ${t.object_fresh ? 'fresh' : 'stale'} (${(t.object_age * 1000).toFixed(0)} ms)`
    ],
    [
      'tracking',
      `${t.rejections} rejections, ${t.deadman_stops} deadman stops${t.lost ? ', LOST' : ''}`
    ],
    [
      'collection',
      s.collect.target ?
          `${s.strategy.initial}/${s.collect.target} initial, ${s.collect.queries} queries, ` +
              `${s.collect.in_a_row} in a row` :
          '-'
    ],
    [
      'last result',
      last ? `${last.kind} #${last.job}: ${last.outcome}, ${last.time.toFixed(1)} s` +
              (last.final_error !== undefined ? `, ${(last.final_error * 1000).toFixed(1)} mm` :
                                                '') +
              (last.final_heading_error !== undefined ?
                   `, ${(last.final_heading_error * 180 / Math.PI).toFixed(1)} deg` :
                   '') :
                                                '-'
    ],
    ['engine', `${s.engine.deadline_misses} late ticks, ${s.viewers} viewers`],
  ];
  const body = $('state').tBodies[0];
  body.innerHTML = '';
  for (const [k, v] of rows) {
    const tr = body.insertRow();
    tr.insertCell().textContent = k;
    tr.insertCell().textContent = v;
  }
  // The engine's goal replaces the one drawn on click once it is there.
  if (page.pendingGoal && s.goal &&
      Math.hypot(s.goal.x - page.pendingGoal.x, s.goal.y - page.pendingGoal.y) < 1e-6) {
    page.pendingGoal.confirmed = true;
  }
  const busy = s.job.name !== 'idle';
  for (const id of ['collect', 'reset', 'object', 'scene']) $(id).disabled = busy;
  fillSelect($('start'), ['default', ...s.starts], s.start);
  $('start').disabled = busy;
  // The room changes with the scene and the object; drawn again when it does.
  const room = s.goal_room;
  const roomKey = `${s.scene}|${s.object}|` + (room ? `${room.columns}x${room.rows}:${room.cells}` : '');
  if (first || roomKey !== page.roomKey) {
    page.roomKey = roomKey;
    drawOverlay();
  }
}

function showEvents(events) {
  const log = $('log');
  for (const e of events) {
    if (e.seq <= page.lastEvent) continue;
    page.lastEvent = e.seq;
    const li = document.createElement('li');
    li.className = e.kind;
    li.textContent = `[${e.time.toFixed(1)} s] ${e.text}`;
    log.appendChild(li);
    if (e.kind === 'error' || e.kind === 'job_failed') showError(e.text);
  }
  while (log.children.length > 200) log.removeChild(log.firstChild);
  log.scrollTop = log.scrollHeight;
}

// ---- buttons ----

// A change of method may move the page's layout under the view: the overlay follows it.
$('method').onchange = drawOverlay;
$('stop').onclick = () => api('POST', '/api/stop', {}).catch(() => {});
$('collect').onclick = () => api('POST', '/api/collect', {
                               samples: Number($('samples').value),
                               evaluate: $('evaluate').checked,
                               active: $('active').checked
                             }).catch(() => {});
$('reset').onclick = () => {
  page.pendingGoal = null;
  drawOverlay();
  api('POST', '/api/reset', $('start').value ? {start: $('start').value} : {}).catch(() => {});
};
$('object').onchange = () => api('POST', '/api/object', {name: $('object').value}).catch(() => {});
$('scene').onchange = () => api('POST', '/api/scene', {name: $('scene').value}).catch(() => {});
for (const id of ['k', 'kw', 'offset', 'speed'])
  $(id).oninput = () => {
    $(id).dataset.edited = '1';
  };
$('apply').onclick = async () => {
  const body = {
    k: Number($('k').value),
    kw: Number($('kw').value) / 100,
    offset: Number($('offset').value) / 100,
    speed: Number($('speed').value)
  };
  try {
    await api('POST', '/api/params', body);
  } catch (_) {
    return;
  }
  for (const id of ['k', 'kw', 'offset', 'speed']) $(id).dataset.edited = '';
};
$('upload').onchange = async () => {
  const f = $('upload').files[0];
  if (!f) return;
  try {
    await api('PUT', '/api/strategy', await f.text(), 'text/csv');
  } catch (_) { /* shown */
  }
  $('upload').value = '';
};

connect();
